// events/src/noise_floor.cpp -- the scaled MAD of a trace's increments, in bounded memory.
#include "events/noise_floor.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace events {
namespace {

// The median of v (reordered in place); v not empty.
double median_of(std::vector<double>& v) {
  const std::size_t n = v.size();
  const auto mid = v.begin() + std::ptrdiff_t(n / 2);
  std::nth_element(v.begin(), mid, v.end());
  const double upper = *mid;
  if (n % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), mid);
  return 0.5 * (lower + upper);
}

}  // namespace

NoiseFloorMeter::NoiseFloorMeter(std::size_t capacity) : capacity_(capacity) {
  if (capacity_ < 16) throw core::Error("noise floor capacity = " + std::to_string(capacity) + " is out of range: must be >= 16");
  kept_.reserve(capacity_);
}

void NoiseFloorMeter::add(double sigma) {
  if (has_last_) {
    const double d = sigma - last_;
    if (seen_ % stride_ == 0) {
      if (kept_.size() == capacity_) {  // thin to every other one, double the spacing
        std::size_t w = 0;
        for (std::size_t r = 0; r < kept_.size(); r += 2) kept_[w++] = kept_[r];
        kept_.resize(w);
        stride_ *= 2;
      }
      if (seen_ % stride_ == 0) kept_.push_back(d);
    }
    ++seen_;
  }
  last_ = sigma;
  has_last_ = true;
}

NoiseFloor NoiseFloorMeter::result() const {
  NoiseFloor nf;
  nf.increments = seen_;
  nf.used = kept_.size();
  nf.stride = stride_;
  if (kept_.empty()) return nf;
  std::vector<double> v = kept_;
  nf.baseline = median_of(v);
  for (double& x : v) x = std::fabs(x - nf.baseline);
  nf.floor = 1.4826 * median_of(v);
  return nf;
}

NoiseFloor measure_noise_floor(const std::vector<double>& sigma, std::size_t capacity) {
  NoiseFloorMeter m(capacity);
  for (double s : sigma) m.add(s);
  return m.result();
}

}  // namespace events
