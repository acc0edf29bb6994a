// cli/commands.hpp -- how a tier plugs its tools into the `agingshear` command.
//
// Each tier has one file here (aging_commands.cpp, pt_commands.cpp, ...) that defines its
// register_* function: it adds a subcommand group to the app, with one subcommand per tool.
// Every run subcommand takes the common options of add_run_options() and builds its
// configuration with resolve_config(). The CLI stays thin: it reads configuration, builds the
// tier's validated parameter structs, calls the tier's driver and writes files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/config.hpp"
#include "core/run_info.hpp"

namespace cli {

//! The options every run subcommand takes.
struct RunOptions {
  std::string config_file;          //!< --config FILE.toml
  std::vector<std::string> sets;    //!< --set KEY=VALUE (repeatable)
  std::string out;                  //!< --out DIR
  std::uint64_t seed = 1;           //!< --seed N
  int threads = 0;                  //!< --threads N (0 = all cores)
  bool quiet = false;               //!< --quiet
  bool no_plot = false;             //!< --no-plot: CSV only, no figures
};

//! Adds --config, --set, --out (default `default_out`), --seed, --threads, --quiet, --no-plot
//! to `cmd`.
std::shared_ptr<RunOptions> add_run_options(CLI::App* cmd, std::string default_out);

//! Defaults text -> file -> --set overrides, validated. Also applies --threads, --quiet and
//! --no-plot, and creates the output directory.
core::Config resolve_config(std::string_view defaults_toml, const RunOptions& opt);

//! What every run command does around its work, once: the resolved configuration (defaults,
//! --config, --set; --threads, --quiet, --no-plot applied; the output folder created), its
//! run.json (RunInfo, written by finish()), the files' folder and the figures.
struct RunContext {
  RunContext(std::string tool, std::string_view defaults_toml, const RunOptions& opt);
  core::Config cfg;
  std::filesystem::path out;
  core::RunInfo info;
  //! A file of the run's folder.
  std::filesystem::path file(const std::string& name) const { return out / name; }
  //! Draws plots/<script> (nothing with --no-plot; a warning if matplotlib is missing).
  void plot(const std::string& script, const std::vector<std::string>& args) const;
  //! Writes run.json and prints the closing line (unless --quiet).
  void finish(const std::string& message) const;
};

//! Adds a `defaults` subcommand to a tool that prints its documented default configuration.
//! With `tools` (name, text): `defaults NAME` prints that tool's text instead.
void add_print_defaults(CLI::App* group, std::string name, std::string defaults_toml,
                        std::vector<std::pair<std::string, std::string>> tools = {});

void register_aging(CLI::App& app);
void register_pt(CLI::App& app);
void register_stack(CLI::App& app);
void register_md(CLI::App& app);
void register_md_flowcurve(CLI::App* md_group);
void register_md_ratemap(CLI::App* md_group);
//! The md protocol commands; each returns (its name, its defaults text) for `md defaults NAME`.
std::pair<std::string, std::string> register_md_ratestep(CLI::App* md_group);
std::vector<std::pair<std::string, std::string>> register_md_slow_drive(CLI::App* md_group);  // heal, stickslip
std::pair<std::string, std::string> register_md_stop(CLI::App* md_group);
void register_md_movie(CLI::App* md_group);
void register_compare(CLI::App& app);
void register_events(CLI::App& app);

//! The demo: a list of agingshear command lines run in order, each writing under runs/demo/.
//! Each tier appends its own steps in its demo_steps_* function.
std::vector<std::vector<std::string>> demo_steps(const std::string& out_root);
void demo_steps_pt(std::vector<std::vector<std::string>>& steps, const std::string& out_root);
void demo_steps_stack(std::vector<std::vector<std::string>>& steps, const std::string& out_root);
void demo_steps_md(std::vector<std::vector<std::string>>& steps, const std::string& out_root);

//! Builds the full application (used by main and by the demo to run each step).
std::unique_ptr<CLI::App> make_app();

}  // namespace cli
