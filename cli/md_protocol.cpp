// cli/md_protocol.cpp -- see cli/md_protocol.hpp.
#include "cli/md_protocol.hpp"

#include <algorithm>
#include <fstream>

#include "aging/aging.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/plot.hpp"
#include "core/progress.hpp"
#include "core/run_info.hpp"
#include "core/signals.hpp"
#include "core/threads.hpp"
#include "md/config.hpp"
#include "md/io.hpp"
#include "md/shear_output.hpp"

namespace fs = std::filesystem;

namespace cli {
namespace {

// The files every protocol run writes into its folder (removed by --fresh with the command's own).
bool is_run_output(const fs::path& p, const std::vector<std::string>& own) {
  const std::string name = p.filename().string();
  for (const auto& o : own)
    if (name == o) return true;
  return name == "trace.csv" || name == "checkpoint.bin" || name == "last.xyz" || name == "run.json" ||
         name == "trace.png" || name == "last.png" ||
         (name.rfind("snap_", 0) == 0 && p.extension() == ".xyz") ||
         (name.rfind("live_ratemap_", 0) == 0 && p.extension() == ".csv");
}

// run.json of a run of `tool` in `dir` (empty if there is none or it is another tool's).
nlohmann::json earlier_run(const fs::path& dir, const std::string& tool) {
  std::ifstream f(dir / "run.json");
  if (!f) return nlohmann::json::object();
  try {
    nlohmann::json j = nlohmann::json::parse(f);
    if (j.value("tool", "") == tool) return j;
  } catch (const std::exception&) {
  }
  return nlohmann::json::object();
}

}  // namespace

fs::path resolve_from(const fs::path& from) {
  if (fs::is_directory(from)) {
    for (const char* name : {"checkpoint.bin", "packing.xyz", "last.xyz"})
      if (fs::exists(from / name)) return from / name;
    throw core::Error("--from " + from.string() + ": folder holds no checkpoint.bin, packing.xyz or last.xyz");
  }
  if (!fs::exists(from)) throw core::Error("--from " + from.string() + ": no such file or folder");
  return from;
}

bool run_protocol(const ProtocolCommand& cmd, const RunOptions& opt, const std::string& from_arg, bool fresh) {
  const fs::path from = resolve_from(from_arg);
  const bool checkpoint = md::is_checkpoint(from);
  const fs::path out = opt.out;
  core::Config cfg = resolve_config(cmd.defaults, opt);
  const fs::path from_dir = fs::absolute(from).parent_path();
  const bool own_folder = fs::exists(out) && fs::equivalent(out, from_dir);
  // Continued: a checkpoint of this command's own run (md shear: of any run), with the
  // configuration stored in it and the user's file and --set on top.
  const bool resume = checkpoint && (cmd.continue_any || (own_folder && !earlier_run(from_dir, cmd.tool).empty()));
  md::CheckpointData ck;
  if (checkpoint) ck = md::read_checkpoint(from);
  if (resume) {
    cfg = core::Config::from_defaults(cmd.defaults);
    cfg.merge_text(ck.meta, "checkpoint " + from.string());
    if (!opt.config_file.empty()) cfg.merge_file(opt.config_file);
    for (const auto& s : opt.sets) cfg.set(s);
  }
  const bool continues_own = resume && own_folder;
  // A new run would replace the files of the one in this folder: only on request.
  const bool replace = !continues_own && fs::exists(out / "checkpoint.bin");
  if (replace && !fresh)
    throw core::Error(out.string() + " already holds a run (checkpoint.bin); continue it with --from " +
                      out.string() + " --out " + out.string() +
                      ", or start over there with --fresh (its files are replaced)");
  md::Params params = md::params_from_config(cfg);
  const md::ShearSpec io = cmd.io ? cmd.io(cfg) : md::shear_from_config(cfg);
  const md::Schedule schedule = cmd.schedule(cfg);
  const aging::Aging ag = aging::from_config(cfg, 0.0);
  const double first_rate = schedule.empty() ? 0.0 : schedule.front().rate;

  auto make_engine = [&]() {
    if (checkpoint) {
      md::Engine e = md::Engine::load_state(ck.state, ag);
      e.set_params(params);
      if (!resume) e.restart_counters();  // another command's state: ages kept, counters from 0
      return e;
    }
    const md::Snapshot s = md::read_xyz(from);
    return md::start_shear(s.particles, s.box, params, ag, first_rate);
  };
  md::Engine e = make_engine();
  cfg.set("md.n=" + std::to_string(e.particles().size()));  // what runs, not the prepare default
  if (replace)  // only now: the input is read and every parameter is valid
    for (const auto& entry : fs::directory_iterator(out)) {
      if (entry.is_regular_file() && is_run_output(entry.path(), cmd.outputs)) fs::remove(entry.path());
      if (entry.is_directory() && std::find(cmd.outputs.begin(), cmd.outputs.end(),
                                            entry.path().filename().string()) != cmd.outputs.end())
        fs::remove_all(entry.path());
    }
  const auto ends = md::segment_ends(schedule, params.dt);
  const std::int64_t last = ends.empty() ? 0 : ends.back();
  if (last <= 0) throw core::Error(cmd.tool + ": the schedule has no steps (every segment has length 0)");

  // run.json: the whole run, segment by segment (a resumed run continues the earlier one's).
  const nlohmann::json before = resume ? earlier_run(from_dir, cmd.tool) : nlohmann::json::object();
  const nlohmann::json before_results = before.value("results", nlohmann::json::object());
  nlohmann::json segments = nlohmann::json::array();
  for (const auto& seg : before_results.value("segments", nlohmann::json::array()))
    if (seg.value("first_step", std::int64_t{0}) < e.step_count()) segments.push_back(seg);
  const std::string origin = before_results.value("from", from.string());
  const double wall_before = before_results.value("wall_seconds_total", before.value("wall_seconds", 0.0));
  core::RunInfo info(cmd.tool, cfg, opt.seed, core::threads());
  const std::int64_t first_step = e.step_count();
  nlohmann::json plan = nlohmann::json::array();
  for (std::size_t k = 0; k < schedule.size(); ++k)
    plan.push_back({{"label", schedule[k].label}, {"rate", schedule[k].rate},
                    {"begin_step", k ? ends[k - 1] : 0}, {"end_step", ends[k]},
                    {"aging_frozen", schedule[k].aging_frozen}});
  auto describe = [&](bool finished, bool stopped) {
    nlohmann::json seg = {{"from", from.string()}, {"first_step", first_step}, {"last_step", e.step_count()},
                          {"threads", core::threads()}, {"wall_seconds", info.elapsed_seconds()}};
    nlohmann::json all = segments;
    all.push_back(seg);
    info.result("from", origin);
    info.result("resumed", resume);
    info.result("started_from_state", checkpoint && !resume);
    info.result("schedule", plan);
    info.result("segments", all);
    info.result("wall_seconds_total", wall_before + info.elapsed_seconds());
    info.result("steps", e.step_count());
    info.result("strain", e.strain());
    info.result("target_steps", last);
    info.result("rebuilds", e.rebuilds());
    info.result("finished", finished);
    info.result("stopped", stopped);
    info.result("bytes_per_particle", e.bytes_per_particle());
    info.write(out);
  };

  if (e.step_count() >= last) {
    if (!cmd.after) {
      // A finished run resumed with the same target: nothing to do, nothing written.
      core::warn(cmd.tool + ": " + from.string() + " is already at step " + std::to_string(e.step_count()) +
                 " (strain " + core::format_short(e.strain()) + "), the target is step " + std::to_string(last) +
                 "; nothing done (raise md.strain or md.time to go on)");
      return true;
    }
    core::info(cmd.tool + ": " + from.string() + " is finished (step " + std::to_string(e.step_count()) +
               "); its analysis is done again");
    nlohmann::json results = before_results;
    ProtocolRun run{cfg, out, info, e, schedule, false};
    for (auto it = results.begin(); it != results.end(); ++it) info.result(it.key(), it.value());
    cmd.after(run);
    info.write(out);
    return true;
  }

  core::install_stop_handler();
  struct Files : md::ShearOutput {
    using md::ShearOutput::ShearOutput;
    const ProtocolCommand* cmd = nullptr;
    fs::path dir;
    std::shared_ptr<md::ShearObserver> extra;
    void sample(const md::Engine& eng, const md::Analysis& a) override {
      if (extra) extra->sample(eng, a);
      md::ShearOutput::sample(eng, a);
    }
    void snapshot(const md::Engine& eng) override {
      if (extra) extra->snapshot(eng);
      md::ShearOutput::snapshot(eng);
    }
    void checkpoint(const md::Engine& eng, const std::string& state) override {
      if (extra) extra->checkpoint(eng, state);
      md::ShearOutput::checkpoint(eng, state);
    }
    void unstable(const std::string& state) override {
      if (extra) extra->unstable(state);
      md::ShearOutput::unstable(state);
    }
    void segment_done(const md::Engine& eng, std::size_t k) override {
      if (extra) extra->segment_done(eng, k);
      if (cmd->on_segment) cmd->on_segment(eng, k, dir);
    }
  } files(out, cfg.to_toml(), opt.quiet, last, [&] { describe(false, false); }, cmd.tool);
  files.cmd = &cmd;
  files.dir = out;
  if (cmd.observer) files.extra = cmd.observer(cfg, schedule, out, resume ? from_dir : fs::path{}, e.step_count());
  if (resume) {
    const fs::path earlier = from_dir / "trace.csv";
    const std::size_t kept = files.resume_trace(earlier, e.step_count());
    if (kept == 0 && e.step_count() > 0)
      core::warn(cmd.tool + ": no trace.csv beside " + from.string() + "; the trace starts at step " +
                 std::to_string(e.step_count()));
  }
  md::ShearEnd end;
  try {
    end = md::run_schedule(e, schedule, io, ag, files);
  } catch (const md::InstabilityError& err) {
    files.finish();
    throw core::Error(std::string(err.what()) + " (last good state written to " +
                      (out / "checkpoint.bin").string() + ")");
  }
  files.finish();
  const bool done = end == md::ShearEnd::done;
  describe(done, !done);
  core::plot("md_trace.py", {(out / "trace.csv").string(), (out / "trace.png").string()});
  core::plot("md_snapshot.py", {(out / "last.xyz").string(), (out / "last.png").string()});
  if (!done) {
    core::info(cmd.tool + ": stopped at step " + std::to_string(e.step_count()) + "; continue with `agingshear " +
               cmd.tool + " --from " + out.string() + " --out " + out.string() + "`");
    return false;
  }
  if (cmd.after) {
    ProtocolRun run{cfg, out, info, e, schedule, true};
    cmd.after(run);
    info.write(out);
  }
  core::info(cmd.tool + ": " + std::to_string(e.step_count()) + " steps, strain " + core::format_short(e.strain()) +
             " -> " + (out / "trace.csv").string());
  return true;
}

void add_protocol_command(CLI::App* group, const std::string& name, const std::string& help,
                          std::function<ProtocolCommand()> make, const std::string& default_out) {
  auto* sub = group->add_subcommand(name, help);
  auto opt = add_run_options(sub, default_out);
  auto from = std::make_shared<std::string>();
  sub->add_option("--from", *from, "A packing (.xyz), a checkpoint (.bin) or a folder holding one")->required();
  auto fresh = std::make_shared<bool>(false);
  sub->add_flag("--fresh", *fresh,
                "Start a new run in an --out folder that holds an earlier one (its files are replaced); "
                "without it such a run is refused");
  sub->callback([opt, from, fresh, make] { run_protocol(make(), *opt, *from, *fresh); });
}

}  // namespace cli
