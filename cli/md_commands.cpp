// cli/md_commands.cpp -- the `agingshear md` tools (not yet built).
#include "cli/commands.hpp"

namespace cli {

void register_md(CLI::App& app) {
  (void)app;
}

void demo_steps_md(std::vector<std::vector<std::string>>& steps, const std::string& out_root) {
  (void)steps;
  (void)out_root;
}

}  // namespace cli
