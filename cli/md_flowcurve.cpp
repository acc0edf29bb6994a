// cli/md_flowcurve.cpp -- `agingshear md flowcurve`: the MD flow curve (the paper's lf0).
#include <filesystem>
#include <sstream>

#include "aging/aging.hpp"
#include "cli/commands.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/progress.hpp"
#include "core/signals.hpp"
#include "core/threads.hpp"
#include "md/config.hpp"
#include "md/flowcurve.hpp"
#include "md/io.hpp"
#include "md/protocols.hpp"

namespace fs = std::filesystem;

namespace cli {
namespace {

const std::vector<std::string> kColumns = {
    "rate", "sigma_mean", "sigma_std", "sigma_sem", "strain_skipped", "strain_used", "drift", "drift_sem",
    "converged", "sigma_xy_diss", "p_xx", "p_yy", "l_y", "mean_g", "band_share", "band_sliding", "band_width",
    "band_centre", "band_rate", "steps", "wall_seconds"};

void write_curve(const fs::path& path, const std::vector<md::FlowCurvePoint>& pts) {
  core::CsvWriter w(path, kColumns);
  for (const auto& p : pts)
    w.row({p.rate, p.sigma_mean, p.sigma_std, p.sigma_sem, p.strain_skipped, p.strain_used, p.drift, p.drift_sem,
           p.converged ? 1.0 : 0.0, p.sigma_xy_diss, p.p_xx, p.p_yy, p.l_y, p.mean_g, p.band.share, p.band.sliding,
           p.band.width, p.band.centre, p.band.rate, double(p.steps), p.wall_seconds});
  w.commit();
}

// The packing every point starts from: --from, else the one an earlier run of this sweep
// prepared in its folder, else a new one (md.n disks at md.pressure, seed --seed) written there.
fs::path packing_for(const RunContext& run, const RunOptions& opt, const std::string& from) {
  if (!from.empty()) {
    fs::path p = from;
    if (fs::is_directory(p)) p /= "packing.xyz";
    if (!fs::exists(p)) throw core::Error("--from " + from + ": no packing.xyz there (give a packing from md prepare)");
    if (md::is_checkpoint(p))
      throw core::Error("--from " + from + ": a checkpoint; md flowcurve starts every point from a packing (md prepare)");
    return p;
  }
  const fs::path mine = run.file("packing") / "packing.xyz";
  if (fs::exists(mine)) {
    core::info("md flowcurve: every point starts from " + mine.string() + " (prepared by an earlier run here)");
    return mine;
  }
  const auto n = static_cast<std::size_t>(run.cfg.get_int("md.n"));
  core::info("md flowcurve: preparing " + std::to_string(n) + " disks at p = " +
             core::format_short(run.cfg.get_double("md.pressure")) + " (every point starts from this packing; "
             "give one with --from to share it between sweeps)");
  core::RandomStream rng(opt.seed);
  md::Particles p;
  md::LeesEdwardsBox box;
  const auto r = md::prepare_packing(n, md::params_from_config(run.cfg), md::prepare_from_config(run.cfg), rng, p, box);
  if (!r.settled) core::warn("md flowcurve: the packing did not settle in md.prep_max_steps; it is used as it is");
  core::ensure_directory(run.file("packing"));
  std::ostringstream xyz;
  md::write_xyz(xyz, p, box, 0.0, 0, 0.0, {});
  core::write_file_atomic(mine, xyz.str());
  return mine;
}

void run_md_flowcurve(const RunOptions& opt, const std::string& from) {
  RunContext run("md flowcurve", md::default_toml(), opt);
  const core::Config& cfg = run.cfg;
  const md::Params params = md::params_from_config(cfg);
  const md::FlowCurveSpec spec = md::flowcurve_from_config(cfg);
  const aging::Aging ag = aging::from_config(cfg, 0.0);
  const bool reference = cfg.get_bool("md.flow_reference");
  const fs::path pack = packing_for(run, opt, from);
  const md::Snapshot s = md::read_xyz(pack);
  const std::size_t n = s.particles.size();

  core::install_stop_handler();
  const std::size_t total = spec.rates.size() * (reference ? 2 : 1);
  core::Progress progress("md flowcurve", double(total), opt.quiet, " points");
  const auto sw = md::flow_curve_sweep(s.particles, s.box, params, ag, spec, reference, run.file("points"),
                                       [&](const md::FlowCurvePoint&) { progress.add(1.0); }, core::stop_requested);
  progress.finish();
  auto& info = run.info;
  info.result("packing", pack.string());
  info.result("n", n);
  info.result("points_run", sw.points_run);
  info.result("points_loaded", sw.points_loaded);
  if (sw.stopped) {
    info.result("stopped", true);
    run.finish("md flowcurve: stopped; " + std::to_string(sw.points_run + sw.points_loaded) + " of " +
               std::to_string(total) + " points are done (in " + run.file("points").string() +
               "); the same command continues the sweep");
    return;
  }
  write_curve(run.file("flowcurve.csv"), sw.aging);
  if (reference) write_curve(run.file("flowcurve_noaging.csv"), sw.reference);
  double steps = 0.0, wall = 0.0;
  int converged = 0;
  for (const auto* curve : {&sw.aging, &sw.reference})
    for (const auto& p : *curve) steps += double(p.steps), wall += p.wall_seconds, converged += p.converged;
  info.result("stopped", false);
  info.result("points_converged", converged);
  info.result("atom_steps", steps * double(n));
  info.result("point_seconds_total", wall);
  info.result("atom_steps_per_second_per_point", wall > 0.0 ? steps * double(n) / wall : 0.0);
  std::vector<std::string> args = {run.file("flowcurve.csv").string(), run.file("flowcurve.png").string()};
  if (reference) args.push_back(run.file("flowcurve_noaging.csv").string());
  run.plot("md_flowcurve.py", args);
  args[1] = run.file("vdw.png").string();  // the paper's vdw: the same data, its three regimes shaded
  run.plot("md_vdw.py", args);
  run.finish("md flowcurve: " + std::to_string(total) + " points (" + std::to_string(sw.points_run) + " run now, " +
             std::to_string(sw.points_loaded) + " read back; " + std::to_string(converged) +
             " reached the sem target), " + core::format_short(steps * double(n) / std::max(wall, 1e-9) / 1e6, 3) +
             " M atom-steps/s per point -> " + run.file("flowcurve.csv").string());
}

}  // namespace

void register_md_flowcurve(CLI::App* group) {
  auto* fc = group->add_subcommand(
      "flowcurve", "Sweep md.rates from one packing, with aging and (md.flow_reference) without: "
                   "flowcurve.csv, flowcurve_noaging.csv, points/*, flowcurve.png");
  auto opt = add_run_options(fc, "runs/md-flowcurve");
  auto from = std::make_shared<std::string>();
  fc->add_option("--from", *from, "A packing (.xyz from md prepare, or its folder); default: one prepared here");
  fc->callback([opt, from] { run_md_flowcurve(*opt, *from); });
}

}  // namespace cli
