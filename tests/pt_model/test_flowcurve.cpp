// tests/pt_model/test_flowcurve.cpp -- the flow-curve driver: the same numbers on 1 and 2 threads,
// reentrant with aging and linear without; the refined minimum against a fine grid (issue 14).
#include <cmath>

#include "core/threads.hpp"
#include "core/validate.hpp"
#include "support.hpp"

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
