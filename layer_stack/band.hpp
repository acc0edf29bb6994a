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

#include "layer_stack/observer.hpp"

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

//! The band measurement of a run, as an observer (Integrator::run): at every frame, the band of
//! the mean profile of the last `window` frames (detect_band with `threshold` and `floor`), kept
//! with the frame's end time and, with keep_profiles, the frame's own profile.
class BandMeter : public Observer {
 public:
  BandMeter(int window, double threshold, double floor, bool keep_profiles);
  void on_frame(const Frame& f) override;

  std::vector<double> frame_t;                //!< frame ends
  std::vector<Band> frame_bands;              //!< per frame: band of the last `window` frames
  std::vector<std::vector<double>> profiles;  //!< per frame: its slip rates (with keep_profiles)

  //! Width, rate, sliding and clusters averaged over the frames whose window is full: the band
  //! as it is at each moment, even when it moves.
  struct Average {
    double width = 0.0, rate = 0.0, sliding = 0.0, clusters = 0.0;
  };
  Average average() const;

 private:
  int window_;
  double threshold_, floor_;
  bool keep_;
  std::vector<std::vector<double>> recent_;  // the last `window` profiles
};

}  // namespace layer_stack
