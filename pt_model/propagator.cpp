// pt_model/propagator.cpp -- tabulated integrating-factor solution and exact dwell in a well.
#include "pt_model/propagator.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace pt {
namespace {

constexpr int N = AgingPropagator::kDegree;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxPieces = 200000;

// Chebyshev-Lobatto node j of [a, b]: j = 0 is b, j = N is a.
double node(double a, double b, int j) {
  return 0.5 * (a + b) + 0.5 * (b - a) * std::cos(std::numbers::pi * double(j) / N);
}

// sum_k c[k] T_k(x), Clenshaw.
double clenshaw(const double* c, double x) {
  double b1 = 0.0, b2 = 0.0;
  for (int k = N; k >= 1; --k) {
    const double b0 = 2.0 * x * b1 - b2 + c[k];
    b2 = b1;
    b1 = b0;
  }
  return x * b1 - b2 + c[0];
}

struct OdeCtx {
  const AgingPropagator* p;
  const aging::Aging* aging;
};

int table_rhs(double s, const double v[], double dv[], void* params) {
  auto* c = static_cast<OdeCtx*>(params);
  const double H = c->p->h(s);
  const double lam = c->p->lambda(s);
  const double P0 = v[0], P1 = v[1];
  dv[0] = -lam * P0 + 1.0;
  dv[1] = -lam * P1 + s;
  double* q = dv + 2;
  q[AgingPropagator::qH] = H;
  q[AgingPropagator::qP0] = P0;
  q[AgingPropagator::qP1] = P1;
  q[AgingPropagator::quH] = s * H;
  q[AgingPropagator::quP0] = s * P0;
  q[AgingPropagator::quP1] = s * P1;
  q[AgingPropagator::qHH] = H * H;
  q[AgingPropagator::q00] = P0 * P0;
  q[AgingPropagator::q11] = P1 * P1;
  q[AgingPropagator::qH0] = H * P0;
  q[AgingPropagator::qH1] = H * P1;
  q[AgingPropagator::q01] = P0 * P1;
  return GSL_SUCCESS;
}

}  // namespace

AgingPropagator::AgingPropagator(const aging::Aging& aging, double k0) : aging_(aging), k0_(k0) {
  if (aging_.frozen || aging_.is_constant()) {
    s_sat_ = 0.0;
    lambda_inf_ = 2.0 * aging_.value(0.0) + k0_;
  } else if (auto* e = std::get_if<aging::ExpSaturation>(&aging_.law)) {
    const double d = std::abs(e->gmax - 1.0);
    s_sat_ = d == 0.0 ? 0.0 : e->tau * std::log(d / (1e-17 * e->gmax));
    lambda_inf_ = 2.0 * e->gmax + k0_;
  } else {
    s_sat_ = kInf;
    lambda_inf_ = kInf;
  }
  h_next_ = 0.25 / lambda(0.0);
  state_.fill(0.0);
  if (std::isfinite(s_sat_)) ensure(s_sat_);
  else ensure(100.0);
}

double AgingPropagator::lambda(double s) const {
  if (aging_.frozen) return 2.0 * aging_.value(0.0) + k0_;
  return 2.0 * aging_.value(s) + k0_;
}

double AgingPropagator::lambda_rate(double s) const {
  if (aging_.frozen) return 0.0;
  return 2.0 * aging_.derivative(s);
}

double AgingPropagator::h(double s) const {
  const double I = aging_.frozen ? aging_.value(0.0) * s : aging_.integral(s);
  return std::exp(-(2.0 * I + k0_ * s));
}

void AgingPropagator::ensure(double s) {
  const double target = std::min(s, s_sat_);
  while (covered() < target) {
    if (pieces_.size() >= kMaxPieces)
      throw core::Error("pt exact solver: the propagator table reached " + std::to_string(kMaxPieces) +
                        " pieces (age " + std::to_string(covered()) +
                        "); this aging law never saturates and the dwell is too long: use pt.solver = cvode");
    add_piece();
  }
}

