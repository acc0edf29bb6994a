// tests/md/test_stability.cpp -- the instability detection: blow-ups stopped, the aged force chain not.
#include "support.hpp"

// ---- stability ----------------------------------------------------------------------------------
TEST(Stability, LargeTimeStepIsCaught) {
  core::set_threads(1);
  const Packing& pk = packing200();
  Params q;
  q.dt = 0.6;  // above the aging-zone limit for G = 5 (estimate ~0.05), below the repulsion's ~1
  q.alpha = 0.99;
  Engine ok = start_shear(pk.p, pk.box, Params{}, const_aging(5.0), 0.01);
  for (int s = 0; s < 200; ++s) ok.step();  // dt = 0.01 is fine
  Engine e = start_shear(pk.p, pk.box, q, const_aging(5.0), 0.01);
  try {
    for (int s = 0; s < 2000; ++s) e.step();
    FAIL() << "no instability detected";
  } catch (const InstabilityError& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find("step"), std::string::npos) << m;
    EXPECT_NE(m.find("time step"), std::string::npos) << m;
  }
  EXPECT_NEAR(stable_dt_estimate(Params{}, 0.0, 2.0), 1.0, 1e-12);
}

// ---- instability detection: stop blow-ups only (docs/md.md, "Instability detection") ----------
namespace {
Engine aged_run_state() {
  const auto ck = read_checkpoint(std::filesystem::path(AGINGSHEAR_MD_TEST_DATA) /
                                  "aged_n3000_rate0.01_step14000.bin");
  Engine e = Engine::load_state(ck.state, log_aging());
  e.set_rate(0.01);
  return e;
}
}  // namespace

// The paper's aged run at gdot = 0.01 reaches d/S < 0.5 at step ~14500 through a force chain,
// with nothing blowing up: the old default stop (min_distance_ratio 0.5) ended it there; the
// default detection lets it run on, with sane energy and normal stress.
TEST(Stability, AgedForceChainRunsThrough) {
  core::set_threads(1);
  {
    Engine e = aged_run_state();
    Params q = e.params();
    q.min_distance_ratio = 0.5;  // the former default
    e.set_params(q);
    EXPECT_THROW(
        {
          try {
            e.run(700);
          } catch (const InstabilityError& err) {
            EXPECT_NE(std::string(err.what()).find("overlap"), std::string::npos) << err.what();
            throw;
          }
        },
        InstabilityError);
  }
  Engine e = aged_run_state();
  Params q = e.params();
  const Params defaults;
  q.min_distance_ratio = defaults.min_distance_ratio;
  q.max_step_move = defaults.max_step_move;
  q.max_kinetic = defaults.max_kinetic;
  e.set_params(q);
  EXPECT_EQ(q.min_distance_ratio, 0.0) << "the overlap stop is off by default";
  double smallest = 1.0, pyy = 0.0;
  for (int chunk = 0; chunk < 7; ++chunk) {
    ASSERT_NO_THROW(e.run(100));
    smallest = std::min(smallest, e.analyze().min_distance_ratio);
    pyy += e.last().p_yy() / 7.0;
  }
  EXPECT_LT(smallest, 0.5) << "the deep overlap of the recorded event";
  EXPECT_GT(smallest, 0.3);
  EXPECT_LT(e.last().kinetic_energy / 3000.0, 0.02);  // as in steady shear (0.006 here)
  EXPECT_NEAR(pyy, 0.2, 0.02);
}

// An energy runaway (every disk moving fast, no single step too long) is caught by md.max_kinetic.
TEST(Stability, EnergyRunawayIsCaught) {
  core::set_threads(1);
  const Packing& pk = packing200();
  Particles p = pk.p;
  core::RandomStream rng(3);
  for (std::size_t i = 0; i < p.size(); ++i) p.vx[i] = 2.0 * rng.normal(), p.vy[i] = 2.0 * rng.normal();
  Params q;
  q.barostat = Barostat::none;
  Engine e(q, const_aging(1.0), p, pk.box);  // kinetic energy ~4 per disk; a step moves ~0.03
  try {
    e.step();
    FAIL() << "no instability detected";
  } catch (const InstabilityError& err) {
    EXPECT_NE(std::string(err.what()).find("md.max_kinetic"), std::string::npos) << err.what();
  }
  q.max_kinetic = 100.0;
  Engine calm(q, const_aging(1.0), p, pk.box);
  EXPECT_NO_THROW(calm.step());
}

