// tests/pt_model/test_exact_solver.cpp -- the exact solver against CVODE (issue 14): the grazing
// exit of the issue, the concavity the exit search relies on, grazes bisected for random laws, and
// random landscapes well by well.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "ode/cvode.hpp"
#include "support.hpp"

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
