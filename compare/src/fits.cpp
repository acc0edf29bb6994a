// compare/src/fits.cpp -- Herschel-Bulkley fits, the reentrant minimum and the affine maps between
// curves (GSL nonlinear least squares), errors by bootstrap over the sem or from the covariance.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include "compare/compare.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "core/validate.hpp"
#include "pt_model/drivers.hpp"

namespace compare {
namespace {

using Residuals = std::function<void(const std::vector<double>& p, std::vector<double>& r)>;

struct LsqResult {
  bool ok = false;
  std::vector<double> p, err, cov;  // err: sqrt of the covariance's diagonal (unscaled); cov row-major
  double chi2 = 0.0;
};

// GSL trust-region least squares of already weighted residuals r(p) (n of them), from p0;
// the Jacobian by GSL's finite differences.
LsqResult least_squares(const Residuals& fun, std::vector<double> p0, std::size_t n) {
  LsqResult out;
  const std::size_t np = p0.size();
  if (n < np) return out;
  gsl_set_error_handler_off();
  struct Ctx {
    const Residuals* fun;
    std::size_t np, n;
  } ctx{&fun, np, n};
  auto f = [](const gsl_vector* x, void* data, gsl_vector* y) -> int {
    auto* c = static_cast<Ctx*>(data);
    std::vector<double> p(c->np), r(c->n);
    for (std::size_t i = 0; i < c->np; ++i) p[i] = gsl_vector_get(x, i);
    (*c->fun)(p, r);
    for (std::size_t i = 0; i < c->n; ++i) {
      if (!std::isfinite(r[i])) return GSL_EDOM;
      gsl_vector_set(y, i, r[i]);
    }
    return GSL_SUCCESS;
  };
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = f;
  fdf.df = nullptr;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = np;
  fdf.params = &ctx;
  gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, n, np);
  gsl_vector_view x0 = gsl_vector_view_array(p0.data(), np);
  int info = 0;
  int st = gsl_multifit_nlinear_init(&x0.vector, &fdf, w);
  if (st == GSL_SUCCESS) st = gsl_multifit_nlinear_driver(200, 1e-10, 1e-10, 1e-12, nullptr, nullptr, &info, w);
  if (st == GSL_SUCCESS || st == GSL_EMAXITER) {
    const gsl_vector* x = gsl_multifit_nlinear_position(w);
    const gsl_vector* r = gsl_multifit_nlinear_residual(w);
    gsl_matrix* J = gsl_multifit_nlinear_jac(w);
    gsl_matrix* cov = gsl_matrix_alloc(np, np);
    gsl_multifit_nlinear_covar(J, 1e-12, cov);
    double chi = 0.0;
    gsl_blas_ddot(r, r, &chi);
    out.p.resize(np), out.err.resize(np), out.cov.resize(np * np);
    for (std::size_t i = 0; i < np * np; ++i) out.cov[i] = gsl_matrix_get(cov, i / np, i % np);
    for (std::size_t i = 0; i < np; ++i) {
      out.p[i] = gsl_vector_get(x, i);
      out.err[i] = std::sqrt(std::max(0.0, gsl_matrix_get(cov, i, i)));
    }
    out.chi2 = chi;
    out.ok = std::isfinite(chi);
    gsl_matrix_free(cov);
  }
  gsl_multifit_nlinear_free(w);
  return out;
}

// The weight of a point: 1 / max(sem, floor), the floor keeping a noiseless curve fittable.
double sem_floor(const FlowCurve& c) {
  double s = 0.0;
  for (double v : c.sigma) s = std::max(s, std::abs(v));
  return 1e-9 * std::max(s, 1e-300);
}

double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  double m = 0.0;
  for (double x : v) m += x;
  m /= double(v.size());
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1));
}

