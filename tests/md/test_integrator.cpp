// tests/md/test_integrator.cpp -- stress, energy and momentum, reversibility, threads and splits, barostat, preparation.
#include "support.hpp"

// ---- stress ------------------------------------------------------------------------------------
TEST(Stress, MatchesBruteForcePairSum) {
  core::set_threads(2);
  Particles p;
  LeesEdwardsBox box;
  liquid(300, 0.88, 4, 0.1, p, box);
  box.offset = -4.2;
  box.rate = 0.03;
  Params q;
  q.alpha = 0.9;
  q.min_distance_ratio = 0.0;
  Engine e(q, const_aging(3.0), p, box);
  const auto& pp = e.particles();
  const AgingWell w{q.v0, q.alpha};
  double sxx = 0, sxy = 0, syy = 0, dxy = 0, dyx = 0;
  std::vector<double> fx(pp.size()), fy(pp.size());
  for (std::size_t i = 0; i < pp.size(); ++i)
    for (std::size_t j = i + 1; j < pp.size(); ++j) {
      double dx, dy, dvx, dvy;
      e.box().pair(pp.x[i], pp.y[i], pp.vx[i], pp.vy[i], pp.x[j], pp.y[j], pp.vx[j], pp.vy[j], dx, dy, dvx, dvy);
      const double d = std::hypot(dx, dy), s = pp.radius[i] + pp.radius[j];
      if (d >= s) continue;
      const double dv = SoftDiskElastic::evaluate(d, s).dvdd + 3.0 * w.evaluate(d, s).dvdd;
      const double fxi = dv * dx / d, fyi = dv * dy / d;  // on i from j
      sxx += fxi * dx, sxy += fxi * dy, syy += fyi * dy;
      double gx, gy;
      ContactDashpot{q.damping}.evaluate(dvx, dvy, gx, gy);
      dxy += gx * dy, dyx += gy * dx;
      fx[i] += fxi + gx, fy[i] += fyi + gy, fx[j] -= fxi + gx, fy[j] -= fyi + gy;
    }
  const double a = e.box().area();
  EXPECT_NEAR(e.last().interaction.xx, sxx / a, 1e-12);
  EXPECT_NEAR(e.last().interaction.xy, sxy / a, 1e-12);
  EXPECT_NEAR(e.last().interaction.yy, syy / a, 1e-12);
  EXPECT_NEAR(e.last().dissipative.xy, dxy / a, 1e-12);
  EXPECT_NEAR(e.last().dissipative.yx, dyx / a, 1e-12);
  EXPECT_LT(e.last().interaction.xx, 0.0);  // compressed: p_xx > 0
  for (std::size_t i = 0; i < pp.size(); ++i) {
    EXPECT_NEAR(pp.fx[i], fx[i], 1e-10);
    EXPECT_NEAR(pp.fy[i], fy[i], 1e-10);
  }
}

// ---- integrator --------------------------------------------------------------------------------
// NVE (no dissipation, aging or shear): relative energy drift below 1e-5 over 1e4 steps at
// dt = 0.01 (see docs/md.md for the bound), momentum conserved to round-off.
TEST(Integrator, EnergyAndMomentumConserved) {
  core::set_threads(2);
  // the prepared packing (P = 0.2) with thermal velocities: a dense, jammed solid that rattles
  Particles p = packing200().p;
  const LeesEdwardsBox box = packing200().box;
  core::RandomStream rng(12);
  for (std::size_t i = 0; i < p.size(); ++i) p.vx[i] = 0.05 * rng.normal(), p.vy[i] = 0.05 * rng.normal();
  double px0 = 0, py0 = 0;
  for (std::size_t i = 0; i < p.size(); ++i) px0 += p.vx[i], py0 += p.vy[i];
  Engine e(conservative(), log_aging(), p, box);
  const double e0 = total_energy(e);
  double worst = 0.0, first = 0.0, last = 0.0;
  for (int s = 1; s <= 10000; ++s) {
    e.step();
    if (s % 10) continue;
    const double en = total_energy(e);
    worst = std::max(worst, std::abs(en - e0) / e0);
    if (s <= 1000) first += en / 100;
    if (s > 9000) last += en / 100;
  }
  const double drift = std::abs(last - first) / e0;
  std::printf("NVE: relative energy drift over 1e4 steps = %.3g, largest deviation %.3g (E0 = %.4g, rebuilds %lld)\n",
              drift, worst, e0, static_cast<long long>(e.rebuilds()));
  EXPECT_LT(drift, 1e-5);
  EXPECT_LT(worst, 1e-3);
  double px = 0, py = 0;
  for (std::size_t i = 0; i < p.size(); ++i) px += e.particles().vx[i], py += e.particles().vy[i];
  EXPECT_NEAR(px, px0, 1e-11);
  EXPECT_NEAR(py, py0, 1e-11);
}

