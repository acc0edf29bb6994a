// md/src/config.cpp -- [md] keys and their conversion into validated parameter structs.
#include "md/config.hpp"

#include "aging/aging.hpp"
#include "core/error.hpp"
#include "core/validate.hpp"

namespace md {

std::string default_toml() {
  return R"([md]
# Tier 3: 2D soft disks (radii uniform in [0.8, 1.2]) with contact aging, Lees-Edwards shear.
n = 3000                 # md prepare: number of disks
dt = 0.01                # time step (velocity Verlet); stable below ~sqrt(2/k_max), see docs/md.md
rate = 0.002             # imposed strain rate gdot (md shear)
strain = 1.0             # md shear: total strain from the start of shearing
time = 0.0               # md shear: if > 0, shear for this time instead of md.strain
pressure = 0.2           # target pressure P (preparation) and normal stress p_yy (shear barostat)
v0 = 0.01                # depth V0 of the aging well (0: no attraction)
alpha = 0.99             # inner edge of the aging well in units of R_i + R_j, in (0, 1)
damping = 0.3            # C of the contact dashpot -C (v_i - v_j)
skin = 0.5               # Verlet-list skin
barostat = "normal"      # md shear: "normal" (L_y holds p_yy = P, L_x fixed) or "none" (fixed volume)
barostat_tau = 10.0      # barostat time tau_p: d ln L_y/dt = (p_yy - P)/(M tau_p)
barostat_modulus = 4.0   # barostat modulus scale M (relaxation time ~ tau_p M / M_true)
max_step_move = 0.2      # instability: largest displacement of a disk in one step
max_kinetic = 1.0        # instability: largest kinetic energy per disk relative to the flow (runaway; steady shear at gdot = 0.1 has 0.016)
min_distance_ratio = 0.0 # optional stop: smallest d/(R_i+R_j) allowed in a contact (0: off; deep overlaps are physical here, see docs/md.md)
sample_every = 100       # md shear: steps between rows of trace.csv
snapshot_every = 0       # md shear: steps between snapshots (0: only the last)
checkpoint_every = 100000  # md shear: steps between checkpoints (0: only at the end or on a signal)
live_ratemap = 0.0       # md shear: if > 0, rate maps during the run over consecutive windows of this strain (live_windows.csv, live_ratemap_<k>.csv; md.profile_bins x md.profile_bins cells, one sample each md.sample_every steps)
rates = [5e-5, 1.5e-4, 5e-4, 1.5e-3, 5e-3, 1.5e-2, 5e-2, 1e-1]  # md flowcurve: strain rates (the paper's range)
flow_reference = true    # md flowcurve: also the curve without attraction (V0 = 0), flowcurve_noaging.csv
flow_check_strain = 0.25 # md flowcurve: strain between two looks at the steady window
flow_strain_min = 1.0    # md flowcurve: no look before this strain (the overshoot of a fresh packing)
flow_window_min = 0.5    # md flowcurve: the window spans at least this strain
flow_sem_target = 0.01   # md flowcurve: a point ends when sem < target * |mean stress| ...
flow_strain_max = 4.0    # ... or at this strain ...
flow_time_max = 20000.0  # ... or this time (2e6 steps at dt = 0.01: the lowest rates)
flow_sample_every = 50   # md flowcurve: steps between stress samples
profile_bins = 50        # md flowcurve: rows of the velocity profile across L_y (the paper's 50 x 50 grid)
band_threshold = 0.5     # md flowcurve: a row slides when its local rate exceeds this times gdot (band_sliding)
prep_phi0 = 0.8          # md prepare: packing fraction of the random start
prep_drag = 0.1          # md prepare: background drag on the velocities
prep_tau = 5.0           # md prepare: isotropic barostat time
prep_max_steps = 300000  # md prepare: give up (with a warning) after this many steps
prep_pressure_tol = 0.002  # md prepare: settled when |p - P| < tol P ...
prep_energy_tol = 1e-5   # ... and the potential energy changes by < tol (relative) per 1000 steps ...
prep_ke_tol = 1e-9       # ... and the kinetic energy per disk is below this
)" + aging::default_toml("log");
}

std::string default_toml_with(const std::vector<std::pair<std::string, std::string>>& md_values) {
  const std::string text = default_toml();
  std::string out;
  std::size_t at = 0;
  bool in_md = false;
  std::vector<bool> used(md_values.size(), false);
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(at, end - at);
    if (!line.empty() && line[0] == '[') in_md = line == "[md]";
    for (std::size_t k = 0; in_md && k < md_values.size(); ++k) {
      const auto& [key, value] = md_values[k];
      if (line.rfind(key + " ", 0) != 0 && line.rfind(key + "=", 0) != 0) continue;
      const std::size_t hash = line.find('#');
      std::string head = key + " = " + value;
      if (head.size() < 25) head.resize(25, ' ');
      line = head + (hash == std::string::npos ? "# " : line.substr(hash) + " ") + "(this command's default)";
      used[k] = true;
    }
    out += line + "\n";
    at = end + 1;
  }
  for (std::size_t k = 0; k < md_values.size(); ++k)
    if (!used[k]) throw core::Error("md: no key md." + md_values[k].first + " to give another default");
  return out;
}

