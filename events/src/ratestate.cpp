// events/src/ratestate.cpp -- the Dieterich-Ruina aging law with a spring: response and fit.
#include "events/ratestate.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace events {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Law {
  RateStateParams p;
  double v0;
  double V;  // the imposed rate now
};

// v = v0 exp((sigma - sigma0 - b phi) / a), phi = ln(v0 theta / D_c); the exponent is capped.
double slip_rate(const Law& L, double sigma, double phi) {
  return L.v0 * std::exp(std::min((sigma - L.p.sigma0 - L.p.b * phi) / L.p.a, 600.0));
}

int rhs(double, const double y[], double dydt[], void* params) {
  const auto& L = *static_cast<const Law*>(params);
  const double v = slip_rate(L, y[0], y[1]);
  dydt[0] = L.p.k * (L.V - v);
  dydt[1] = (L.v0 * std::exp(-y[1]) - v) / L.p.dc;
  return std::isfinite(dydt[0]) && std::isfinite(dydt[1]) ? GSL_SUCCESS : GSL_EBADFUNC;
}

int jac(double, const double y[], double* dfdy, double dfdt[], void* params) {
  const auto& L = *static_cast<const Law*>(params);
  const double v = slip_rate(L, y[0], y[1]);
  const double dv_ds = v / L.p.a, dv_dphi = -L.p.b * v / L.p.a;
  dfdy[0] = -L.p.k * dv_ds;
  dfdy[1] = -L.p.k * dv_dphi;
  dfdy[2] = -dv_ds / L.p.dc;
  dfdy[3] = (-L.v0 * std::exp(-y[1]) - dv_dphi) / L.p.dc;
  dfdt[0] = dfdt[1] = 0.0;
  return GSL_SUCCESS;
}

struct FitData {
  const std::vector<RateSegment>* seg;
  const std::vector<double>* t;
  const std::vector<double>* sigma;
  double v0;
};

RateStateParams from_x(const gsl_vector* x) {
  return {std::exp(gsl_vector_get(x, 0)), gsl_vector_get(x, 1), std::exp(gsl_vector_get(x, 2)),
          std::exp(gsl_vector_get(x, 3)), gsl_vector_get(x, 4)};
}

int residuals(const gsl_vector* x, void* params, gsl_vector* f) {
  const auto& d = *static_cast<const FitData*>(params);
  const auto model = rate_state_response(*d.seg, from_x(x), d.v0, *d.t);
  for (std::size_t i = 0; i < model.size(); ++i) {
    const double r = model[i] - (*d.sigma)[i];
    gsl_vector_set(f, i, std::isfinite(r) ? r : 1e3);
  }
  return GSL_SUCCESS;
}

}  // namespace

std::vector<double> rate_state_response(const std::vector<RateSegment>& seg, const RateStateParams& p, double v0,
                                        const std::vector<double>& t) {
  std::vector<double> out(t.size(), kNaN);
  if (seg.empty()) return out;
  Law L{p, v0, seg[0].rate};
  gsl_odeiv2_system sys{&rhs, &jac, 2, &L};
  const double scale = std::max(std::fabs(p.sigma0), p.a);
  gsl_odeiv2_driver* drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_msbdf, 1e-6, 1e-10 * scale, 1e-10);
  double y[2] = {p.sigma0, 0.0};  // steady state at v0
  double now = seg[0].t_begin;
  std::size_t s = 0;
  bool ok = true;
  for (std::size_t i = 0; i < t.size() && ok; ++i) {
    if (t[i] <= now) {
      out[i] = y[0];
      continue;
    }
    while (ok && s + 1 < seg.size() && t[i] >= seg[s].t_end) {  // to the end of this segment, then the next rate
      if (seg[s].t_end > now) ok = gsl_odeiv2_driver_apply(drv, &now, seg[s].t_end, y) == GSL_SUCCESS;
      ++s;
      L.V = seg[s].rate;
      gsl_odeiv2_driver_reset(drv);
    }
    if (ok) ok = gsl_odeiv2_driver_apply(drv, &now, t[i], y) == GSL_SUCCESS;
    if (ok) out[i] = y[0];
  }
  gsl_odeiv2_driver_free(drv);
  return out;
}

