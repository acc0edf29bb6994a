// cli/stack_commands.cpp -- the `agingshear stack` tools (not yet built).
#include "cli/commands.hpp"

namespace cli {

void register_stack(CLI::App& app) {
  (void)app;
}

void demo_steps_stack(std::vector<std::vector<std::string>>& steps, const std::string& out_root) {
  (void)steps;
  (void)out_root;
}

}  // namespace cli
