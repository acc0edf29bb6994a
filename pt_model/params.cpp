// pt_model/params.cpp -- defaults, parsing and validation of the tier-1 parameters.
#include "pt_model/params.hpp"

#include <cmath>
#include <cstdio>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/validate.hpp"

namespace pt {
using core::require;

std::string to_string(LandscapeKind k) { return k == LandscapeKind::parabolic ? "parabolic" : "cosine"; }

std::string to_string(SolverKind k) {
  switch (k) {
    case SolverKind::exact: return "exact";
    case SolverKind::cvode: return "cvode";
    case SolverKind::gsl: return "gsl";
    case SolverKind::rk4: return "rk4";
    case SolverKind::euler: return "euler";
  }
  return "?";
}

SolverKind parse_solver(const std::string& name, const std::string& key) {
  constexpr SolverKind kinds[] = {SolverKind::exact, SolverKind::cvode, SolverKind::gsl,
                                  SolverKind::rk4, SolverKind::euler};
  return kinds[core::choice(key, name, {"exact", "cvode", "gsl", "rk4", "euler"})];
}

LandscapeKind parse_landscape(const std::string& name, const std::string& key) {
  constexpr LandscapeKind kinds[] = {LandscapeKind::parabolic, LandscapeKind::cosine};
  return kinds[core::choice(key, name, {"parabolic", "cosine"})];
}

void LandscapeParams::validate(const std::string& p) const {
  require(delta_min > 0 && std::isfinite(delta_min), p + "delta_min", delta_min, "must be > 0");
  require(std::isfinite(delta_max), p + "delta_max", delta_max, "must be finite");
  if (delta_min > delta_max)
    throw core::Error(p + "delta_min = " + core::format_number(delta_min) + " > " + p + "delta_max = " + core::format_number(delta_max) +
                      ": the well widths are drawn from [delta_min, delta_max]");
}

void ModelParams::validate(const std::string& p) const {
  require(k0 > 0 && std::isfinite(k0), p + "k0", k0, "the spring constant must be > 0");
  landscape.validate(p);
  aging::validate(aging.law, "aging.");
}

void SolverParams::validate(const std::string& p) const {
  require(rtol > 0 && rtol < 1, p + "rtol", rtol, "must be in (0, 1)");
  require(atol > 0 && std::isfinite(atol), p + "atol", atol, "must be > 0");
  require(dt > 0 && std::isfinite(dt), p + "dt", dt, "the fixed step must be > 0");
  static const char* steppers[] = {"rk8pd", "rkf45", "rkck", "rk2", "rk4"};
  bool ok = false;
  for (auto* s : steppers) ok = ok || gsl_stepper == s;
  if (!ok)
    throw core::Error(p + "gsl_stepper = \"" + gsl_stepper + "\" is unknown: must be rk8pd, rkf45, rkck, rk2 or rk4");
}

void FlowCurveParams::validate(const std::string& p) const {
  if (rates.empty()) throw core::Error(p + "rates is empty: give at least one rate");
  for (double r : rates) require(r > 0 && std::isfinite(r), p + "rates", r, "every rate must be > 0");
  require(wells >= 1, p + "wells", double(wells), "must be >= 1");
  require(transient_wells >= 0, p + "transient_wells", double(transient_wells), "must be >= 0");
  require(seeds >= 1 && seeds <= 100000, p + "seeds", double(seeds), "must be in [1, 1e5]");
  require(blocks >= 2, p + "blocks", double(blocks), "must be >= 2");
  require(fit_rate_max > 0, p + "fit_rate_max", fit_rate_max, "must be > 0");
  require(refine_points >= 1 && refine_points <= 100, p + "refine_points", double(refine_points), "must be in [1, 100]");
  require(refine_rate_tol > 0 && refine_rate_tol < 10, p + "refine_rate_tol", refine_rate_tol, "must be in (0, 10)");
  require(refine_sigma_tol > 0 && refine_sigma_tol < 1, p + "refine_sigma_tol", refine_sigma_tol, "must be in (0, 1)");
  require(refine_max_rounds >= 1 && refine_max_rounds <= 100, p + "refine_max_rounds", double(refine_max_rounds),
          "must be in [1, 100]");
}

void TraceParams::validate(const std::string& p) const {
  if (rates.empty()) throw core::Error(p + "trace_rates is empty: give at least one rate");
  for (double r : rates) require(r > 0 && std::isfinite(r), p + "trace_rates", r, "every rate must be > 0");
  require(strain > 0, p + "trace_strain", strain, "must be > 0");
  require(transient_strain >= 0, p + "trace_transient_strain", transient_strain, "must be >= 0");
  require(samples >= 2 && samples <= 10000000, p + "trace_samples", double(samples), "must be in [2, 1e7]");
}

std::string default_toml() {
  return R"([pt]
# Tier 1: one mass on an endless landscape of parabolic wells, driven by a spring.
#   dx/dt = -dV/dx + k0 (gdot t - x),  sigma = k0 (gdot t - x),  V = (x - c)^2 G(t - t_entry)
k0 = 0.3                 # spring constant, > 0
delta_min = 0.5          # smallest well width, > 0
delta_max = 1.5          # largest well width, >= delta_min
landscape = "parabolic"  # parabolic (cusps: linear flow curve) | cosine (smooth: 3/2 power law)
# Flow curve: rates from a list, or (list empty) a log range rate_min..rate_max with rate_points.
rates = []
rate_min = 1e-5
rate_max = 10.0
rate_points = 13
wells = 2000             # wells averaged per rate and seed after the transient, >= 1
transient_wells = 200    # wells skipped first, >= 0
seeds = 4                # independent landscapes per rate (seed i = stream split(i)), >= 1
blocks = 16              # blocks per seed for the standard error of the mean, >= 2
reference = true         # also compute the curve without aging (aging.kind = none)
fit_rate_max = 0.1       # fit gdot = C (sigma - sigma_c) to the non-aging points with rate <= this
# Reentrant minimum: the grid above misses it (it is sharp). When the aging curve is reentrant,
# rounds add rates around its lowest point (minimum.csv) until the minimum is converged: the grid
# spacing there is below refine_rate_tol or below the width the noise allows, and the estimate
# (parabola in log rate through the lowest point and its neighbours) moved less than its error
# bars (or than refine_sigma_tol in stress) in the last round. Errors in run.json and the plot.
refine_minimum = true    # refine the rate grid around the reentrant minimum (false: the given rates only)
refine_points = 2        # rates added per round on each side of the lowest point, in [1, 100]
refine_rate_tol = 0.01   # target grid spacing at the minimum, relative rate step, in (0, 10)
refine_sigma_tol = 1e-3  # stress change in a round accepted as converged, relative, in (0, 1)
refine_max_rounds = 8    # rounds at most, in [1, 100]; run.json says whether the rule was met
# Solver: exact (event-driven, closed form / integrating factor) | cvode (BDF + roots)
#         | gsl (adaptive explicit, gsl_stepper) | rk4 | euler (fixed step dt)
solver = "exact"
rtol = 1e-10             # relative tolerance of cvode and gsl, in (0, 1)
atol = 1e-12             # absolute tolerance of cvode and gsl, > 0
dt = 0.01                # step of rk4 and euler, > 0
gsl_stepper = "rk8pd"    # rk8pd | rkf45 | rkck | rk2 | rk4
# Traces sigma(t) (pt trace): one per rate, with and without aging.
trace_rates = [0.01, 1.0]
trace_strain = 100.0          # drive displacement gdot t shown per trace, > 0
trace_transient_strain = 20.0 # skipped before the trace, >= 0
trace_samples = 4000          # samples per trace, uniform in t
)" + aging::default_toml("exp_saturation");
}

