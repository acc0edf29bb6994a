// cli/pt_commands.cpp -- the `agingshear pt` tools: flowcurve, trace, workprecision, defaults.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "cli/commands.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/progress.hpp"
#include "core/run_info.hpp"
#include "core/threads.hpp"
#include "pt_model/drivers.hpp"
#include "pt_model/params.hpp"
#include "pt_model/workprecision.hpp"

namespace cli {
namespace {

using core::format_short;

const std::vector<std::string> kFlowColumns = {"rate", "sigma_mean", "sigma_std", "sigma_sem", "dwell_mean", "wells",
                                               "sigma_exit_mean", "sigma_exit_max", "time", "steps", "cpu_seconds"};

std::vector<double> flow_row(const pt::FlowCurvePoint& p) {
  return {p.rate, p.sigma_mean, p.sigma_std, p.sigma_sem, p.dwell_mean, double(p.wells), p.sigma_exit_mean,
          p.sigma_exit_max, p.time, double(p.steps), p.cpu_seconds};
}

void write_flowcurve(const std::filesystem::path& path, const pt::FlowCurve& fc) {
  core::CsvWriter csv(path, kFlowColumns);
  for (const auto& p : fc.points) csv.row(flow_row(p));
  csv.commit();
}

// The rates added around the reentrant minimum: flowcurve.csv's columns plus the round, by rate.
void write_minimum(const std::filesystem::path& path, const pt::RefinedMinimum& m) {
  auto cols = kFlowColumns;
  cols.push_back("round");
  core::CsvWriter csv(path, cols);
  std::vector<std::size_t> order(m.added.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return m.added[a].rate < m.added[b].rate; });
  for (auto i : order) {
    auto row = flow_row(m.added[i]);
    row.push_back(double(m.added_round[i]));
    csv.row(row);
  }
  csv.commit();
}

nlohmann::json fit_json(const pt::LinearFit& f) {
  return {{"ok", f.ok}, {"sigma_c", f.sigma_c}, {"C", f.C}, {"r2", f.r2}, {"points", f.points}};
}

nlohmann::json min_json(const pt::ReentrantMinimum& m) {
  return {{"reentrant", m.reentrant}, {"rate", m.rate}, {"sigma", m.sigma}, {"depth", m.depth}};
}

nlohmann::json refined_json(const pt::RefinedMinimum& m, const pt::FlowCurveParams& sweep) {
  auto j = min_json(m.coarse);
  j["coarse"] = min_json(m.coarse);
  j["refined"] = m.refined;
  if (!m.refined) return j;
  j["rate"] = m.rate;
  j["rate_err"] = m.rate_err;
  j["rate_lo"] = m.rate_lo;
  j["rate_hi"] = m.rate_hi;
  j["sigma"] = m.sigma;
  j["sigma_err"] = m.sigma_err;
  j["depth"] = m.depth;
  j["converged"] = m.converged;
  j["rounds"] = m.rounds;
  j["rates_added"] = m.added.size();
  j["spacing_log10"] = m.spacing;
  j["flat_width_log10"] = std::isfinite(m.flat_width) ? nlohmann::json(m.flat_width) : nlohmann::json(nullptr);
  j["criterion"] =
      "vertex of the parabola in log10 rate through the lowest point and its neighbours; sigma_err from their "
      "sigma_sem; log-rate error max(h/2, sqrt(sigma_err/a)); converged when the spacing h <= max(log10(1 + " +
      format_short(sweep.refine_rate_tol, 6) +
      "), sqrt(sigma_err/a)) and the last round moved the estimate less than its errors (or sigma by < " +
      format_short(sweep.refine_sigma_tol, 6) + " relative)";
  j["cpu_seconds"] = m.cpu_seconds;
  return j;
}

void run_flowcurve(const RunOptions& opt) {
  RunContext run("pt flowcurve", pt::default_toml(), opt);
  const core::Config& cfg = run.cfg;
  auto& info = run.info;
  const auto model = pt::model_from_config(cfg);
  const auto solver = pt::solver_from_config(cfg);
  const auto sweep = pt::flowcurve_from_config(cfg);
  const std::filesystem::path& out = run.out;
  const core::RandomStream root(opt.seed);
  const bool aged = !model.aging.is_constant();
  const bool reference = sweep.reference && aged;
  const double tasks = double(sweep.rates.size() * std::size_t(sweep.seeds)) * (reference ? 2.0 : 1.0);
  core::Progress progress("pt flowcurve", tasks, opt.quiet, " tasks");
  auto tick = [&] { progress.add(1.0); };

  std::shared_ptr<pt::AgingPropagator> table;  // the exact solver's table, shared with the refinement
  if (solver.kind == pt::SolverKind::exact && model.landscape.kind == pt::LandscapeKind::parabolic)
    table = pt::make_propagator(model.aging, model.k0);
  const auto fc = pt::flow_curve(model, solver, sweep, root, tick, table);
  write_flowcurve(out / "flowcurve.csv", fc);
  pt::FlowCurve ref;
  if (reference) {
    auto plain = model;
    plain.aging.law = aging::Constant{1.0};
    plain.aging.frozen = false;
    ref = pt::flow_curve(plain, solver, sweep, root, tick);
    write_flowcurve(out / "flowcurve_noaging.csv", ref);
  }
  progress.finish();
  const auto& linear = reference ? ref : fc;
  // the linear law is the non-aging one: fit only a curve without aging
  const auto fit = (reference || !aged) ? pt::fit_linear(linear, sweep.fit_rate_max) : pt::LinearFit{};
  const auto w_refine = std::chrono::steady_clock::now();
  const auto mn = pt::refine_minimum(model, solver, sweep, root, fc, table);
  const double refine_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w_refine).count();
  if (mn.refined) write_minimum(out / "minimum.csv", mn);
  info.result("aging_kind", fc.aging_kind);
  info.result("solver", pt::to_string(solver.kind));
  info.result("fit_noaging", fit_json(fit));
  auto mj = refined_json(mn, sweep);
  if (mn.refined) mj["wall_seconds"] = refine_wall;
  info.result("minimum", mj);
  if (reference) info.result("minimum_noaging", min_json(pt::find_minimum(ref)));
  const double cpu = fc.cpu_seconds + ref.cpu_seconds + mn.cpu_seconds;
  const double wells = double(fc.wells_total + ref.wells_total + mn.wells_total);
  info.result("cpu_seconds", cpu);
  info.result("wells_total", wells);
  info.result("wells_per_cpu_second", wells / std::max(cpu, 1e-9));

