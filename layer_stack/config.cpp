// layer_stack/config.cpp -- the keys of [stack]: the documented defaults (the schema), the
// parameter structs read from them, and the drivers' parameter checks.
#include "layer_stack/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "aging/aging.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/validate.hpp"

namespace layer_stack {

using core::require;

std::string default_toml() {
  return R"([stack]
# Tier 2: N aging PT interfaces in series (periodic), one shared stress:
#   sigma = (k0/N) (N gdot t - sum_i x_i),   (M v)_i = -dV_i/dx_i + sigma,   M = I + eta L
layers = 64              # number of interfaces N, >= 1
coupling_kind = "viscous"  # viscous: eta couples adjacent slip rates | rejuvenation: a crossing rewinds the neighbours' clocks
coupling = 3.0           # viscous: eta >= 0; rejuvenation: c in [0, 1] (age -> (1 - c) age); 0 = mean field
drive = "series"         # series: one spring on the stack, one shared stress (the model) | parallel: each
                         # interface on its own spring k0 at gdot (the homogeneous state: no band can form)
rejuvenation = 0.0       # with viscous coupling: also rewind the neighbours' clocks at a crossing, age -> (1 - c) age, c in [0, 1]
initial_age = 1000.0     # age of every well at t = 0, >= 0: 0 = fresh wells (tier 1's start), large = an aged sample
weak_layers = 0          # layers 0..weak_layers-1 start fresh (age 0) instead: a weak zone that seeds one band, in [0, layers]
creep_rejuvenation = 0.0 # b >= 0: slip of the neighbours rejuvenates a layer's age (slip-law-like state),
                         # d tau_i/dt = 1 - b tau_i (|v_(i-1)| + |v_(i+1)|), tau_i = 0 at a new well; 0 = off
creep_self = 0.0         # b_s >= 0: a layer's own slip rejuvenates its age (Dieterich's aging law),
                         # adds - b_s tau_i |v_i| to d tau_i/dt; 0 = off
creep_eps = 1e-6         # smoothing of |v| = sqrt(v^2 + eps^2) - eps in the creep rejuvenation, > 0
# Per-interface PT parameters (tier 1's, same meaning as pt.*).
k0 = 0.3                 # spring constant per interface, > 0
delta_min = 0.5          # smallest well width, > 0
delta_max = 1.5          # largest well width, >= delta_min
landscape = "parabolic"  # parabolic | cosine
# Solver: cvode (BDF + roots, O(N) structured Newton solves) | cvode_dense (ode::CvodeIntegrator, dense)
#         | euler (fixed-step implicit Euler, crossings by interpolation)
solver = "cvode"
rtol = 1e-7              # relative tolerance of cvode, in (0, 1)
atol = 1e-9              # absolute tolerance of cvode, > 0
dt = 0.02                # step of euler, > 0
# stack run: one rate.
rate = 0.3               # imposed shear rate gdot per layer (total rate N gdot), > 0 (0.3: the band regime)
strain = 60.0            # imposed strain gdot t after the transient, > 0
transient_strain = 20.0  # skipped first (start-up yield of the aged sample), >= 0
samples = 4000           # stress samples (uniform in t) after the transient, >= 2
frames = 200             # slip-rate profile frames (heat-map columns), >= 1
band_window = 10         # frames averaged for the band over time, >= 1
band_threshold = 0.5     # a layer slides if its window-averaged slip rate > threshold * max rate, in (0, 1)
# stack flowcurve: rates from a list, or (list empty) a log range rate_min..rate_max with rate_points.
rates = []
rate_min = 0.05          # stick-slip below ~0.1, one band up to ~1.5, uniform above
rate_max = 2.5
rate_points = 8
sweep = "independent"    # independent: each rate from the start, in parallel | continuation: one stack ramped through the rates in order
blocks = 16              # blocks for the standard error of the mean, >= 2
single_rates = 24        # rates of the reference flow curve for the lever rule (over rate_min/3 .. rate_max*3), >= 2
single_strain = 100.0    # strain (wells) per single-interface rate and landscape, > 0
single_landscapes = 0    # the stack's landscapes (layers 0..L-1) pooled in the single-interface curve, >= 0; 0 = all N (at most 256)
refine = 16              # extra reference-curve rates around its minimum and around the crossing of sigma_0, >= 0
lever_reference = "single" # gdot_0 from: single (the tier-1 curve) | coupled (the stack's homogeneous state: each
                           # interface on its own spring at gdot, with the coupling; no band can form)
reference_layers = 32    # coupled reference: interfaces of that homogeneous stack, >= 1 (runs as long as the sweep's)
# stack stop: drive into a band, stop the drive, keep aging (and the frozen-aging control).
stop_rate = 0.3          # drive rate before the stop, > 0
stop_strain = 30.0       # strain driven before the stop, > 0
stop_wait = 2000.0       # time waited after the stop, > 0
event_gap = 5.0          # crossings closer than this in time form one event (events_*.csv), > 0
rest_rate = 1e-4         # the relaxation ends at the first sample with every slip rate below this and the
                         # static margin above 1 (at rest, statically stable), > 0
aftershock_drop = 0.005  # an aftershock: an abrupt drop of the held stress by more than this after the
                         # relaxation (a monotone descent of the samples; one crossing unloads ~k0/N), > 0
)" + aging::default_toml("exp_saturation");
}