TEST(Integrator, TimeReversible) {
  core::set_threads(1);
  Particles p;
  LeesEdwardsBox box;
  liquid(150, 0.85, 13, 0.05, p, box);
  Engine e(conservative(), log_aging(), p, box);
  const Particles start = p;  // indexed by id
  for (int s = 0; s < 500; ++s) e.step();
  for (auto& v : e.mutable_particles().vx) v = -v;
  for (auto& v : e.mutable_particles().vy) v = -v;
  for (int s = 0; s < 500; ++s) e.step();
  const auto& pp = e.particles();
  double worst = 0;
  for (std::size_t k = 0; k < pp.size(); ++k) {
    const int i = pp.id[k];
    double dx = pp.x[k] - start.x[i], dy = pp.y[k] - start.y[i];
    e.box().minimum_image(dx, dy);
    worst = std::max(worst, std::hypot(dx, dy));
  }
  EXPECT_LT(worst, 1e-8);
}


// Results do not depend on the thread count (bit for bit). The packing is tiled 4 x 4 (3200
// disks) so that the engine really runs its loops on two threads, and 7 x 7 (9800 disks, above
// the scatter threshold: one thread scatters every pair force, two store those that cross
// between the threads' ranges), with the barostat and without it (two threads drift ahead).
TEST(Integrator, IndependentOfThreadCount) {
  ASSERT_LT(3200u, scatter_threshold());
  ASSERT_GE(9800u, scatter_threshold());
  for (int k : {4, 7}) {
    const auto [p, box] = tiled_packing(k);
    for (Barostat baro : {Barostat::normal, Barostat::none}) {
      SCOPED_TRACE(std::to_string(p.size()) + " disks, barostat " + (baro == Barostat::none ? "none" : "normal"));
      expect_same_bits(shear_trace(p, box, baro, 1), shear_trace(p, box, baro, 2));
    }
  }
}

// Engine::run(k) keeps one parallel region over k steps, leaving it for each list rebuild: the
// same bits as k calls of step() on one thread, across several rebuilds (a fast shear), with and
// without the barostat, in chunks of several lengths (1, a few, longer than a rebuild interval).
TEST(Integrator, RunEqualsStepsAcrossRebuilds) {
  const auto [p, box] = tiled_packing(4);  // 3200 disks: two threads really run
  for (Barostat baro : {Barostat::none, Barostat::normal}) {
    SCOPED_TRACE(baro == Barostat::none ? "barostat none" : "barostat normal");
    Params q;
    q.barostat = baro;
    core::set_threads(1);
    Engine a = start_shear(p, box, q, log_aging(), 0.2);
    core::set_threads(2);
    Engine b = start_shear(p, box, q, log_aging(), 0.2);
    const std::int64_t r0 = b.rebuilds();
    std::vector<double> ta, tb;
    for (int chunk : {1, 7, 150, 2, 240, 1, 100}) {
      core::set_threads(1);
      for (int s = 0; s < chunk; ++s) a.step(s == chunk - 1);
      core::set_threads(2);
      b.run(chunk, true);
      ASSERT_EQ(a.step_count(), b.step_count());
      ASSERT_EQ(b.stress_step(), b.step_count());
      for (Engine* e : {&a, &b}) {
        auto& t = e == &a ? ta : tb;
        t.push_back(e->last().interaction.xy), t.push_back(e->box().ly);
        t.push_back(e->last().kinetic_energy), t.push_back(e->particles().x[777]);
      }
    }
    core::set_threads(1);
    EXPECT_GE(b.rebuilds() - r0, 3) << "the run should cross several list rebuilds";
    EXPECT_EQ(a.rebuilds(), b.rebuilds());
    expect_same_bits(ta, tb);
    EXPECT_EQ(a.particles().x, b.particles().x);
    EXPECT_EQ(a.particles().vy, b.particles().vy);
  }
}

