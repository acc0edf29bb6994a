// cli/md_slow_drive.cpp -- `agingshear md heal` and `agingshear md stickslip`: a band made at
// one rate, then a slow drive, measured window by window (md/slow_drive.hpp). md heal is the
// paper's foto3_tanh (5e-5: the band heals), md stickslip its foto3 (5e-4: stick-slip in a
// thin band, the stress drops catalogued by events/, the tracer lines around the largest slip).
#include <algorithm>
#include <cmath>
#include <iomanip>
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
#include "events/catalogue.hpp"
#include "events/config.hpp"
#include "events/waiting.hpp"
#include "md/config.hpp"
#include "md/io.hpp"
#include "md/slow_drive.hpp"

namespace fs = std::filesystem;

namespace cli {
namespace {

struct Variant {
  std::string name;     // "heal" or "stickslip": the command and its section
  std::string figure;   // the paper's figure
  double rate, strain;  // the slow drive's defaults
  std::string snapshot_every;
  bool events;          // catalogue the drive's stress drops
};

const Variant kHeal{"heal", "foto3_tanh", 5e-5, 0.5, "125000", false};
const Variant kStickSlip{"stickslip", "foto3", 5e-4, 1.0, "2000", true};

// A TOML float (1 -> "1.0", so that the key takes floats).
std::string toml_float(double v) {
  std::string t = core::format_short(v);
  if (t.find_first_of(".eE") == std::string::npos) t += ".0";
  return t;
}

std::string slow_drive_toml(const Variant& v) {
  std::ostringstream s;
  s << md::default_toml_with({{"snapshot_every", v.snapshot_every}, {"checkpoint_every", "0"}}) << "\n[" << v.name
    << "]\n# md " << v.name << " (the paper's " << v.figure
    << "): a band made at band_rate, then the slow drive at rate, measured in windows.\n"
    << "band_rate = 0.005        # the rate that makes the band (md ratemap's aged case: share 0.085 at N = 3000)\n"
    << "band_strain = 1.5        # its strain (0: the --from state is the banded one, e.g. a checkpoint)\n"
    << "rate = " << toml_float(v.rate) << std::string(18 - toml_float(v.rate).size(), ' ')
    << "# the slow drive (the paper's " << v.figure << ")\n"
    << "strain = " << toml_float(v.strain) << std::string(16 - toml_float(v.strain).size(), ' ')
    << "# strain of the slow drive\n"
    << "window = 0.02            # strain of each window of the band measures (the paper's foto2 window)\n"
    << "bins = 50                # rows of the velocity profile across L_y\n"
    << "band_threshold = 0.5     # a row slides when its local rate exceeds this times gdot\n";
  if (v.events) s << "\n" << events::default_toml();
  return s.str();
}

md::SlowDriveSpec spec_from_config(const core::Config& cfg, const std::string& sec) {
  md::SlowDriveSpec s;
  s.band_rate = cfg.get_double(sec + ".band_rate");
  s.band_strain = cfg.get_double(sec + ".band_strain");
  s.rate = cfg.get_double(sec + ".rate");
  s.strain = cfg.get_double(sec + ".strain");
  s.window = cfg.get_double(sec + ".window");
  s.bins = static_cast<int>(cfg.get_int(sec + ".bins"));
  s.band_threshold = cfg.get_double(sec + ".band_threshold");
  s.validate(sec);
  return s;
}

const std::vector<std::string>& window_columns() {
  static const std::vector<std::string> c = {
      "segment", "drive", "rate", "step_start", "step_end", "t_start", "t_end", "strain_start", "strain_end",
      "samples", "band_share", "band_sliding", "band_width", "band_centre", "band_rate", "g_inside",
      "g_outside", "g_ratio", "band_share_cumulative", "band_centre_cumulative"};
  return c;
}

// windows.csv grows with the run (written at each checkpoint, continued on resume); the state at
// the end of the band (the drive's start) is kept as start.xyz.
class WindowFiles : public md::ShearObserver {
 public:
  WindowFiles(const md::Schedule& s, double dt, const md::SlowDriveSpec& spec, const fs::path& out,
              const fs::path& earlier, std::int64_t step)
      : csv_(out / "windows.csv", window_columns(), "step_end"),
        windows_(s, dt, spec.bins, spec.band_threshold, [this](const md::BandWindow& w) { add(w); }),
        schedule_(s), out_(out) {
    if (!earlier.empty()) csv_.resume(earlier / "windows.csv", double(step));
  }
  void sample(const md::Engine& e, const md::Analysis& a) override { windows_.sample(e, a); }
  void checkpoint(const md::Engine&, const std::string&) override { csv_.flush(); }
  void unstable(const std::string&) override { csv_.flush(); }
  void segment_done(const md::Engine& e, std::size_t k) override {
    windows_.segment_done(e, k);
    const bool last_band = schedule_[k].label == "band" && (k + 1 == schedule_.size() || schedule_[k + 1].label != "band");
    if (last_band) {
      std::ostringstream xyz;
      md::write_xyz(xyz, e);
      core::write_file_atomic(out_ / "start.xyz", xyz.str());
    }
  }

