// cli/events_commands.cpp -- `agingshear events --in RUN_OR_TRACE`: the catalogue of stress drops of
// any tier's trace (events.csv, run.json, events.png), the trace streamed twice (noise floor, then
// detection), so memory grows with the events, not the rows; then their statistics (sizes,
// waiting times, Omori-Utsu: stats.json, ccdf.csv, waiting.csv, omori.csv, stats.png).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/progress.hpp"
#include "events/catalogue.hpp"
#include "events/config.hpp"
#include "events/noise_floor.hpp"
#include "events/omori.hpp"
#include "events/ratestate.hpp"
#include "events/size_stats.hpp"
#include "events/trace_reader.hpp"
#include "events/waiting.hpp"

namespace fs = std::filesystem;

namespace cli {
namespace {

constexpr std::uint64_t kMinRows = 8;       // fewer rows cannot give a floor worth the name
constexpr std::uint64_t kViewBins = 4000;   // rows of trace_view.csv (the figure's trace)

core::Config config_of(const RunOptions& opt) {  // as resolve_config, but creating no folder
  auto cfg = core::Config::from_defaults(events::default_toml());
  if (!opt.config_file.empty()) cfg.merge_file(opt.config_file);
  for (const auto& s : opt.sets) cfg.set(s);
  return cfg;
}

// The default output folder: RUN/events for a run folder, TRACE's folder/<stem>_events for a file.
std::string default_out(const fs::path& in) {
  std::error_code ec;
  if (fs::is_directory(in, ec)) return (in / "events").string();
  return (in.parent_path() / (in.stem().string() + "_events")).string();
}

// The figure's view of the trace: per bin of rows its first time and its lowest and highest stress.
struct ViewBin {
  double t = 0.0;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
};

// The statistics of a catalogue and the tables of their figure.
struct Statistics {
  events::SizeStats sizes;
  events::WaitingStats waiting;
  std::vector<events::LogBin> waiting_hist;
  bool omori = false;
  events::OmoriWindow window;
  events::OmoriFit fit;
  std::vector<events::LogBin> omori_hist;  // over the time since the main shock
  std::vector<events::CcdfPoint> ccdf;
  bool has_control = false;
  std::string control_trace;
  std::size_t control_n = 0;                  // control events in the Omori window
  std::vector<std::size_t> control_counts;    // per omori_hist bin
  std::size_t used = 0;                    // events in [stats_t_min, stats_t_max]
};

Statistics statistics(const std::vector<events::Event>& evs, const events::StatsSpec& spec, double t_last) {
  Statistics st;
  std::vector<double> sizes, times, all_times;
  for (const auto& e : evs) {
    all_times.push_back(e.t_start);
    if (e.t_start < spec.t_min || e.t_start > spec.t_max) continue;
    sizes.push_back(e.size);
    times.push_back(e.t_start);
  }
  st.used = sizes.size();
  st.ccdf = events::ccdf(sizes);
  st.sizes = events::size_statistics(sizes, spec.sizes);
  st.waiting = events::waiting_stats(times);
  st.waiting_hist = events::log_histogram(events::intervals(times), spec.waiting_bins);
  if (spec.omori) {
    st.omori = true;
    st.window = spec.omori_window(t_last);
    st.fit = events::fit_omori(all_times, st.window);
    std::vector<double> since;
    for (double t : all_times)
      if (t >= st.window.t_begin && t <= st.window.t_end) since.push_back(t - st.window.t_main);
    const double T1 = st.window.t_begin - st.window.t_main, T2 = st.window.t_end - st.window.t_main;
    double lo = T1;
    if (!(lo > 0.0)) {  // from the first event (or 1e-4 of the window) when the window starts at the shock
      lo = 1e-4 * T2;
      for (double t : since)
        if (t > 0.0) lo = std::min(lo, t);
    }
    if (T2 > lo) st.omori_hist = events::log_histogram(since, spec.omori_bins, lo, T2);
  }
  return st;
}

// The control's trace: a file is itself; a folder's stop_trace_frozen.csv (stack stop), else its trace.
fs::path control_path(const std::string& arg) {
  std::error_code ec;
  const fs::path p = arg;
  if (fs::is_directory(p, ec) && fs::exists(p / "stop_trace_frozen.csv", ec)) return p / "stop_trace_frozen.csv";
  return events::trace_path(p, "auto");
}

// The control's event start times, detected with the run's own thresholds (as md stop does).
std::vector<double> control_times(const fs::path& trace, const events::TraceColumns& want,
                                  const events::DetectorParams& params) {
  events::EventDetector det(params);
  events::TraceStream ts(trace, want);
  events::Sample s;
  while (ts.next(s)) det.add(s);
  det.finish();
  std::vector<double> t;
  for (const auto& e : det.events()) t.push_back(e.t_start);
  return t;
}

// Adds the control's counts in the Omori window and in each bin of the rate.
void add_control(Statistics& st, const fs::path& trace, const std::vector<double>& times) {
  st.has_control = true;
  st.control_trace = trace.string();
  st.control_counts.assign(st.omori_hist.size(), 0);
  for (double t : times) {
    if (t < st.window.t_begin || t > st.window.t_end) continue;
    ++st.control_n;
    const double x = t - st.window.t_main;
    for (std::size_t k = 0; k < st.omori_hist.size(); ++k)
      if (x >= st.omori_hist[k].lo && (x < st.omori_hist[k].hi || k + 1 == st.omori_hist.size()) &&
          x <= st.omori_hist[k].hi) {
        ++st.control_counts[k];
        break;
      }
  }
}

nlohmann::json stats_json(const Statistics& st, const events::StatsSpec& spec) {
  const auto& s = st.sizes;
  const auto& f = s.fit;
  const double b_lo = s.tau_lo - 1.0, b_hi = s.tau_hi - 1.0;
  nlohmann::json sizes = {
      {"events", s.n},
      {"xmin_method", spec.sizes.xmin_method},
      {"xmin", f.xmin},
      {"n_tail", f.n_tail},
      {"tau", f.tau},
      {"tau_err", f.tau_err},
      {"ks_distance", f.ks},
      {"b", s.b.b},
      {"b_err", s.b.b_err},
      {"mc", s.b.mc},
      {"mag_bin", spec.sizes.mag_bin},
      {"mc_maxc", s.mc_maxc},
      {"bootstrap", {{"resamples", spec.sizes.bootstrap}, {"fitted", s.bootstrap_ok}, {"tau_lo", s.tau_lo},
                     {"tau_hi", s.tau_hi}, {"b_lo", b_lo}, {"b_hi", b_hi}, {"xmin_lo", s.xmin_lo},
                     {"xmin_hi", s.xmin_hi}}},
      {"b_positive", {{"b", s.b_pos.b}, {"b_err", s.b_pos.b_err}, {"n", s.b_pos.n}, {"delta", s.b_pos.mc}}},
      {"lr_vs_exponential", {{"R", s.lr.r}, {"z", s.lr.z}, {"p", s.lr.p}, {"lambda", s.lr.lambda}, {"n", s.lr.n},
                             {"favours", !(s.lr.p == s.lr.p) ? "undecided"
                                         : s.lr.p >= 0.1 ? "neither (p >= 0.1)"
                                         : s.lr.r > 0.0  ? "power law" : "exponential"}}},
      {"note", s.note}};
  const auto& w = st.waiting;
  nlohmann::json waiting = {{"intervals", w.n}, {"mean", w.mean}, {"std", w.std}, {"cv", w.cv}, {"cv_err", w.cv_err}};
  nlohmann::json omori = {{"fitted", st.omori}};
  if (st.omori) {
    const auto& o = st.fit;
    omori = {{"fitted", true}, {"t_main", st.window.t_main}, {"t_begin", st.window.t_begin}, {"t_end", st.window.t_end},
             {"n", o.n}, {"K", o.K}, {"K_err", o.K_err}, {"c", o.c}, {"c_err", o.c_err}, {"p", o.p},
             {"p_err", o.p_err}, {"log_likelihood", o.log_likelihood}, {"converged", o.converged},
             {"iterations", o.iterations}, {"note", o.note}};
    if (st.has_control) omori["control"] = {{"trace", st.control_trace}, {"n", st.control_n}};
  }
  return {{"events_used", st.used}, {"t_min", spec.t_min}, {"t_max", spec.t_max},
          {"sizes", sizes}, {"waiting", waiting}, {"omori", omori}};
}

void write_stats_tables(const RunContext& run, const Statistics& st) {
  const auto& s = st.sizes;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  core::CsvWriter cc(run.file("ccdf.csv"), {"size", "ccdf", "fit_ccdf", "mean_field_ccdf"});
  const double frac = s.n ? double(s.fit.n_tail) / double(s.n) : 0.0;
  for (const auto& pt : st.ccdf) {
    double fit = nan, mf = nan;
    if (s.fit.ok() && pt.x >= s.fit.xmin) {
      fit = frac * std::pow(pt.x / s.fit.xmin, 1.0 - s.fit.tau);
      mf = frac * std::pow(pt.x / s.fit.xmin, -0.5);
    }
    cc.row({pt.x, pt.p, fit, mf});
  }
  cc.commit();
  core::CsvWriter wv(run.file("waiting.csv"), {"dt_lo", "dt_hi", "dt", "count", "density", "poisson_density"});
  for (const auto& b : st.waiting_hist) {
    const double m = st.waiting.mean;
    const double pois = m > 0.0 ? (std::exp(-b.lo / m) - std::exp(-b.hi / m)) / (b.hi - b.lo) : nan;
    wv.row({b.lo, b.hi, b.centre, double(b.count), b.density, pois});
  }
  wv.commit();
  if (!st.omori) return;
  core::CsvWriter om(run.file("omori.csv"),
                     {"t_lo", "t_hi", "t", "count", "rate", "rate_err", "fit_rate", "control_count", "control_rate"});
  for (std::size_t k = 0; k < st.omori_hist.size(); ++k) {
    const auto& b = st.omori_hist[k];
    const double w = b.hi - b.lo;
    const double fit = st.fit.K == st.fit.K ? st.fit.K * events::omori_integral(st.fit.c, st.fit.p, b.lo, b.hi) / w : nan;
    const double cc = st.has_control ? double(st.control_counts[k]) : nan;
    om.row({b.lo, b.hi, b.centre, double(b.count), b.rate, std::sqrt(double(b.count)) / w, fit, cc, cc / w});
  }
  om.commit();
}

// A rate-step run's schedule (run.json beside the trace: results.schedule with rate, begin_step,
// end_step per segment), for the rate-and-state fit; the protocol's own a - b when it has one.
struct RateSchedule {
  std::vector<double> rate, begin_step, end_step;
  nlohmann::json protocol;  // the run's a_minus_b and a_minus_b_sem, when there
};

RateSchedule read_schedule(const fs::path& in, const fs::path& trace) {
  std::error_code ec;
  const fs::path rj = (fs::is_directory(in, ec) ? in : trace.parent_path()) / "run.json";
  std::ifstream f(rj);
  if (!f) throw core::Error("events.ratestate = true: no " + rj.string() + " (a rate-step run folder, md ratestep)");
  nlohmann::json j;
  try {
    f >> j;
  } catch (const std::exception&) {
    throw core::Error("events.ratestate = true: " + rj.string() + " is not JSON");
  }
  const auto* sch = j.contains("results") && j["results"].contains("schedule") ? &j["results"]["schedule"] : nullptr;
  if (!sch || !sch->is_array() || sch->size() < 2)
    throw core::Error("events.ratestate = true: " + rj.string() + " has no results.schedule of 2 or more segments");
  RateSchedule r;
  for (const auto& seg : *sch) {
    if (!seg.contains("rate") || !seg.contains("begin_step") || !seg.contains("end_step") || !seg["rate"].is_number())
      throw core::Error("events.ratestate = true: a segment of " + rj.string() + " lacks rate, begin_step or end_step");
    r.rate.push_back(seg["rate"].get<double>());
    r.begin_step.push_back(seg["begin_step"].get<double>());
    r.end_step.push_back(seg["end_step"].get<double>());
    if (!(r.rate.back() > 0.0))
      throw core::Error("events.ratestate = true: a segment of " + rj.string() + " has rate <= 0 (the law needs v > 0)");
  }
  for (const char* k : {"a_minus_b", "a_minus_b_sem"})
    if (j["results"].contains(k)) r.protocol[k] = j["results"][k];
  return r;
}

void run_events(RunOptions opt, const std::string& in_arg) {
  const auto clock0 = std::chrono::steady_clock::now();
  // Everything is read and computed before the output folder is made: bad input writes nothing.
  const core::Config cfg0 = config_of(opt);
  const events::CatalogueSpec spec = events::spec_from_config(cfg0);
  const events::TraceColumns want = events::columns_from_config(cfg0);
  const events::StatsSpec stats_spec = events::stats_spec_from_config(cfg0, opt.seed);
  const fs::path in = in_arg;
  const fs::path trace = events::trace_path(in, cfg0.get_string("events.trace_file"));
  if (opt.out.empty()) opt.out = default_out(in);

  RateSchedule schedule;
  if (stats_spec.ratestate) schedule = read_schedule(in, trace);

  // Pass 1: the noise floor.
  events::NoiseFloorMeter meter;
  std::uint64_t rows = 0;
  events::ResolvedColumns cols;
  double t_first = 0.0, t_last = 0.0;
  std::int64_t step_first = -1, step_last = -1;
  {
    events::TraceStream ts(trace, want);
    cols = ts.columns();
    events::Sample s;
    while (ts.next(s)) {
      if (rows == 0) t_first = s.t, step_first = s.step;
      t_last = s.t;
      step_last = s.step;
      meter.add(s.sigma);
      ++rows;
    }
  }
  if (rows < kMinRows)
    throw core::Error(trace.string() + ": " + std::to_string(rows) + " rows, too few for a noise floor (at least " +
                      std::to_string(kMinRows) + ")");
  const events::NoiseFloor floor = meter.result();
  const events::DetectorParams params = events::detector_params(spec, floor);

  // The rate-step segments in the trace's time: t = t_first + (step - step_first) dt.
  std::vector<events::RateSegment> segments;
  double v0 = 0.0;
  if (stats_spec.ratestate) {
    if (cols.step.empty() || cols.step == "none" || !(step_last > step_first))
      throw core::Error("events.ratestate = true: " + trace.string() + " needs a step column to place the schedule");
    const double dt = (t_last - t_first) / double(step_last - step_first);
    auto time_of = [&](double step) { return t_first + (step - double(step_first)) * dt; };
    const std::size_t first = stats_spec.rs_first_segment;
    if (first >= schedule.rate.size())
      throw core::Error("events.rs_first_segment = " + std::to_string(first) + " is out of range: the schedule has " +
                        std::to_string(schedule.rate.size()) + " segments");
    v0 = schedule.rate[first - 1];
    for (std::size_t k = first; k < schedule.rate.size(); ++k)
      segments.push_back({time_of(schedule.begin_step[k]), time_of(schedule.end_step[k]), schedule.rate[k]});
  }
  std::vector<double> rs_t, rs_sigma;
  double warm_len = 0.0;  // the length of the segment before the fitted ones
  if (!segments.empty()) {
    const double dt = (t_last - t_first) / double(step_last - step_first);
    const std::size_t k = stats_spec.rs_first_segment - 1;
    warm_len = (schedule.end_step[k] - schedule.begin_step[k]) * dt;
  }
  double warm_sum = 0.0;
  std::size_t warm_n = 0;
  const std::uint64_t rs_stride = std::max<std::uint64_t>(1, rows / stats_spec.rs_points);

  // Pass 2: the events, and the figure's view of the trace.
  events::EventDetector det(params);
  const std::uint64_t nbins = std::min(rows, kViewBins);
  std::vector<ViewBin> view(nbins);
  {
    events::TraceStream ts(trace, want);
    events::Sample s;
    std::uint64_t r = 0;
    while (ts.next(s)) {
      if (r >= rows) break;
      det.add(s);
      if (!segments.empty()) {
        const double t0 = segments.front().t_begin;
        if (s.t >= t0 && r % rs_stride == 0) rs_t.push_back(s.t), rs_sigma.push_back(s.sigma);
        if (s.t < t0 && s.t >= t0 - 0.2 * warm_len) warm_sum += s.sigma, ++warm_n;  // the steady segment's last fifth
      }
      auto& b = view[r * nbins / rows];
      if (s.sigma < b.lo) {
        if (!std::isfinite(b.lo)) b.t = s.t;
        b.lo = s.sigma;
      }
      b.hi = std::max(b.hi, s.sigma);
      ++r;
    }
    if (r != rows) throw core::Error(trace.string() + ": the file changed while it was read");
    det.finish();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count();
  const auto& evs = det.events();
  const auto clock1 = std::chrono::steady_clock::now();
  Statistics st = statistics(evs, stats_spec, t_last);
  if (st.omori && !stats_spec.omori_control.empty()) {
    const fs::path ct = control_path(stats_spec.omori_control);
    add_control(st, ct, control_times(ct, want, params));
  }
  events::RateStateFit rs;
  std::vector<double> rs_model;
  if (!segments.empty()) {
    events::RateStateParams guess = stats_spec.rs_guess;
    guess.sigma0 = warm_n ? warm_sum / double(warm_n) : (rs_sigma.empty() ? 0.0 : rs_sigma.front());
    rs = events::fit_rate_state(segments, rs_t, rs_sigma, guess, v0);
    rs_model = events::rate_state_response(segments, rs.p, v0, rs_t);
  }
  const double stats_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock1).count();

  RunContext run("events", events::default_toml(), opt);
  core::CsvWriter csv(run.file("events.csv"),
                      {"index", "t_start", "t_end", "duration", "sigma_start", "sigma_end", "drop", "size",
                       "sample_start", "sample_end", "step_start", "step_end", "activity_peak", "truncated"});
  double largest = 0.0, total = 0.0;
  std::size_t truncated = 0;
  for (const auto& e : evs) {
    csv.row({double(e.index), e.t_start, e.t_end, e.duration, e.sigma_start, e.sigma_end, e.drop, e.size,
             double(e.sample_start), double(e.sample_end), double(e.step_start), double(e.step_end), e.activity_peak,
             e.truncated ? 1.0 : 0.0});
    largest = std::max(largest, e.drop);
    total += e.drop;
    truncated += e.truncated ? 1 : 0;
  }
  csv.commit();
  core::CsvWriter vw(run.file("trace_view.csv"), {"t", "sigma_min", "sigma_max"});
  for (const auto& b : view)
    if (std::isfinite(b.lo)) vw.row({b.t, b.lo, b.hi});
  vw.commit();

  auto& info = run.info;
  info.result("in", in.string());
  info.result("trace", trace.string());
  info.result("rows", rows);
  info.result("t_first", t_first);
  info.result("t_last", t_last);
  info.result("columns", {{"time", cols.time}, {"sigma", cols.sigma}, {"activity", cols.activity}, {"step", cols.step}});
  info.result("noise_floor", floor.floor);
  info.result("baseline_increment", floor.baseline);
  info.result("floor_increments_used", floor.used);
  info.result("floor_stride", floor.stride);
  info.result("threshold", params.threshold);
  info.result("step_tolerance", params.step);
  info.result("events", evs.size());
  info.result("events_truncated", truncated);
  info.result("largest_drop", largest);
  info.result("mean_drop", evs.empty() ? 0.0 : total / double(evs.size()));
  info.result("catalogue_seconds", seconds);
  nlohmann::json sj = stats_json(st, stats_spec);
  sj["stats_seconds"] = stats_seconds;
  if (!segments.empty()) {
    sj["ratestate"] = {{"a", rs.p.a}, {"a_err", rs.err.a}, {"b", rs.p.b}, {"b_err", rs.err.b}, {"dc", rs.p.dc},
                       {"dc_err", rs.err.dc}, {"k", rs.p.k}, {"k_err", rs.err.k}, {"sigma0", rs.p.sigma0},
                       {"sigma0_err", rs.err.sigma0}, {"a_minus_b", rs.a_minus_b}, {"a_minus_b_err", rs.a_minus_b_err},
                       {"v0", v0}, {"t_begin", segments.front().t_begin}, {"rms", rs.rms},
                       {"residual_lag1_correlation", rs.rho}, {"error_inflation", rs.err_inflation}, {"samples", rs.n}, {"converged", rs.converged},
                       {"iterations", rs.iterations}, {"note", rs.note}, {"protocol", schedule.protocol}};
  }
  info.result("stats", sj);
  info.result("stats_seconds", stats_seconds);
  core::write_file_atomic(run.file("stats.json"), sj.dump(2) + "\n");
  write_stats_tables(run, st);
  if (!segments.empty()) {
    core::CsvWriter rc(run.file("ratestate.csv"), {"t", "sigma", "fit", "rate"});
    std::size_t k = 0;
    for (std::size_t i = 0; i < rs_t.size(); ++i) {
      while (k + 1 < segments.size() && rs_t[i] >= segments[k].t_end) ++k;
      rc.row({rs_t[i], rs_sigma[i], rs_model[i], segments[k].rate});
    }
    rc.commit();
    run.plot("ratestate.py", {run.file("ratestate.csv").string(), run.file("stats.json").string(),
                              run.file("ratestate.png").string()});
  }
  run.plot("events.py", {run.file("events.csv").string(), run.file("trace_view.csv").string(),
                         run.file("events.png").string(), cols.sigma, core::format_double(params.threshold),
                         core::format_double(floor.floor)});
  run.plot("event_stats.py", {run.file("ccdf.csv").string(), run.file("waiting.csv").string(),
                              st.omori ? run.file("omori.csv").string() : std::string("-"),
                              run.file("stats.json").string(), run.file("stats.png").string()});
  std::string summary;
  if (st.sizes.fit.ok())
    summary = ", tau " + core::format_short(st.sizes.fit.tau, 3) + " +- " + core::format_short(st.sizes.fit.tau_err, 2) +
              " (b " + core::format_short(st.sizes.b.b, 3) + ")";
  if (st.waiting.cv == st.waiting.cv) summary += ", CV " + core::format_short(st.waiting.cv, 3);
  if (st.omori && st.fit.p == st.fit.p)
    summary += ", Omori p " + core::format_short(st.fit.p, 3) + " +- " + core::format_short(st.fit.p_err, 2);
  if (st.omori)
    summary += ", " + std::to_string(st.fit.n) + " events in the Omori window" +
               (st.has_control ? " (control " + std::to_string(st.control_n) + ")" : "");
  if (!segments.empty())
    summary += ", rate-state a - b " + core::format_short(rs.a_minus_b, 3) + " +- " + core::format_short(rs.a_minus_b_err, 2);
  run.finish("events: " + std::to_string(rows) + " rows of " + trace.string() + ", noise floor " +
             core::format_short(floor.floor, 3) + ", threshold " + core::format_short(params.threshold, 3) + ": " +
             std::to_string(evs.size()) + " events, largest drop " + core::format_short(largest, 4) + summary + " (" +
             core::format_short(seconds, 3) + " s) -> " + run.out.string());
}

}  // namespace

void register_events(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "events", "The catalogue of stress drops of a trace and its statistics ([events]): events.csv, trace_view.csv, "
                "stats.json, ccdf.csv, waiting.csv, omori.csv, events.png, stats.png "
                "(default --out: RUN/events, or TRACE's folder/<stem>_events)");
  auto opt = add_run_options(cmd, "");
  auto in = std::make_shared<std::string>();
  cmd->add_option("--in", *in,
                  "A trace CSV (t with sigma or sigma_xy: pt trace, stack run, stack stop, md shear) or a run "
                  "folder holding trace.csv (or stop_trace_aging.csv)");
  add_print_defaults(cmd, "events", events::default_toml());
  cmd->callback([cmd, opt, in] {
    if (cmd->get_subcommand("defaults")->parsed()) return;
    if (in->empty()) throw core::Error("events: --in RUN_OR_TRACE is required");
    run_events(*opt, *in);
  });
}

}  // namespace cli
