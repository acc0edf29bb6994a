// cli/md_ratestep.cpp -- `agingshear md ratestep --from PATH`: the strain rate switched between
// two values cycle after cycle (the paper's figure v1_v2), the cycles superposed and averaged.
#include "cli/commands.hpp"
#include "cli/md_protocol.hpp"
#include "core/csv.hpp"
#include "core/format.hpp"
#include "core/plot.hpp"
#include "core/progress.hpp"
#include "md/config.hpp"
#include "md/ratestep.hpp"

namespace cli {
namespace {

std::string ratestep_toml() {
  return md::default_toml_with({{"v0", "0.0067"}, {"sample_every", "20"}}) + R"(
[ratestep]
# md ratestep: a warm-up at rates[0], then cycles of a half cycle at rates[1] and one at rates[0].
rates = [0.01, 0.001]    # the two strain rates (the paper's v1_v2)
cycles = 7               # number of cycles (the paper: seven, superposed)
step_strain = 1.0        # strain of each half cycle (0.3 is too short for the stress at 0.01 to settle, docs/md.md)
warmup_strain = 2.0      # strain at rates[0] before the first step (the band forms and ages)
bins = 60                # bins of strain since the step per half cycle (the superposed curves)
)";
}

md::RateStepSpec ratestep_from_config(const core::Config& cfg) {
  md::RateStepSpec s;
  s.rates = cfg.get_doubles("ratestep.rates");
  s.cycles = static_cast<int>(cfg.get_int("ratestep.cycles"));
  s.step_strain = cfg.get_double("ratestep.step_strain");
  s.warmup_strain = cfg.get_double("ratestep.warmup_strain");
  s.bins = static_cast<int>(cfg.get_int("ratestep.bins"));
  s.validate();
  return s;
}

void write_curve_rows(core::CsvWriter& w, const md::RateStepCurve& c) {
  for (std::size_t b = 0; b < c.strain.size(); ++b) {
    std::vector<double> row = {double(c.cycle), c.rate, c.rate_before, c.strain[b], c.sigma[b]};
    if (!c.sigma_std.empty()) row.push_back(c.sigma_std[b]);
    w.row(row);
  }
}

void analyze(ProtocolRun& run) {
  const md::RateStepSpec spec = ratestep_from_config(run.cfg);
  const core::CsvTable trace = core::read_csv(run.out / "trace.csv");
  const md::RateStepResult r = md::analyze_rate_steps(trace.values("step"), trace.values("strain"),
                                                      trace.values("sigma_xy"), spec, run.cfg.get_double("md.dt"));
  core::CsvWriter cycles(run.file("ratestep_cycles.csv"),
                         {"cycle", "rate", "rate_before", "strain_since_step", "sigma"});
  for (const auto& h : r.halves) write_curve_rows(cycles, h);
  cycles.commit();
  core::CsvWriter mean(run.file("ratestep_mean.csv"),
                       {"cycle", "rate", "rate_before", "strain_since_step", "sigma_mean", "sigma_std"});
  write_curve_rows(mean, r.mean_slow);
  write_curve_rows(mean, r.mean_fast);
  mean.commit();
  core::CsvWriter halves(run.file("ratestep.csv"), {"cycle", "rate", "rate_before", "sigma_ss", "extremum",
                                                    "extremum_strain", "excess", "relax_strain"});
  auto half_row = [&](const md::RateStepCurve& c) {
    halves.row({double(c.cycle), c.rate, c.rate_before, c.sigma_ss, c.extremum, c.extremum_strain, c.excess,
                c.relax_strain});
  };
  for (const auto& h : r.halves) half_row(h);
  half_row(r.mean_slow);
  half_row(r.mean_fast);
  halves.commit();
  auto& info = run.info;
  info.result("sigma_ss_slow", r.ss_slow), info.result("sigma_ss_slow_sem", r.ss_slow_sem);
  info.result("sigma_ss_fast", r.ss_fast), info.result("sigma_ss_fast_sem", r.ss_fast_sem);
  info.result("weakening", r.weakening), info.result("weakening_sem", r.weakening_sem);
  info.result("a_minus_b", r.a_minus_b), info.result("a_minus_b_sem", r.a_minus_b_sem);
  info.result("overshoot", r.overshoot), info.result("overshoot_sem", r.overshoot_sem);
  info.result("undershoot", r.undershoot), info.result("undershoot_sem", r.undershoot_sem);
  info.result("overshoot_of_mean", r.mean_fast.excess), info.result("undershoot_of_mean", r.mean_slow.excess);
  info.result("relax_strain_fast", r.mean_fast.relax_strain);
  info.result("relax_strain_slow", r.mean_slow.relax_strain);
  info.write(run.out);  // the figure reads the results
  core::plot("md_ratestep.py", {run.out.string()});
  core::info("md ratestep: sigma_ss " + core::format_short(r.ss_slow) + " at " +
             core::format_short(std::min(spec.rates[0], spec.rates[1])) + " against " +
             core::format_short(r.ss_fast) + " at " + core::format_short(std::max(spec.rates[0], spec.rates[1])) +
             " (weakening " + core::format_short(r.weakening) + " +- " + core::format_short(r.weakening_sem) +
             "), overshoot " + core::format_short(r.overshoot) + " +- " + core::format_short(r.overshoot_sem) +
             ", undershoot " + core::format_short(r.undershoot) + " +- " + core::format_short(r.undershoot_sem) +
             " -> " + run.file("ratestep.csv").string());
}

ProtocolCommand ratestep_command() {
  ProtocolCommand c;
  c.tool = "md ratestep";
  c.defaults = ratestep_toml();
  c.schedule = [](const core::Config& cfg) { return md::rate_step_schedule(ratestep_from_config(cfg)); };
  c.io = md::output_from_config;
  c.outputs = {"ratestep.csv", "ratestep_cycles.csv", "ratestep_mean.csv", "ratestep.png"};
  c.after = analyze;
  return c;
}

}  // namespace

std::pair<std::string, std::string> register_md_ratestep(CLI::App* group) {
  add_protocol_command(group, "ratestep",
                       "Rate steps (the paper's v1_v2): gdot switched between ratestep.rates, cycles superposed "
                       "and averaged: ratestep.csv, ratestep_mean.csv, ratestep_cycles.csv, ratestep.png",
                       ratestep_command, "runs/md-ratestep");
  return {"ratestep", ratestep_toml()};
}

}  // namespace cli