 private:
  void add(const md::BandWindow& w) {
    csv_.add({double(w.segment), w.label == "drive" ? 1.0 : 0.0, w.rate, double(w.step_start), double(w.step_end),
              w.t_start, w.t_end, w.strain_start, w.strain_end, double(w.samples), w.band.share, w.band.sliding,
              w.band.width, w.band.centre, w.band.rate, w.g_inside, w.g_outside, w.g_ratio, w.cumulative.share,
              w.cumulative.centre});
  }
  core::GrowingCsv csv_;
  md::BandWindows windows_;
  const md::Schedule& schedule_;
  fs::path out_;
};

// The drive's stress drops (events/), written as events.csv; those that start in the drive's
// first window are the relaxation after the step down from the band's rate ("transient"), not
// stick-slip: left out of the counts and of the largest.
void catalogue_drops(ProtocolRun& run, std::int64_t drive_start, std::int64_t first_window_end) {
  const std::vector<events::Sample> samples = md_trace_samples(run.file("trace.csv"), drive_start);
  if (samples.size() < 8) {
    core::warn("md stickslip: fewer than 8 samples in the drive; no catalogue");
    return;
  }
  const events::Catalogue c = events::catalogue(samples, events::spec_from_config(run.cfg));
  core::CsvWriter w(run.file("events.csv"), event_columns({"transient"}));
  double largest = 0.0, sum = 0.0;
  std::size_t at = 0, counted = 0;
  std::vector<double> times, sizes;
  for (const auto& ev : c.events) {
    const bool transient = ev.step_start < first_window_end;
    w.row(event_row(ev, {transient ? 1.0 : 0.0}));
    if (transient) continue;
    if (ev.drop > largest) largest = ev.drop, at = ev.index;
    sum += ev.drop;
    ++counted;
    times.push_back(ev.t_start), sizes.push_back(ev.size);
  }
  w.commit();
  // the slips' statistics, by the shared events/ code: sizes and waiting times
  const events::SizeStats ss = events::size_statistics(sizes, events::stats_spec_from_config(run.cfg, 1).sizes);
  const events::WaitingStats wt = events::waiting_stats(times);
  nlohmann::json stats = {{"tau", ss.fit.tau}, {"tau_err", ss.fit.tau_err}, {"b", ss.b.b}, {"b_err", ss.b.b_err},
                          {"xmin", ss.fit.xmin}, {"tail", ss.fit.n_tail}, {"waiting_cv", wt.cv},
                          {"waiting_cv_err", wt.cv_err}, {"note", ss.note}};
  for (auto it = stats.begin(); it != stats.end(); ++it)
    if (it->is_number_float() && !std::isfinite(it->get<double>())) *it = nullptr;
  run.info.result("statistics", stats);
  run.info.result("events", counted);
  run.info.result("transient_drops", c.events.size() - counted);
  run.info.result("noise_floor", c.floor.floor);
  run.info.result("drop_threshold", c.params.threshold);
  run.info.result("largest_drop", largest);
  run.info.result("mean_drop", counted == 0 ? 0.0 : sum / double(counted));
  if (counted > 0) {
    run.info.result("largest_drop_step_start", c.events[at].step_start);
    run.info.result("largest_drop_step_end", c.events[at].step_end);
  }
}

void analyze(ProtocolRun& run, const Variant& v) {
  const md::SlowDriveSpec spec = spec_from_config(run.cfg, v.name);
  const double dt = run.cfg.get_double("md.dt");
  const auto ends = md::segment_ends(run.schedule, dt);
  std::int64_t drive_start = 0, first_window_end = 0;
  for (std::size_t k = 0; k < run.schedule.size(); ++k) {
    if (run.schedule[k].label == "band") drive_start = ends[k];
    if (run.schedule[k].label == "drive" && first_window_end == 0) first_window_end = ends[k];
  }
  run.info.result("drive_start_step", drive_start);
  const core::CsvTable w = core::read_csv(run.file("windows.csv"));
  const auto share = w.values("band_share"), drive = w.values("drive"), ratio = w.values("g_ratio");
  // (a run from before the accumulated share existed has no such column: NaN)
  const bool has_cum = std::find(w.columns.begin(), w.columns.end(), "band_share_cumulative") != w.columns.end();
  const auto cum = has_cum ? w.values("band_share_cumulative") : std::vector<double>(share.size(), std::nan(""));
  double first = -1.0, last = -1.0, band_end = -1.0, ratio_end = -1.0, cum_last = -1.0, ratio_last = -1.0;
  for (std::size_t i = 0; i < share.size(); ++i) {
    if (drive[i] == 0.0) band_end = share[i], ratio_end = ratio[i];
    if (drive[i] == 1.0 && first < 0.0) first = share[i];
    if (drive[i] == 1.0) last = share[i], cum_last = cum[i], ratio_last = ratio[i];
  }
  run.info.result("band_share_drive_cumulative", cum_last);
  run.info.result("g_ratio_drive_last", ratio_last);
  run.info.result("band_share_band_end", band_end);
  run.info.result("g_ratio_band_end", ratio_end);
  run.info.result("band_share_drive_first", first);
  run.info.result("band_share_drive_last", last);
  if (v.events) catalogue_drops(run, drive_start, first_window_end);
  run.info.write(run.out);  // the figure reads the results
  core::plot("md_slow_drive.py", {run.out.string(), v.name});
  core::info("md " + v.name + ": band share " + core::format_short(band_end) + " at the band's end, " +
             core::format_short(first) + " in the drive's first window, " + core::format_short(last) +
             " in its last -> " + run.file("windows.csv").string());
  (void)spec;
}

ProtocolCommand slow_drive_command(const Variant& v) {
  ProtocolCommand c;
  c.tool = "md " + v.name;
  c.defaults = slow_drive_toml(v);
  c.schedule = [v](const core::Config& cfg) { return md::slow_drive_schedule(spec_from_config(cfg, v.name)); };
  c.io = md::output_from_config;
  c.outputs = {"windows.csv", "start.xyz", v.name + ".png", "events.csv", "stickslip_slip.png"};
  c.observer = [v](const core::Config& cfg, const md::Schedule& s, const fs::path& out, const fs::path& earlier,
                   std::int64_t step) -> std::shared_ptr<md::ShearObserver> {
    return std::make_shared<WindowFiles>(s, cfg.get_double("md.dt"), spec_from_config(cfg, v.name), out, earlier, step);
  };
  if (v.events) (void)events::spec_from_config;  // validated with the rest in analyze
  c.after = [v](ProtocolRun& run) { analyze(run, v); };
  return c;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> register_md_slow_drive(CLI::App* group) {
  add_protocol_command(group, "heal",
                       "A band made at heal.band_rate, then driven at 5e-5 (the paper's foto3_tanh): the band "
                       "share window by window (windows.csv), G_tot snapshots, heal.png",
                       [] { return slow_drive_command(kHeal); }, "runs/md-heal");
  add_protocol_command(group, "stickslip",
                       "A band made at stickslip.band_rate, then driven at 5e-4 (the paper's foto3): stick-slip, "
                       "the stress drops (events.csv), tracer lines around the largest slip, stickslip.png",
                       [] { return slow_drive_command(kStickSlip); }, "runs/md-stickslip");
  return {{"heal", slow_drive_toml(kHeal)}, {"stickslip", slow_drive_toml(kStickSlip)}};
}

}  // namespace cli
