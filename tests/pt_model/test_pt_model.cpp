// tests/pt_model/test_pt_model.cpp -- tier 1: landscape, exact well solution, solvers, drivers.
#include <gsl/gsl_integration.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <functional>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/threads.hpp"
#include "pt_model/drivers.hpp"
#include "pt_model/params.hpp"
#include "pt_model/propagator.hpp"
#include "pt_model/solver.hpp"
#include "pt_model/workprecision.hpp"

using namespace pt;

namespace {

ModelParams paper(bool aging_on) {
  ModelParams m;
  m.aging.law = aging_on ? aging::Law(aging::ExpSaturation{4.0, 10.0}) : aging::Law(aging::Constant{1.0});
  return m;
}

double quad(const std::function<double(double)>& f, double a, double b) {
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(1000);
  struct Ctx { const std::function<double(double)>* f; } ctx{&f};
  gsl_function F{[](double x, void* p) { return (*static_cast<Ctx*>(p)->f)(x); }, &ctx};
  double r = 0, err = 0;
  gsl_integration_qag(&F, a, b, 1e-300, 1e-13, 1000, GSL_INTEG_GAUSS61, w, &r, &err);
  gsl_integration_workspace_free(w);
  return r;
}

struct Records : Observer {
  std::vector<WellRecord> wells;
  std::vector<Sample> samples;
  void on_well(const WellRecord& r) override { wells.push_back(r); }
  void on_sample(const Sample& s) override { samples.push_back(s); }
};

Records run(const ModelParams& mp, SolverParams sp, double rate, std::int64_t wells, std::uint64_t seed = 7,
            double sample_dt = 0.0) {
  PtModel m(mp, rate, core::RandomStream(seed));
  auto s = make_solver(sp, mp);
  Records r;
  RunLimits lim;
  lim.wells = wells;
  lim.sample_dt = sample_dt;
  s->run(m, lim, r);
  return r;
}

double mean_sigma(const Records& r, std::size_t skip = 0) {
  double t = 0, I = 0;
  for (std::size_t i = skip; i < r.wells.size(); ++i) {
    t += r.wells[i].t_exit - r.wells[i].t_entry;
    I += r.wells[i].int_sigma;
  }
  return I / t;
}

}  // namespace

TEST(Landscape, WidthsInRangeDeterministicAndMemoryBounded) {
  LandscapeParams lp;
  Landscape a(lp, core::RandomStream(3)), b(lp, core::RandomStream(3));
  EXPECT_DOUBLE_EQ(a.well(0).centre(), 0.0);
  for (int k = 0; k < 1000; ++k) {
    const Well& w = a.well(k);
    EXPECT_GE(w.width(), lp.delta_min);
    EXPECT_LE(w.width(), lp.delta_max);
    if (k > 0) {
      EXPECT_EQ(w.left, a.well(k - 1).right);
    }
  }
  // visiting order does not change the wells: b draws well 500 first
  EXPECT_EQ(b.well(500).left, a.well(500).left);
  EXPECT_EQ(b.well(-3).width(), a.well(-3).width());
  Interface I(lp, aging::Aging{}, core::RandomStream(3));
  for (int k = 0; k < 100000; ++k) I.enter(+1, double(k));
  EXPECT_LT(I.landscape().stored(), 300u);
  EXPECT_EQ(I.well().left, a.well(100000).left);
}

TEST(ExactWell, ClosedFormWithoutAging) {
  AgingPropagator prop(aging::Aging{aging::Constant{1.0}, false}, 0.3);
  ExactWell ew(prop);
  const double k0 = 0.3, lam = 2.0 + k0, rate = 0.01, half = 0.6;
  const WellEntry e{-half, 2.0, rate, half};
  auto y = [&](double s) {  // independent: y = A + B s + (y0 - A) e^{-lam s}
    const double B = k0 * rate / lam, A = (k0 * e.z0 - B) / lam;
    return A + B * s + (e.y0 - A) * std::exp(-lam * s);
  };
  const auto ex = ew.solve(e, std::numeric_limits<double>::infinity());
  ASSERT_EQ(ex.direction, +1);
  EXPECT_NEAR(y(ex.s), half, 1e-13);
  EXPECT_LT(y(ex.s * (1 - 1e-9)), half);
  auto sig = [&](double s) { return k0 * (e.z0 + rate * s - y(s)); };
  EXPECT_NEAR(ex.int_sigma, quad(sig, 0, ex.s), 1e-11 * std::abs(ex.int_sigma));
  EXPECT_NEAR(ex.int_sigma2, quad([&](double s) { return sig(s) * sig(s); }, 0, ex.s), 1e-11 * ex.int_sigma2);
}

