// layer_stack/observer.hpp -- what a run of the stack hands out, and when (tier 1's design,
// pt_model/solver.hpp: a solver runs to its limits and reports to an Observer).
//
// Integrator::run advances through the frames and samples of RunLimits and hands each, and every
// well crossing on the way, to an Observer; the drivers' observers (and BandMeter, band.hpp) keep
// what they need. Models and solvers never open files.
#pragma once

#include <limits>
#include <vector>

#include "layer_stack/stack.hpp"

namespace layer_stack {

//! The state at one sample time: x is the integrator's state (the layers' x_i, then the ages).
struct Sample {
  double t = 0.0;
  const std::vector<double>& x;
};

//! One frame: the slip-rate profile r_i (band.hpp's slip_rates) over the frame that ends at t.
struct Frame {
  double t = 0.0;
  const std::vector<double>& rates;
};

//! Receives what a run produces.
class Observer {
 public:
  virtual ~Observer() = default;
  //! A layer entered a neighbouring well (the model has crossed; the state is at c.t).
  virtual void on_crossing(const Crossing&) {}
  virtual void on_frame(const Frame&) {}
  virtual void on_sample(const Sample&) {}
};

//! What a run measures, from `start` over `span`: `samples` samples at start + span (k + 1) /
//! samples, k = 0 .. samples - 1, and `frames` frames of length span / frames, frame f ending at
//! start + f span / frames (the last at `end` when that is given: the run's exact end when span
//! was computed from it). A frame that ends with a sample comes first.
struct RunLimits {
  double start = 0.0;
  double span = 0.0;
  int samples = 1;
  int frames = 0;
  double end = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace layer_stack
