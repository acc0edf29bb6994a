// md/profile.hpp -- the mean x velocity in rows across the gap, summed sample by sample.
//
// Row k of n holds the disks with y in [k L_y / n, (k + 1) L_y / n) (that sample's L_y); the
// profile is the mean v_x per row over the samples added (0 for a row no disk visited). With
// md::local_rates and md::band_measures (md/flowcurve.hpp) it gives the band of a window.
#pragma once

#include <cstddef>
#include <vector>

#include "md/particles.hpp"

namespace md {

class VelocityProfile {
 public:
  explicit VelocityProfile(std::size_t rows = 50) : sum_(rows, 0.0), count_(rows, 0.0) {}
  //! Adds the disks of one sample (positions in [0, L_y)).
  void add(const Particles& p, double ly);
  //! Adds the sums of another profile of the same rows.
  void add(const VelocityProfile& other);
  //! Mean v_x per row over the samples added.
  std::vector<double> mean() const;
  void clear();
  std::size_t rows() const { return sum_.size(); }
  std::size_t samples() const { return samples_; }

 private:
  std::vector<double> sum_, count_;
  std::size_t samples_ = 0;
};

}  // namespace md