// Any split of the blocks between two threads gives the same bits (run() moves the split to
// balance the threads' measured work): forced splits far from even (and all blocks on one
// thread, the other only signalling), below the scatter threshold
// (3200 disks, 13 blocks) and above it (9800 disks), with and without the barostat.
TEST(Integrator, AnyThreadSplitGivesTheSameBits) {
  for (int k : {4, 7}) {
    const auto [p, box] = tiled_packing(k);
    const std::ptrdiff_t nb = static_cast<std::ptrdiff_t>((p.size() + 255) / 256);
    for (Barostat baro : {Barostat::none, Barostat::normal}) {
      const auto ref = shear_trace(p, box, baro, 1);
      for (std::ptrdiff_t first : {std::ptrdiff_t{0}, std::ptrdiff_t{1}, nb / 3, nb - 2, nb}) {
        SCOPED_TRACE(std::to_string(p.size()) + " disks, thread 1 from block " + std::to_string(first));
        std::vector<double> split;
        {
          const ScopedThreadSplit forced(first);
          split = shear_trace(p, box, baro, 2);
        }
        expect_same_bits(ref, split);
      }
    }
  }
}

// An instability inside run() is reported as by step(): the same step, the same state after it.
TEST(Integrator, RunReportsAnInstabilityAsStepDoes) {
  const auto [p, box] = tiled_packing(4);
  Params q;
  q.dt = 0.14;  // unstable for G = 5 (estimate ~0.05): fails at step 40 here
  q.alpha = 0.99;
  q.barostat = Barostat::none;
  auto fail_at = [&](int threads, bool chunked) {
    core::set_threads(threads);
    Engine e = start_shear(p, box, q, const_aging(5.0), 0.01);
    std::string what;
    try {
      if (chunked) e.run(2000);
      else
        for (int s = 0; s < 2000; ++s) e.step();
    } catch (const InstabilityError& err) {
      what = err.what();
    }
    core::set_threads(1);
    return std::make_pair(what, e.particles().x);
  };
  const auto stepped = fail_at(1, false);
  ASSERT_FALSE(stepped.first.empty()) << "no instability detected";
  EXPECT_EQ(stepped.first.find("unstable at step 1 "), std::string::npos) << "should fail inside the run";
  const auto ran = fail_at(2, true);
  EXPECT_EQ(ran.first, stepped.first);
  EXPECT_EQ(ran.second, stepped.second);
}

// The pair-force scatter (set_scatter_threshold) changes no bit: the same sums in the same order.
TEST(Integrator, ScatterAndGatherGiveTheSameBits) {
  const auto [p, box] = tiled_packing(4);
  std::vector<double> scattered, scattered2, gathered;
  {
    const ScopedScatterThreshold always(0);
    scattered = shear_trace(p, box, Barostat::none, 1);
    scattered2 = shear_trace(p, box, Barostat::none, 2);
  }
  {
    const ScopedScatterThreshold never(std::size_t(1) << 40);
    gathered = shear_trace(p, box, Barostat::none, 1);
  }
  expect_same_bits(scattered, gathered);
  expect_same_bits(scattered2, gathered);
}

