// tests/pt_model/test_pt_model.cpp -- tier 1: landscape, exact well solution, solvers, drivers.
#include <gsl/gsl_integration.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>
#include <functional>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/threads.hpp"
#include "core/validate.hpp"
#include "ode/cvode.hpp"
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

// ---- the exact solver against CVODE: grazing exits and randomized landscapes (issue 14) -------
namespace {

// Fewer cases in unoptimised (Debug, sanitizer) builds; the Release run is the strong one.
#if defined(__OPTIMIZE__)
constexpr int kLawsPerKind = 2, kGrazesPerLaw = 2, kLandscapesPerLaw = 2, kWellsPerLandscape = 200;
#else
constexpr int kLawsPerKind = 1, kGrazesPerLaw = 1, kLandscapesPerLaw = 1, kWellsPerLandscape = 60;
#endif

double log_uniform(core::RandomStream& r, double a, double b) { return a * std::pow(b / a, r.uniform()); }

// A random aging law of kind k (0 exp_saturation, 1 log, 2 bounded_log, 3 power) with G(0) > 0.
aging::Aging random_law(core::RandomStream& r, int k) {
  aging::Aging a;
  if (k == 0) a.law = aging::ExpSaturation{1.0 + log_uniform(r, 0.3, 8.0), log_uniform(r, 1.0, 30.0)};
  else if (k == 1) a.law = aging::Logarithmic{log_uniform(r, 1.0, 50.0), r.uniform(0.2, 2.0)};
  else if (k == 2) {
    const double t0 = log_uniform(r, 1.0, 50.0);
    a.law = aging::BoundedLog{t0, t0 * log_uniform(r, 3.0, 1000.0), r.uniform(0.2, 2.0)};
  } else a.law = aging::PowerLaw{log_uniform(r, 1.0, 50.0), r.uniform(0.2, 0.8), r.uniform(0.2, 2.0)};
  return a;
}

// Independent single-well reference: CVODE on dy/ds = -(2 G(s) + k0) y + k0 (z0 + gdot s), roots
// y = +-half, the step capped at 1e-3 so that a short excursion beyond an edge is not stepped over.
WellExit cvode_well(const aging::Aging& ag, double k0, const WellEntry& e, double s_max) {
  ode::CvodeIntegrator::Options o;
  o.rtol = 1e-12;
  o.atol = {1e-14};
  o.max_step = 1e-3;
  o.root_direction = {+1, -1};
  ode::CvodeIntegrator cv(
      1, 2, [&](double s, const double* y, double* dy) { dy[0] = -(2.0 * ag.value(s) + k0) * y[0] + k0 * (e.z0 + e.rate * s); },
      [&](double, const double* y, double* g) {
        g[0] = y[0] - e.half;
        g[1] = y[0] + e.half;
      },
      [&](double s, const double*, double* J) { J[0] = -(2.0 * ag.value(s) + k0); }, o);
  WellExit out;
  out.s = s_max;
  out.y = e.y0;
  if (!(s_max > 1e-9)) return out;  // no early window
  cv.reinit(0.0, &e.y0);
  double s = 0.0, y = e.y0;
  if (cv.advance(s_max, s, &y) == ode::CvodeIntegrator::Stop::root) out.direction = cv.roots_found()[0] != 0 ? +1 : -1;
  out.s = s;
  out.y = y;
  return out;
}

// The random (law, k0) pairs of the randomized tests, kLawsPerKind of each kind, with their
// propagator tables (built once: ~0.1-0.3 s each).
struct LawCase {
  aging::Aging aging;
  double k0;
  std::shared_ptr<AgingPropagator> table;
};
const std::vector<LawCase>& law_cases() {
  static const std::vector<LawCase> cases = [] {
    std::vector<LawCase> v;
    core::RandomStream r(2024);
    for (int k = 0; k < 4; ++k)
      for (int l = 0; l < kLawsPerKind; ++l) {
        LawCase c;
        c.aging = random_law(r, k);
        c.k0 = log_uniform(r, 0.1, 1.0);
        c.table = make_propagator(c.aging, c.k0);
        v.push_back(c);
      }
    return v;
  }();
  return cases;
}

// End of the first interval [0, s1] on which d y* >= half, y* = k0 z / lambda (0 if y*(0) is inside):
// the only place where a mass entering at the opposite edge can leave on side d early.
double early_window(const aging::Aging& ag, double k0, const WellEntry& e, int d) {
  auto f = [&](double s) { return d * k0 * (e.z0 + e.rate * s) - e.half * (2.0 * ag.value(s) + k0); };
  if (f(0.0) < 0.0) return 0.0;
  double s = 0.0, ds = 1e-3;
  while (f(s + ds) >= 0.0 && s < 1e4) {
    s += ds;
    ds *= 1.5;
  }
  double a = s, b = s + ds;
  for (int i = 0; i < 100; ++i) {
    const double m = 0.5 * (a + b);
    (f(m) >= 0.0 ? a : b) = m;
  }
  return b;
}

}  // namespace

