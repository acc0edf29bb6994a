// cli/demo.cpp -- the default demo: the steps of every tier, in order.
#include "cli/commands.hpp"

namespace cli {

std::vector<std::vector<std::string>> demo_steps(const std::string& out_root) {
  std::vector<std::vector<std::string>> steps;
  // The aging laws side by side: what a teacher shows first.
  steps.push_back({"aging", "curve", "--out", out_root + "/aging", "--compare", "--set",
                   "curve.s_max=1e5"});
  demo_steps_pt(steps, out_root);
  demo_steps_stack(steps, out_root);
  demo_steps_md(steps, out_root);
  return steps;
}

}  // namespace cli
