// cli/aging_commands.cpp -- `agingshear aging curve`: G(s), G'(s) and int_0^s G to CSV and PNG.
#include <cmath>

#include "aging/aging.hpp"
#include "cli/commands.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/plot.hpp"
#include "core/progress.hpp"
#include "core/run_info.hpp"
#include "core/threads.hpp"

namespace cli {
namespace {

std::string curve_defaults() {
  return aging::default_toml("exp_saturation") + R"(
[curve]
s_max = 1000.0       # largest age s drawn, > 0
points = 400         # number of ages, >= 2 (the first is s = 0)
spacing = "log"      # log | linear: spacing of the ages after s = 0
)";
}

std::vector<double> ages(const core::Config& cfg) {
  const double s_max = cfg.get_double("curve.s_max");
  const auto n = cfg.get_int("curve.points");
  const auto spacing = cfg.get_string("curve.spacing");
  if (!(s_max > 0) || !std::isfinite(s_max))
    throw core::Error("curve.s_max = " + std::to_string(s_max) + " is out of range: must be > 0");
  if (n < 2 || n > 10000000)
    throw core::Error("curve.points = " + std::to_string(n) + " is out of range: must be in [2, 1e7]");
  if (spacing != "log" && spacing != "linear")
    throw core::Error("curve.spacing = \"" + spacing + "\" is unknown: must be log or linear");
  std::vector<double> s(static_cast<std::size_t>(n));
  s[0] = 0.0;
  const double s_min = s_max * 1e-4;
  for (std::int64_t i = 1; i < n; ++i) {
    double f = n > 2 ? double(i - 1) / double(n - 2) : 1.0;
    s[i] = spacing == "log" ? s_min * std::pow(s_max / s_min, f) : s_max * double(i) / double(n - 1);
  }
  return s;
}

// The law of one kind with the configured parameters (for the comparison chart).
aging::Law law_of_kind(core::Config cfg, const std::string& kind) {
  cfg.set("aging.kind=\"" + kind + "\"");
  return aging::from_config(cfg, 1.0).law;
}

void run_curve(const RunOptions& opt, bool compare) {
  RunContext run("aging curve", curve_defaults(), opt);
  const core::Config& cfg = run.cfg;
  auto& info = run.info;
  const auto law = aging::from_config(cfg, 1.0);
  const auto s = ages(cfg);
  const std::filesystem::path& out = run.out;

  core::CsvWriter csv(out / "aging_curve.csv", {"s", "g", "dg_ds", "integral"});
  for (double si : s) csv.row({si, law.value(si), law.derivative(si), law.integral(si)});
  csv.commit();
  info.result("kind", aging::kind_name(law.law));
  info.result("g_at_0", law.value(0.0));
  info.result("g_at_s_max", law.value(s.back()));

  std::vector<std::string> plot_args = {(out / "aging_curve.csv").string(),
                                        (out / "aging_curve.png").string(),
                                        aging::kind_name(law.law)};
  if (compare) {
    const std::vector<std::string> kinds = {"exp_saturation", "log", "bounded_log", "power"};
    std::vector<aging::Law> laws;
    std::vector<std::string> cols = {"s"};
    for (const auto& k : kinds) {
      laws.push_back(law_of_kind(cfg, k));
      cols.push_back("g_" + k);
    }
    core::CsvWriter cmp(out / "aging_compare.csv", cols);
    for (double si : s) {
      std::vector<double> row = {si};
      for (const auto& l : laws) row.push_back(aging::value(l, si));
      cmp.row(row);
    }
    cmp.commit();
    plot_args.push_back((out / "aging_compare.csv").string());
    plot_args.push_back((out / "aging_compare.png").string());
  }
  run.plot("aging_curve.py", plot_args);
  run.finish("aging curve: wrote " + (out / "aging_curve.csv").string());
}

}  // namespace

void register_aging(CLI::App& app) {
  auto* group = app.add_subcommand("aging", "The shared aging laws G(s)");
  group->require_subcommand(1);
  auto* curve = group->add_subcommand(
      "curve", "Write G(s), G'(s) and int_0^s G to aging_curve.csv and draw aging_curve.png");
  auto opt = add_run_options(curve, "runs/aging-curve");
  auto compare = std::make_shared<bool>(false);
  curve->add_flag("--compare", *compare,
                  "Also draw every aging law with the configured parameters on one chart "
                  "(aging_compare.csv, aging_compare.png)");
  curve->callback([opt, compare] { run_curve(*opt, *compare); });
  add_print_defaults(group, "aging curve", curve_defaults());
}

}  // namespace cli
