// cli/compare_commands.cpp -- the `agingshear compare` tools (not yet built).
#include "cli/commands.hpp"

namespace cli {

void register_compare(CLI::App& app) {
  (void)app;
}

}  // namespace cli