  std::vector<std::string> args = {(out / "flowcurve.csv").string(), (out / "flowcurve.png").string(),
                                   reference ? (out / "flowcurve_noaging.csv").string() : std::string("-"),
                                   fc.aging_kind};
  if (fit.ok) {
    args.push_back("--fit");
    args.push_back(format_short(fit.sigma_c, 6));
    args.push_back(format_short(fit.C, 6));
  }
  if (mn.reentrant) {
    args.push_back("--minimum");
    args.push_back(mn.refined ? (out / "minimum.csv").string() : std::string("-"));
    for (double v : {mn.rate, mn.rate_lo, mn.rate_hi, mn.sigma, mn.sigma_err}) args.push_back(format_short(v, 6));
    args.push_back(mn.refined ? (mn.converged ? "converged" : "not-converged") : "coarse");
  }
  run.plot("pt_flowcurve.py", args);
  run.finish("pt flowcurve: wrote " + run.file("flowcurve.csv").string() +
             (reference ? " and flowcurve_noaging.csv" : std::string()));
  if (fit.ok)
    core::info("pt flowcurve: without aging gdot = C (sigma - sigma_c), sigma_c = " + format_short(fit.sigma_c, 6) +
               ", C = " + format_short(fit.C, 6) + " (r2 = " + format_short(fit.r2, 6) + ", " +
               std::to_string(fit.points) + " rates <= " + format_short(sweep.fit_rate_max, 6) + ")");
  if (mn.reentrant && mn.refined)
    core::info("pt flowcurve: reentrant, minimum sigma = " + format_short(mn.sigma) + " +- " +
               format_short(mn.sigma_err, 2) + " at gdot = " + format_short(mn.rate) + " +- " +
               format_short(mn.rate_err, 2) + " (" + format_short(mn.rate_lo) + " .. " + format_short(mn.rate_hi) +
               "), depth " + format_short(mn.depth) + "; " + (mn.converged ? "converged" : "NOT converged") +
               " in " + std::to_string(mn.rounds) + " rounds, " + std::to_string(mn.added.size()) +
               " rates added (minimum.csv, " + format_short(refine_wall, 2) + " s); the given rates alone: " +
               format_short(mn.coarse.sigma) + " at " + format_short(mn.coarse.rate));
  else if (mn.reentrant)
    core::info("pt flowcurve: reentrant, minimum sigma = " + format_short(mn.sigma, 6) + " at gdot = " +
               format_short(mn.rate, 6) + ", depth " + format_short(mn.depth, 6) +
               " (on the given rates only: pt.refine_minimum = false)");
  else
    core::info("pt flowcurve: not reentrant (lowest sigma at gdot = " + format_short(mn.rate, 6) + ")");
  core::info("pt flowcurve: " + format_short(wells, 6) + " wells in " + format_short(cpu, 6) + " CPU s (" +
             format_short(wells / std::max(cpu, 1e-9), 6) + " wells/s, solver " + pt::to_string(solver.kind) + ")");
}

