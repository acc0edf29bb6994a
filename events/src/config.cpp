// events/src/config.cpp -- the `[events]` section.
#include "events/config.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "core/validate.hpp"

namespace events {

std::string default_toml() {
  return R"([events]
# The noise floor is measured from the trace: floor = 1.4826 * MAD of the sample-to-sample
# increments (their robust standard deviation), baseline = their median.
k = 5.0                    # an event is a drop >= max(k * floor, min_drop), > 0
step_k = 2.0               # an increment is a clear decrease below baseline - step_k * floor (a clear rise ends a drop), in [0, k]
min_drop = 0.0             # the smallest drop counted, in stress units, whatever the floor, >= 0
gap = 2                    # calm increments in a row a drop may contain (its allowed upward noise), >= 0
system_size = 1.0          # size = drop * system_size (a moment-like size; e.g. the number of disks or layers), > 0
trace_file = "auto"        # in a run folder: auto = trace.csv, else stop_trace_aging.csv; or a file name
time_column = "t"          # the time column
sigma_column = "auto"      # auto = sigma, else sigma_xy; or a column name
activity_column = "auto"   # peak per event: auto = kinetic (md), else max_rate (stack stop), else none; none; or a name
step_column = "auto"       # auto = step if the file has it, else none; none; or a name
# Statistics (stats.json, ccdf.csv, waiting.csv, omori.csv, stats.png). Sizes S = drop * system_size,
# magnitudes m = log10 S, P(S >= x) ~ x^(1 - tau) above the threshold xmin, b = tau - 1.
stats_t_min = -inf         # the statistics take the events with stats_t_min <= t_start <= stats_t_max
stats_t_max = inf
xmin_method = "ks"         # completeness threshold: ks (the xmin whose power-law fit has the smallest KS distance, Clauset et al. 2009), maxc (maximum curvature: the modal bin of m), fixed (= xmin)
xmin = 0.0                 # the threshold for xmin_method = "fixed", in size units, > 0 there
min_tail = 10              # the fewest events a threshold may leave above it, >= 2
mag_bin = 0.0              # bin width of binned magnitudes (Aki-Utsu's dm/2 correction; maxc's bin); 0 = unbinned (maxc then uses 0.1), >= 0
maxc_offset = 0.0          # added to the maximum-curvature m_c (seismology often adds 0.2)
bootstrap = 200            # bootstrap resamples of the sizes, the threshold re-chosen in each; 0 = none
bpos_delta = 0.0           # b-positive: the smallest successive magnitude difference taken (at least mag_bin; 0 = every positive one)
omori = false              # fit the Omori-Utsu rate K / (c + t)^p to the event times after omori_start
omori_start = 0.0          # the time of the main shock or stop: t = 0 of the law
omori_skip = 0.0           # the fit window begins at omori_start + omori_skip (leave out a relaxation), >= 0
omori_end = -1.0           # the fit window's end; < 0 = the trace's last time
omori_control = ""         # a control run (folder: stop_trace_frozen.csv, else its trace) or trace, catalogued with this run's thresholds: its count in the Omori window beside the fit; "" = none
omori_bins = 20            # log-spaced bins of the rate in omori.csv (the figure), in [2, 1000]
waiting_bins = 30          # log-spaced bins of the waiting-time density in waiting.csv, in [2, 1000]
# Rate and state (a rate-step run: run.json beside the trace with results.schedule, segments of rate,
# begin_step, end_step, as md ratestep writes): the Dieterich-Ruina aging law with a spring fitted
# to the trace from the end of the first (warm-up) segment, steady there at its rate.
ratestate = false          # fit it (ratestate.csv, ratestate.png, stats.json "ratestate")
rs_a = 0.02                # the fit's starting a, > 0
rs_b = 0.01                # starting b
rs_dc = 0.1                # starting D_c, in strain, > 0
rs_k = 10.0                # starting spring modulus k (stress per strain), > 0
rs_points = 2000           # the trace is thinned to about this many samples for the fit, in [10, 1e6]
rs_first_segment = 1       # the first schedule segment fitted (0-based); the one before it is taken as steady at its rate, >= 1
)";
}

CatalogueSpec spec_from_config(const core::Config& cfg) {
  CatalogueSpec s;
  s.k = cfg.get_double("events.k");
  s.step_k = cfg.get_double("events.step_k");
  s.min_drop = cfg.get_double("events.min_drop");
  const auto gap = cfg.get_int("events.gap");
  core::require(gap >= 0 && gap <= 1000000, "events.gap", double(gap), "must be in [0, 1e6]");
  s.gap = int(gap);
  s.system_size = cfg.get_double("events.system_size");
  s.validate();
  return s;
}