void AgingPropagator::add_piece() {
  const double a = covered();
  OdeCtx ctx{this, &aging_};
  gsl_odeiv2_system sys{table_rhs, nullptr, kFuncs, &ctx};
  double h = h_next_;
  for (int attempt = 0;; ++attempt) {
    double b = a + h;
    if (b > s_sat_) b = s_sat_;
    if (!(b > a)) b = a + h;  // s_sat_ reached within rounding
    std::array<std::array<double, kFuncs>, N + 1> f{};
    std::array<double, kFuncs> v = state_;
    double s = a;
    gsl_odeiv2_driver* d =
        gsl_odeiv2_driver_alloc_standard_new(&sys, gsl_odeiv2_step_rk8pd, std::min(1e-3, 0.1 * (b - a)), 1e-300,
                                             1e-15, 1.0, 0.0);
    bool fail = false;
    for (int j = N; j >= 0; --j) {
      const double sj = j == N ? a : (j == 0 ? b : node(a, b, j));
      if (sj > s) {
        if (gsl_odeiv2_driver_apply(d, &s, sj, v.data()) != GSL_SUCCESS) {
          fail = true;
          break;
        }
        s = sj;
      }
      f[std::size_t(j)] = v;
    }
    gsl_odeiv2_driver_free(d);
    if (fail) throw core::Error("pt exact solver: building the propagator table failed at age " + std::to_string(a));
    // Chebyshev coefficients c_k = (2/N) sum'' f_j cos(pi j k / N), end terms halved.
    Piece piece;
    piece.a = a;
    piece.b = b;
    double worst = 0.0;
    for (int fn = 0; fn < kFuncs; ++fn) {
      double* c = piece.c.data() + fn * (N + 1);
      double scale = 0.0;
      for (int j = 0; j <= N; ++j) scale = std::max(scale, std::abs(f[std::size_t(j)][std::size_t(fn)]));
      for (int k = 0; k <= N; ++k) {
        double sum = 0.0;
        for (int j = 0; j <= N; ++j) {
          const double w = (j == 0 || j == N) ? 0.5 : 1.0;
          sum += w * f[std::size_t(j)][std::size_t(fn)] * std::cos(std::numbers::pi * double(j * k) / N);
        }
        c[k] = 2.0 / N * sum * ((k == 0 || k == N) ? 0.5 : 1.0);
      }
      if (scale > 0) worst = std::max(worst, std::max(std::abs(c[N - 1]), std::abs(c[N])) / scale);
    }
    if (worst > 1e-14 && attempt < 60 && (b - a) > 1e-12) {
      h *= 0.5;
      continue;
    }
    h_next_ = std::min(16.0, worst < 1e-16 ? h * 1.6 : h);
    const auto& e = f[0];
    piece.end.h = this->h(b);
    piece.end.p0 = e[0];
    piece.end.p1 = e[1];
    for (int q = 0; q < kQ; ++q) piece.end.q[std::size_t(q)] = e[std::size_t(2 + q)];
    state_ = e;
    pieces_.push_back(piece);
    return;
  }
}

std::size_t AgingPropagator::find_piece(double s) const {
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s, [](double v, const Piece& p) { return v < p.b; });
  if (it == pieces_.end()) return pieces_.size() - 1;
  return std::size_t(it - pieces_.begin());
}

void AgingPropagator::eval_p(std::size_t i, double s, double& p0, double& p1) const {
  const Piece& p = pieces_[i];
  const double x = std::clamp((2.0 * s - p.a - p.b) / (p.b - p.a), -1.0, 1.0);
  p0 = clenshaw(p.c.data(), x);
  p1 = clenshaw(p.c.data() + (N + 1), x);
}

AgingPropagator::Values AgingPropagator::eval(std::size_t i, double s) const {
  const Piece& p = pieces_[i];
  const double x = std::clamp((2.0 * s - p.a - p.b) / (p.b - p.a), -1.0, 1.0);
  Values v;
  v.h = h(s);
  v.p0 = clenshaw(p.c.data(), x);
  v.p1 = clenshaw(p.c.data() + (N + 1), x);
  for (int q = 0; q < kQ; ++q) v.q[std::size_t(q)] = clenshaw(p.c.data() + (2 + q) * (N + 1), x);
  return v;
}