StackParams stack_from_config(const core::Config& cfg) {
  StackParams p;
  const auto layers = cfg.get_int("stack.layers");
  if (layers < 1 || layers > 1000000)
    throw core::Error("stack.layers = " + std::to_string(layers) + " is out of range: must be in [1, 1e6]");
  p.layers = int(layers);
  p.coupling_kind = parse_coupling(cfg.get_string("stack.coupling_kind"));
  p.coupling = cfg.get_double("stack.coupling");
  p.drive = core::choice("stack.drive", cfg.get_string("stack.drive"), {"series", "parallel"}) == 0
                ? DriveKind::series
                : DriveKind::parallel;
  p.initial_age = cfg.get_double("stack.initial_age");
  p.weak_layers = int(std::clamp<std::int64_t>(cfg.get_int("stack.weak_layers"), -1, 2000000));
  p.rejuvenation = cfg.get_double("stack.rejuvenation");
  p.creep_rejuvenation = cfg.get_double("stack.creep_rejuvenation");
  p.creep_self = cfg.get_double("stack.creep_self");
  p.creep_eps = cfg.get_double("stack.creep_eps");
  p.interface.k0 = cfg.get_double("stack.k0");
  p.interface.landscape.delta_min = cfg.get_double("stack.delta_min");
  p.interface.landscape.delta_max = cfg.get_double("stack.delta_max");
  p.interface.landscape.kind = pt::parse_landscape(cfg.get_string("stack.landscape"), "stack.landscape");
  p.interface.aging = aging::from_config(cfg, 1.0);
  p.validate();
  return p;
}

void RunParams::validate(const std::string& p) const {
  require(rate > 0 && std::isfinite(rate), p + "rate", rate, "must be > 0");
  require(strain > 0 && std::isfinite(strain), p + "strain", strain, "must be > 0");
  require(transient_strain >= 0 && std::isfinite(transient_strain), p + "transient_strain", transient_strain,
          "must be >= 0");
  require(samples >= 2 && samples <= 10000000, p + "samples", samples, "must be in [2, 1e7]");
  require(frames >= 1 && frames <= 100000, p + "frames", frames, "must be in [1, 1e5]");
  require(band_window >= 1 && band_window <= frames, p + "band_window", band_window, "must be in [1, frames]");
  require(band_threshold > 0 && band_threshold < 1, p + "band_threshold", band_threshold, "must be in (0, 1)");
  require(blocks >= 2 && blocks <= samples, p + "blocks", blocks, "must be in [2, samples]");
}

void FlowCurveParams::validate(const std::string& p) const {
  if (rates.empty()) throw core::Error(p + "rates is empty: give at least one rate");
  for (double r : rates) require(r > 0 && std::isfinite(r), p + "rates", r, "every rate must be > 0");
  require(single_rates >= 2 && single_rates <= 1000, p + "single_rates", single_rates, "must be in [2, 1000]");
  require(single_strain > 0 && std::isfinite(single_strain), p + "single_strain", single_strain, "must be > 0");
  require(single_landscapes >= 0 && single_landscapes <= 1000000, p + "single_landscapes", single_landscapes,
          "must be in [0, 1e6] (0: every layer's)");
  require(refine >= 0 && refine <= 1000, p + "refine", refine, "must be in [0, 1000]");
  require(reference_layers >= 1 && reference_layers <= 1000000, p + "reference_layers", reference_layers,
          "must be in [1, 1e6]");
}