TraceColumns columns_from_config(const core::Config& cfg) {
  TraceColumns c;
  c.time = cfg.get_string("events.time_column");
  c.sigma = cfg.get_string("events.sigma_column");
  c.activity = cfg.get_string("events.activity_column");
  c.step = cfg.get_string("events.step_column");
  return c;
}

void StatsSpec::validate() const {
  sizes.validate();
  core::require(!std::isnan(t_min) && !std::isnan(t_max) && t_min <= t_max, "events.stats_t_min", t_min,
                "must be <= events.stats_t_max");
  core::require(std::isfinite(omori_start), "events.omori_start", omori_start, "must be finite");
  core::require(omori_skip >= 0.0 && std::isfinite(omori_skip), "events.omori_skip", omori_skip, "must be >= 0");
  core::require(std::isfinite(omori_end), "events.omori_end", omori_end, "must be finite (< 0: the trace's end)");
  core::require(omori_end < 0.0 || omori_end > omori_start + omori_skip, "events.omori_end", omori_end,
                "must be after omori_start + omori_skip (or < 0: the trace's end)");
  core::require(omori_bins >= 2 && omori_bins <= 1000, "events.omori_bins", double(omori_bins), "must be in [2, 1000]");
  core::require(waiting_bins >= 2 && waiting_bins <= 1000, "events.waiting_bins", double(waiting_bins),
                "must be in [2, 1000]");
  core::require(rs_guess.a > 0.0 && std::isfinite(rs_guess.a), "events.rs_a", rs_guess.a, "must be > 0");
  core::require(std::isfinite(rs_guess.b), "events.rs_b", rs_guess.b, "must be finite");
  core::require(rs_guess.dc > 0.0 && std::isfinite(rs_guess.dc), "events.rs_dc", rs_guess.dc, "must be > 0");
  core::require(rs_guess.k > 0.0 && std::isfinite(rs_guess.k), "events.rs_k", rs_guess.k, "must be > 0");
}

OmoriWindow StatsSpec::omori_window(double t_last) const {
  OmoriWindow w{omori_start, omori_start + omori_skip, omori_end < 0.0 ? t_last : omori_end};
  w.validate();
  return w;
}

StatsSpec stats_spec_from_config(const core::Config& cfg, std::uint64_t seed) {
  StatsSpec s;
  auto count = [&](const char* key, std::int64_t lo, std::int64_t hi) {
    const auto v = cfg.get_int(key);
    core::require(v >= lo && v <= hi, key, double(v), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return std::size_t(v);
  };
  s.t_min = cfg.get_double("events.stats_t_min");
  s.t_max = cfg.get_double("events.stats_t_max");
  s.sizes.xmin_method = cfg.get_string("events.xmin_method");
  s.sizes.xmin = cfg.get_double("events.xmin");
  s.sizes.min_tail = count("events.min_tail", 2, 1000000);
  s.sizes.mag_bin = cfg.get_double("events.mag_bin");
  s.sizes.maxc_offset = cfg.get_double("events.maxc_offset");
  s.sizes.bootstrap = count("events.bootstrap", 0, 100000);
  s.sizes.bpos_delta = cfg.get_double("events.bpos_delta");
  s.sizes.seed = seed;
  s.omori = cfg.get_bool("events.omori");
  s.omori_start = cfg.get_double("events.omori_start");
  s.omori_skip = cfg.get_double("events.omori_skip");
  s.omori_end = cfg.get_double("events.omori_end");
  s.omori_bins = count("events.omori_bins", 2, 1000);
  s.omori_control = cfg.get_string("events.omori_control");
  s.waiting_bins = count("events.waiting_bins", 2, 1000);
  s.ratestate = cfg.get_bool("events.ratestate");
  s.rs_guess.a = cfg.get_double("events.rs_a");
  s.rs_guess.b = cfg.get_double("events.rs_b");
  s.rs_guess.dc = cfg.get_double("events.rs_dc");
  s.rs_guess.k = cfg.get_double("events.rs_k");
  s.rs_points = count("events.rs_points", 10, 1000000);
  s.rs_first_segment = count("events.rs_first_segment", 1, 1000000);
  s.validate();
  return s;
}

}  // namespace events