TEST(ExactSolver, GrazingExitOfIssue14MatchesCvode) {
  // pt flowcurve --set 'pt.rates=[0.01]' --set pt.seeds=3 --seed 11 (exp_saturation 4, 10): on the
  // third landscape the mass enters well 275 at t = 28019.78 unable to stay (y* above the right
  // edge), reaches the edge at age 1.3069 while the deepening well pulls y* back inside at 1.316.
  // The excursion beyond the edge (8e-6) fell inside one table piece [1.304, 1.413]: the exact
  // solver used to keep the mass for 1096 time units (sigma_mean 3.376228 against 3.377723).
  const auto mp = paper(true);
  SolverParams ex, cv;
  cv.kind = SolverKind::cvode;
  cv.rtol = 1e-11;
  cv.atol = 1e-13;
  auto run_on = [&](const SolverParams& sp) {
    PtModel m(mp, 0.01, core::RandomStream(11).split(2));
    auto s = make_solver(sp, mp);
    Records r;
    RunLimits lim;
    lim.wells = 280;
    s->run(m, lim, r);
    return r;
  };
  const auto a = run_on(ex), b = run_on(cv);
  ASSERT_EQ(a.wells.size(), b.wells.size());
  const auto& w = a.wells[275];
  EXPECT_EQ(w.well, 275);
  EXPECT_NEAR(w.t_entry, 28019.7836, 1e-3);
  EXPECT_NEAR(w.t_exit - w.t_entry, 1.3069037, 1e-6);
  EXPECT_EQ(w.direction, +1);
  for (std::size_t i = 0; i < a.wells.size(); ++i) {
    ASSERT_EQ(a.wells[i].well, b.wells[i].well) << i;
    EXPECT_NEAR(a.wells[i].t_exit, b.wells[i].t_exit, 1e-6) << "well " << i;
  }
}

TEST(ExactSolver, AgingLawsAreConcave) {
  // The exact solver's exit search relies on G'' <= 0 for every law (phi_d convex).
  core::RandomStream r(404);
  for (int k = 0; k < 4; ++k)
    for (int n = 0; n < 20; ++n) {
      const auto ag = random_law(r, k);
      double prev = ag.derivative(0.0);
      for (double s = 1e-3; s < 1e5; s *= 1.1) {
        const double d = ag.derivative(s);
        EXPECT_LE(d, prev * (1 + 1e-12) + 1e-300) << aging::kind_name(ag.law) << " s = " << s;
        EXPECT_GE(d, 0.0);
        prev = d;
      }
    }
}

TEST(ExactSolver, GrazingExitsAgreeWithCvodeRandomized) {
  // For random laws, k0, widths and rates: the entry at one edge is bisected (on z0, with the
  // CVODE reference) to the tangency at which the mass just fails to pass the far edge during the
  // well's early deepening; just beyond it (relative offsets 1e-3, 1e-5, 1e-7: overshoots ~1e-4 ..
  // 1e-8) the exact solver must leave where CVODE does, just below it it must stay. Both edges.
  core::RandomStream r(2025);
  int grazes = 0;
  for (const auto& lc : law_cases()) {
      const auto& ag = lc.aging;
      const double k0 = lc.k0;
      AgingPropagator prop(*lc.table);  // ExactWell may extend it
      ExactWell ew(prop);
      for (int g = 0; g < kGrazesPerLaw; ++g)
        for (int d : {+1, -1}) {
          const double half = r.uniform(0.15, 0.75), rate = log_uniform(r, 1e-3, 3.0);
          auto entry = [&](double z) { return WellEntry{-d * half, d * z, rate, half}; };
          auto passes = [&](double z) {
            const auto e = entry(z);
            const double s1 = early_window(ag, k0, e, d);
            return s1 > 0.0 && cvode_well(ag, k0, e, s1).direction == d;
          };
          double lo = half * (2.0 * ag.value(0.0) + k0) / k0, hi = 2.0 * lo + 1.0;
          for (int i = 0; i < 40 && !passes(hi); ++i) hi *= 2.0;
          ASSERT_TRUE(passes(hi));
          if (passes(lo)) continue;  // passes as soon as y* reaches the edge: no tangency
          for (int i = 0; i < 34; ++i) {
            const double m = 0.5 * (lo + hi);
            (passes(m) ? hi : lo) = m;
          }
          if (hi < 1.01 * half * (2.0 * ag.value(0.0) + k0) / k0) continue;  // tangency at entry: no early window below it
          ++grazes;
          for (double eps : {1e-3, 1e-5, 1e-7}) {
            for (int side : {+1, -1}) {
              const auto e = entry(hi * (1.0 + side * eps));
              const double s1 = early_window(ag, k0, e, d);
              const auto ref = cvode_well(ag, k0, e, s1);
              // past the window (an age limit at s1 would test y where it peaks, hiding the bug)
              const auto got = ew.solve(e, 4.0 * s1 + 10.0);
              char what[200];
              std::snprintf(what, sizeof what, "%s k0 %.6g half %.6g rate %.6g edge %d offset %+.0e",
                            aging::kind_name(ag.law).c_str(), k0, half, rate, d, side * eps);
              ASSERT_EQ(ref.direction, side > 0 ? d : 0) << what;
              if (side > 0) {
                EXPECT_EQ(got.direction, d) << what;
                EXPECT_NEAR(got.s, ref.s, 1e-5 * std::max(1.0, ref.s)) << what << ": exact s " << got.s;
              } else {
                EXPECT_TRUE(got.direction == 0 || got.s > s1) << what << ": exact leaves at " << got.s << " < " << s1;
              }
            }
          }
        }
  }
  EXPECT_GE(grazes, 4 * kLawsPerKind * kGrazesPerLaw);
}