void write_trace(const std::filesystem::path& path, const std::vector<pt::Sample>& s) {
  core::CsvWriter csv(path, {"t", "x", "sigma", "g", "well"});
  for (const auto& v : s) csv.row({v.t, v.x, v.sigma, v.g, double(v.well)});
  csv.commit();
}

void run_trace(const RunOptions& opt) {
  RunContext run("pt trace", pt::default_toml(), opt);
  const core::Config& cfg = run.cfg;
  const auto model = pt::model_from_config(cfg);
  const auto solver = pt::solver_from_config(cfg);
  const auto tp = pt::trace_from_config(cfg);
  const std::filesystem::path& out = run.out;
  const core::RandomStream land = core::RandomStream(opt.seed).split(0);
  auto plain = model;
  plain.aging.law = aging::Constant{1.0};
  plain.aging.frozen = false;
  const std::size_t n = tp.rates.size();
  std::vector<std::vector<pt::Sample>> traces(2 * n);
  core::parallel_for(2 * n, [&](std::size_t i) {
    traces[i] = pt::trace(i % 2 == 0 ? model : plain, solver, tp.rates[i / 2], tp, land);
  });
  std::vector<std::string> args = {(out / "trace.png").string()};
  nlohmann::json files = nlohmann::json::array();
  for (std::size_t r = 0; r < n; ++r) {
    for (int a = 0; a < 2; ++a) {
      const std::string name = "trace_" + std::to_string(r) + (a == 0 ? "_aging" : "_noaging") + ".csv";
      write_trace(out / name, traces[2 * r + std::size_t(a)]);
      args.push_back((out / name).string());
      args.push_back(format_short(tp.rates[r], 6));
      args.push_back(a == 0 ? "aging" : "none");
      files.push_back({{"file", name}, {"rate", tp.rates[r]}, {"aging", a == 0}});
    }
  }
  write_trace(out / "trace.csv", traces[0]);
  run.info.result("traces", files);
  run.plot("pt_trace.py", args);
  run.finish("pt trace: wrote " + run.file("trace.csv").string() + " and " + std::to_string(2 * n) + " traces");
}

std::string workprecision_defaults() {
  return pt::default_toml() + R"(
[workprecision]
# Work-precision: every solver on one landscape at `rate`, error of sigma_mean against exact.
rate = 0.01
transient_wells = 20
wells = 200
rtols = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12]   # cvode, gsl
dts = [0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001]                  # rk4, euler
# Stability map: largest stable step of rk4 and euler against Gmax and k0.
map_gmax = [1.0, 2.0, 4.0, 8.0, 16.0]
map_k0 = [0.1, 0.3, 1.0, 3.0]
map_rate = 0.01
map_wells = 20
)";
}