Params params_from_config(const core::Config& cfg) {
  Params p;
  p.dt = cfg.get_double("md.dt");
  p.damping = cfg.get_double("md.damping");
  p.v0 = cfg.get_double("md.v0");
  p.alpha = cfg.get_double("md.alpha");
  p.skin = cfg.get_double("md.skin");
  p.pressure = cfg.get_double("md.pressure");
  p.barostat_tau = cfg.get_double("md.barostat_tau");
  p.barostat_modulus = cfg.get_double("md.barostat_modulus");
  p.max_step_move = cfg.get_double("md.max_step_move");
  p.max_kinetic = cfg.get_double("md.max_kinetic");
  p.min_distance_ratio = cfg.get_double("md.min_distance_ratio");
  constexpr Barostat barostats[] = {Barostat::normal, Barostat::none};
  p.barostat = barostats[core::choice("md.barostat", cfg.get_string("md.barostat"), {"normal", "none"})];
  p.validate("md.");
  const double rate = cfg.get_double("md.rate");
  core::require(rate >= 0.0, "md.rate", rate, "must be >= 0");
  return p;
}

PrepareSpec prepare_from_config(const core::Config& cfg) {
  PrepareSpec s;
  s.phi0 = cfg.get_double("md.prep_phi0");
  s.drag = cfg.get_double("md.prep_drag");
  s.tau = cfg.get_double("md.prep_tau");
  s.max_steps = cfg.get_int("md.prep_max_steps");
  s.pressure_tol = cfg.get_double("md.prep_pressure_tol");
  s.energy_tol = cfg.get_double("md.prep_energy_tol");
  s.ke_tol = cfg.get_double("md.prep_ke_tol");
  core::require(s.phi0 > 0.05 && s.phi0 < 1.2, "md.prep_phi0", s.phi0, "must be in (0.05, 1.2)");
  core::require(s.drag >= 0.0, "md.prep_drag", s.drag, "must be >= 0");
  core::require(s.tau > 0.0, "md.prep_tau", s.tau, "must be > 0");
  core::require(s.max_steps >= 1000, "md.prep_max_steps", double(s.max_steps), "must be >= 1000");
  core::require(cfg.get_int("md.n") >= 10, "md.n", double(cfg.get_int("md.n")), "must be >= 10");
  return s;
}

FlowCurveSpec flowcurve_from_config(const core::Config& cfg) {
  FlowCurveSpec s;
  s.rates = cfg.get_doubles("md.rates");
  s.check_strain = cfg.get_double("md.flow_check_strain");
  s.strain_min = cfg.get_double("md.flow_strain_min");
  s.window_min = cfg.get_double("md.flow_window_min");
  s.sem_target = cfg.get_double("md.flow_sem_target");
  s.strain_max = cfg.get_double("md.flow_strain_max");
  s.time_max = cfg.get_double("md.flow_time_max");
  s.sample_every = cfg.get_int("md.flow_sample_every");
  s.profile_bins = static_cast<int>(cfg.get_int("md.profile_bins"));
  s.band_threshold = cfg.get_double("md.band_threshold");
  s.validate();
  return s;
}

ShearSpec output_from_config(const core::Config& cfg) {
  ShearSpec s;
  s.sample_every = cfg.get_int("md.sample_every");
  s.snapshot_every = cfg.get_int("md.snapshot_every");
  s.checkpoint_every = cfg.get_int("md.checkpoint_every");
  core::require(s.sample_every >= 1, "md.sample_every", double(s.sample_every), "must be >= 1");
  core::require(s.snapshot_every >= 0, "md.snapshot_every", double(s.snapshot_every), "must be >= 0");
  core::require(s.checkpoint_every >= 0, "md.checkpoint_every", double(s.checkpoint_every), "must be >= 0");
  return s;
}

ShearSpec shear_from_config(const core::Config& cfg) {
  ShearSpec s = output_from_config(cfg);
  s.strain = cfg.get_double("md.strain");
  s.time = cfg.get_double("md.time");
  if (!(s.strain > 0.0) && !(s.time > 0.0)) throw core::Error("md.strain must be > 0 (or md.time > 0)");
  return s;
}

}  // namespace md