// ---------------------------------------------------------------------------------------------
namespace {

// Closed form with constant lambda: y = A + B s + D exp(-lambda s), sigma = alpha + beta s - k0 D e^{-lambda s}.
struct ClosedForm {
  double k0, lam, A, B, D, alpha, beta;
  ClosedForm(double k0_, double lam_, double y0, double z0, double rate) : k0(k0_), lam(lam_) {
    B = k0 * rate / lam;
    A = (k0 * z0 - B) / lam;
    D = y0 - A;
    alpha = k0 * (z0 - A);
    beta = k0 * (rate - B);
  }
  double y(double s) const { return A + B * s + D * std::exp(-lam * s); }
  double dy(double s) const { return B - lam * D * std::exp(-lam * s); }
  // int_0^s e^{-l u} du and int_0^s u e^{-l u} du
  static double e1(double l, double s) { return -std::expm1(-l * s) / l; }
  static double e2(double l, double s) {
    const double x = l * s;
    if (x < 0.1) {  // s^2 sum_n (-x)^n / (n! (n + 2))
      double term = 1.0, sum = 0.5;
      for (int n = 1; n < 20; ++n) {
        term *= -x / n;
        sum += term / (n + 2);
      }
      return s * s * sum;
    }
    return (-std::expm1(-x) - x * std::exp(-x)) / (l * l);
  }
  double int_sigma(double s) const { return alpha * s + 0.5 * beta * s * s - k0 * D * e1(lam, s); }
  double int_sigma2(double s) const {
    return alpha * alpha * s + alpha * beta * s * s + beta * beta * s * s * s / 3.0 -
           2.0 * k0 * D * (alpha * e1(lam, s) + beta * e2(lam, s)) + k0 * k0 * D * D * e1(2.0 * lam, s);
  }
};

struct RootCtx {
  const AgingPropagator* p;
  const ClosedForm* cf;
  std::size_t piece;
  double y0, a, b, target;
};

double table_y(double s, void* params) {
  auto* c = static_cast<RootCtx*>(params);
  double p0, p1;
  c->p->eval_p(c->piece, s, p0, p1);
  return c->y0 * c->p->h(s) + c->a * p0 + c->b * p1 - c->target;
}

double closed_y(double s, void* params) {
  auto* c = static_cast<RootCtx*>(params);
  return c->cf->y(s) - c->target;
}

// Root of f in [lo, hi] (f(lo), f(hi) of opposite signs or zero), GSL Brent.
double brent(double (*f)(double, void*), RootCtx& ctx, double lo, double hi) {
  gsl_function F{f, &ctx};
  const double flo = f(lo, &ctx), fhi = f(hi, &ctx);
  if (flo == 0.0) return lo;
  if (fhi == 0.0) return hi;
  if ((flo > 0) == (fhi > 0)) return hi;  // caller guarantees a bracket; stay safe
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &F, lo, hi);
  double r = hi;
  for (int it = 0; it < 200; ++it) {
    gsl_root_fsolver_iterate(s);
    r = gsl_root_fsolver_root(s);
    const double l = gsl_root_fsolver_x_lower(s), h = gsl_root_fsolver_x_upper(s);
    if (gsl_root_test_interval(l, h, 1e-300, 2e-16) == GSL_SUCCESS) {
      // the upper end of the bracket lies on the exit side
      r = (f(h, &ctx) > 0) == (fhi > 0) ? h : l;
      break;
    }
  }
  gsl_root_fsolver_free(s);
  return r;
}

// Root of a closed-form f on [lo, hi] with f(lo), f(hi) of opposite signs (or zero), GSL Brent.
template <class F>
double brent_fn(const F& f, double lo, double hi, double flo, double fhi, double rtol = 1e-13) {
  if (flo == 0.0) return lo;
  if (fhi == 0.0) return hi;
  gsl_function G{[](double x, void* p) { return (*static_cast<const F*>(p))(x); }, const_cast<F*>(&f)};
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &G, lo, hi);
  double r = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    gsl_root_fsolver_iterate(s);
    r = gsl_root_fsolver_root(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 1e-300, rtol) ==
        GSL_SUCCESS)
      break;
  }
  gsl_root_fsolver_free(s);
  return r;
}

