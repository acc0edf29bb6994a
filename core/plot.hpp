// core/plot.hpp -- the one way tools turn CSV into PNG.
//
// A figure is drawn by a Python script in plots/ (matplotlib, Agg backend) from CSV files the
// run has already written. If python3 or matplotlib is missing, or the script fails, plot()
// prints a warning and returns false: the run still succeeds and its CSV files stay.
// The plots directory is found from $AGINGSHEAR_PLOTS, else the source tree the binary was
// built from.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace core {

//! Runs `python3 plots/<script> args...`; returns true if the script succeeded. Returns false
//! at once, silently, while figures are switched off (--no-plot).
bool plot(const std::string& script, const std::vector<std::string>& args);
//! Switches figures on or off for the process (every run command's --no-plot).
void set_plots_enabled(bool on);
bool plots_enabled();
//! Empty when python3 with matplotlib can draw, otherwise why not (for tools whose output is a
//! figure and must refuse before writing anything, such as md movie).
std::string plotting_problem();
//! The plots directory in use.
std::filesystem::path plots_dir();

}  // namespace core
