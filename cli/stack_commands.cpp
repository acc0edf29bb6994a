// cli/stack_commands.cpp -- the `agingshear stack` tools: run, flowcurve, stop, defaults.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli/commands.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/plot.hpp"
#include "core/progress.hpp"
#include "core/run_info.hpp"
#include "core/threads.hpp"
#include "layer_stack/drivers.hpp"

namespace cli {
namespace {

namespace ls = layer_stack;

std::string fmt(double v) { return core::format_short(v); }

nlohmann::json band_json(const ls::Band& b) {
  return {{"width", b.width},       {"centre", b.centre},     {"rate", b.rate},
          {"sliding", b.sliding},   {"clusters", b.clusters}, {"participation", b.participation}};
}

nlohmann::json stats_json(const ls::RunResult& r) {
  const double per = r.crossings_total > 0 ? r.cpu_seconds / double(r.crossings_total) : 0.0;
  return {{"crossings_total", r.crossings_total}, {"crossings_window", r.crossings},
          {"steps", r.stats.steps},               {"rhs_evals", r.stats.rhs_evals},
          {"restarts", r.stats.restarts},         {"cpu_seconds", r.cpu_seconds},
          {"seconds_per_crossing", per}};
}

// Writes the profile (layer against time) as a long table t,layer,rate.
void write_profile(const std::filesystem::path& path, const std::vector<double>& t,
                   const std::vector<std::vector<double>>& profile) {
  core::CsvWriter csv(path, {"t", "layer", "rate"});
  for (std::size_t f = 0; f < profile.size(); ++f)
    for (std::size_t i = 0; i < profile[f].size(); ++i) csv.row({t[f], double(i), profile[f][i]});
  csv.commit();
}

void run_run(const RunOptions& opt) {
  RunContext run("stack run", ls::default_toml(), opt);
  const core::Config& cfg = run.cfg;
  auto& info = run.info;
  const auto sp = ls::stack_from_config(cfg);
  const auto solver = ls::solver_from_config(cfg);
  const auto rp = ls::run_from_config(cfg);
  const std::filesystem::path& out = run.out;
  core::info("stack run: N = " + std::to_string(sp.layers) + ", gdot = " + fmt(rp.rate) + ", " +
             ls::to_string(sp.coupling_kind) + " coupling " + fmt(sp.coupling) + ", solver " +
             ls::to_string(solver.kind));
  const auto r = ls::run_stack(sp, solver, rp, core::RandomStream(opt.seed));

  core::CsvWriter tr(out / "trace.csv", {"t", "strain", "sigma"});
  for (std::size_t k = 0; k < r.t.size(); ++k) tr.row({r.t[k], rp.rate * r.t[k], r.sigma[k]});
  tr.commit();
  write_profile(out / "profile.csv", r.frame_t, r.profile);
  core::CsvWriter bd(out / "band.csv", {"t", "strain", "width", "centre", "rate", "sliding", "clusters", "participation"});
  for (std::size_t f = 0; f < r.frame_bands.size(); ++f) {
    const auto& b = r.frame_bands[f];
    bd.row({r.frame_t[f], rp.rate * r.frame_t[f], double(b.width), b.centre, b.rate, double(b.sliding),
            double(b.clusters), b.participation});
  }
  bd.commit();
  core::CsvWriter mp(out / "mean_profile.csv", {"layer", "rate"});
  for (std::size_t i = 0; i < r.mean_profile.size(); ++i) mp.row({double(i), r.mean_profile[i]});
  mp.commit();

  info.result("sigma_mean", r.sigma_mean);
  info.result("sigma_std", r.sigma_std);
  info.result("sigma_sem", r.sigma_sem);
  info.result("drop_max", r.drop_max);
  info.result("band", band_json(r.band));
  info.result("solver_stats", stats_json(r));
  run.plot("stack_run.py", {out.string(), fmt(rp.rate), std::to_string(sp.layers),
                            ls::to_string(sp.coupling_kind) + " " + fmt(sp.coupling)});
  run.finish("stack run: sigma = " + fmt(r.sigma_mean) + " +- " + fmt(r.sigma_std) + ", band width " +
             std::to_string(r.band.width) + " (" + std::to_string(r.band.clusters) + " cluster(s)), rate in band " +
             fmt(r.band.rate) + "; " + std::to_string(r.crossings_total) + " crossings in " + fmt(r.cpu_seconds) +
             " s; wrote " + out.string());
}

void run_flowcurve(const RunOptions& opt) {
  RunContext run("stack flowcurve", ls::default_toml(), opt);
  const core::Config& cfg = run.cfg;
  auto& info = run.info;
  const auto sp = ls::stack_from_config(cfg);
  const auto solver = ls::solver_from_config(cfg);
  auto rp = ls::run_from_config(cfg);
  const auto sweep = ls::flowcurve_from_config(cfg);
  const std::filesystem::path& out = run.out;
  core::Progress progress("stack flowcurve", double(sweep.rates.size()), opt.quiet, " rates");
  const auto fc = ls::flow_curve(sp, solver, rp, sweep, core::RandomStream(opt.seed), [&] { progress.add(1.0); });
  progress.finish();

  core::CsvWriter csv(out / "flowcurve.csv",
                      {"rate", "sigma_mean", "sigma_std", "sigma_sem", "band_width", "band_rate", "band_centre",
                       "sliding", "clusters", "participation", "window_width", "window_rate", "window_sliding",
                       "window_clusters", "drop_max", "crossings", "cpu_seconds"});
  std::int64_t crossings = 0;
  double cpu = 0.0;
  for (const auto& p : fc.points) {
    csv.row({p.rate, p.sigma_mean, p.sigma_std, p.sigma_sem, double(p.band.width), p.band.rate, p.band.centre,
             double(p.band.sliding), double(p.band.clusters), p.band.participation, p.window_width, p.window_rate,
             p.window_sliding, p.window_clusters, p.drop_max,
             double(p.crossings_total), p.cpu_seconds});
    crossings += p.crossings_total;
    cpu += p.cpu_seconds;
  }
  csv.commit();
  auto write_curve = [&](const std::string& name, const std::vector<ls::SinglePoint>& c) {
    core::CsvWriter w(out / name, {"rate", "sigma_mean", "sigma_std", "sigma_sem"});
    for (const auto& p : c) w.row({p.rate, p.sigma_mean, p.sigma_std, p.sigma_sem});
    w.commit();
  };
  write_curve("single_flowcurve.csv", fc.single);
  if (!fc.coupled.empty()) write_curve("coupled_flowcurve.csv", fc.coupled);
  for (std::size_t i = 0; i < fc.points.size(); ++i) {
    const auto& p = fc.points[i];
    core::CsvWriter mp(out / ("profile_" + std::to_string(i) + ".csv"), {"layer", "rate"});
    for (std::size_t j = 0; j < p.mean_profile.size(); ++j) mp.row({double(j), p.mean_profile[j]});
    mp.commit();
  }
  const auto& lr = fc.lever;
  auto lever_json = [](const ls::LeverRule& l, const std::string& reference) {
    return nlohmann::json{{"ok", l.ok},          {"reference", reference},   {"sigma_0", l.sigma_0},
                          {"gdot_0", l.gdot_0},  {"gdot_min", l.gdot_min},   {"sigma_min", l.sigma_min},
                          {"band_points", l.band_points}};
  };
  const bool coupled = sweep.reference == ls::LeverReference::coupled;
  info.result("lever_rule", lever_json(lr, coupled ? "coupled" : "single"));
  if (coupled) info.result("lever_rule_single", lever_json(fc.lever_single, "single"));
  info.result("sweep_wall_seconds", fc.wall_seconds);
  info.result("single_wall_seconds", fc.single_wall_seconds);
  info.result("crossings_total", crossings);
  info.result("cpu_seconds_total", cpu);
  info.result("cpu_seconds_per_crossing", crossings > 0 ? cpu / double(crossings) : 0.0);
  run.plot("stack_flowcurve.py", {out.string(), std::to_string(sp.layers), fmt(lr.gdot_0), fmt(lr.sigma_0),
                                  fmt(fc.lever_single.gdot_0)});
  run.finish("stack flowcurve: " + std::to_string(fc.points.size()) + " rates in " + fmt(fc.wall_seconds) +
             " s (" + std::to_string(crossings) + " crossings, " +
             fmt(crossings > 0 ? 1e6 * cpu / double(crossings) : 0.0) + " us CPU each); sigma_0 = " +
             fmt(lr.sigma_0) + ", gdot_0 = " + fmt(lr.gdot_0) + (coupled ? " (coupled reference; single interface: " + fmt(fc.lever_single.gdot_0) + ")" : "") +
             (lr.ok ? "" : " (lever rule not determined)") +
             "; wrote " + out.string());
}

void run_stop(const RunOptions& opt) {
  RunContext run("stack stop", ls::default_toml(), opt);
  const core::Config& cfg = run.cfg;
  auto& info = run.info;
  const auto sp = ls::stack_from_config(cfg);
  const auto solver = ls::solver_from_config(cfg);
  const auto stp = ls::stop_from_config(cfg);
  const double threshold = cfg.get_double("stack.band_threshold");
  const std::filesystem::path& out = run.out;
  std::vector<ls::StopResult> res(2);
  core::parallel_for(2, [&](std::size_t i) {
    res[i] = ls::stop_protocol(sp, solver, stp, threshold, i == 1, core::RandomStream(opt.seed));
  });
  for (const auto& r : res) {
    const std::string tag = r.frozen ? "frozen" : "aging";
    core::CsvWriter tr(out / ("stop_trace_" + tag + ".csv"), {"t", "sigma", "max_rate", "margin"});
    for (std::size_t k = 0; k < r.t.size(); ++k) tr.row({r.t[k], r.sigma[k], r.max_rate[k], r.margin[k]});
    tr.commit();
    write_profile(out / ("stop_profile_" + tag + ".csv"), r.frame_t, r.profile);
    core::CsvWriter ev(out / ("aftershocks_" + tag + ".csv"),
                       {"event", "t_start", "t_end", "crossings", "layers", "first_layer", "sigma_start", "sigma_end",
                        "drop", "rate_max"});
    for (std::size_t k = 0; k < r.events.size(); ++k) {
      const auto& e = r.events[k];
      ev.row({double(k), e.t_start, e.t_end, double(e.crossings), double(e.layers), double(e.first_layer),
              e.sigma_start, e.sigma_end, e.drop, e.rate_max});
    }
    ev.commit();
    core::CsvWriter al(out / ("events_" + tag + ".csv"),
                       {"event", "t_start", "t_end", "crossings", "layers", "first_layer", "sigma_start", "sigma_end",
                        "drop", "rate_before", "margin_before", "aftershock"});
    for (std::size_t k = 0; k < r.all_events.size(); ++k) {
      const auto& e = r.all_events[k];
      al.row({double(k), e.t_start, e.t_end, double(e.crossings), double(e.layers), double(e.first_layer),
              e.sigma_start, e.sigma_end, e.drop, e.rate_before, std::isfinite(e.margin_before) ? e.margin_before : -1.0,
              e.aftershock ? 1.0 : 0.0});
    }
    al.commit();
    int crossings = 0;
    double drop_max = 0.0, drop_sum = 0.0;
    for (const auto& e : r.events) {
      crossings += e.crossings;
      drop_max = std::max(drop_max, e.drop);
      drop_sum += e.drop;
    }
    info.result(tag, {{"aftershocks", r.events.size()},
                      {"aftershock_crossings", crossings},
                      {"aftershock_drop_max", drop_max},
                      {"aftershock_drop_mean", r.events.empty() ? 0.0 : drop_sum / double(r.events.size())},
                      {"t_rest", r.t_rest},
                      {"relaxation_crossings", r.relaxation.crossings},
                      {"relaxation_duration", r.relaxation.t_end},
                      {"sigma_at_stop", r.sigma.empty() ? 0.0 : r.sigma.front()},
                      {"sigma_at_end", r.sigma.empty() ? 0.0 : r.sigma.back()},
                      {"band_at_stop", band_json(r.band_at_stop)}});
    core::info("stack stop (" + tag + "): " + std::to_string(r.events.size()) + " aftershocks (stress drops > " +
               fmt(stp.aftershock_drop) + ", largest " + fmt(drop_max) + ", " + std::to_string(crossings) +
               " crossings in them) after the relaxation (" + std::to_string(r.relaxation.crossings) +
               " crossings, at rest from t = " + fmt(r.t_rest) + "); band at stop " +
               std::to_string(r.band_at_stop.width) + " layers");
  }
  info.result("t_stop", res[0].t_stop);
  run.plot("stack_stop.py", {out.string()});
  run.finish("stack stop: wrote " + out.string());
}

}  // namespace

void register_stack(CLI::App& app) {
  auto* group = app.add_subcommand("stack", "Tier 2: a stack of coupled aging PT interfaces (shear bands)");
  group->require_subcommand(1);

  auto* run = group->add_subcommand(
      "run", "Drive the stack at stack.rate: trace.csv (t,strain,sigma), profile.csv (slip rate, layer x time), "
             "band.csv (width, centre, rate over time), heat map stack_run.png");
  auto run_opt = add_run_options(run, "runs/stack-run");
  run->callback([run_opt] { run_run(*run_opt); });

  auto* fc = group->add_subcommand(
      "flowcurve", "Sweep stack.rates: flowcurve.csv (rate,sigma_mean,sigma_std,sigma_sem,band_width,band_rate,...), "
                   "the single-interface curve and the lever-rule plot stack_flowcurve.png");
  auto fc_opt = add_run_options(fc, "runs/stack-flowcurve");
  fc->callback([fc_opt] { run_flowcurve(*fc_opt); });

  auto* stop = group->add_subcommand(
      "stop", "Drive into a band, stop the drive and wait, with aging on and (control) frozen at the stop: "
              "aftershocks_aging.csv, aftershocks_frozen.csv, stack_stop.png");
  auto stop_opt = add_run_options(stop, "runs/stack-stop");
  stop->callback([stop_opt] { run_stop(*stop_opt); });

  add_print_defaults(group, "stack", ls::default_toml());
}

void demo_steps_stack(std::vector<std::vector<std::string>>& steps, const std::string& out_root) {
  // A shear band in the reentrant regime, with its slip-rate heat map.
  steps.push_back({"stack", "run", "--out", out_root + "/stack-run", "--set", "stack.strain=30"});
  // Aftershocks after the drive stops (creep rejuvenation), with the frozen control.
  const auto scene = core::source_dir() / "scenes" / "stack_aftershocks.toml";
  if (std::filesystem::exists(scene))
    steps.push_back({"stack", "stop", "--out", out_root + "/stack-stop", "--config", scene.string()});
}

}  // namespace cli
