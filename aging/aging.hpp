// aging/aging.hpp -- the shared aging-function library of agingshear.
//
// An aging function G(s) of the age s >= 0 of a contact (MD) or of the time since the mass
// entered its current well (PT). Every tier takes its G from here; no tier writes its own.
//
// Forms (config key `aging.kind`), with their value at s = 0 stated and tested:
//
//   none            G(s) = c                       G(0) = c: 1 for the PT tier (plain wells),
//                                                  0 for the MD tier (attraction off). The tier
//                                                  says which constant "none" means.
//   exp_saturation  G(s) = (1 - gmax) e^{-s/tau} + gmax                  G(0) = 1
//                   (paper, PT section; gmax is the caption's f_max; gmax >= 1, tau > 0)
//   log             G(s) = g0 + log(1 + s/tau0)                          G(0) = g0 (default 0)
//                   (paper Eq. (G), tau0 = 30; unbounded)
//   bounded_log     G(s) = g0 + log[(1 + s/tau0) / (1 + s/tau1)]         G(0) = g0 (default 0)
//                   logarithmic for tau0 << s << tau1, saturating at g0 + log(tau1/tau0);
//                   tau1 > tau0 > 0
//   power           G(s) = g0 + (1 + s/tau0)^p - 1                       G(0) = g0 (default 0)
//                   power-law aging with exponent 0 < p <= 1 (p = 1: linear)
//
// For each form: value G(s), derivative G'(s) = dG/ds and the integral I(s) = int_0^s G(u) du,
// each in closed form and accurate to near machine precision (small-s cancellations are
// avoided with expm1/log1p and series). The exact PT solver needs I(s).
//
// Frozen aging (`aging.frozen = true`) stops the clocks: Aging::advance() then leaves every age
// unchanged, so G stays at the value it had when aging was frozen. This is the control run of
// the aftershock protocol.
#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <variant>

namespace core {
class Config;
}

namespace aging {

//! G(s) = c. Used as the reference without aging.
struct Constant {
  double c = 1.0;
};

//! G(s) = (1 - gmax) exp(-s/tau) + gmax; G(0) = 1, G(inf) = gmax.
struct ExpSaturation {
  double gmax = 4.0;
  double tau = 10.0;
};

//! G(s) = g0 + log(1 + s/tau0); G(0) = g0.
struct Logarithmic {
  double tau0 = 30.0;
  double g0 = 0.0;

  //! Fast G for inner loops: g0 + (log(tau0 + s) - log_tau0), log_tau0 = log(tau0) hoisted by
  //! the caller. One log instead of log1p (about half the cost). Accuracy: absolute error a few
  //! ulp of log(tau0 + s) (~4e-15 at s = 1e8), against aging::value's log1p form; the relative
  //! error grows for s << tau0 (cancellation), the absolute one does not. Tested to 1e-14
  //! absolute for s in [0, 1e8] (tests/aging). The MD force pass evaluates this same form with
  //! md::fast_log (md/fast_log.hpp: plain arithmetic, so the loop over contacts vectorises).
  double value_fast(double s, double log_tau0) const {
    return value_fast_with(s, log_tau0, [](double v) { return std::log(v); });
  }
  //! value_fast with another logarithm (the MD kernel's vectorisable md::fast_log).
  template <class Log>
  double value_fast_with(double s, double log_tau0, Log log) const {
    return g0 + (log(tau0 + s) - log_tau0);
  }
  double value_fast(double s) const { return value_fast(s, std::log(tau0)); }
};

//! G(s) = g0 + log((1 + s/tau0)/(1 + s/tau1)); G(0) = g0, G(inf) = g0 + log(tau1/tau0).
struct BoundedLog {
  double tau0 = 30.0;
  double tau1 = 3.0e4;
  double g0 = 0.0;
};

//! G(s) = g0 + (1 + s/tau0)^p - 1; G(0) = g0.
struct PowerLaw {
  double tau0 = 30.0;
  double p = 0.5;
  double g0 = 0.0;
};

//! The closed set of aging laws. Adding a law: add a struct here and its three functions
//! in aging.cpp, and its name in kind_names() / from_config(). No other file switches on type.
using Law = std::variant<Constant, ExpSaturation, Logarithmic, BoundedLog, PowerLaw>;

//! G(s), for s >= 0.
double value(const Law& law, double s);
//! dG/ds at s >= 0.
double derivative(const Law& law, double s);
//! int_0^s G(u) du, for s >= 0.
double integral(const Law& law, double s);
//! The config name of the law's kind ("none", "exp_saturation", ...).
std::string kind_name(const Law& law);
//! Comma-separated list of the valid `aging.kind` values.
std::string_view kind_names();

//! An aging law plus the frozen switch: what a tier holds.
struct Aging {
  Law law = ExpSaturation{};
  bool frozen = false;

  double value(double s) const { return aging::value(law, s); }
  double derivative(double s) const { return aging::derivative(law, s); }
  double integral(double s) const { return aging::integral(law, s); }
  //! The age after a time dt has passed: s + dt, or s when aging is frozen.
  double advance(double s, double dt) const { return frozen ? s : s + dt; }
  //! True when G does not depend on s (kind "none").
  bool is_constant() const { return std::holds_alternative<Constant>(law); }
};

//! The [aging] section of a tool's default configuration, with `default_kind` preselected
//! (the PT tools use exp_saturation, the MD tools log). Every key is documented in comments.
std::string default_toml(std::string_view default_kind);

//! Builds and validates an Aging from the [aging] section of `cfg`. `none_value` is the
//! constant that kind "none" stands for in the calling tier (1 for PT, 0 for MD).
//! Throws core::Error naming the key and its allowed range on a bad value.
Aging from_config(const core::Config& cfg, double none_value);

//! Throws core::Error (naming the key `prefix + field`) when a law's parameters are invalid.
void validate(const Law& law, std::string_view prefix = "aging.");

}  // namespace aging
