// layer_stack/drivers.hpp -- the stack's protocols, one header each:
//   run.hpp        a run at one rate: stress statistics, slip-rate profiles, the band
//   flowcurve.hpp  a rate sweep with the lever-rule prediction and its reference curves
//   stop.hpp       the stop-driving (aftershock) protocol
//   config.hpp     their parameters read from a configuration
#pragma once

#include "layer_stack/config.hpp"
#include "layer_stack/flowcurve.hpp"
#include "layer_stack/run.hpp"
#include "layer_stack/stop.hpp"
