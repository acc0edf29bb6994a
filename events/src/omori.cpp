// events/src/omori.cpp -- the Omori-Utsu maximum-likelihood fit (GSL simplex, observed information).
#include "events/omori.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multimin.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/validate.hpp"

namespace events {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kHuge = 1e300;
constexpr double kPMax = 20.0;  // p is searched in (-10, 20)

struct Data {
  const std::vector<double>* t;  // times since t_main inside [T1, T2]
  double T1, T2;
  double lc_min;                 // ln c is held at or above this (c << T1 cannot be resolved)
  bool c_fixed = false;          // x = (p) only, ln c = lc_min
};

// sum ln(c + t_i)
double sum_log(const std::vector<double>& t, double c) {
  double s = 0.0;
  for (double x : t) s += std::log(c + x);
  return s;
}

// -ln L with K profiled out (K = N / I), as a function of (ln c, p).
double profile_nll(const gsl_vector* x, void* params) {
  const auto& d = *static_cast<const Data*>(params);
  const double lc = d.c_fixed ? d.lc_min : gsl_vector_get(x, 0);
  const double p = gsl_vector_get(x, d.c_fixed ? 0 : 1);
  const double below = std::max(0.0, d.lc_min - lc);  // beyond the bound: flat plus a small slope back
  const double c = std::exp(std::max(lc, d.lc_min));
  if (!(c > 0.0) || !std::isfinite(c) || !(p > -10.0 && p < kPMax)) return kHuge;
  const double I = omori_integral(c, p, d.T1, d.T2);
  if (!(I > 0.0) || !std::isfinite(I)) return kHuge;
  const double n = double(d.t->size());
  const double v = -n * std::log(n / I) + p * sum_log(*d.t, c) + n + below;
  return std::isfinite(v) ? v : kHuge;
}

}  // namespace

void OmoriWindow::validate() const {
  core::require(std::isfinite(t_main), "events.omori_start", t_main, "must be finite");
  core::require(std::isfinite(t_begin) && t_begin >= t_main, "events.omori_skip", t_begin - t_main,
                "the window must begin at or after events.omori_start");
  core::require(std::isfinite(t_end) && t_end > t_begin, "events.omori_end", t_end,
                "must be after the window's beginning (omori_start + omori_skip)");
}

double OmoriFit::rate(double t) const { return K / std::pow(c + t, p); }

double omori_integral(double c, double p, double T1, double T2) {
  const double a = c + T1, b = c + T2;
  const double L = std::log(b / a), u = 1.0 - p;
  const double au = std::exp(u * std::log(a));
  if (std::fabs(u * L) < 1e-8) return au * L * (1.0 + 0.5 * u * L);
  return au * std::expm1(u * L) / u;
}

double omori_log_likelihood(const std::vector<double>& t, double T1, double T2, double K, double c, double p) {
  return double(t.size()) * std::log(K) - p * sum_log(t, c) - K * omori_integral(c, p, T1, T2);
}

