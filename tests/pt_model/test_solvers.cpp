// tests/pt_model/test_solvers.cpp -- the solvers of one element: records across crossings, exact
// against CVODE, the energy ledger, the quasi-static limit, convergence orders, runaway detection.
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "support.hpp"

TEST(Solvers, ContinuityAndAgingClockResetAtCrossings) {
  const auto mp = paper(true);
  SolverParams sp;
  sp.kind = SolverKind::cvode;
  sp.rtol = 1e-9;
  const auto r = run(mp, sp, 0.05, 60, 7, 0.01);
  ASSERT_EQ(r.wells.size(), 60u);
  for (std::size_t i = 1; i < r.wells.size(); ++i) {
    EXPECT_EQ(r.wells[i].t_entry, r.wells[i - 1].t_exit);
    EXPECT_EQ(r.wells[i].well, r.wells[i - 1].well + 1);
  }
  // samples: x continuous (|dx| <= max speed * dt) and G back to ~1 right after each entry
  int resets = 0;
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const auto &a = r.samples[i - 1], &b = r.samples[i];
    EXPECT_LT(std::abs(b.x - a.x), 0.01 * 30.0);
    if (b.well != a.well) {
      ++resets;
      EXPECT_LT(b.g, 1.0 + 0.3 * 0.011);  // G(s) = 1 + (Gmax - 1)(1 - e^{-s/tau}) <= 1 + 0.3 s
    }
  }
  EXPECT_GT(resets, 30);
}

TEST(Solvers, MultiWellSlipsExactAndCvodeAgree) {
  const auto mp = paper(false);
  SolverParams ex, cv;
  cv.kind = SolverKind::cvode;
  cv.rtol = 1e-11;
  cv.atol = 1e-13;
  const auto a = run(mp, ex, 1e-3, 300), b = run(mp, cv, 1e-3, 300);
  int quick = 0;
  for (std::size_t i = 0; i < a.wells.size(); ++i) {
    EXPECT_NEAR(a.wells[i].t_exit, b.wells[i].t_exit, 1e-7 * a.wells[i].t_exit);
    if (a.wells[i].t_exit - a.wells[i].t_entry < 10.0) ++quick;  // passed through during a slip
  }
  EXPECT_GT(quick, 20);  // typical stick dwell ~ Delta / gdot = 1000
}

TEST(Solvers, ExactAndCvodeAgreeOnSigmaMean) {
  for (bool ag : {false, true})
    for (double rate : {1e-3, 0.1}) {
      const auto mp = paper(ag);
      SolverParams ex, cv;
      cv.kind = SolverKind::cvode;
      cv.rtol = 1e-11;
      cv.atol = 1e-13;
      const double a = mean_sigma(run(mp, ex, rate, 150), 20), b = mean_sigma(run(mp, cv, rate, 150), 20);
      EXPECT_NEAR(b / a, 1.0, 1e-6) << "aging " << ag << " rate " << rate;
    }
}

TEST(Solvers, EnergyBalance) {
  // E(t) - E(0) = W - D + A + sum of jumps at the crossings
  const auto mp = paper(true);
  PtModel m(mp, 0.02, core::RandomStream(11), true);
  SolverParams sp;
  sp.kind = SolverKind::cvode;
  sp.rtol = 1e-10;
  sp.atol = 1e-12;
  auto s = make_solver(sp, mp);
  const double e0 = m.energy(m.t, m.x);
  Records r;
  RunLimits lim;
  lim.wells = 400;
  s->run(m, lim, r);
  const double lhs = m.energy(m.t, m.x) - e0;
  const double rhs = m.work - m.dissipation + m.aging_work + m.jump_energy;
  EXPECT_GT(m.work, 100.0);
  EXPECT_GT(m.aging_work, 1.0);
  EXPECT_NEAR(lhs, rhs, 1e-6 * m.work);
}

TEST(Solvers, QuasiStaticLimitWithoutAging) {
  const auto mp = paper(false);
  const double qs = quasistatic_sigma(mp.landscape, mp.k0, core::RandomStream(5), 50, 1050);
  PtModel m(mp, 1e-7, core::RandomStream(5));
  auto s = make_solver(SolverParams{}, mp);
  WindowAverage w;
  w.first = 50;
  w.last = 1050;
  RunLimits lim;
  lim.wells = 1051;
  s->run(m, lim, w);
  EXPECT_GT(qs, 0.9);
  EXPECT_NEAR(w.int_sigma / w.time, qs, 1e-5 * qs);
}

TEST(Solvers, ConvergenceOrderAwayFromCrossings) {
  // inside well 0 (no crossing before t = 4 at this rate), aging on
  const auto mp = paper(true);
  auto final_x = [&](SolverParams sp) {
    PtModel m(mp, 0.05, core::RandomStream(9));
    m.x = -0.2;
    auto s = make_solver(sp, mp);
    Records r;
    RunLimits lim;
    lim.t_end = 4.0;
    s->run(m, lim, r);
    EXPECT_TRUE(r.wells.empty());
    return m.x;
  };
  const double ref = final_x(SolverParams{});
  for (auto kind : {SolverKind::euler, SolverKind::rk4}) {
    SolverParams sp;
    sp.kind = kind;
    sp.dt = 0.02;
    const double e1 = std::abs(final_x(sp) - ref);
    sp.dt = 0.01;
    const double e2 = std::abs(final_x(sp) - ref);
    const double order = std::log2(e1 / e2);
    EXPECT_NEAR(order, kind == SolverKind::euler ? 1.0 : 4.0, 0.15) << to_string(kind);
  }
}

TEST(Solvers, EulerInstabilityIsDetectedAndReported) {
  const auto mp = paper(true);
  const double bound = stable_step(SolverKind::euler, 2.0 * 4.0 + 0.3);
  SolverParams sp;
  sp.kind = SolverKind::euler;
  sp.dt = 1.1 * bound;
  try {
    run(mp, sp, 0.01, 20);
    FAIL() << "no error above the stable step";
  } catch (const core::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("ran away at t = "), std::string::npos) << msg;
    EXPECT_NE(msg.find("dt = "), std::string::npos) << msg;
    EXPECT_NE(msg.find("stable step here is dt < 0.24"), std::string::npos) << msg;
  }
  sp.dt = 0.9 * bound;
  EXPECT_NO_THROW(run(mp, sp, 0.01, 20));
}
