// cli/pt_commands.cpp -- the `agingshear pt` tools (not yet built).
#include "cli/commands.hpp"

namespace cli {

void register_pt(CLI::App& app) {
  (void)app;
}

void demo_steps_pt(std::vector<std::vector<std::string>>& steps, const std::string& out_root) {
  (void)steps;
  (void)out_root;
}

}  // namespace cli
