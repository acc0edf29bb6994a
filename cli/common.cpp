// cli/common.cpp -- options shared by every run subcommand, and the app itself.
#include <iostream>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/plot.hpp"
#include "core/progress.hpp"
#include "core/run_info.hpp"
#include "core/threads.hpp"

namespace cli {

std::shared_ptr<RunOptions> add_run_options(CLI::App* cmd, std::string default_out) {
  auto opt = std::make_shared<RunOptions>();
  opt->out = std::move(default_out);
  cmd->add_option("--config", opt->config_file, "TOML configuration file (keys as in `defaults`)");
  cmd->add_option("--set", opt->sets,
                  "Override one key: --set KEY=VALUE, VALUE a TOML value (repeatable), "
                  "e.g. --set aging.kind=log --set 'pt.rates=[1e-3,1e-2]'")
      ->take_all();
  cmd->add_option("--out", opt->out, "Output directory")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Random seed")->capture_default_str();
  cmd->add_option("--threads", opt->threads, "Threads (0 = all cores); results do not depend on it")
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", opt->quiet, "No progress line or informational output");
  cmd->add_flag("--no-plot", opt->no_plot, "Write the CSV files only, no PNG figures (saves ~2.5 s a run)");
  return opt;
}

core::Config resolve_config(std::string_view defaults_toml, const RunOptions& opt) {
  core::set_quiet(opt.quiet);
  core::set_threads(opt.threads);
  core::set_plots_enabled(!opt.no_plot);
  auto cfg = core::Config::from_defaults(defaults_toml);
  if (!opt.config_file.empty()) cfg.merge_file(opt.config_file);
  for (const auto& s : opt.sets) cfg.set(s);
  core::ensure_directory(opt.out);
  return cfg;
}

RunContext::RunContext(std::string tool, std::string_view defaults_toml, const RunOptions& opt)
    : cfg(resolve_config(defaults_toml, opt)), out(opt.out), info(std::move(tool), cfg, opt.seed, core::threads()) {}

void RunContext::plot(const std::string& script, const std::vector<std::string>& args) const {
  core::plot(script, args);
}

void RunContext::finish(const std::string& message) const {
  info.write(out);
  core::info(message);
}

void add_print_defaults(CLI::App* group, std::string name, std::string defaults_toml,
                        std::vector<std::pair<std::string, std::string>> tools) {
  auto* cmd = group->add_subcommand(
      "defaults", "Print the documented default configuration of `" + name + "` (a valid --config file)" +
                      (tools.empty() ? "" : "; `defaults TOOL` that of one of its tools with its own keys"));
  auto tool = std::make_shared<std::string>();
  if (!tools.empty()) {
    std::string names;
    for (const auto& t : tools) names += (names.empty() ? "" : ", ") + t.first;
    cmd->add_option("tool", *tool, "One of: " + names);
  }
  cmd->callback([text = std::move(defaults_toml), tools = std::move(tools), tool] {
    if (tool->empty()) {
      std::cout << text;
      return;
    }
    for (const auto& t : tools)
      if (t.first == *tool) {
        std::cout << t.second;
        return;
      }
    throw core::Error("defaults: no tool \"" + *tool + "\" here");
  });
}

std::unique_ptr<CLI::App> make_app() {
  auto app = std::make_unique<CLI::App>(
      "agingshear " + core::version() +
      ": sheared granular matter with contact aging, in three tiers\n"
      "  aging  the shared aging laws G(s)\n"
      "  pt     tier 1, the aging Prandtl-Tomlinson model (mean field)\n"
      "  stack  tier 2, a stack of coupled PT interfaces (shear bands)\n"
      "  md     tier 3, molecular dynamics of soft disks with contact aging\n"
      "  events the catalogue of stress drops of any tier's trace\n"
      "  demo   the default demo, written under runs/demo/",
      "agingshear");
  app->set_version_flag("--version", "agingshear " + core::version() + " (git " +
                                          core::git_revision() + ")");
  app->require_subcommand(1);
  register_aging(*app);
  register_pt(*app);
  register_stack(*app);
  register_md(*app);
  register_compare(*app);
  register_events(*app);

  auto* demo = app->add_subcommand("demo", "Run the default demo (every tier's quick look) into --out");
  auto out = std::make_shared<std::string>("runs/demo");
  auto quiet = std::make_shared<bool>(false);
  auto no_plot = std::make_shared<bool>(false);
  demo->add_option("--out", *out, "Output root")->capture_default_str();
  demo->add_flag("--quiet,-q", *quiet, "No progress line");
  demo->add_flag("--no-plot", *no_plot, "CSV files only, no figures");
  demo->callback([out, quiet, no_plot] {
    for (auto args : demo_steps(*out)) {
      if (*quiet) args.push_back("--quiet");
      if (*no_plot) args.push_back("--no-plot");
      std::string line = "agingshear";
      for (const auto& a : args) line += " " + a;
      std::cerr << "demo: " << line << "\n";
      auto step = make_app();
      std::vector<std::string> rev(args.rbegin(), args.rend());  // CLI11 takes them reversed
      step->parse(rev);
    }
    std::cerr << "demo: done, results under " << *out << "/\n";
  });
  return app;
}

}  // namespace cli