TEST(ExactWell, AgingMatchesIntegratingFactorQuadrature) {
  const aging::Aging ag{aging::ExpSaturation{4.0, 10.0}, false};
  AgingPropagator prop(ag, 0.3);
  ExactWell ew(prop);
  const double k0 = 0.3;
  const WellEntry e{-0.5, 1.0, 0.02, 0.5};
  auto phi = [&](double s) { return 2.0 * ag.integral(s) + k0 * s; };
  // y(s) = e^{-Phi(s)} [y0 + k0 int_0^s e^{Phi(u)} z(u) du], evaluated directly (s small: no overflow)
  auto y = [&](double s) {
    const double I = quad([&](double u) { return std::exp(phi(u) - phi(s)) * (e.z0 + e.rate * u); }, 0, s);
    return std::exp(-phi(s)) * e.y0 + k0 * I;
  };
  for (double s : {0.01, 0.3, 2.0, 7.5, 25.0, 60.0}) EXPECT_NEAR(ew.y_at(e, s), y(s), 2e-13) << "s = " << s;
  const auto ex = ew.solve(e, 30.0);  // stops at the age limit inside the well
  ASSERT_EQ(ex.direction, 0);
  auto sig = [&](double s) { return k0 * (e.z0 + e.rate * s - y(s)); };
  EXPECT_NEAR(ex.int_sigma, quad(sig, 0, 30.0), 1e-11 * std::abs(ex.int_sigma));
  EXPECT_NEAR(ex.int_sigma2, quad([&](double s) { return sig(s) * sig(s); }, 0, 30.0), 1e-11 * ex.int_sigma2);
  // beyond saturation the closed form continues smoothly
  const double ss = prop.saturation_age();
  EXPECT_GT(ss, 300.0);
  EXPECT_NEAR(ew.y_at(e, ss * (1 - 1e-12)), ew.y_at(e, ss * (1 + 1e-12)), 1e-11);
}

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

TEST(Params, BadValuesNameTheKey) {
  auto expect_error = [](const std::string& set, const std::string& key) {
    auto cfg = core::Config::from_defaults(default_toml());
    cfg.set(set);
    try {
      model_from_config(cfg);
      flowcurve_from_config(cfg);
      solver_from_config(cfg);
      FAIL() << set;
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error("pt.delta_min=2.0", "pt.delta_min = 2 > pt.delta_max = 1.5");
  expect_error("pt.k0=0", "pt.k0");
  expect_error("pt.k0=-1", "pt.k0");
  expect_error("pt.rates=[1e-3,-1e-2]", "pt.rates");
  expect_error("pt.solver=rk5", "pt.solver");
  expect_error("pt.dt=0", "pt.dt");
  SolverParams sp;
  ModelParams cos = paper(false);
  cos.landscape.kind = LandscapeKind::cosine;
  EXPECT_THROW(make_solver(sp, cos), core::Error);
}

TEST(Drivers, FlowCurveIndependentOfThreadsAndReentrant) {
  FlowCurveParams fp;
  fp.rates = {1e-3, 1e-2, 0.1, 1.0, 3.0, 10.0, 30.0};
  fp.wells = 150;
  fp.transient_wells = 20;
  fp.seeds = 3;
  const auto mp = paper(true);
  core::set_threads(1);
  const auto a = flow_curve(mp, SolverParams{}, fp, core::RandomStream(1));
  core::set_threads(2);
  const auto b = flow_curve(mp, SolverParams{}, fp, core::RandomStream(1));
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].sigma_mean, b.points[i].sigma_mean);
    EXPECT_EQ(a.points[i].sigma_sem, b.points[i].sigma_sem);
    EXPECT_GT(a.points[i].sigma_sem, 0.0);
    EXPECT_LT(a.points[i].sigma_sem, a.points[i].sigma_std);
  }
  const auto mn = find_minimum(a);
  EXPECT_TRUE(mn.reentrant);
  EXPECT_GT(mn.depth, 0.5);
  // without aging: monotone, linear at low rates
  const auto n = flow_curve(paper(false), SolverParams{}, fp, core::RandomStream(1));
  for (std::size_t i = 1; i < n.points.size(); ++i) EXPECT_GT(n.points[i].sigma_mean, n.points[i - 1].sigma_mean);
  EXPECT_FALSE(find_minimum(n).reentrant);
  const auto fit = fit_linear(n, 0.2);
  EXPECT_TRUE(fit.ok);
  EXPECT_GT(fit.sigma_c, 0.9);
  EXPECT_LT(fit.sigma_c, 1.3);
}

