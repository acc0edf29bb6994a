// cli/md_commands.cpp -- the `agingshear md` tools: prepare, shear, forces, export-lammps.
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "aging/aging.hpp"
#include "cli/commands.hpp"
#include "cli/md_protocol.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/growing_csv.hpp"
#include "core/plot.hpp"
#include "core/progress.hpp"
#include "core/run_info.hpp"
#include "core/signals.hpp"
#include "core/threads.hpp"
#include "core/validate.hpp"
#include "md/config.hpp"
#include "md/engine.hpp"
#include "md/io.hpp"
#include "md/protocols.hpp"
#include "md/ratemap.hpp"
#include "md/shear_output.hpp"

namespace fs = std::filesystem;

namespace cli {
namespace {


void write_text(const fs::path& path, const std::string& text) { core::write_file_atomic(path, text); }


// ---- md prepare ----------------------------------------------------------------------------
void run_prepare(const RunOptions& opt) {
  RunContext run("md prepare", md::default_toml(), opt);
  const core::Config& cfg = run.cfg;
  auto& info = run.info;
  const md::Params params = md::params_from_config(cfg);
  const md::PrepareSpec spec = md::prepare_from_config(cfg);
  const auto n = static_cast<std::size_t>(cfg.get_int("md.n"));
  const fs::path& out = run.out;
  core::install_stop_handler();
  core::RandomStream rng(opt.seed);
  core::Progress progress("md prepare", static_cast<double>(spec.max_steps), opt.quiet, "steps");
  core::CsvWriter log(out / "prepare.csv", {"step", "pressure", "p_xx", "p_yy", "potential_energy",
                                            "kinetic_energy", "phi", "l"});
  md::Particles p;
  md::LeesEdwardsBox box;
  const auto r = md::prepare_packing(n, params, spec, rng, p, box, [&](const md::Engine& e, const md::Analysis& a) {
    progress.set(static_cast<double>(e.step_count()));
    const auto& o = e.last();
    log.row({double(e.step_count()), 0.5 * (o.p_xx() + o.p_yy()), o.p_xx(), o.p_yy(),
             a.potential_energy / double(n), o.kinetic_energy / double(n),
             md::packing_fraction(e.particles(), e.box()), e.box().lx});
  });
  progress.finish();
  log.commit();
  std::ostringstream xyz;
  md::write_xyz(xyz, p, box, 0.0, 0, 0.0, {});
  write_text(out / "packing.xyz", xyz.str());
  std::ostringstream lmp;
  md::write_lammps_data(lmp, p, box);
  write_text(out / "packing.data", lmp.str());
  info.result("settled", r.settled);
  info.result("steps", r.steps);
  info.result("pressure", r.pressure);
  info.result("packing_fraction", r.phi);
  info.result("potential_energy_per_disk", r.potential_energy);
  info.result("kinetic_energy_per_disk", r.kinetic_energy);
  info.result("l", box.lx);
  run.plot("md_snapshot.py", {(out / "packing.xyz").string(), (out / "packing.png").string()});
  if (!r.settled)
    core::warn("md prepare: not settled after " + std::to_string(r.steps) + " steps (pressure " +
               core::format_short(r.pressure) + "); raise md.prep_max_steps or loosen the tolerances");
  run.finish("md prepare: " + std::to_string(n) + " disks at p = " + core::format_short(r.pressure) +
             ", phi = " + core::format_short(r.phi) + " after " + std::to_string(r.steps) + " steps -> " +
             (out / "packing.xyz").string());
}

// ---- md shear ------------------------------------------------------------------------------
// One segment at md.rate for md.strain (or md.time); a checkpoint from any folder is continued.
// md.live_ratemap > 0: the rate maps of consecutive windows during the run (live_windows.csv,
// growing at checkpoints and continued on resume, and live_ratemap_<k>.csv, k its row).
class LiveMapFiles : public md::ShearObserver {
 public:
  LiveMapFiles(const core::Config& cfg, const fs::path& out, const fs::path& earlier, std::int64_t step)
      : csv_(out / "live_windows.csv",
             {"window", "strain_start", "strain_end", "samples", "step_start", "step_end", "uniformity", "cv",
              "mean_rate_over_gdot", "empty_cells"},
             "step_end"),
        maps_(int(cfg.get_int("md.profile_bins")), int(cfg.get_int("md.profile_bins")),
              cfg.get_double("md.live_ratemap"), [this](const md::RateMap& m) { add(m); }),
        out_(out) {
    if (!earlier.empty()) next_ = csv_.resume(earlier / "live_windows.csv", double(step));
  }
  void sample(const md::Engine& e, const md::Analysis& a) override {
    gdot_ = e.box().rate;
    maps_.sample(e, a);
  }
  void checkpoint(const md::Engine&, const std::string&) override { csv_.flush(); }
  void unstable(const std::string&) override { csv_.flush(); }

