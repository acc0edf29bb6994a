// tests/md/test_evaluators.cpp -- the pair terms and the fast logarithm: forces against energies, the inlined law.
#include "support.hpp"

// ---- evaluators -------------------------------------------------------------------------------
TEST(Evaluators, ForceIsMinusEnergyDerivative) {
  const AgingWell well{0.01, 0.99};
  const AgingWell well8{0.01, 0.8};
  for (double s : {1.6, 2.0, 2.4}) {
    // sample the repulsion everywhere and the aging blend densely (both alphas), ends included
    std::vector<double> ds;
    for (int k = 1; k < 100; ++k) ds.push_back(s * (0.5 + 0.5 * k / 100.0));
    for (double alpha : {0.99, 0.8})
      for (int k = 0; k <= 40; ++k) ds.push_back(s * (alpha + (1 - alpha) * (0.001 + 0.998 * k / 40.0)));
    for (double d : ds) {
      const double h = 1e-7 * s;
      // finite differences straddling the curvature jumps at alpha S and S are not derivatives
      if (std::abs(d - 0.99 * s) < 10 * h || std::abs(d - 0.8 * s) < 10 * h || std::abs(d - s) < 10 * h) continue;
      auto fd = [&](auto f) { return (f(d + h) - f(d - h)) / (2 * h); };
      const double el = fd([&](double x) { return SoftDiskElastic::evaluate(x, s).energy; });
      EXPECT_NEAR(SoftDiskElastic::evaluate(d, s).dvdd, el, 1e-6) << d;
      for (const AgingWell* w : {&well, &well8}) {
        const double ag = fd([&](double x) { return w->evaluate(x, s).energy; });
        EXPECT_NEAR(w->evaluate(d, s).dvdd, ag, 1e-6 * (1 + std::abs(ag))) << "alpha " << w->alpha << " d " << d;
      }
    }
    // continuity of the aging force at both ends of the blend, depth V0
    EXPECT_NEAR(well.evaluate(0.99 * s * (1 + 1e-12), s).dvdd, 0.0, 1e-9);
    EXPECT_NEAR(well.evaluate(s * (1 - 1e-12), s).dvdd, 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(well.evaluate(0.9 * s, s).energy, -0.01);
    EXPECT_NEAR(well.evaluate(s * (1 - 1e-12), s).energy, 0.0, 1e-12);
    EXPECT_NEAR(well.evaluate(0.995 * s, s).energy, -0.005, 1e-12);  // midpoint u = 0
  }
  double fx, fy;
  ContactDashpot{0.3}.evaluate(1.0, -2.0, fx, fy);
  EXPECT_DOUBLE_EQ(fx, 0.3);
  EXPECT_DOUBLE_EQ(fy, -0.6);
}

// The engine's force loop (all three terms, constant G) against finite differences of its
// energy, for a dense configuration with many pairs in the aging blend zone.
TEST(Engine, ForcesAreMinusGradientOfEnergy) {
  core::set_threads(1);
  Particles p;
  LeesEdwardsBox box;
  liquid(120, 0.9, 3, 0.0, p, box);
  Params q = conservative();
  q.v0 = 0.01;
  q.alpha = 0.8;  // a wide blend zone: many pairs inside it
  box.offset = 3.7;
  Engine e(q, const_aging(2.5), p, box);
  int checked = 0;
  for (std::size_t i = 0; i < e.particles().size(); i += 7) {
    for (int c = 0; c < 2; ++c) {
      const double h = 1e-6;
      auto energy_at = [&](double delta) {
        Particles pp = e.particles();
        (c == 0 ? pp.x : pp.y)[i] += delta;
        Engine f(q, const_aging(2.5), pp, e.box());
        return f.analyze().potential_energy;
      };
      const double fd = -(energy_at(h) - energy_at(-h)) / (2 * h);
      const double f = (c == 0 ? e.particles().fx : e.particles().fy)[i];
      EXPECT_NEAR(f, fd, 1e-6 * (1 + std::abs(f)));
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(Engine, InlinedLogLawMatchesAgingLibrary) {
  core::set_threads(1);
  const Packing& pk = packing200();
  Params q;
  q.alpha = 0.9;  // many contacts in the blend zone
  auto run = [&](const aging::Aging& ag) {
    Engine e = start_shear(pk.p, pk.box, q, ag, 0.01);
    e.set_all_ages(500.0);
    return e;
  };
  const Engine a = run(log_aging());
  const Engine b = run(aging::Aging{aging::BoundedLog{30.0, 1e300, 0.0}, false});
  double worst = 0.0;
  for (std::size_t i = 0; i < a.particles().size(); ++i)
    worst = std::max(worst, std::abs(a.particles().fx[i] - b.particles().fx[i]));
  EXPECT_LT(worst, 1e-13);
  EXPECT_NE(a.last().interaction.xy, Engine(q, const_aging(0.0), pk.p, pk.box).last().interaction.xy);
}

// md::fast_log (the force pass's vectorisable logarithm) against std::log: within 1 ulp over the
// whole normal range, exact at 1, and G(0) = g0 exactly in the engine (log_tau0 by fast_log).
TEST(FastLog, WithinOneUlpOfStdLog) {
  auto ulps = [](double a, double b) {
    std::int64_t x, y;
    std::memcpy(&x, &a, 8);
    std::memcpy(&y, &b, 8);
    return std::abs(x - y);
  };
  core::RandomStream rng(7);
  std::int64_t worst = 0;
  double worst_x = 0.0;
  auto check = [&](double x) {
    const std::int64_t u = ulps(fast_log(x), std::log(x));
    if (u > worst) worst = u, worst_x = x;
  };
  for (int k = 0; k < 200000; ++k) check(std::exp(rng.uniform(-708.0, 709.0)));  // log-uniform
  for (int k = 0; k < 200000; ++k) check(rng.uniform(0.5, 2.0));                 // near 1
  for (int k = 0; k < 100000; ++k) check(30.0 + rng.uniform(0.0, 1e8));          // tau0 + age
  for (double x : {std::numeric_limits<double>::min(), std::numeric_limits<double>::max(), 2.0, 0.5,
                   std::sqrt(2.0), std::nextafter(std::sqrt(2.0), 2.0), std::nextafter(std::sqrt(2.0), 1.0),
                   std::nextafter(1.0, 2.0), std::nextafter(1.0, 0.0), 30.0, 1e8})
    check(x);
  EXPECT_LE(worst, 1) << "at x = " << worst_x;
  EXPECT_EQ(fast_log(1.0), 0.0);
}

// The saved state is a function of the state alone (no indeterminate padding bytes): a state
// loaded and saved again gives the same bytes, and so do two engines built the same way.
