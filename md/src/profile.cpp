// md/src/profile.cpp -- see md/profile.hpp.
#include "md/profile.hpp"

#include <algorithm>

namespace md {

void VelocityProfile::add(const Particles& p, double ly) {
  const std::size_t nb = sum_.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto k = std::min(nb - 1, static_cast<std::size_t>(p.y[i] / ly * double(nb)));
    sum_[k] += p.vx[i];
    count_[k] += 1.0;
  }
  ++samples_;
}

void VelocityProfile::add(const VelocityProfile& o) {
  for (std::size_t k = 0; k < sum_.size(); ++k) sum_[k] += o.sum_[k], count_[k] += o.count_[k];
  samples_ += o.samples_;
}

std::vector<double> VelocityProfile::mean() const {
  std::vector<double> u(sum_.size(), 0.0);
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = count_[k] > 0.0 ? sum_[k] / count_[k] : 0.0;
  return u;
}

void VelocityProfile::clear() {
  std::fill(sum_.begin(), sum_.end(), 0.0);
  std::fill(count_.begin(), count_.end(), 0.0);
  samples_ = 0;
}

}  // namespace md
