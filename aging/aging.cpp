// aging/aging.cpp -- values, derivatives and integrals of the aging laws (see aging.hpp).
#include "aging/aging.hpp"

#include <cmath>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/validate.hpp"

namespace aging {
namespace {

template <class... Ts>
struct overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
overloaded(Ts...) -> overloaded<Ts...>;

// J(x) = (1 + x) log(1 + x) - x, for x >= 0, without cancellation at small x.
// int_0^s log(1 + u/a) du = a J(s/a).
// Series: J(x) = sum_{n>=2} (-1)^n x^n / (n (n - 1)).
double log_integral_j(double x) {
  if (x < 0.05) {
    double sum = 0.0, xn = x;
    for (int n = 2; n <= 30; ++n) {
      xn *= x;
      double term = xn / (n * (n - 1.0));
      sum += (n % 2 == 0) ? term : -term;
      if (std::abs(term) < 1e-18 * std::abs(sum)) break;
    }
    return sum;
  }
  return (1.0 + x) * std::log1p(x) - x;
}

// P(x; q) = ((1 + x)^q - 1) / q - x, for x >= 0, q = p + 1 > 1, without cancellation.
// int_0^s [(1 + u/a)^p - 1] du = a P(s/a; p + 1).
// Series: P = sum_{n>=2} c_n x^n with c_n = binom(q, n) / q.
double power_integral_p(double x, double q) {
  if (x < 0.05) {
    double sum = 0.0, xn = x, c = 1.0;  // c = q (q-1) ... (q-n+1) / (n! q)
    for (int n = 2; n <= 40; ++n) {
      xn *= x;
      c *= (q - n + 1.0) / n;
      double term = c * xn;
      sum += term;
      if (std::abs(term) < 1e-18 * std::abs(sum)) break;
    }
    return sum;
  }
  return std::expm1(q * std::log1p(x)) / q - x;
}

// (1 + x)^p - 1 without cancellation at small x.
double power_minus_one(double x, double p) { return std::expm1(p * std::log1p(x)); }

}  // namespace

double value(const Law& law, double s) {
  return std::visit(
      overloaded{
          [&](const Constant& l) { return l.c; },
          [&](const ExpSaturation& l) { return (1.0 - l.gmax) * std::exp(-s / l.tau) + l.gmax; },
          [&](const Logarithmic& l) { return l.g0 + std::log1p(s / l.tau0); },
          [&](const BoundedLog& l) {
            return l.g0 + std::log1p(s / l.tau0) - std::log1p(s / l.tau1);
          },
          [&](const PowerLaw& l) { return l.g0 + power_minus_one(s / l.tau0, l.p); },
      },
      law);
}

double derivative(const Law& law, double s) {
  return std::visit(
      overloaded{
          [&](const Constant&) { return 0.0; },
          [&](const ExpSaturation& l) { return (l.gmax - 1.0) / l.tau * std::exp(-s / l.tau); },
          [&](const Logarithmic& l) { return 1.0 / (l.tau0 + s); },
          [&](const BoundedLog& l) {
            // 1/(tau0 + s) - 1/(tau1 + s), written without cancellation.
            return (l.tau1 - l.tau0) / ((l.tau0 + s) * (l.tau1 + s));
          },
          [&](const PowerLaw& l) {
            return l.p / l.tau0 * std::exp((l.p - 1.0) * std::log1p(s / l.tau0));
          },
      },
      law);
}

double integral(const Law& law, double s) {
  return std::visit(
      overloaded{
          [&](const Constant& l) { return l.c * s; },
          [&](const ExpSaturation& l) {
            // gmax s + (1 - gmax) tau (1 - e^{-s/tau})
            return l.gmax * s + (1.0 - l.gmax) * l.tau * (-std::expm1(-s / l.tau));
          },
          [&](const Logarithmic& l) { return l.g0 * s + l.tau0 * log_integral_j(s / l.tau0); },
          [&](const BoundedLog& l) {
            return l.g0 * s + l.tau0 * log_integral_j(s / l.tau0) -
                   l.tau1 * log_integral_j(s / l.tau1);
          },
          [&](const PowerLaw& l) {
            return l.g0 * s + l.tau0 * power_integral_p(s / l.tau0, l.p + 1.0);
          },
      },
      law);
}

std::string kind_name(const Law& law) {
  return std::visit(overloaded{
                        [](const Constant&) { return std::string("none"); },
                        [](const ExpSaturation&) { return std::string("exp_saturation"); },
                        [](const Logarithmic&) { return std::string("log"); },
                        [](const BoundedLog&) { return std::string("bounded_log"); },
                        [](const PowerLaw&) { return std::string("power"); },
                    },
                    law);
}

std::string_view kind_names() { return "none, exp_saturation, log, bounded_log, power"; }

namespace {
void require(bool ok, std::string_view prefix, const char* field, double v, const char* range) {
  core::require(ok, std::string(prefix) + field, v, std::string("must be ") + range);
}
}  // namespace

void validate(const Law& law, std::string_view prefix) {
  auto finite = [](double v) { return std::isfinite(v); };
  std::visit(overloaded{
                 [&](const Constant& l) {
                   require(finite(l.c), prefix, "none value", l.c, "finite");
                 },
                 [&](const ExpSaturation& l) {
                   require(finite(l.gmax) && l.gmax >= 1.0, prefix, "gmax", l.gmax,
                           ">= 1 (the wells deepen with age; G(0) = 1)");
                   require(finite(l.tau) && l.tau > 0.0, prefix, "tau", l.tau, "> 0");
                 },
                 [&](const Logarithmic& l) {
                   require(finite(l.tau0) && l.tau0 > 0.0, prefix, "tau0", l.tau0, "> 0");
                   require(finite(l.g0) && l.g0 >= 0.0, prefix, "g0", l.g0, ">= 0");
                 },
                 [&](const BoundedLog& l) {
                   require(finite(l.tau0) && l.tau0 > 0.0, prefix, "tau0", l.tau0, "> 0");
                   require(finite(l.tau1) && l.tau1 > l.tau0, prefix, "tau1", l.tau1,
                           "> aging.tau0 (the saturation time follows the onset time)");
                   require(finite(l.g0) && l.g0 >= 0.0, prefix, "g0", l.g0, ">= 0");
                 },
                 [&](const PowerLaw& l) {
                   require(finite(l.tau0) && l.tau0 > 0.0, prefix, "tau0", l.tau0, "> 0");
                   require(finite(l.p) && l.p > 0.0 && l.p <= 1.0, prefix, "exponent", l.p,
                           "in (0, 1]");
                   require(finite(l.g0) && l.g0 >= 0.0, prefix, "g0", l.g0, ">= 0");
                 },
             },
             law);
}

std::string default_toml(std::string_view default_kind) {
  std::string t = R"([aging]
# Aging function G(s) of the age s of a contact (MD) or of the dwell time in a well (PT).
# kind: none | exp_saturation | log | bounded_log | power
#   none            G = 1 in the PT tiers (plain wells), G = 0 in the MD (attraction off)
#   exp_saturation  G = (1 - gmax) exp(-s/tau) + gmax          G(0) = 1   (paper, PT model)
#   log             G = g0 + log(1 + s/tau0)                   G(0) = g0  (paper, MD)
#   bounded_log     G = g0 + log((1 + s/tau0)/(1 + s/tau1))    G(0) = g0, saturates at g0 + log(tau1/tau0)
#   power           G = g0 + (1 + s/tau0)^exponent - 1         G(0) = g0
kind = "KIND"
gmax = 4.0        # exp_saturation: aged depth factor (the paper's f_max), >= 1
tau = 10.0        # exp_saturation: aging time, > 0
tau0 = 30.0       # log, bounded_log, power: onset time of aging, > 0
tau1 = 30000.0    # bounded_log: saturation time, > tau0
exponent = 0.5    # power: exponent, in (0, 1]
g0 = 0.0          # log, bounded_log, power: G at age 0, >= 0 (use 1 in the PT tiers for wells that exist at entry)
frozen = false    # true: clocks stop, every age keeps its value (control run of the aftershock protocol)
)";
  t.replace(t.find("KIND"), 4, default_kind);
  return t;
}

Aging from_config(const core::Config& cfg, double none_value) {
  const std::string kind = cfg.get_string("aging.kind");
  Aging a;
  a.frozen = cfg.get_bool("aging.frozen");
  if (kind == "none") {
    a.law = Constant{none_value};
  } else if (kind == "exp_saturation") {
    a.law = ExpSaturation{cfg.get_double("aging.gmax"), cfg.get_double("aging.tau")};
  } else if (kind == "log") {
    a.law = Logarithmic{cfg.get_double("aging.tau0"), cfg.get_double("aging.g0")};
  } else if (kind == "bounded_log") {
    a.law = BoundedLog{cfg.get_double("aging.tau0"), cfg.get_double("aging.tau1"),
                       cfg.get_double("aging.g0")};
  } else if (kind == "power") {
    a.law = PowerLaw{cfg.get_double("aging.tau0"), cfg.get_double("aging.exponent"),
                     cfg.get_double("aging.g0")};
  } else {
    throw core::Error("aging.kind = \"" + kind + "\" is unknown: must be one of " +
                      std::string(kind_names()));
  }
  validate(a.law, "aging.");
  return a;
}

}  // namespace aging