// ---- pt::CvodeIntegrator's custom linear-solver hook -----------------------------------------
#include "pt_model/cvode.hpp"

namespace {
// y' = A y with A = [[-a, b], [0, -c]]: exact y2 = y2(0) e^{-c t},
// y1 = e^{-a t} (y1(0) + b y2(0) (1 - e^{-(c - a) t}) / (c - a)).
struct Linear2 {
  double a = 1.0, b = 0.5, c = 30.0;
  void rhs(const double* y, double* yd) const {
    yd[0] = -a * y[0] + b * y[1];
    yd[1] = -c * y[1];
  }
};
}  // namespace

TEST(CvodeIntegrator, CustomLinearSolverMatchesDenseAndExact) {
  const Linear2 m;
  pt::CvodeIntegrator::Options o;
  o.rtol = 1e-10;
  o.atol = {1e-12};
  int setups = 0, solves = 0;
  double gamma = 0.0;
  auto run = [&](bool custom) {
    pt::CvodeIntegrator::Options oo = o;
    if (custom) {
      // (I - gamma A) x = b, upper triangular: back substitution with the gamma of the setup.
      oo.linear_solver.setup = [&](double, const double*, double g) {
        ++setups;
        gamma = g;
      };
      oo.linear_solver.solve = [&](const double* r, double* x) {
        ++solves;
        x[1] = r[1] / (1.0 + gamma * m.c);
        x[0] = (r[0] + gamma * m.b * x[1]) / (1.0 + gamma * m.a);
        return 0;
      };
    }
    pt::CvodeIntegrator cv(
        2, 1, [&](double, const double* y, double* yd) { m.rhs(y, yd); },
        [](double, const double* y, double* g) { g[0] = y[0] - 0.5; }, {}, oo);
    const double y0[2] = {1.0, 1.0};
    cv.reinit(0.0, y0);
    double t = 0.0, y[2] = {0, 0};
    EXPECT_EQ(cv.advance(10.0, t, y), pt::CvodeIntegrator::Stop::root);  // y1 falls through 0.5
    const double troot = t;
    cv.reinit(t, y);
    EXPECT_EQ(cv.advance(2.0, t, y), pt::CvodeIntegrator::Stop::reached);
    return std::array<double, 3>{troot, y[0], y[1]};
  };
  const auto dense = run(false);
  const auto custom = run(true);
  EXPECT_GT(setups, 0);
  EXPECT_GT(solves, setups);
  const double t = 2.0;
  const double y2 = std::exp(-m.c * t);
  const double y1 = std::exp(-m.a * t) * (1.0 + m.b * (1.0 - std::exp(-(m.c - m.a) * t)) / (m.c - m.a));
  EXPECT_NEAR(custom[1], y1, 1e-8);
  EXPECT_NEAR(custom[2], y2, 1e-8);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(custom[std::size_t(k)], dense[std::size_t(k)], 1e-8);
}

TEST(CvodeIntegrator, CustomLinearSolverErrorsAreCarriedAndCheckedAtConstruction) {
  pt::CvodeIntegrator::Options o;
  o.linear_solver.setup = [](double, const double*, double) {};
  auto rhs = [](double, const double* y, double* yd) { yd[0] = -y[0]; };
  EXPECT_THROW(pt::CvodeIntegrator(1, 0, rhs, {}, {}, o), core::Error);  // solve missing
  o.linear_solver.solve = [](const double*, double*) -> int { throw std::runtime_error("solve failed"); };
  EXPECT_THROW(pt::CvodeIntegrator(1, 0, rhs, {}, [](double, const double*, double* j) { j[0] = -1; }, o),
               core::Error);  // both a Jacobian and a custom solver
  pt::CvodeIntegrator cv(1, 0, rhs, {}, {}, o);
  const double y0 = 1.0;
  cv.reinit(0.0, &y0);
  double t = 0.0, y = 0.0;
  EXPECT_THROW(cv.advance(1.0, t, &y), std::runtime_error);
}