void run_workprecision(const RunOptions& opt) {
  RunContext run("pt workprecision", workprecision_defaults(), opt);
  const core::Config& cfg = run.cfg;
  auto& info = run.info;
  const auto model = pt::model_from_config(cfg);
  pt::WorkPrecisionParams wp;
  wp.rate = cfg.get_double("workprecision.rate");
  wp.transient_wells = cfg.get_int("workprecision.transient_wells");
  wp.wells = cfg.get_int("workprecision.wells");
  wp.rtols = cfg.get_doubles("workprecision.rtols");
  wp.dts = cfg.get_doubles("workprecision.dts");
  if (!(wp.rate > 0))
    throw core::Error("workprecision.rate = " + format_short(wp.rate, 6) + " is out of range: must be > 0");
  if (wp.wells < 1) throw core::Error("workprecision.wells must be >= 1");
  const std::filesystem::path& out = run.out;
  const core::RandomStream land = core::RandomStream(opt.seed).split(0);
  core::info("pt workprecision: " + std::to_string(2 * (wp.rtols.size() + wp.dts.size()) + 1) + " runs at gdot = " +
             format_short(wp.rate, 6) + " (one thread)");
  const auto rows = pt::work_precision(model, wp, land);
  core::CsvWriter csv(out / "pt_work_precision.csv", {"solver", "setting", "sigma_mean", "rel_error", "cpu_seconds",
                                                       "wells", "wells_per_second", "steps", "status"});
  nlohmann::json speed = nlohmann::json::object();
  for (const auto& r : rows) {
    std::string status = r.status;
    for (auto& ch : status)
      if (ch == ',' || ch == '\n') ch = ';';
    csv.row_text({r.solver, core::format_double(r.setting), core::format_double(r.sigma_mean),
                  core::format_double(r.rel_error), core::format_double(r.cpu_seconds), std::to_string(r.wells),
                  core::format_double(r.wells_per_second), std::to_string(r.steps), status == "ok" ? "ok" : "\"" + status + "\""});
    if (r.status == "ok") speed[r.solver + "_" + format_short(r.setting, 6)] = r.wells_per_second;
  }
  csv.commit();
  info.result("wells_per_second", speed);

  const auto gm = cfg.get_doubles("workprecision.map_gmax");
  const auto k0 = cfg.get_doubles("workprecision.map_k0");
  const auto map = pt::stability_map(model, gm, k0, cfg.get_double("workprecision.map_rate"),
                                     cfg.get_int("workprecision.map_wells"), land);
  core::CsvWriter ms(out / "pt_stability_map.csv", {"solver", "gmax", "k0", "dt_measured", "dt_theory"});
  for (const auto& r : map)
    ms.row_text({r.solver, core::format_double(r.gmax), core::format_double(r.k0), core::format_double(r.dt_measured),
                 core::format_double(r.dt_theory)});
  ms.commit();
  run.plot("pt_work_precision.py", {(out / "pt_work_precision.csv").string(), (out / "pt_work_precision.png").string(),
                                    (out / "pt_stability_map.csv").string(), (out / "pt_stability_map.png").string()});
  run.finish("pt workprecision: wrote pt_work_precision.csv and pt_stability_map.csv in " + out.string());
}

}  // namespace

void register_pt(CLI::App& app) {
  auto* group = app.add_subcommand("pt", "Tier 1: the aging Prandtl-Tomlinson model");
  group->require_subcommand(1);
  auto* fc = group->add_subcommand(
      "flowcurve", "Steady-state flow curve (flowcurve.csv, flowcurve_noaging.csv, flowcurve.png), fit of "
                   "sigma_c and C without aging, reentrant minimum");
  auto fo = add_run_options(fc, "runs/pt-flowcurve");
  fc->callback([fo] { run_flowcurve(*fo); });
  auto* tr = group->add_subcommand("trace", "sigma(t) at pt.trace_rates with and without aging (trace_*.csv, trace.png)");
  auto to = add_run_options(tr, "runs/pt-trace");
  tr->callback([to] { run_trace(*to); });
  auto* wp = group->add_subcommand(
      "workprecision", "Work-precision of every solver and the stability map of rk4/euler (pt_work_precision.csv, "
                       "pt_stability_map.csv and PNGs)");
  auto wo = add_run_options(wp, "bench/results");
  wp->callback([wo] { run_workprecision(*wo); });
  add_print_defaults(group, "pt flowcurve / pt trace", pt::default_toml());
}

void demo_steps_pt(std::vector<std::vector<std::string>>& steps, const std::string& out_root) {
  // The reentrant flow curve with and without aging (13 rates, 1e-5 .. 10; the rate grid refined
  // around its minimum, pt.refine_minimum), then sigma(t).
  steps.push_back({"pt", "flowcurve", "--out", out_root + "/pt-flowcurve", "--set", "pt.wells=1000", "--set",
                   "pt.seeds=2"});
  steps.push_back({"pt", "trace", "--out", out_root + "/pt-trace"});
}

}  // namespace cli