RateStateFit fit_rate_state(const std::vector<RateSegment>& seg, const std::vector<double>& t,
                            const std::vector<double>& sigma, const RateStateParams& g, double v0) {
  if (t.size() != sigma.size()) throw core::Error("fit_rate_state: t and sigma differ in length");
  if (!(g.a > 0.0 && g.dc > 0.0 && g.k > 0.0 && v0 > 0.0))
    throw core::Error("fit_rate_state: the guess needs a, D_c, k and v0 > 0");
  RateStateFit fit;
  fit.n = t.size();
  constexpr std::size_t np = 5;
  if (fit.n <= np + 1) {
    fit.note = "too few samples";
    return fit;
  }
  FitData d{&seg, &t, &sigma, v0};
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = &residuals;
  fdf.df = nullptr;  // finite-difference Jacobian
  fdf.fvv = nullptr;
  fdf.n = fit.n;
  fdf.p = np;
  fdf.params = &d;
  gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
  par.h_df = 1e-5;  // the finite-difference step, well above the integrator's relative error (1e-10)
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, fit.n, np);
  gsl_vector* x = gsl_vector_alloc(np);
  gsl_vector_set(x, 0, std::log(g.a));
  gsl_vector_set(x, 1, g.b);
  gsl_vector_set(x, 2, std::log(g.dc));
  gsl_vector_set(x, 3, std::log(g.k));
  gsl_vector_set(x, 4, g.sigma0);
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  gsl_multifit_nlinear_init(x, &fdf, w);
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(200, 1e-8, 1e-8, 0.0, nullptr, nullptr, &info, w);
  fit.converged = status == GSL_SUCCESS;
  fit.iterations = int(gsl_multifit_nlinear_niter(w));
  const gsl_vector* xb = gsl_multifit_nlinear_position(w);
  fit.p = from_x(xb);
  const gsl_vector* f = gsl_multifit_nlinear_residual(w);
  double chi2 = 0.0;
  gsl_blas_ddot(f, f, &chi2);
  fit.rms = std::sqrt(chi2 / double(fit.n));
  gsl_matrix* C = gsl_matrix_alloc(np, np);
  // Correlated residuals (an MD trace's fluctuations) carry fewer independent samples than n: with
  // their lag-1 autocorrelation rho (AR(1)), the variance is inflated by (1 + rho) / (1 - rho).
  double lag = 0.0;
  for (std::size_t i = 1; i < fit.n; ++i) lag += gsl_vector_get(f, i) * gsl_vector_get(f, i - 1);
  fit.rho = chi2 > 0.0 ? std::clamp(lag / chi2, -0.99, 0.99) : 0.0;
  fit.err_inflation = std::sqrt(std::max(1.0, (1.0 + fit.rho) / (1.0 - fit.rho)));
  const double s2 = chi2 / double(fit.n - np) * fit.err_inflation * fit.err_inflation;
  if (gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, C) == GSL_SUCCESS) {
    auto c = [&](std::size_t i, std::size_t j) { return s2 * gsl_matrix_get(C, i, j); };
    fit.err = {fit.p.a * std::sqrt(c(0, 0)), std::sqrt(c(1, 1)), fit.p.dc * std::sqrt(c(2, 2)),
               fit.p.k * std::sqrt(c(3, 3)), std::sqrt(c(4, 4))};
    fit.a_minus_b = fit.p.a - fit.p.b;
    const double var = fit.p.a * fit.p.a * c(0, 0) + c(1, 1) - 2.0 * fit.p.a * c(0, 1);
    fit.a_minus_b_err = std::sqrt(std::max(var, 0.0));
  } else {
    fit.err = {kNaN, kNaN, kNaN, kNaN, kNaN};
    fit.a_minus_b = fit.p.a - fit.p.b;
    fit.note = "singular covariance: no errors";
  }
  if (!fit.converged && fit.note.empty()) fit.note = std::string("the fit did not converge: ") + gsl_strerror(status);
  gsl_set_error_handler(old);
  gsl_matrix_free(C);
  gsl_vector_free(x);
  gsl_multifit_nlinear_free(w);
  return fit;
}

}  // namespace events