ModelParams model_from_config(const core::Config& cfg) {
  ModelParams m;
  m.k0 = cfg.get_double("pt.k0");
  m.landscape.delta_min = cfg.get_double("pt.delta_min");
  m.landscape.delta_max = cfg.get_double("pt.delta_max");
  m.landscape.kind = parse_landscape(cfg.get_string("pt.landscape"));
  m.aging = aging::from_config(cfg, 1.0);
  m.validate();
  return m;
}

SolverParams solver_from_config(const core::Config& cfg) {
  SolverParams s;
  s.kind = parse_solver(cfg.get_string("pt.solver"));
  s.rtol = cfg.get_double("pt.rtol");
  s.atol = cfg.get_double("pt.atol");
  s.dt = cfg.get_double("pt.dt");
  s.gsl_stepper = cfg.get_string("pt.gsl_stepper");
  s.validate();
  return s;
}

FlowCurveParams flowcurve_from_config(const core::Config& cfg) {
  FlowCurveParams f;
  f.rates = cfg.get_doubles("pt.rates");
  if (f.rates.empty()) {
    const double lo = cfg.get_double("pt.rate_min"), hi = cfg.get_double("pt.rate_max");
    const auto n = cfg.get_int("pt.rate_points");
    require(lo > 0 && std::isfinite(lo), "pt.rate_min", lo, "must be > 0");
    require(hi >= lo && std::isfinite(hi), "pt.rate_max", hi, "must be >= pt.rate_min");
    require(n >= 1 && n <= 100000, "pt.rate_points", double(n), "must be in [1, 1e5]");
    f.rates = core::log_range(lo, hi, n);
  }
  f.wells = cfg.get_int("pt.wells");
  f.transient_wells = cfg.get_int("pt.transient_wells");
  f.seeds = cfg.get_int("pt.seeds");
  f.blocks = cfg.get_int("pt.blocks");
  f.reference = cfg.get_bool("pt.reference");
  f.fit_rate_max = cfg.get_double("pt.fit_rate_max");
  f.refine_minimum = cfg.get_bool("pt.refine_minimum");
  f.refine_points = cfg.get_int("pt.refine_points");
  f.refine_rate_tol = cfg.get_double("pt.refine_rate_tol");
  f.refine_sigma_tol = cfg.get_double("pt.refine_sigma_tol");
  f.refine_max_rounds = cfg.get_int("pt.refine_max_rounds");
  f.validate();
  return f;
}

TraceParams trace_from_config(const core::Config& cfg) {
  TraceParams t;
  t.rates = cfg.get_doubles("pt.trace_rates");
  t.strain = cfg.get_double("pt.trace_strain");
  t.transient_strain = cfg.get_double("pt.trace_transient_strain");
  t.samples = cfg.get_int("pt.trace_samples");
  t.validate();
  return t;
}

}  // namespace pt