TEST(ExactSolver, AgreesWithCvodeWellByWellRandomized) {
  // Random laws (all four kinds), k0, width ranges, rates 1e-3 .. 3 and landscapes: every well of
  // an exact run is rerun by the CVODE solver from the same entry state (trajectories themselves
  // may diverge: with aging the sequence of dwells is chaotic at some rates, an error of 1e-10
  // grows to order 1 in ~150 wells). Each well's exit side, dwell and int sigma must agree.
  core::RandomStream r(77);
  SolverParams sc;
  sc.kind = SolverKind::cvode;
  sc.rtol = 1e-11;
  sc.atol = 1e-13;
  std::int64_t checked = 0, passes = 0;
  for (const auto& lc : law_cases()) {
      ModelParams mp;
      mp.aging = lc.aging;
      mp.k0 = lc.k0;
      const auto& table = lc.table;
      for (int c = 0; c < kLandscapesPerLaw; ++c) {
        mp.landscape.delta_min = r.uniform(0.3, 1.0);
        mp.landscape.delta_max = mp.landscape.delta_min + r.uniform(0.0, 1.0);
        double rate = log_uniform(r, 1e-3, 3.0);
        // bounded dwells: the stress k0 gdot s passes the strength G(s) Delta_max well before s = 2000
        while (mp.k0 * rate * 2000.0 < 2.0 * mp.landscape.delta_max * mp.aging.value(2000.0)) rate *= 2.0;
        const core::RandomStream land = r.split(std::uint64_t(100 * checked + c));
        Records a;
        {
          PtModel m(mp, rate, land);
          RunLimits lim;
          lim.wells = kWellsPerLandscape;
          make_solver(SolverParams{}, mp, table)->run(m, lim, a);
        }
        auto cv = make_solver(sc, mp);
        PtModel m(mp, rate, land);
        for (std::size_t i = 0; i < a.wells.size(); ++i) {
          const auto& w = a.wells[i];
          m.interface().place(w.well, w.t_entry);
          m.t = w.t_entry;
          m.x = i == 0 ? 0.0 : (a.wells[i - 1].direction > 0 ? m.interface().well().left : m.interface().well().right);
          Records b;
          RunLimits lim;
          lim.wells = 1;
          cv->run(m, lim, b);
          ASSERT_EQ(b.wells.size(), 1u);
          const auto& q = b.wells[0];
          const double da = w.t_exit - w.t_entry, db = q.t_exit - q.t_entry;
          ASSERT_EQ(w.direction, q.direction) << aging::kind_name(mp.aging.law) << " rate " << rate << " well " << w.well;
          ASSERT_NEAR(da, db, 1e-6 * std::max(1.0, db)) << aging::kind_name(mp.aging.law) << " rate " << rate
                                                         << " well " << w.well << " t_entry " << w.t_entry;
          EXPECT_NEAR(w.int_sigma, q.int_sigma, 1e-6 * std::max(1.0, std::abs(q.int_sigma)));
          ++checked;
          if (da < 0.5 * (mp.landscape.delta_min / rate)) ++passes;
        }
      }
  }
  EXPECT_EQ(checked, 4 * kLawsPerKind * kLandscapesPerLaw * kWellsPerLandscape);
  EXPECT_GT(passes, checked / 10);  // many wells are crossed within slips
}