// One Herschel-Bulkley fit on (rate, sigma) with per-point scales s; p = (sigma_c, ln A, ln n).
LsqResult hb_once(const std::vector<double>& g, const std::vector<double>& y, const std::vector<double>& s) {
  const std::size_t n = g.size();
  Residuals fun = [&](const std::vector<double>& p, std::vector<double>& r) {
    const double A = std::exp(p[1]), e = std::exp(p[2]);
    for (std::size_t i = 0; i < n; ++i) r[i] = (p[0] + A * std::pow(g[i], e) - y[i]) / s[i];
  };
  LsqResult best;
  for (double e0 : {0.3, 0.6, 1.0, 1.5}) {  // starts: (sigma_c, A) by weighted linear least squares
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double w = 1.0 / (s[i] * s[i]), x = std::pow(g[i], e0);
      sw += w, sx += w * x, sy += w * y[i], sxx += w * x * x, sxy += w * x * y[i];
    }
    const double det = sw * sxx - sx * sx;
    double A0 = det != 0 ? (sw * sxy - sx * sy) / det : 1.0;
    const double c0 = det != 0 ? (sy - A0 * sx) / sw : y.front();
    if (!(A0 > 0)) A0 = std::max(1e-12, std::abs(A0));
    auto r = least_squares(fun, {c0, std::log(A0), std::log(e0)}, n);
    if (r.ok && (!best.ok || r.chi2 < best.chi2)) best = r;
  }
  return best;
}

}  // namespace

HerschelBulkley fit_herschel_bulkley(const FlowCurve& c, int boots, std::uint64_t seed) {
  HerschelBulkley hb;
  const std::size_t n = c.size();
  hb.points = int(n);
  if (n < 4) return hb;  // three parameters and at least one degree of freedom
  const double fl = sem_floor(c);
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) s[i] = std::max(c.sem[i], fl);
  const auto r = hb_once(c.rate, c.sigma, s);
  if (!r.ok) return hb;
  hb.ok = true;
  hb.chi2_dof = r.chi2 / double(n - 3);
  hb.sigma_c.v = r.p[0], hb.A.v = std::exp(r.p[1]), hb.n.v = std::exp(r.p[2]);
  // bootstrap over the sem
  core::RandomStream rng(seed);
  std::vector<double> bc, bA, bn, y(n);
  for (int b = 0; b < boots; ++b) {
    for (std::size_t i = 0; i < n; ++i) y[i] = c.sigma[i] + c.sem[i] * rng.normal();
    const auto q = hb_once(c.rate, y, s);
    if (!q.ok) continue;
    bc.push_back(q.p[0]), bA.push_back(std::exp(q.p[1])), bn.push_back(std::exp(q.p[2]));
  }
  const double scale = std::sqrt(std::max(1.0, hb.chi2_dof));
  if (bc.size() >= 2) {
    hb.sigma_c.err = scale * stddev(bc), hb.A.err = scale * stddev(bA), hb.n.err = scale * stddev(bn);
  } else {  // no bootstrap: the covariance (in the fit's variables)
    hb.sigma_c.err = scale * r.err[0], hb.A.err = scale * hb.A.v * r.err[1], hb.n.err = scale * hb.n.v * r.err[2];
  }
  return hb;
}

Minimum find_minimum(const FlowCurve& c, int boots, std::uint64_t seed) {
  auto estimate = [&](const std::vector<double>& y) {
    pt::FlowCurve fc;
    for (std::size_t i = 0; i < c.size(); ++i) {
      pt::FlowCurvePoint p;
      p.rate = c.rate[i], p.sigma_mean = y[i], p.sigma_std = c.std[i], p.sigma_sem = c.sem[i];
      fc.points.push_back(p);
    }
    return pt::find_minimum(fc);
  };
  Minimum m;
  const auto m0 = estimate(c.sigma);
  // the span of negative slope: the falling run that ends at the lowest point
  std::size_t k = 0;
  for (std::size_t i = 1; i < c.size(); ++i)
    if (c.sigma[i] < c.sigma[k]) k = i;
  std::size_t lo = k;
  while (lo > 0 && c.sigma[lo - 1] > c.sigma[lo]) --lo;
  if (lo < k) m.fall_lo = c.rate[lo], m.fall_hi = c.rate[k];
  m.reentrant = m0.reentrant;
  m.rate.v = m0.rate, m.sigma.v = m0.sigma, m.depth.v = m0.depth;
  core::RandomStream rng(seed);
  std::vector<double> br, bs, bd, y(c.size());
  for (int b = 0; b < boots; ++b) {
    for (std::size_t i = 0; i < c.size(); ++i) y[i] = c.sigma[i] + c.sem[i] * rng.normal();
    const auto q = estimate(y);
    br.push_back(std::log10(q.rate)), bs.push_back(q.sigma), bd.push_back(q.depth);
  }
  m.rate.err = m.rate.v * std::log(10.0) * stddev(br);  // from the spread of log10 rate
  m.sigma.err = stddev(bs);
  m.depth.err = stddev(bd);
  return m;
}

