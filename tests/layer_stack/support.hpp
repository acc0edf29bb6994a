// tests/layer_stack/support.hpp -- what the tier-2 tests share: the stack's headers and a small
// stack built from the documented defaults.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/rng.hpp"
#include "layer_stack/band.hpp"
#include "layer_stack/drivers.hpp"
#include "layer_stack/solvers.hpp"
#include "layer_stack/stack.hpp"

namespace layer_stack::test {

//! The default stack with n layers, viscous coupling eta, fresh wells (initial_age = 0), and
//! exp_saturation aging (or none).
StackParams small_stack(int n, double eta, bool aging = true);

}  // namespace layer_stack::test

namespace ls = layer_stack;
using namespace layer_stack::test;