// The edge test of one side d = +1 (right edge y = half) or -1 (left edge y = -half):
//   phi_d(s) = d k0 z(s) - half lambda(s) >= 0   <=>   d y*(s) >= half,   y* = k0 z / lambda,
// y* the force-balance point (dy/ds = lambda (y* - y)). The mass can reach the edge on side d
// only where phi_d >= 0 (there it moves toward that edge), and on an interval where phi_d >= 0
// d y rises monotonically while inside. phi_d'' = -2 half G'' >= 0: phi_d is convex, because
// every law of aging/ is concave (G'' <= 0; tested in tests/pt_model), so {phi_d >= 0} is at most
// two intervals of any window, found from the ends, the minimum and the roots.
struct EdgeFn {
  const AgingPropagator* p;
  double k0, z0, rate, half;
  int d;
  double f(double s) const { return d * k0 * (z0 + rate * s) - half * p->lambda(s); }
  double df(double s) const { return d * k0 * rate - half * p->lambda_rate(s); }
};

struct Interval {
  double a, b;
  int d;
};

// At most two intervals per side.
struct Intervals {
  std::array<Interval, 4> v;
  std::size_t n = 0;
  void push_back(const Interval& i) { v[n++] = i; }
  Interval* begin() { return v.data(); }
  Interval* end() { return v.data() + n; }
};

// Appends {s in [lo, hi] : phi(s) >= 0} (phi convex) to `out`, as at most two intervals.
void nonneg_set(const EdgeFn& e, double lo, double hi, Intervals& out) {
  const double flo = e.f(lo), fhi = e.f(hi);
  auto f = [&](double s) { return e.f(s); };
  if (flo < 0.0 && fhi < 0.0) return;  // convex: phi <= max(phi(lo), phi(hi)) < 0
  if (flo >= 0.0 && fhi < 0.0) {
    out.push_back({lo, brent_fn(f, lo, hi, flo, fhi), e.d});
    return;
  }
  if (flo < 0.0 && fhi >= 0.0) {
    out.push_back({brent_fn(f, lo, hi, flo, fhi), hi, e.d});
    return;
  }
  // both ends >= 0: phi dips below 0 in between only if its minimum is interior and negative
  const double dlo = e.df(lo), dhi = e.df(hi);
  if (dlo >= 0.0 || dhi <= 0.0) {
    out.push_back({lo, hi, e.d});
    return;
  }
  const double sm = brent_fn([&](double s) { return e.df(s); }, lo, hi, dlo, dhi);
  const double fm = e.f(sm);
  if (fm >= 0.0) {
    out.push_back({lo, hi, e.d});
    return;
  }
  out.push_back({lo, brent_fn(f, lo, sm, flo, fm), e.d});
  out.push_back({brent_fn(f, sm, hi, fm, fhi), hi, e.d});
}

}  // namespace