TEST(Drivers, RefinedMinimumMatchesAFineGrid) {
  // Issue 14: on the default 13-point grid (1e-5 .. 10) the reentrant minimum was reported at the
  // lowest point or a parabola through three coarse points: sigma 2.41 at gdot 0.98, while a fine
  // grid puts it at 1.95 near 1.44 (the minimum is sharp). refine_minimum must agree with a fine
  // grid within its stated errors; the coarse estimate (what was reported) must not.
  const auto mp = paper(true);
  FlowCurveParams fp;
  fp.rates = core::log_range(1e-5, 10.0, 13);
  fp.wells = 400;
  fp.transient_wells = 100;
  fp.seeds = 2;
  const core::RandomStream root(3);
  const auto table = make_propagator(mp.aging, mp.k0);
  const auto coarse = flow_curve(mp, SolverParams{}, fp, root, {}, table);
  const auto m = refine_minimum(mp, SolverParams{}, fp, root, coarse, table);
  ASSERT_TRUE(m.reentrant);
  ASSERT_TRUE(m.refined);
  EXPECT_TRUE(m.converged);
  EXPECT_EQ(m.added.size(), m.added_round.size());
  EXPECT_EQ(m.added.size(), std::size_t(2 * fp.refine_points * m.rounds));
  EXPECT_GT(m.sigma_err, 0.0);
  EXPECT_GT(m.rate_err, 0.0);
  EXPECT_LT(m.rate_lo, m.rate);
  EXPECT_GT(m.rate_hi, m.rate);
  // an independent fine grid, same landscapes: least-squares parabola near its lowest point
  FlowCurveParams fine = fp;
  fine.rates = core::log_range(1.1, 1.9, 49);
  const auto f = flow_curve(mp, SolverParams{}, fine, root, {}, table);
  std::size_t k = 0;
  for (std::size_t i = 1; i < f.points.size(); ++i)
    if (f.points[i].sigma_mean < f.points[k].sigma_mean) k = i;
  ASSERT_GT(k, 0u);
  ASSERT_LT(k + 1, f.points.size());
  const double xk = std::log10(f.points[k].rate);
  double S[5] = {0, 0, 0, 0, 0}, T[3] = {0, 0, 0};  // sums of u^n and sigma u^n, u = x - xk
  for (const auto& p : f.points) {
    const double u = std::log10(p.rate) - xk;
    if (std::abs(u) > 0.03) continue;
    double un = 1.0;
    for (int n = 0; n < 5; ++n, un *= u) {
      S[n] += un;
      if (n < 3) T[n] += p.sigma_mean * un;
    }
  }
  // normal equations of sigma = c0 + c1 u + c2 u^2 (Cramer)
  auto det3 = [](double a, double b, double c, double d, double e, double f2, double g, double h, double i) {
    return a * (e * i - f2 * h) - b * (d * i - f2 * g) + c * (d * h - e * g);
  };
  const double D = det3(S[0], S[1], S[2], S[1], S[2], S[3], S[2], S[3], S[4]);
  const double c0 = det3(T[0], S[1], S[2], T[1], S[2], S[3], T[2], S[3], S[4]) / D;
  const double c1 = det3(S[0], T[0], S[2], S[1], T[1], S[3], S[2], T[2], S[4]) / D;
  const double c2 = det3(S[0], S[1], T[0], S[1], S[2], T[1], S[2], S[3], T[2]) / D;
  ASSERT_GT(c2, 0.0);
  const double u_ref = -c1 / (2.0 * c2);
  const double rate_ref = std::pow(10.0, xk + u_ref), sigma_ref = c0 - c1 * c1 / (4.0 * c2);
  EXPECT_GT(rate_ref, 1.3);
  EXPECT_LT(rate_ref, 1.6);
  EXPECT_NEAR(m.sigma, sigma_ref, 3.0 * m.sigma_err + 2e-3) << "fine grid: " << sigma_ref << " at " << rate_ref;
  EXPECT_NEAR(m.rate, rate_ref, 2.0 * m.rate_err + 0.01 * rate_ref) << "refined " << m.rate << " +- " << m.rate_err;
  // the coarse estimate (pt.refine_minimum = false, the old report) is far off
  EXPECT_GT(m.coarse.sigma - sigma_ref, 0.2 * sigma_ref);
  EXPECT_GT(rate_ref / m.coarse.rate, 1.3);
  FlowCurveParams off = fp;
  off.refine_minimum = false;
  const auto c = refine_minimum(mp, SolverParams{}, off, root, coarse, table);
  EXPECT_FALSE(c.refined);
  EXPECT_EQ(c.sigma, m.coarse.sigma);
  // not reentrant: nothing to refine
  const auto n = flow_curve(paper(false), SolverParams{}, fp, root);
  EXPECT_FALSE(refine_minimum(paper(false), SolverParams{}, fp, root, n).refined);
}
