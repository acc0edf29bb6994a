// tests/layer_stack/support.cpp -- see support.hpp.
#include "support.hpp"

#include "core/config.hpp"

namespace layer_stack::test {

StackParams small_stack(int n, double eta, bool aging) {
  auto cfg = core::Config::from_defaults(default_toml());
  cfg.set("stack.layers=" + std::to_string(n));
  cfg.set("stack.coupling=" + std::to_string(eta));
  cfg.set("stack.initial_age=0");
  if (!aging) cfg.set("aging.kind=none");
  return stack_from_config(cfg);
}

}  // namespace layer_stack::test