 private:
  void add(const md::RateMap& m) {
    md::write_rate_map(out_ / ("live_ratemap_" + std::to_string(next_) + ".csv"), m, gdot_);
    csv_.add({double(next_), m.strain_start, m.strain_end, double(m.count), double(m.step_start), double(m.step_end),
              m.uniformity, m.cv, gdot_ != 0.0 ? m.mean_rate / gdot_ : std::nan(""), double(m.empty)});
    ++next_;
  }
  core::GrowingCsv csv_;
  md::LiveRateMaps maps_;
  fs::path out_;
  std::size_t next_ = 0;
  double gdot_ = 0.0;
};

ProtocolCommand shear_command() {
  ProtocolCommand c;
  c.tool = "md shear";
  c.defaults = md::default_toml();
  c.continue_any = true;
  c.schedule = [](const core::Config& cfg) {
    const md::ShearSpec s = md::shear_from_config(cfg);
    return md::Schedule{{"shear", cfg.get_double("md.rate"), s.strain, s.time, false}};
  };
  c.outputs = {"live_windows.csv"};
  c.observer = [](const core::Config& cfg, const md::Schedule&, const fs::path& out, const fs::path& earlier,
                  std::int64_t step) -> std::shared_ptr<md::ShearObserver> {
    const double w = cfg.get_double("md.live_ratemap");
    core::require(w >= 0.0, "md.live_ratemap", w, "must be >= 0 (0: off)");
    if (w == 0.0) return nullptr;
    return std::make_shared<LiveMapFiles>(cfg, out, earlier, step);
  };
  return c;
}

// ---- md forces -----------------------------------------------------------------------------
void run_forces(const RunOptions& opt, const std::string& in, const std::shared_ptr<double>& age) {
  RunContext run("md forces", md::default_toml(), opt);
  const core::Config& cfg = run.cfg;
  auto& info = run.info;
  md::Params params = md::params_from_config(cfg);
  params.barostat = md::Barostat::none;
  params.min_distance_ratio = 0.0;
  const aging::Aging ag = aging::from_config(cfg, 0.0);
  const md::Snapshot s = md::read_xyz(resolve_from(in));
  const fs::path& out = run.out;
  auto engine = [&](double damping) {
    md::Params q = params;
    q.damping = damping;
    md::Engine e(q, ag, s.particles, s.box);
    if (!std::isnan(*age)) e.set_all_ages(*age);
    return e;
  };
  const md::Engine ei = engine(0.0);             // interaction forces only
  const md::Engine et = engine(params.damping);  // plus the dashpot, with the snapshot's velocities
  const auto& pi = ei.particles();
  const auto& pt = et.particles();
  const std::size_t n = pi.size();
  std::vector<std::size_t> ki(n), kt(n);
  for (std::size_t k = 0; k < n; ++k) ki[pi.id[k]] = k, kt[pt.id[k]] = k;
  core::CsvWriter f(out / "forces.csv", {"id", "fx", "fy", "fx_total", "fy_total"});
  for (std::size_t i = 0; i < n; ++i)
    f.row({double(i), pi.fx[ki[i]], pi.fy[ki[i]], pt.fx[kt[i]], pt.fy[kt[i]]});
  f.commit();
  const auto& o = ei.last();
  const auto& ot = et.last();
  core::CsvWriter st(out / "stress.csv", {"sigma_xx", "sigma_xy", "sigma_yy", "sigma_yx", "sigma_xy_diss",
                                          "sigma_yx_diss", "sigma_xx_kin", "sigma_xy_kin", "sigma_yy_kin",
                                          "p_xx", "p_yy", "contacts"});
  st.row({o.interaction.xx, o.interaction.xy, o.interaction.yy, o.interaction.yx, ot.dissipative.xy,
          ot.dissipative.yx, o.kinetic.xx, o.kinetic.xy, o.kinetic.yy, ot.p_xx(), ot.p_yy(), double(o.contacts)});
  st.commit();
  info.result("in", in);
  info.result("contacts", o.contacts);
  info.result("sigma_xy", o.interaction.xy);
  run.finish("md forces: " + std::to_string(n) + " disks, " + std::to_string(o.contacts) + " contacts -> " +
             (out / "forces.csv").string() + ", " + (out / "stress.csv").string());
}

// ---- md export-lammps ----------------------------------------------------------------------
void run_export(const std::string& in, const std::string& file) {
  const fs::path src = resolve_from(in);
  md::Particles p;
  md::LeesEdwardsBox box;
  if (md::is_checkpoint(src)) {
    const auto ck = md::read_checkpoint(src);
    const md::Engine e = md::Engine::load_state(ck.state, aging::Aging{aging::Constant{0.0}, false});
    p = e.particles();
    box = e.box();
  } else {
    const md::Snapshot s = md::read_xyz(src);
    p = s.particles;
    box = s.box;
  }
  std::ostringstream lmp;
  md::write_lammps_data(lmp, p, box);
  write_text(file, lmp.str());
  core::info("md export-lammps: " + std::to_string(p.size()) + " disks -> " + file);
}

}  // namespace

void register_md(CLI::App& app) {
  auto* group = app.add_subcommand("md", "Tier 3: molecular dynamics of soft disks with contact aging");
  group->require_subcommand(1);

  auto* prep = group->add_subcommand(
      "prepare", "Random disks compressed to md.pressure (aging off) until settled: packing.xyz, packing.data");
  auto popt = add_run_options(prep, "runs/md-prepare");
  prep->callback([popt] { run_prepare(*popt); });

  add_protocol_command(group, "shear",
                       "Shear a packing or resume a checkpoint: trace.csv, snapshots, checkpoint.bin, last.png",
                       shear_command, "runs/md-shear");

  auto* forces = group->add_subcommand(
      "forces", "Per-particle forces (forces.csv) and stress (stress.csv) of one configuration");
  auto fopt = add_run_options(forces, "runs/md-forces");
  auto in = std::make_shared<std::string>();
  auto age = std::make_shared<double>(std::nan(""));
  forces->add_option("--in", *in, "Snapshot (extended XYZ) or a folder holding one")->required();
  forces->add_option("--age", *age, "Give every contact this age (default: 0, newly formed)");
  forces->callback([fopt, in, age] { run_forces(*fopt, *in, age); });

  auto* exp = group->add_subcommand("export-lammps", "Write a configuration as a LAMMPS data file (atom_style sphere)");
  auto ein = std::make_shared<std::string>();
  auto eout = std::make_shared<std::string>("packing.data");
  exp->add_option("--in", *ein, "Packing, snapshot or checkpoint (or a folder holding one)")->required();
  exp->add_option("--out", *eout, "Output data file")->capture_default_str();
  exp->callback([ein, eout] { run_export(*ein, *eout); });

  register_md_flowcurve(group);
  register_md_ratemap(group);
  register_md_movie(group);
  std::vector<std::pair<std::string, std::string>> tools;
  tools.push_back(register_md_ratestep(group));
  for (auto& t : register_md_slow_drive(group)) tools.push_back(std::move(t));
  tools.push_back(register_md_stop(group));

  add_print_defaults(group, "md", md::default_toml(), tools);
}

void demo_steps_md(std::vector<std::vector<std::string>>& steps, const std::string& out_root) {
  const std::string prep = out_root + "/md-prepare", shear = out_root + "/md-shear";
  steps.push_back({"md", "prepare", "--out", prep, "--set", "md.n=400"});
  steps.push_back({"md", "shear", "--fresh", "--from", prep, "--out", shear, "--set", "md.rate=0.01", "--set",
                   "md.strain=1.0", "--set", "md.sample_every=50"});
}

}  // namespace cli
