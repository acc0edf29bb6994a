// events/noise_floor.hpp -- the noise floor of a stress trace, measured from the trace itself.
//
// The floor is the robust spread of the sample-to-sample increments d_i = sigma_i - sigma_{i-1}:
//     floor = 1.4826 * median_i |d_i - median_j d_j|        (the scaled MAD of the increments)
// and the baseline is median_j d_j, the typical increment (the loading per sample of a driven
// trace, the slow decay per sample of a relaxing one). For white noise of standard deviation s
// on sigma the floor is sqrt(2) s, the standard deviation of an increment. A steady drift moves
// the baseline, not the floor; the stress drops are rare outliers of the increments and change
// neither (the MAD tolerates up to half the increments being outliers).
//
// Memory is bounded: at most `capacity` increments are kept. When the buffer is full every
// other one is dropped and from then on only every 2nd (4th, ...) increment is taken, so the
// kept increments are an evenly spaced subsample of the whole trace.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace events {

//! The measured floor and baseline of a trace's increments.
struct NoiseFloor {
  double floor = 0.0;            //!< 1.4826 MAD of the increments (stress units)
  double baseline = 0.0;         //!< median increment (stress units per sample)
  std::uint64_t increments = 0;  //!< increments seen
  std::uint64_t used = 0;        //!< increments the medians were taken over
  std::uint64_t stride = 1;      //!< the subsample's spacing (1: every increment)
};

//! Streams a trace's stress values and measures its noise floor in bounded memory.
class NoiseFloorMeter {
 public:
  //! Keeps at most `capacity` increments (>= 16; the default 2^17 gives the MAD to ~0.3%).
  explicit NoiseFloorMeter(std::size_t capacity = std::size_t(1) << 17);
  //! Takes the next stress value of the trace.
  void add(double sigma);
  //! The floor and baseline of the increments seen so far (zero before two values).
  NoiseFloor result() const;
  //! Increments held now (never more than the capacity).
  std::size_t stored() const { return kept_.size(); }

 private:
  std::size_t capacity_;
  std::vector<double> kept_;
  double last_ = 0.0;
  bool has_last_ = false;
  std::uint64_t seen_ = 0;
  std::uint64_t stride_ = 1;
};

//! The noise floor of a whole trace held in memory (the same numbers as NoiseFloorMeter).
NoiseFloor measure_noise_floor(const std::vector<double>& sigma,
                               std::size_t capacity = std::size_t(1) << 17);

}  // namespace events