void MapParams::validate(const std::string& prefix) const {
  core::require(scan_decades > 0 && scan_decades <= 12, prefix + "map_scan_decades", scan_decades, "must be in (0, 12]");
  core::require(scan_points >= 3 && scan_points <= 100000, prefix + "map_scan_points", scan_points,
                "must be in [3, 1e5]");
  core::require(min_points >= 3 && min_points <= 1000, prefix + "map_min_points", min_points, "must be in [3, 1000]");
}

AffineMap fit_map(const std::vector<std::pair<const FlowCurve*, const FlowCurve*>>& pairs, const MapParams& mp) {
  AffineMap m;
  // B's points inside A's rates mapped by c = 10^l
  struct Pt {
    std::size_t pair, j;
  };
  auto inside = [&](double l) {
    std::vector<Pt> v;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const auto& A = *pairs[k].first;
      const auto& B = *pairs[k].second;
      const double lo = std::log10(A.rate.front()) + l - 1e-12, hi = std::log10(A.rate.back()) + l + 1e-12;
      for (std::size_t j = 0; j < B.size(); ++j) {
        const double x = std::log10(B.rate[j]);
        if (x >= lo && x <= hi) v.push_back({k, j});
      }
    }
    return v;
  };
  auto scale_of = [&](const Pt& q, double a, double l, double* sA) {
    const auto& A = *pairs[q.pair].first;
    const auto& B = *pairs[q.pair].second;
    double semA = 0.0;
    const double s = sigma_at(A, B.rate[q.j] / std::pow(10.0, l), &semA);
    if (sA) *sA = s;
    return std::sqrt(B.sem[q.j] * B.sem[q.j] + a * a * semA * semA) + sem_floor(B);
  };
  // the scan: log10 c on a grid, (a, b) by weighted linear least squares at each. Among the c that
  // bring the most reference points inside the mapped curve's rates, the one of least chi2/dof (a
  // small overlap would always fit).
  const std::size_t need = std::size_t(std::max(mp.min_points, 3));
  std::vector<double> grid(std::size_t(mp.scan_points));
  std::size_t most = 0;
  for (int g = 0; g < mp.scan_points; ++g) {
    grid[std::size_t(g)] = -mp.scan_decades + 2 * mp.scan_decades * g / double(mp.scan_points - 1);
    most = std::max(most, inside(grid[std::size_t(g)]).size());
  }
  if (most < need) {
    m.why = "fewer than " + std::to_string(need) + " points of the reference lie inside the mapped curve's rates";
    return m;
  }
  double best_score = std::numeric_limits<double>::infinity(), best_l = 0, best_a = 1, best_b = 0;
  for (const double l : grid) {
    const auto pts = inside(l);
    if (pts.size() < most) continue;
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    std::vector<double> xs(pts.size()), ws(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      double x = 0.0;
      const double s = scale_of(pts[i], 0.0, l, &x);  // B's sem alone: the scale a is not known yet
      const double w = 1.0 / (s * s), y = pairs[pts[i].pair].second->sigma[pts[i].j];
      xs[i] = x, ws[i] = w;
      sw += w, sx += w * x, sy += w * y, sxx += w * x * x, sxy += w * x * y;
    }
    const double det = sw * sxx - sx * sx;
    if (!(std::abs(det) > 0)) continue;
    const double a = (sw * sxy - sx * sy) / det, b = (sy - a * sx) / sw;
    if (!(a > 0)) continue;  // a map that turns a curve upside down is not a change of units
    double chi = 0.0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double y = pairs[pts[i].pair].second->sigma[pts[i].j];
      chi += ws[i] * (y - a * xs[i] - b) * (y - a * xs[i] - b);
    }
    const double score = chi / double(pts.size() - 2);
    if (score < best_score) best_score = score, best_l = l, best_a = a, best_b = b;
  }
  if (!std::isfinite(best_score)) {
    m.why = "no map with a > 0 (the curves fall where the other rises)";
    return m;
  }
  const auto pts = inside(best_l);
  // Effective variance sem_B^2 + (a_w sem_A)^2 with a_w held fixed within a fit (a free a in the
  // weights would let a grow to hide the misfit behind A's sem): first a_w = 0, then the fitted |a|.
  double a_w = 0.0;
  Residuals fun = [&](const std::vector<double>& p, std::vector<double>& r) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      double x = 0.0;
      const double s = scale_of(pts[i], a_w, p[2], &x);
      r[i] = (pairs[pts[i].pair].second->sigma[pts[i].j] - p[0] * x - p[1]) / s;
    }
  };
  auto r = least_squares(fun, {best_a, best_b, best_l}, pts.size());
  if (r.ok) {
    a_w = std::abs(r.p[0]);
    const auto r2 = least_squares(fun, r.p, pts.size());
    if (r2.ok) r = r2;
  }
  if (!r.ok) {
    m.why = "the least-squares fit failed";
    return m;
  }
  m.ok = true;
  m.points = int(pts.size());
  const double dof = double(pts.size()) - 3.0;
  m.chi2_dof = dof > 0 ? r.chi2 / dof : 0.0;
  const double scale = std::sqrt(std::max(1.0, m.chi2_dof));
  m.a = {r.p[0], scale * r.err[0]};
  m.b = {r.p[1], scale * r.err[1]};
  m.log10_c = {r.p[2], scale * r.err[2]};
  m.c = std::pow(10.0, r.p[2]);
  for (std::size_t i = 0; i < 9; ++i) m.cov[i] = scale * scale * r.cov[i];
  // residuals at every point of B (outside the mapped rates: the clamped end value, marked by NaN)
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto& A = *pairs[k].first;
    const auto& B = *pairs[k].second;
    for (std::size_t j = 0; j < B.size(); ++j) {
      MapPoint q;
      q.pair = k, q.rate = B.rate[j], q.sigma = B.sigma[j];
      const double ra = B.rate[j] / m.c;
      const bool in = ra >= A.rate.front() * (1 - 1e-12) && ra <= A.rate.back() * (1 + 1e-12);
      double semA = 0.0;
      q.mapped = in ? m.a.v * sigma_at(A, ra, &semA) + m.b.v : NAN;
      q.residual = in ? (q.sigma - q.mapped) / (std::sqrt(B.sem[j] * B.sem[j] + m.a.v * m.a.v * semA * semA) + sem_floor(B))
                      : NAN;
      m.residuals.push_back(q);
    }
  }
  return m;
}

