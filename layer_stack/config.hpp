// layer_stack/config.hpp -- the drivers' parameters read from a configuration (the keys of
// [stack] in default_toml(), stack.hpp), each validated before it is returned.
#pragma once

#include "layer_stack/flowcurve.hpp"
#include "layer_stack/run.hpp"
#include "layer_stack/solvers.hpp"
#include "layer_stack/stop.hpp"

namespace core {
class Config;
}

namespace layer_stack {

SolverParams solver_from_config(const core::Config& cfg);
RunParams run_from_config(const core::Config& cfg);
FlowCurveParams flowcurve_from_config(const core::Config& cfg);
StopParams stop_from_config(const core::Config& cfg);

}  // namespace layer_stack
