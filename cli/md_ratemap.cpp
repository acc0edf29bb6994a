// cli/md_ratemap.cpp -- `agingshear md ratemap --in RUN`: the local strain rate on a grid from
// the snapshots of an `md shear` run (the paper's foto1 / foto2), after the fact.
#include <cmath>
#include <filesystem>
#include <string>

#include "cli/commands.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/progress.hpp"
#include "md/io.hpp"
#include "md/ratemap.hpp"

namespace fs = std::filesystem;

namespace cli {
namespace {

std::string ratemap_defaults() {
  return R"([ratemap]
bins_x = 50                        # cells along x (the paper's 50 x 50), >= 2
bins_y = 50                        # cells along y (rows of y / L_y; also the rows of the profile), >= 2
windows = [0.02, 0.06, 0.2, 0.6]   # strain windows, each the run's last snapshots spanning it, > 0
skip_strain = 0.0                  # the run's profile uses the snapshots with strain >= this, >= 0
band_threshold = 0.5               # a row slides when its local rate exceeds this times gdot, > 0
)";
}

core::Config config_of(const RunOptions& opt) {  // as resolve_config, but creating no folder
  auto cfg = core::Config::from_defaults(ratemap_defaults());
  if (!opt.config_file.empty()) cfg.merge_file(opt.config_file);
  for (const auto& s : opt.sets) cfg.set(s);
  return cfg;
}

md::RateMapSpec spec_of(const core::Config& cfg) {
  md::RateMapSpec s;
  s.bins_x = static_cast<int>(cfg.get_int("ratemap.bins_x"));
  s.bins_y = static_cast<int>(cfg.get_int("ratemap.bins_y"));
  s.windows = cfg.get_doubles("ratemap.windows");
  s.skip_strain = cfg.get_double("ratemap.skip_strain");
  s.band_threshold = cfg.get_double("ratemap.band_threshold");
  s.validate();
  return s;
}

void run_md_ratemap(RunOptions opt, const std::string& in) {
  const fs::path dir = in;
  if (opt.out.empty()) opt.out = (dir / "ratemap").string();
  // Everything is computed before the output folder is made: bad input writes nothing.
  const md::RateMapSpec spec = spec_of(config_of(opt));
  const auto files = md::snapshot_files(dir);
  if (files.empty())
    throw core::Error("--in " + in + ": no snap_<step>.xyz snapshots there (run md shear with md.snapshot_every > 0)");
  std::vector<md::BinnedSnapshot> snaps;
  core::Progress progress("md ratemap", double(files.size()), opt.quiet, " snapshots");
  for (const auto& f : files) {
    snaps.push_back(md::bin_snapshot(md::read_xyz(f), spec.bins_x, spec.bins_y));
    progress.add(1.0);
  }
  progress.finish();
  std::vector<md::RateMap> maps;
  for (double w : spec.windows) maps.push_back(md::rate_map(snaps, md::window_first(snaps, w), w));
  const md::RateProfile prof = md::rate_profile(snaps, spec.skip_strain, spec.band_threshold);
  const double gdot = snaps.back().rate;
  // The age of the band: the last snapshot's disks in the profile's sliding rows against the rest.
  const md::Snapshot last = md::read_xyz(files.back());
  const md::BandAge age = md::band_age(last, md::sliding_rows(prof.local, gdot, spec.band_threshold));
  const md::BandAge core_age = md::band_age(last, md::band_core(prof.local, gdot, spec.band_threshold));

  RunContext run("md ratemap", ratemap_defaults(), opt);
  auto& info = run.info;
  std::vector<std::string> plot_args = {run.file("windows.csv").string(), run.file("ratemap.png").string(),
                                        "--disks", run.file("disks.csv").string()};
  core::CsvWriter wc(run.file("windows.csv"), {"window", "strain_start", "strain_end", "snapshots", "step_start",
                                               "step_end", "uniformity", "cv", "mean_rate_over_gdot", "empty_cells"});
  nlohmann::json jw = nlohmann::json::array();
  for (std::size_t k = 0; k < maps.size(); ++k) {
    const auto& m = maps[k];
    const std::string name = "ratemap_" + std::to_string(k) + ".csv";
    md::write_rate_map(run.file(name), m, gdot);
    plot_args.push_back(run.file(name).string());
    const double mr = gdot != 0.0 ? m.mean_rate / gdot : std::nan("");
    wc.row({m.window, m.strain_start, m.strain_end, double(m.count), double(m.step_start), double(m.step_end),
            m.uniformity, m.cv, mr, double(m.empty)});
    jw.push_back({{"window", m.window}, {"strain_start", m.strain_start}, {"strain_end", m.strain_end},
                  {"snapshots", m.count}, {"uniformity", m.uniformity}, {"cv", m.cv}, {"empty_cells", m.empty}});
    core::info("md ratemap: window " + core::format_short(m.window) + " (strain " + core::format_short(m.strain_start) +
               " to " + core::format_short(m.strain_end) + ", " + std::to_string(m.count) + " snapshots): uniformity " +
               core::format_short(m.uniformity, 3) + ", cv " + core::format_short(m.cv, 3) + ", " +
               std::to_string(m.empty) + " cells without a rate");
  }
  wc.commit();
  core::CsvWriter pr(run.file("profile.csv"), {"row", "y_over_ly", "v_x", "local_rate"});
  for (std::size_t k = 0; k < prof.u.size(); ++k)
    pr.row({double(k), (double(k) + 0.5) / double(prof.u.size()), prof.u[k], prof.local[k]});
  pr.commit();
  core::CsvWriter dk(run.file("disks.csv"), {"id", "x", "y", "radius", "g_tot", "tracer", "in_band", "in_core"});
  for (std::size_t i = 0; i < last.particles.size(); ++i) {
    double x = last.particles.x[i], y = last.particles.y[i], vx = 0.0, sx = 0.0, sy = 0.0;
    last.box.wrap(x, y, vx, sx, sy);
    dk.row({double(last.particles.id.empty() ? i : last.particles.id[i]), x, y, last.particles.radius[i],
            last.g_tot.empty() ? 0.0 : last.g_tot[i], double(last.particles.tracer[i]), double(age.in_band[i]),
            double(core_age.in_band[i])});
  }
  dk.commit();
  info.result("in", dir.string());
  info.result("snapshots", files.size());
  info.result("rate", gdot);
  info.result("windows", jw);
  info.result("profile_snapshots", prof.count);
  info.result("profile_strain_start", snaps[prof.first].strain);
  info.result("band_share", prof.band.share);
  info.result("band_sliding", prof.band.sliding);
  info.result("band_width", prof.band.width);
  info.result("band_centre", prof.band.centre);
  info.result("band_rate", prof.band.rate);
  info.result("band_age_step", last.step);
  info.result("band_age_strain", last.strain);
  info.result("band_age_inside", age.inside);
  info.result("band_age_outside", age.outside);
  info.result("g_tot_inside", age.g_inside);
  info.result("g_tot_outside", age.g_outside);
  info.result("g_tot_ratio", age.ratio);
  info.result("band_core_inside", core_age.inside);
  info.result("g_tot_core", core_age.g_inside);
  info.result("g_tot_outside_core", core_age.g_outside);
  info.result("g_tot_ratio_core", core_age.ratio);
  run.plot("md_ratemap.py", plot_args);
  run.finish("md ratemap: " + std::to_string(files.size()) + " snapshots; profile over " + std::to_string(prof.count) +
             ": band share " + core::format_short(prof.band.share, 3) + ", width " +
             core::format_short(prof.band.width, 3) + " diameters, centre " + core::format_short(prof.band.centre, 3) +
             ", inner rate " + core::format_short(prof.band.rate, 3) + "; G_tot inside / outside the band " +
             core::format_short(age.ratio, 3) + " (" + std::to_string(age.inside) + " / " +
             std::to_string(age.outside) + " disks, last snapshot; " + core::format_short(core_age.ratio, 3) +
             " for its connected core, " + std::to_string(core_age.inside) + " disks) -> " + run.out.string());
}

}  // namespace

void register_md_ratemap(CLI::App* group) {
  auto* rm = group->add_subcommand(
      "ratemap", "Local strain rate on a grid from an md shear run's snapshots, per strain window ([ratemap]): "
                 "ratemap_<k>.csv, windows.csv, profile.csv, disks.csv, ratemap.png (default --out: RUN/ratemap)");
  auto opt = add_run_options(rm, "");
  auto in = std::make_shared<std::string>();
  rm->add_option("--in", *in, "An md shear run folder holding snap_<step>.xyz")->required();
  rm->callback([opt, in] { run_md_ratemap(*opt, *in); });
}

}  // namespace cli