Value map_stress(const AffineMap& m, Value s) {
  const double var = m.a.v * m.a.v * s.err * s.err + s.v * s.v * m.cov[0] + m.cov[4] + 2 * s.v * m.cov[1];
  return {m.a.v * s.v + m.b.v, std::sqrt(std::max(0.0, var))};
}

Value map_rate(const AffineMap& m, Value g) {
  const double v = m.c * g.v;
  return {v, std::abs(v) * std::hypot(g.v != 0 ? g.err / g.v : 0.0, std::log(10.0) * m.log10_c.err)};
}

AffineMap identity_map() {
  AffineMap m;
  m.ok = true;
  m.a = {1.0, 0.0}, m.b = {0.0, 0.0}, m.log10_c = {0.0, 0.0};
  m.c = 1.0;
  return m;
}

FlowCurve apply_map(const FlowCurve& c, const AffineMap& m) {
  FlowCurve o = c;
  for (std::size_t i = 0; i < c.size(); ++i) {
    o.rate[i] = m.c * c.rate[i];
    o.sigma[i] = m.a.v * c.sigma[i] + m.b.v;
    o.std[i] = std::abs(m.a.v) * c.std[i];
    o.sem[i] = std::abs(m.a.v) * c.sem[i];
  }
  for (auto& r : o.band_rate) r *= m.c;
  return o;
}

}  // namespace compare
