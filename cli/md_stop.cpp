// cli/md_stop.cpp -- `agingshear md stop --from PATH`: aftershocks (the paper's figure aftersh).
// The drive makes a band, the drive stops, aging goes on: the stress relaxes with abrupt drops
// (the aftershocks, catalogued by events/); the control (control/) rests from the same state
// with aging frozen. Position frames during the rest (frames.bin) give the displacement field
// of single aftershocks.
#include <cmath>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/md_events.hpp"
#include "cli/md_protocol.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/format.hpp"
#include "core/growing_csv.hpp"
#include "core/plot.hpp"
#include "core/progress.hpp"
#include "core/validate.hpp"
#include "events/catalogue.hpp"
#include "events/config.hpp"
#include "events/waiting.hpp"
#include "md/config.hpp"
#include "md/frames.hpp"
#include "md/io.hpp"
#include "md/slow_drive.hpp"
#include "md/stop.hpp"

namespace fs = std::filesystem;

namespace cli {
namespace {

std::string stop_toml() {
  return md::default_toml_with({{"alpha", "0.8"}, {"checkpoint_every", "50000"}}) + R"(
[stop]
# md stop (the paper's aftersh): drive, then stop the drive and keep aging; the control rests
# from the same state with aging frozen (control/).
band_rate = 0.005        # a first drive that makes a band (at alpha = 0.99 it does; at 0.8 none forms: docs/md.md, "Aftershocks")
band_strain = 0.0        # its strain (0: none; the --from state as it is)
drive_rate = 5e-4        # the slow drive before the stop (below gdot*: stuck between slips at the stop)
drive_strain = 1.0       # its strain
window = 0.05            # strain of each window of the band measures during the drives (windows.csv)
rest_time = 5000.0       # time after the stop
frame_every = 500        # steps between position frames during the rest (frames.bin; 0: none)
control = true           # also the frozen-aging control from the stop state (control/trace.csv)
settle_time = 100.0      # drops that start within this time of the stop are the stop's own relaxation (both runs have them), not aftershocks
bins = 50                # rows of the velocity profile across L_y
band_threshold = 0.5     # a row slides when its local rate exceeds this times gdot

)" + events::default_toml();
}

md::StopSpec stop_from_config(const core::Config& cfg) {
  md::StopSpec s;
  s.band_rate = cfg.get_double("stop.band_rate");
  s.band_strain = cfg.get_double("stop.band_strain");
  s.drive_rate = cfg.get_double("stop.drive_rate");
  s.drive_strain = cfg.get_double("stop.drive_strain");
  s.window = cfg.get_double("stop.window");
  s.rest_time = cfg.get_double("stop.rest_time");
  s.frame_every = cfg.get_int("stop.frame_every");
  s.bins = static_cast<int>(cfg.get_int("stop.bins"));
  s.band_threshold = cfg.get_double("stop.band_threshold");
  s.validate();
  core::require(cfg.get_double("stop.settle_time") >= 0.0, "stop.settle_time", cfg.get_double("stop.settle_time"),
                "must be >= 0");
  events::spec_from_config(cfg);  // its keys checked before the run
  return s;
}

std::int64_t stop_step(const core::Config& cfg) {
  const md::StopSpec spec = stop_from_config(cfg);
  const auto s = md::stop_schedule(spec, false);
  return md::segment_ends(s, cfg.get_double("md.dt"))[s.size() - 2];
}

const std::vector<std::string>& window_columns() {
  static const std::vector<std::string> c = {"segment", "step_start", "step_end", "strain_start", "strain_end",
                                             "samples", "band_share", "band_sliding", "band_width",
                                             "band_centre", "band_rate", "g_inside", "g_outside", "g_ratio"};
  return c;
}

// The drive's windows (windows.csv), the stop state (stop.xyz, and stop.bin for the control) and
// the rest's position frames (frames.bin).
class StopFiles : public md::ShearObserver {
 public:
  StopFiles(const core::Config& cfg, const md::Schedule& s, const fs::path& out, const fs::path& earlier,
            std::int64_t step, bool main)
      : spec_(stop_from_config(cfg)), csv_(out / "windows.csv", window_columns(), "step_end"),
        windows_(s, cfg.get_double("md.dt"), spec_.bins, spec_.band_threshold, [this](const md::BandWindow& w) { add(w); }),
        frames_(out / "frames.bin"), schedule_(s), out_(out), meta_(cfg.to_toml()), main_(main),
        stop_step_(md::segment_ends(s, cfg.get_double("md.dt"))[s.size() - 2]) {
    if (!earlier.empty()) {
      if (main_) csv_.resume(earlier / "windows.csv", double(step));
      frames_.resume(earlier / "frames.bin", step);
    }
  }
  void sample(const md::Engine& e, const md::Analysis& a) override {
    windows_.sample(e, a);
    if (spec_.frame_every > 0 && e.step_count() >= stop_step_ && (e.step_count() - stop_step_) % spec_.frame_every == 0)
      frames_.add(e);
  }
  void checkpoint(const md::Engine&, const std::string&) override {
    if (main_) csv_.flush();
    frames_.flush();
  }
  void unstable(const std::string&) override {
    if (main_) csv_.flush();
    frames_.flush();
  }
  void segment_done(const md::Engine& e, std::size_t k) override {
    windows_.segment_done(e, k);
    if (main_ && k + 2 == schedule_.size()) {  // the drive's end: the stop state
      std::ostringstream xyz;
      md::write_xyz(xyz, e);
      core::write_file_atomic(out_ / "stop.xyz", xyz.str());
      std::string state;
      e.save_state(state);
      md::write_checkpoint(out_ / "stop.bin", meta_, state);
    }
  }

