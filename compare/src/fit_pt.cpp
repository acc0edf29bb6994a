// compare/src/fit_pt.cpp -- the PT parameters fitted to a flow curve (GSL Nelder-Mead over tier 1's
// public flow-curve driver, each curve mapped onto the target by fit_map).
#include <chrono>
#include <cmath>

#include <gsl/gsl_multimin.h>

#include "compare/compare.hpp"
#include "core/rng.hpp"
#include "core/validate.hpp"
#include "pt_model/drivers.hpp"

namespace compare {

void PtFitParams::validate(const std::string& prefix) const {
  core::require(k0 > 0, prefix + "fit_k0", k0, "must be > 0");
  core::require(gmax > 1, prefix + "fit_gmax", gmax, "must be > 1");
  core::require(tau > 0, prefix + "fit_tau", tau, "must be > 0");
  core::require(spread > 0 && spread < 1, prefix + "fit_spread", spread, "must be in (0, 1)");
  core::require(rate_min > 0 && rate_max > rate_min, prefix + "fit_rate_max", rate_max, "must exceed fit_rate_min > 0");
  core::require(rate_points >= 5 && rate_points <= 1000, prefix + "fit_rate_points", rate_points, "must be in [5, 1000]");
  core::require(wells >= 50 && wells <= 10000000, prefix + "fit_wells", wells, "must be in [50, 1e7]");
  core::require(seeds >= 1 && seeds <= 1000, prefix + "fit_seeds", seeds, "must be in [1, 1000]");
  core::require(max_evals >= 5 && max_evals <= 100000, prefix + "fit_max_evals", max_evals, "must be in [5, 1e5]");
}

namespace {

struct Problem {
  const FlowCurve* target;
  const PtFitParams* p;
  const MapParams* mp;
  std::uint64_t seed;
  std::vector<PtFitEval>* evals;
  FlowCurve last;
  AffineMap last_map;
};

// The parameters of x = (ln k0, ln(gmax - 1), ln tau, logit w).
PtFitEval params_of(const double* x) {
  PtFitEval e;
  e.k0 = std::exp(x[0]);
  e.gmax = 1 + std::exp(x[1]);
  e.tau = std::exp(x[2]);
  e.spread = 1 / (1 + std::exp(-x[3]));
  return e;
}

// The PT aging curve of e, mapped onto the target: chi2 (sum of squared residuals) and dof.
double chi2_of(Problem& pr, const PtFitEval& e, double* dof) {
  pt::ModelParams m;
  m.k0 = e.k0;
  m.landscape.delta_min = 1 - e.spread;
  m.landscape.delta_max = 1 + e.spread;
  m.aging.law = aging::ExpSaturation{e.gmax, e.tau};
  pt::FlowCurveParams f;
  f.rates = core::log_range(pr.p->rate_min, pr.p->rate_max, pr.p->rate_points);
  f.wells = pr.p->wells;
  f.transient_wells = 100;
  f.seeds = pr.p->seeds;
  f.reference = false;
  f.refine_minimum = false;
  const auto fc = pt::flow_curve(m, pt::SolverParams{}, f, core::RandomStream(pr.seed));
  FlowCurve c;
  c.tier = Tier::pt;
  c.label = "pt fit";
  for (const auto& q : fc.points)
    c.rate.push_back(q.rate), c.sigma.push_back(q.sigma_mean), c.std.push_back(q.sigma_std), c.sem.push_back(q.sigma_sem);
  const auto map = fit_map({{&c, pr.target}}, *pr.mp);
  pr.last = c;
  pr.last_map = map;
  if (!map.ok) return 1e30;
  *dof = std::max(1.0, double(map.points) - 7.0);  // the map's 3 parameters and the 4 fitted
  return map.chi2_dof * *dof;
}

double objective(const gsl_vector* v, void* data) {
  auto& pr = *static_cast<Problem*>(data);
  double x[4];
  for (int i = 0; i < 4; ++i) x[i] = gsl_vector_get(v, i);
  auto e = params_of(x);
  double dof = 1;
  const double chi = chi2_of(pr, e, &dof);
  e.chi2_dof = chi / dof;
  pr.evals->push_back(e);
  return e.chi2_dof;
}

}  // namespace

PtFit fit_pt(const FlowCurve& target, const PtFitParams& p, const MapParams& mp, std::uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  PtFit out;
  Problem pr{&target, &p, &mp, seed, &out.evals, {}, {}};
  double x0[4] = {std::log(p.k0), std::log(p.gmax - 1), std::log(p.tau), std::log(p.spread / (1 - p.spread))};
  gsl_vector_view xv = gsl_vector_view_array(x0, 4);
  gsl_vector* step = gsl_vector_alloc(4);
  gsl_vector_set_all(step, 0.4);
  gsl_multimin_function fn{&objective, 4, &pr};
  gsl_multimin_fminimizer* s = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 4);
  gsl_multimin_fminimizer_set(s, &fn, &xv.vector, step);
  out.chi2_dof_start = out.evals.empty() ? 0.0 : out.evals.front().chi2_dof;
  int status = GSL_CONTINUE;
  while (status == GSL_CONTINUE && int(out.evals.size()) < p.max_evals) {
    if (gsl_multimin_fminimizer_iterate(s)) break;
    status = gsl_multimin_test_size(gsl_multimin_fminimizer_size(s), 1e-3);
  }
  double xb[4];
  for (int i = 0; i < 4; ++i) xb[i] = gsl_vector_get(s->x, i);
  gsl_multimin_fminimizer_free(s);
  gsl_vector_free(step);
  // the best curve and its map, then the curvature of chi2 in each x (central differences)
  double dof = 1;
  const auto best = params_of(xb);
  const double chi_b = chi2_of(pr, best, &dof);
  out.curve = pr.last;
  out.map = pr.last_map;
  out.ok = out.map.ok;
  out.chi2_dof = chi_b / dof;
  out.dof = double(out.map.points) - 7.0;  // may be <= 0: then nothing is constrained
  const double scale = std::max(1.0, chi_b / dof);
  double err[4];
  const double h = 0.1;
  for (int j = 0; j < 4; ++j) {
    double xp[4], xm[4];
    for (int i = 0; i < 4; ++i) xp[i] = xm[i] = xb[i];
    xp[j] += h, xm[j] -= h;
    double d1 = 1, d2 = 1;
    const double cp = chi2_of(pr, params_of(xp), &d1), cm = chi2_of(pr, params_of(xm), &d2);
    const double curv = (cp - 2 * chi_b + cm) / (h * h);  // d2 chi2 / dx2; one sd where chi2 rises by 1
    err[j] = curv > 0 ? std::sqrt(2.0 / curv) * std::sqrt(scale) : INFINITY;
  }
  const double sp = best.spread;
  out.k0 = {best.k0, best.k0 * err[0]};
  out.gmax = {best.gmax, (best.gmax - 1) * err[1]};
  out.tau = {best.tau, best.tau * err[2]};
  out.spread = {sp, sp * (1 - sp) * err[3]};
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace compare