WellExit ExactWell::solve(const WellEntry& e, double s_limit) {
  const double k0 = p_.k0();
  const double a = k0 * e.z0, b = k0 * e.rate;
  WellExit out;
  const double s_sat = p_.saturation_age();
  // ---- phase 1: the tabulated aging interval [0, s_sat) ----
  // The exit is the first age at which y reaches +-half. A scan of y at the table's piece ends
  // misses an exit whose excursion beyond the edge ends inside one piece (a grazing exit: the
  // mass reaches the edge while the well deepens and y* falls back inside). Instead, in each
  // window of the table, the candidate intervals {d y* >= half} (EdgeFn) are found from the
  // closed-form G; on each, in age order, d y is monotone while inside, so the mass crosses in
  // it iff d y >= half at its end, and then at the one root in it.
  if (s_sat > 0.0) {
    RootCtx ctx{&p_, nullptr, 0, e.y0, a, b, 0.0};
    auto y_of = [&](double s) {
      ctx.piece = p_.find_piece(s);
      ctx.target = 0.0;
      return table_y(s, &ctx);
    };
    const EdgeFn right{&p_, k0, e.z0, e.rate, e.half, +1}, left{&p_, k0, e.z0, e.rate, e.half, -1};
    double lo = 0.0;
    for (;;) {
      if (!std::isfinite(s_sat) && p_.covered() <= std::min(lo, s_limit)) p_.ensure(lo + 64.0);
      const double hi = std::min({s_limit, s_sat, p_.covered()});
      Intervals cand;
      nonneg_set(right, lo, hi, cand);
      nonneg_set(left, lo, hi, cand);
      for (std::size_t k = 1; k < cand.n; ++k)  // by start age (insertion sort of <= 4)
        for (std::size_t j = k; j > 0 && cand.v[j].a < cand.v[j - 1].a; --j) std::swap(cand.v[j], cand.v[j - 1]);
      int dir = 0;
      double s = hi;
      for (const auto& J : cand) {
        if (J.d * y_of(J.b) < e.half) continue;
        // the crossing lies in [J.a, J.b]: find its piece from the stored piece ends, then Brent
        dir = J.d;
        ctx.target = dir * e.half;
        std::size_t i = p_.find_piece(J.a);
        double w = J.b;
        for (; i < p_.pieces() && p_.piece_end(i) < J.b; ++i) {
          const auto& v = p_.end_values(i);
          if (dir * (e.y0 * v.h + a * v.p0 + b * v.p1) >= e.half) {
            w = p_.piece_end(i);
            break;
          }
        }
        if (i >= p_.pieces()) i = p_.pieces() - 1;
        const double u = std::max(J.a, p_.piece_start(i));
        ctx.piece = i;
        const double fu = table_y(u, &ctx);
        s = dir * fu >= 0.0 ? u : brent(table_y, ctx, u, w);
        break;
      }
      if (dir != 0 || hi >= s_limit) {
        const std::size_t i = p_.find_piece(s);
        const auto v = p_.eval(i, s);
        const double y = e.y0 * v.h + a * v.p0 + b * v.p1;
        using Q = AgingPropagator;
        const double Iy = e.y0 * v.q[Q::qH] + a * v.q[Q::qP0] + b * v.q[Q::qP1];
        const double Iuy = e.y0 * v.q[Q::quH] + a * v.q[Q::quP0] + b * v.q[Q::quP1];
        const double Iyy = e.y0 * e.y0 * v.q[Q::qHH] + a * a * v.q[Q::q00] + b * b * v.q[Q::q11] +
                           2.0 * (e.y0 * a * v.q[Q::qH0] + e.y0 * b * v.q[Q::qH1] + a * b * v.q[Q::q01]);
        const double g = e.rate;
        out.s = s;
        out.direction = dir;
        out.y = dir != 0 ? dir * e.half : y;
        out.int_sigma = k0 * (e.z0 * s + 0.5 * g * s * s - Iy);
        out.int_sigma2 = k0 * k0 *
                         (e.z0 * e.z0 * s + e.z0 * g * s * s + g * g * s * s * s / 3.0 - 2.0 * (e.z0 * Iy + g * Iuy) + Iyy);
        return out;
      }
      if (hi >= s_sat) break;
      lo = hi;
    }
  }
  // ---- phase 2: constant G from s0 = s_sat (or 0) on, closed form ----
  double s0 = 0.0, y0 = e.y0, z0 = e.z0, I1 = 0.0, I2 = 0.0;
  if (s_sat > 0.0) {
    const std::size_t last = p_.pieces() - 1;
    const auto& v = p_.end_values(last);
    s0 = p_.piece_end(last);
    y0 = e.y0 * v.h + a * v.p0 + b * v.p1;
    using Q = AgingPropagator;
    const double Iy = e.y0 * v.q[Q::qH] + a * v.q[Q::qP0] + b * v.q[Q::qP1];
    const double Iuy = e.y0 * v.q[Q::quH] + a * v.q[Q::quP0] + b * v.q[Q::quP1];
    const double Iyy = e.y0 * e.y0 * v.q[Q::qHH] + a * a * v.q[Q::q00] + b * b * v.q[Q::q11] +
                       2.0 * (e.y0 * a * v.q[Q::qH0] + e.y0 * b * v.q[Q::qH1] + a * b * v.q[Q::q01]);
    const double g = e.rate;
    I1 = k0 * (e.z0 * s0 + 0.5 * g * s0 * s0 - Iy);
    I2 = k0 * k0 * (e.z0 * e.z0 * s0 + e.z0 * g * s0 * s0 + g * g * s0 * s0 * s0 / 3.0 - 2.0 * (e.z0 * Iy + g * Iuy) + Iyy);
    z0 = e.z0 + e.rate * s0;
  }
  const ClosedForm cf(k0, p_.lambda_inf(), y0, z0, e.rate);
  RootCtx ctx{&p_, &cf, 0, 0, 0, 0, 0.0};
  const double lim = s_limit - s0;  // remaining age allowed (may be inf)
  // monotone pieces: [0, se] and [se, inf) with se the extremum of y, if any
  double se = -1.0;
  if (cf.D != 0.0 && cf.lam * cf.D / (cf.B != 0 ? cf.B : 1e-300) > 1.0 && cf.B > 0)
    se = std::log(cf.lam * cf.D / cf.B) / cf.lam;
  else if (cf.B == 0.0 && cf.D != 0.0)
    se = kInf;  // monotone toward A
  std::vector<double> ends;
  if (se > 0.0 && std::isfinite(se)) ends.push_back(se);
  double s_far;
  if (cf.B > 0) s_far = std::max(se, 0.0) + (e.half - cf.A + std::abs(cf.D)) / cf.B + 1.0;
  else s_far = kInf;
  ends.push_back(std::min(s_far, lim));
  double lo = 0.0;
  int dir = 0;
  double s = 0.0;
  for (double hi : ends) {
    if (hi > lim) hi = lim;
    if (!(hi > lo)) continue;
    if (!std::isfinite(hi)) {
      // rate 0 and no extremum ahead: the mass relaxes to A and stays if A is inside
      const double yinf = cf.A;
      if (yinf < e.half && yinf > -e.half) break;
      hi = 1.0;
      while (cf.y(hi) < e.half && cf.y(hi) > -e.half) hi *= 2.0;
    }
    const double yh = cf.y(hi);
    if (yh >= e.half || yh <= -e.half) {
      dir = yh >= e.half ? +1 : -1;
      ctx.target = dir * e.half;
      s = brent(closed_y, ctx, lo, hi);
      break;
    }
    lo = hi;
    s = hi;
  }
  if (dir == 0) {
    if (!std::isfinite(lim)) {
      throw core::Error("pt exact solver: the mass never leaves the well at rate " + std::to_string(e.rate) +
                        " (sigma stays below the well's strength); give a time limit or a rate > 0");
    }
    s = lim;
  }
  out.s = s0 + s;
  out.direction = dir;
  out.y = dir != 0 ? dir * e.half : cf.y(s);
  out.int_sigma = I1 + cf.int_sigma(s);
  out.int_sigma2 = I2 + cf.int_sigma2(s);
  return out;
}

double ExactWell::y_at(const WellEntry& e, double s) {
  const double k0 = p_.k0();
  const double a = k0 * e.z0, b = k0 * e.rate;
  const double s_sat = p_.saturation_age();
  if (s_sat > 0.0 && s <= p_.covered()) {
    const std::size_t i = p_.find_piece(s);
    double p0, p1;
    p_.eval_p(i, s, p0, p1);
    return e.y0 * p_.h(s) + a * p0 + b * p1;
  }
  if (s_sat > 0.0 && !std::isfinite(s_sat)) {
    p_.ensure(s);
    return y_at(e, s);
  }
  double s0 = 0.0, y0 = e.y0, z0 = e.z0;
  if (s_sat > 0.0) {
    const auto& v = p_.end_values(p_.pieces() - 1);
    s0 = p_.covered();
    y0 = e.y0 * v.h + a * v.p0 + b * v.p1;
    z0 = e.z0 + e.rate * s0;
  }
  return ClosedForm(k0, p_.lambda_inf(), y0, z0, e.rate).y(s - s0);
}

}  // namespace pt