 private:
  void add(const md::BandWindow& w) {
    csv_.add({double(w.segment), double(w.step_start), double(w.step_end), w.strain_start, w.strain_end,
              double(w.samples), w.band.share, w.band.sliding, w.band.width, w.band.centre, w.band.rate,
              w.g_inside, w.g_outside, w.g_ratio});
  }
  md::StopSpec spec_;
  core::GrowingCsv csv_;
  md::BandWindows windows_;
  md::FrameFile frames_;
  const md::Schedule& schedule_;
  fs::path out_;
  std::string meta_;
  bool main_;
  std::int64_t stop_step_;
};

md::ShearSpec io_from_config(const core::Config& cfg) {
  const md::ShearSpec s = md::output_from_config(cfg);
  const std::int64_t fe = cfg.get_int("stop.frame_every");
  if (fe > 0 && fe % s.sample_every != 0)
    throw core::Error("stop.frame_every must be a multiple of md.sample_every (" + std::to_string(s.sample_every) + ")");
  return s;
}

// The rest's drops of one trace (rows at or after the stop), written to `file`; returns the count.
// With `given` (the control), its thresholds are used instead of the trace's own floor: both runs
// are catalogued alike (the frozen rest can be still to rounding, with no floor of its own).
events::DetectorParams catalogue_rest(const fs::path& trace_file, std::int64_t stop, const core::Config& cfg,
                                      const fs::path& file, nlohmann::json& out,
                                      const events::DetectorParams* given = nullptr) {
  const std::vector<events::Sample> samples = md_trace_samples(trace_file, stop);
  core::CsvWriter w(file, event_columns({"t_since_stop", "aftershock"}));
  if (samples.size() < 8) {
    w.commit();
    out = {{"samples", samples.size()}, {"events", 0}};
    return given ? *given : events::DetectorParams{};
  }
  events::Catalogue c;
  if (given) {
    c.params = *given;
    c.floor = events::measure_noise_floor([&] {
      std::vector<double> v;
      for (const auto& x : samples) v.push_back(x.sigma);
      return v;
    }());
    c.events = events::detect(samples, c.params);
  } else {
    c = events::catalogue(samples, events::spec_from_config(cfg));
  }
  const double settle = cfg.get_double("stop.settle_time"), t_stop = samples.front().t;
  double largest = 0.0;
  std::size_t after = 0;
  std::vector<double> times, sizes;
  for (const auto& ev : c.events) {
    const bool aftershock = ev.t_start - t_stop >= settle;
    w.row(event_row(ev, {ev.t_start - t_stop, aftershock ? 1.0 : 0.0}));
    if (aftershock) largest = std::max(largest, ev.drop), ++after, times.push_back(ev.t_start), sizes.push_back(ev.size);
  }
  w.commit();
  // the aftershocks' statistics, by the shared events/ code: Omori-Utsu from the stop (the
  // window after settle_time), waiting times, sizes
  const events::StatsSpec st = events::stats_spec_from_config(cfg, 1);
  events::OmoriFit om;
  if (t_stop + settle < samples.back().t)
    om = events::fit_omori(times, {t_stop, t_stop + settle, samples.back().t});
  else
    om.note = "stop.settle_time covers the whole rest";
  const events::WaitingStats wt = events::waiting_stats(times);
  const events::SizeStats ss = events::size_statistics(sizes, st.sizes);
  nlohmann::json stats = {{"omori_p", om.p}, {"omori_p_err", om.p_err}, {"omori_c", om.c}, {"omori_c_err", om.c_err},
                          {"omori_K", om.K}, {"omori_events", om.n}, {"omori_note", om.note},
                          {"waiting_cv", wt.cv}, {"waiting_cv_err", wt.cv_err}, {"tau", ss.fit.tau},
                          {"tau_err", ss.fit.tau_err}, {"b", ss.b.b}, {"b_err", ss.b.b_err}, {"sizes_note", ss.note}};
  for (auto it = stats.begin(); it != stats.end(); ++it)
    if (it->is_number_float() && !std::isfinite(it->get<double>())) *it = nullptr;
  out = {{"samples", samples.size()}, {"drops", c.events.size()}, {"events", after}, {"noise_floor", c.floor.floor},
         {"threshold", c.params.threshold}, {"largest_drop", largest},
         {"sigma_at_stop", samples.front().sigma}, {"sigma_at_end", samples.back().sigma},
         {"thresholds_from", given ? "the aging run" : "this trace's noise floor"}, {"statistics", stats}};
  return c.params;
}

ProtocolCommand control_command();

void analyze(ProtocolRun& run, const RunOptions& opt) {
  const bool control = run.cfg.get_bool("stop.control");
  const std::int64_t stop = stop_step(run.cfg);
  if (control) {
    // the control: from stop.bin (or its own checkpoint) into control/, with aging frozen
    const fs::path dir = run.out / "control";
    core::ensure_directory(dir);
    RunOptions o = opt;
    o.out = dir.string();
    const bool own = fs::exists(dir / "checkpoint.bin");
    const bool finished = run_protocol(control_command(), o, (own ? dir : run.out / "stop.bin").string(), !own);
    run.info.result("control_finished", finished);
    if (!finished)
      core::warn("md stop: the control was stopped; aftershocks_control.csv covers its rest so far (run the same "
                 "command again to finish it)");
  }
  nlohmann::json aging, frozen;
  const events::DetectorParams params =
      catalogue_rest(run.file("trace.csv"), stop, run.cfg, run.file("aftershocks.csv"), aging);
  run.info.result("aftershocks", aging);
  if (control && fs::exists(run.out / "control" / "trace.csv")) {
    catalogue_rest(run.out / "control" / "trace.csv", stop, run.cfg, run.file("aftershocks_control.csv"), frozen,
                   &params);
    run.info.result("aftershocks_control", frozen);
  }
  const core::CsvTable w = core::read_csv(run.file("windows.csv"));
  const auto share = w.values("band_share"), ratio = w.values("g_ratio");
  if (!share.empty()) {
    run.info.result("band_share_at_stop", share.back());
    run.info.result("g_ratio_at_stop", ratio.back());
  }
  run.info.result("stop_step", stop);
  run.info.write(run.out);
  core::plot("md_stop.py", {run.out.string()});
  core::info("md stop: " + std::to_string(aging.value("events", 0)) + " aftershocks with aging" +
             (control ? ", " + std::to_string(frozen.value("events", 0)) + " with aging frozen" : std::string()) +
             " (band share at the stop " + (share.empty() ? std::string("?") : core::format_short(share.back())) +
             ") -> " + run.file("aftershocks.csv").string());
}

ProtocolCommand base_command(bool frozen) {
  ProtocolCommand c;
  c.defaults = stop_toml();
  c.schedule = [frozen](const core::Config& cfg) { return md::stop_schedule(stop_from_config(cfg), frozen); };
  c.io = io_from_config;
  c.observer = [frozen](const core::Config& cfg, const md::Schedule& s, const fs::path& out, const fs::path& earlier,
                        std::int64_t step) -> std::shared_ptr<md::ShearObserver> {
    return std::make_shared<StopFiles>(cfg, s, out, earlier, step, !frozen);
  };
  return c;
}

ProtocolCommand control_command() {
  ProtocolCommand c = base_command(true);
  c.tool = "md stop control";
  c.continue_any = true;  // from the stop state: its counters (and the trace up to the stop) go on
  c.outputs = {"frames.bin"};
  return c;
}

}  // namespace