void StopParams::validate(const std::string& p) const {
  require(rate > 0 && std::isfinite(rate), p + "stop_rate", rate, "must be > 0");
  require(drive_strain > 0 && std::isfinite(drive_strain), p + "stop_strain", drive_strain, "must be > 0");
  require(wait > 0 && std::isfinite(wait), p + "stop_wait", wait, "must be > 0");
  require(event_gap > 0 && std::isfinite(event_gap), p + "event_gap", event_gap, "must be > 0");
  require(rest_rate > 0 && std::isfinite(rest_rate), p + "rest_rate", rest_rate, "must be > 0");
  require(aftershock_drop > 0 && std::isfinite(aftershock_drop), p + "aftershock_drop", aftershock_drop, "must be > 0");
}

SolverParams solver_from_config(const core::Config& cfg) {
  SolverParams s;
  s.kind = parse_solver(cfg.get_string("stack.solver"));
  s.rtol = cfg.get_double("stack.rtol");
  s.atol = cfg.get_double("stack.atol");
  s.dt = cfg.get_double("stack.dt");
  s.validate();
  return s;
}

RunParams run_from_config(const core::Config& cfg) {
  RunParams r;
  r.rate = cfg.get_double("stack.rate");
  r.strain = cfg.get_double("stack.strain");
  r.transient_strain = cfg.get_double("stack.transient_strain");
  r.samples = int(std::clamp<std::int64_t>(cfg.get_int("stack.samples"), -1, 100000000));
  r.frames = int(std::clamp<std::int64_t>(cfg.get_int("stack.frames"), -1, 100000000));
  r.band_window = int(std::clamp<std::int64_t>(cfg.get_int("stack.band_window"), -1, 100000000));
  r.band_threshold = cfg.get_double("stack.band_threshold");
  r.blocks = int(std::clamp<std::int64_t>(cfg.get_int("stack.blocks"), -1, 100000000));
  r.validate();
  return r;
}

FlowCurveParams flowcurve_from_config(const core::Config& cfg) {
  FlowCurveParams f;
  f.rates = cfg.get_doubles("stack.rates");
  if (f.rates.empty()) {
    const double lo = cfg.get_double("stack.rate_min"), hi = cfg.get_double("stack.rate_max");
    const auto n = cfg.get_int("stack.rate_points");
    require(lo > 0 && std::isfinite(lo), "stack.rate_min", lo, "must be > 0");
    require(hi >= lo && std::isfinite(hi), "stack.rate_max", hi, "must be >= stack.rate_min");
    require(n >= 1 && n <= 10000, "stack.rate_points", double(n), "must be in [1, 1e4]");
    f.rates = core::log_range(lo, hi, n);
  }
  f.single_rates = int(std::clamp<std::int64_t>(cfg.get_int("stack.single_rates"), -1, 100000));
  f.single_strain = cfg.get_double("stack.single_strain");
  f.single_landscapes = int(std::clamp<std::int64_t>(cfg.get_int("stack.single_landscapes"), -1, 2000000));
  f.refine = int(std::clamp<std::int64_t>(cfg.get_int("stack.refine"), -1, 100000));
  f.reference = core::choice("stack.lever_reference", cfg.get_string("stack.lever_reference"), {"single", "coupled"}) == 0
                    ? LeverReference::single
                    : LeverReference::coupled;
  f.reference_layers = int(std::clamp<std::int64_t>(cfg.get_int("stack.reference_layers"), -1, 2000000));
  const auto sweep = cfg.get_string("stack.sweep");
  if (sweep != "independent" && sweep != "continuation")
    throw core::Error("stack.sweep = \"" + sweep + "\" is unknown: must be independent or continuation");
  f.continuation = sweep == "continuation";
  f.validate();
  return f;
}

StopParams stop_from_config(const core::Config& cfg) {
  StopParams s;
  s.rate = cfg.get_double("stack.stop_rate");
  s.drive_strain = cfg.get_double("stack.stop_strain");
  s.wait = cfg.get_double("stack.stop_wait");
  s.event_gap = cfg.get_double("stack.event_gap");
  s.rest_rate = cfg.get_double("stack.rest_rate");
  s.aftershock_drop = cfg.get_double("stack.aftershock_drop");
  s.samples = int(std::clamp<std::int64_t>(cfg.get_int("stack.samples"), 2, 100000000));
  s.frames = int(std::clamp<std::int64_t>(cfg.get_int("stack.frames"), 1, 100000));
  s.validate();
  return s;
}

}  // namespace layer_stack