OmoriFit fit_omori(const std::vector<double>& times, const OmoriWindow& w) {
  w.validate();
  OmoriFit f;
  std::vector<double> t;
  for (double x : times)
    if (x >= w.t_begin && x <= w.t_end) t.push_back(x - w.t_main);
  f.n = t.size();
  if (f.n < 5) {
    f.note = std::to_string(f.n) + " events in the Omori window: too few for a fit (at least 5; about 50 for p to 20 %)";
    return f;
  }
  const double span = w.t_end - w.t_begin;
  Data d{&t, w.t_begin - w.t_main, w.t_end - w.t_main, std::log(1e-9 * span)};

  // Start: the best of a grid in (ln c, p), then the simplex, restarted once from its result.
  gsl_vector* x = gsl_vector_alloc(2);
  double best = kHuge, lc0 = 0.0, p0 = 1.0;
  for (double lc = std::log(1e-6 * span); lc <= std::log(span); lc += std::log(10.0) / 2)
    for (double p = 0.3; p <= 2.5; p += 0.2) {
      gsl_vector_set(x, 0, lc);
      gsl_vector_set(x, 1, p);
      const double v = profile_nll(x, &d);
      if (v < best) best = v, lc0 = lc, p0 = p;
    }
  gsl_vector_set(x, 0, lc0);
  gsl_vector_set(x, 1, p0);
  gsl_vector* step = gsl_vector_alloc(2);
  gsl_multimin_function fn{&profile_nll, 2, &d};
  gsl_multimin_fminimizer* s = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 2);
  for (int round = 0; round < 2; ++round) {
    gsl_vector_set(step, 0, 0.5);
    gsl_vector_set(step, 1, 0.05);
    gsl_multimin_fminimizer_set(s, &fn, x, step);
    int status = GSL_CONTINUE;
    for (int it = 0; it < 2000 && status == GSL_CONTINUE; ++it) {
      ++f.iterations;
      if (gsl_multimin_fminimizer_iterate(s)) {  // no progress possible: converged if small
        status = gsl_multimin_test_size(gsl_multimin_fminimizer_size(s), 1e-5);
        break;
      }
      status = gsl_multimin_test_size(gsl_multimin_fminimizer_size(s), 1e-7);
    }
    // Converged: the simplex below 1e-7, or (a flat valley, c poorly determined, where rounding
    // keeps it from shrinking further) below 1e-4 in ln c and p, far inside their errors.
    f.converged = status == GSL_SUCCESS || gsl_multimin_fminimizer_size(s) < 1e-4;
    gsl_vector_memcpy(x, s->x);
  }
  const bool at_bound = gsl_vector_get(x, 0) <= d.lc_min + 1e-3;
  f.c = std::exp(std::max(gsl_vector_get(x, 0), d.lc_min));
  f.p = gsl_vector_get(x, 1);
  gsl_multimin_fminimizer_free(s);
  if (at_bound) {  // c held at its bound: p alone
    d.c_fixed = true;
    gsl_vector* y = gsl_vector_alloc(1);
    gsl_vector* dy = gsl_vector_alloc(1);
    gsl_vector_set(y, 0, f.p);
    gsl_vector_set(dy, 0, 0.05);
    gsl_multimin_function fn1{&profile_nll, 1, &d};
    gsl_multimin_fminimizer* s1 = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 1);
    gsl_multimin_fminimizer_set(s1, &fn1, y, dy);
    int status = GSL_CONTINUE;
    for (int it = 0; it < 1000 && status == GSL_CONTINUE; ++it) {
      ++f.iterations;
      if (gsl_multimin_fminimizer_iterate(s1)) {
        status = gsl_multimin_test_size(gsl_multimin_fminimizer_size(s1), 1e-5);
        break;
      }
      status = gsl_multimin_test_size(gsl_multimin_fminimizer_size(s1), 1e-7);
    }
    f.converged = status == GSL_SUCCESS || gsl_multimin_fminimizer_size(s1) < 1e-4;
    f.p = gsl_vector_get(s1->x, 0);
    gsl_multimin_fminimizer_free(s1);
    gsl_vector_free(dy);
    gsl_vector_free(y);
  }
  gsl_vector_free(step);
  gsl_vector_free(x);
  f.K = double(f.n) / omori_integral(f.c, f.p, d.T1, d.T2);
  f.log_likelihood = omori_log_likelihood(t, d.T1, d.T2, f.K, f.c, f.p);
  if (!f.converged) f.note = "the simplex did not converge";
  if (f.p > kPMax - 0.1)
    f.note = "p at its bound (20), c beyond the window: the rate is flat or decays exponentially over the window "
             "(K / (c + t)^p -> K c^-p exp(-p t / c)); no Omori sequence";
  if (at_bound) {
    f.note = "c at its lower bound (c << the window's start, not resolved): errors of K and p with c held";
    f.c_err = kNaN;
  }

  // Errors: the inverse of the observed information, the Hessian of -ln L in (K, c, p) (in (K, p)
  // when c is at its bound).
  const double th[3] = {f.K, f.c, f.p};
  const double h[3] = {1e-4 * f.K, 1e-4 * f.c, 1e-4 * std::max(1.0, std::fabs(f.p))};
  auto nll = [&](const double* q) { return -omori_log_likelihood(t, d.T1, d.T2, q[0], q[1], q[2]); };
  const std::vector<int> free = at_bound ? std::vector<int>{0, 2} : std::vector<int>{0, 1, 2};
  const std::size_t m = free.size();
  gsl_matrix* H = gsl_matrix_alloc(m, m);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = a; b < m; ++b) {
      const int i = free[a], j = free[b];
      double q[3], v[4];
      const int si[4] = {1, 1, -1, -1}, sj[4] = {1, -1, 1, -1};
      for (int k = 0; k < 4; ++k) {
        std::copy(th, th + 3, q);
        q[i] += si[k] * h[i];
        q[j] += sj[k] * h[j];
        v[k] = nll(q);
      }
      const double hij = (v[0] - v[1] - v[2] + v[3]) / (4.0 * h[i] * h[j]);
      gsl_matrix_set(H, a, b, hij);
      gsl_matrix_set(H, b, a, hij);
    }
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  const int chol = gsl_linalg_cholesky_decomp1(H);
  if (chol == GSL_SUCCESS && gsl_linalg_cholesky_invert(H) == GSL_SUCCESS) {
    double* err[3] = {&f.K_err, &f.c_err, &f.p_err};
    for (std::size_t a = 0; a < m; ++a) *err[free[a]] = std::sqrt(gsl_matrix_get(H, a, a));
  } else if (f.note.empty()) {
    f.note = "the observed information is not positive definite: no errors";
  }
  gsl_set_error_handler(old);
  gsl_matrix_free(H);
  return f;
}

}  // namespace events