std::pair<std::string, std::string> register_md_stop(CLI::App* group) {
  auto* sub = group->add_subcommand(
      "stop",
      "Aftershocks (the paper's aftersh): drive into a band, stop, keep aging; the stress drops after the stop "
      "(aftershocks.csv), the frozen-aging control (control/), displacement fields of single aftershocks, stop.png");
  auto opt = add_run_options(sub, "runs/md-stop");
  auto from = std::make_shared<std::string>();
  sub->add_option("--from", *from, "A packing (.xyz), a checkpoint (.bin) or a folder holding one")->required();
  auto fresh = std::make_shared<bool>(false);
  sub->add_flag("--fresh", *fresh, "Start a new run in an --out folder that holds an earlier one (its files are replaced)");
  sub->callback([opt, from, fresh] {
    ProtocolCommand c = base_command(false);
    c.tool = "md stop";
    c.outputs = {"windows.csv", "frames.bin", "stop.xyz", "stop.bin", "aftershocks.csv", "aftershocks_control.csv",
                 "stop.png", "stop_aftershocks.png", "control"};
    const RunOptions o = *opt;
    c.after = [o](ProtocolRun& run) { analyze(run, o); };
    run_protocol(c, *opt, *from, *fresh);
  });
  return {"stop", stop_toml()};
}

}  // namespace cli