// ---- barostat -----------------------------------------------------------------------------------
TEST(Barostat, HoldsNormalStressInSteadyShear) {
  core::set_threads(2);
  const Packing& pk = packing200();
  Params q;
  q.barostat = Barostat::normal;
  q.v0 = 0.0;  // aging keeps compacting the layer for ever; the barostat is tested in steady state
  Engine e = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
  const double lx = e.box().lx;
  for (int s = 0; s < 4000; ++s) e.step();  // transient (strain 0.4)
  double sum = 0;
  const int m = 16000;
  for (int s = 0; s < m; ++s) {
    e.step();
    sum += e.last().p_yy();
  }
  const double mean = sum / m;
  std::printf("barostat: mean p_yy = %.5f (target 0.2), L_y = %.3f\n", mean, e.box().ly);
  EXPECT_NEAR(mean, 0.2, 0.002);
  EXPECT_EQ(e.box().lx, lx);
  EXPECT_GT(e.last().interaction.xy, 0.0);
}

TEST(Prepare, ReachesTargetPressure) {
  const Packing& pk = packing200();
  core::set_threads(1);
  Params q;
  q.v0 = 0.0;
  Engine e(q, log_aging(), pk.p, pk.box);
  const double p = 0.5 * (e.last().p_xx() + e.last().p_yy());
  EXPECT_NEAR(p, 0.2, 0.004);
  EXPECT_GT(packing_fraction(pk.p, pk.box), 0.84);
  EXPECT_NEAR(pk.box.lx, pk.box.ly, 1e-9);
}

// ---- stress on demand ---------------------------------------------------------------------------
TEST(Engine, StressOnDemandLeavesTrajectoryBitIdentical) {
  core::set_threads(2);
  const Packing& pk = packing200();
  Params q;
  q.barostat = Barostat::none;
  q.skin = 0.2;
  Engine a = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
  Engine b = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
  std::string sa, sb;
  for (int s = 1; s <= 700; ++s) {
    a.step();
    const bool need = s % 7 == 0;
    b.step(need);
    ASSERT_EQ(a.last().kinetic_energy, b.last().kinetic_energy) << s;
    ASSERT_EQ(a.last().contacts, b.last().contacts) << s;
    if (need) {
      EXPECT_EQ(b.stress_step(), s);
      ASSERT_EQ(a.last().interaction.xy, b.last().interaction.xy) << s;
      ASSERT_EQ(a.last().dissipative.yx, b.last().dissipative.yx) << s;
      ASSERT_EQ(a.last().kinetic.xy, b.last().kinetic.xy) << s;
      a.save_state(sa), b.save_state(sb);
      ASSERT_EQ(sa, sb) << s;  // every bit of the state, the stress included
    }
  }
  EXPECT_GT(a.rebuilds(), 1);
  // a barostat switched on right after a step without stress is refused
  b.step(false);
  Params on = q;
  on.barostat = Barostat::normal;
  b.set_params(on);
  EXPECT_THROW(b.step(), core::Error);
}


// Engines side by side, one per thread of an enclosing parallel loop (md flowcurve's points),
// run on their own thread each and give the bits they give alone. (An engine on one thread once
// took the enclosing region's team for its own and waited for a partner that never came.)
TEST(Integrator, EnginesSideBySideInAParallelLoop) {
  const auto [p, box] = tiled_packing(4);  // above the size where an engine would use threads
  core::set_threads(1);
  const auto alone = shear_trace(p, box, Barostat::normal, 1);
  core::set_threads(2);
  std::vector<std::vector<double>> side(2);
  core::parallel_for(2, [&](std::size_t k) {
    Params q;
    q.barostat = Barostat::normal;
    Engine e = start_shear(p, box, q, log_aging(), 0.01);
    e.set_max_threads(1);
    side[k] = step_trace(e, 300);
  });
  core::set_threads(1);
  expect_same_bits(alone, side[0]);
  expect_same_bits(alone, side[1]);
}
