// core/src/plot.cpp -- CSV to PNG through the plots/ scripts.
#include "core/plot.hpp"

#include <sys/wait.h>

#include <cstdlib>

#include "core/progress.hpp"
#include "core/run_info.hpp"

namespace core {
namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

// The interpreter: $AGINGSHEAR_PYTHON, else Debian's /usr/bin/python3 (where
// python3-matplotlib installs), else whatever python3 is on PATH.
std::string python() {
  if (const char* env = std::getenv("AGINGSHEAR_PYTHON")) return env;
  if (std::filesystem::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

// nullptr = usable, otherwise the reason why not.
const char* plotting_unavailable() {
  static int status = -1;
  if (status < 0)
    status = std::system((shell_quote(python()) + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) == 0 ? 0 : 1;
  return status == 0 ? nullptr
                     : "python3 with matplotlib not found (install python3-matplotlib); "
                       "the CSV files are written, the PNG is not";
}

bool g_plots_enabled = true;

}  // namespace

void set_plots_enabled(bool on) { g_plots_enabled = on; }
bool plots_enabled() { return g_plots_enabled; }

std::string plotting_problem() {
  const char* why = plotting_unavailable();
  return why ? why : "";
}

std::filesystem::path plots_dir() {
  if (const char* env = std::getenv("AGINGSHEAR_PLOTS")) return env;
  return source_dir() / "plots";
}

bool plot(const std::string& script, const std::vector<std::string>& args) {
  if (!g_plots_enabled) return false;
  if (const char* why = plotting_unavailable()) {
    static bool warned = false;
    if (!warned) warn(why);
    warned = true;
    return false;
  }
  auto path = plots_dir() / script;
  if (!std::filesystem::exists(path)) {
    warn("plot script '" + path.string() + "' not found; CSV kept, no PNG");
    return false;
  }
  std::string cmd = "MPLBACKEND=Agg ";
  cmd.append(shell_quote(python())).append(" ").append(shell_quote(path.string()));
  for (const auto& a : args) cmd.append(" ").append(shell_quote(a));
  cmd += " </dev/null";
  int rc = std::system(cmd.c_str());
  if (rc != 0) {
    warn("plot script '" + script + "' failed (exit " +
         std::to_string(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1) + "); CSV kept, no PNG");
    return false;
  }
  return true;
}

}  // namespace core
