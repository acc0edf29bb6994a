// layer_stack/band.hpp -- shear-band detection on a slip-rate profile r_i (layer i, periodic).
//
// A layer slides when its (time-averaged) slip rate exceeds `threshold` times the largest
// rate of the profile (threshold 0.5: the full width at half maximum) and exceeds `floor`
// (the drivers pass threshold x the imposed rate gdot, so a window without slip shows no band). The band is the longest
// run of consecutive sliding layers, runs wrapping around N-1 -> 0 included (the stack is
// periodic); width in layers, centre = middle layer of the run, rate = mean rate inside it.
// `clusters` counts the separate runs: 1 for a single contiguous band, many for scattered
// sliding (mean-field coupling).
#pragma once

#include <vector>

namespace layer_stack {

struct Band {
  int width = 0;         //!< layers in the band (0: nothing slides)
  double centre = 0.0;   //!< middle of the band, in [0, N)
  double rate = 0.0;     //!< mean slip rate inside the band
  int sliding = 0;       //!< sliding layers in all runs
  int clusters = 0;      //!< number of separate runs of sliding layers
  double participation = 0.0;  //!< (sum r)^2 / sum r^2: threshold-free effective width
};

//! Detects the band of the profile `rates` (see the header).
Band detect_band(const std::vector<double>& rates, double threshold, double floor = 0.0);

//! The slip-rate profile between two states dt apart: r_i = (x1_i - x0_i) / dt for the n layers
//! (the first n components of a state; the ages follow with age states).
std::vector<double> slip_rates(const std::vector<double>& x1, const std::vector<double>& x0, double dt, int n);

}  // namespace layer_stack
