// cli/events_commands.cpp -- `agingshear events --in RUN_OR_TRACE`: the catalogue of stress drops of
// any tier's trace (events.csv, run.json, events.png), the trace streamed twice (noise floor, then
// detection), so memory grows with the events, not the rows.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "cli/commands.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/progress.hpp"
#include "events/catalogue.hpp"
#include "events/config.hpp"
#include "events/noise_floor.hpp"
#include "events/trace_reader.hpp"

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

void run_events(RunOptions opt, const std::string& in_arg) {
  const auto clock0 = std::chrono::steady_clock::now();
  // Everything is read and computed before the output folder is made: bad input writes nothing.
  const core::Config cfg0 = config_of(opt);
  const events::CatalogueSpec spec = events::spec_from_config(cfg0);
  const events::TraceColumns want = events::columns_from_config(cfg0);
  const fs::path in = in_arg;
  const fs::path trace = events::trace_path(in, cfg0.get_string("events.trace_file"));
  if (opt.out.empty()) opt.out = default_out(in);

  // Pass 1: the noise floor.
  events::NoiseFloorMeter meter;
  std::uint64_t rows = 0;
  events::ResolvedColumns cols;
  double t_first = 0.0, t_last = 0.0;
  {
    events::TraceStream ts(trace, want);
    cols = ts.columns();
    events::Sample s;
    while (ts.next(s)) {
      if (rows == 0) t_first = s.t;
      t_last = s.t;
      meter.add(s.sigma);
      ++rows;
    }
  }
  if (rows < kMinRows)
    throw core::Error(trace.string() + ": " + std::to_string(rows) + " rows, too few for a noise floor (at least " +
                      std::to_string(kMinRows) + ")");
  const events::NoiseFloor floor = meter.result();
  const events::DetectorParams params = events::detector_params(spec, floor);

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
  run.plot("events.py", {run.file("events.csv").string(), run.file("trace_view.csv").string(),
                         run.file("events.png").string(), cols.sigma, core::format_double(params.threshold),
                         core::format_double(floor.floor)});
  run.finish("events: " + std::to_string(rows) + " rows of " + trace.string() + ", noise floor " +
             core::format_short(floor.floor, 3) + ", threshold " + core::format_short(params.threshold, 3) + ": " +
             std::to_string(evs.size()) + " events, largest drop " + core::format_short(largest, 4) + " (" +
             core::format_short(seconds, 3) + " s) -> " + run.out.string());
}

}  // namespace

void register_events(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "events", "The catalogue of stress drops of a trace ([events]): events.csv, trace_view.csv, events.png "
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
