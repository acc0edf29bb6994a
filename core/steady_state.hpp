// core/steady_state.hpp -- the steady part of a time series: the start-up transient detected
// from the data, then the window's mean, fluctuation, standard error and drift.
//
// The transient is cut by MSER-m (White 1997, "An effective truncation heuristic for bias
// reduction in simulation output"; Hoad, Robinson & Davies 2010 recommend m = 5): the series is
// grouped into batch means b_1..b_k of m samples; the cut d (in batches, at most half of them)
// minimises the marginal standard error MSE(d) = sum_{j>d} (b_j - mean_{j>d} b)^2 / (k - d)^2,
// i.e. it trades the bias of a transient kept against the variance of data thrown away. An
// overshoot at the start of a sheared packing raises the spread of a window that keeps it, so
// the rule drops it; a series already steady gives d near 0.
#pragma once

#include <cstddef>
#include <vector>

namespace core {

//! The first sample of the steady part (a multiple of `batch`), by MSER-batch.
std::size_t mser_truncation(const std::vector<double>& x, std::size_t batch = 5);

struct SteadyWindow {
  std::size_t first = 0;  //!< index of the first sample in the window
  std::size_t count = 0;  //!< samples in the window
  double mean = 0.0;      //!< mean over the window
  double std = 0.0;       //!< fluctuation: standard deviation of the samples
  double sem = 0.0;       //!< standard error of the mean, from `blocks` block averages
  double drift = 0.0;     //!< mean of the second half of the window minus that of the first
  double drift_sem = 0.0; //!< the drift's standard error (the halves' sem combined)
};

//! The window of x from mser_truncation(x, batch) on, with its statistics.
SteadyWindow steady_window(const std::vector<double>& x, std::size_t batch = 5, int blocks = 10);

}  // namespace core
