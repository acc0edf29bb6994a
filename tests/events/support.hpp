// tests/events/support.hpp -- synthetic traces with known stress drops.
#pragma once

#include <cmath>
#include <vector>

#include "core/rng.hpp"
#include "events/catalogue.hpp"

namespace events_test {

//! A known drop of a synthetic trace: at sample `at` the stress falls by `drop` over `over` samples.
struct KnownDrop {
  std::size_t at;
  double drop;
  std::size_t over = 1;
};

//! Stick-slip: loading at `rate` per sample, a drop of `drop` every `period` samples (the first at
//! period - 1), white noise of standard deviation `noise`; dt = 1.
inline std::vector<events::Sample> sawtooth(std::size_t n, std::size_t period, double rate, double drop, double noise,
                                            std::uint64_t seed, std::vector<KnownDrop>* known = nullptr) {
  core::RandomStream rng(seed);
  std::vector<events::Sample> s(n);
  double clean = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) clean += (i % period == 0) ? -drop : rate;
    if (i > 0 && i % period == 0 && known) known->push_back({i, drop, 1});
    s[i].t = double(i);
    s[i].sigma = clean + noise * rng.normal();
  }
  return s;
}

//! Logarithmic relaxation sigma = s0 - a ln(1 + t / tau) plus white noise and the given abrupt drops.
inline std::vector<events::Sample> log_decay(std::size_t n, double s0, double a, double tau, double noise,
                                             const std::vector<KnownDrop>& drops, std::uint64_t seed) {
  core::RandomStream rng(seed);
  std::vector<events::Sample> s(n);
  double offset = 0.0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k < drops.size() && i >= drops[k].at + drops[k].over) offset += drops[k++].drop;
    double partial = 0.0;
    if (k < drops.size() && i >= drops[k].at)
      partial = drops[k].drop * double(i - drops[k].at + 1) / double(drops[k].over);
    s[i].t = double(i);
    s[i].sigma = s0 - a * std::log1p(double(i) / tau) - offset - partial + noise * rng.normal();
  }
  return s;
}

//! Pure white noise around 1.
inline std::vector<events::Sample> white(std::size_t n, double noise, std::uint64_t seed) {
  core::RandomStream rng(seed);
  std::vector<events::Sample> s(n);
  for (std::size_t i = 0; i < n; ++i) s[i] = {double(i), 1.0 + noise * rng.normal()};
  return s;
}

inline std::vector<double> sigmas(const std::vector<events::Sample>& s) {
  std::vector<double> v;
  v.reserve(s.size());
  for (const auto& x : s) v.push_back(x.sigma);
  return v;
}

}  // namespace events_test
