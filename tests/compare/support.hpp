// tests/compare/support.hpp -- synthetic flow curves for the compare tests.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "compare/compare.hpp"
#include "core/rng.hpp"

namespace compare_test {

//! A curve sigma(gdot) at log-spaced rates lo..hi (n of them), sem = rel_sem |sigma| + abs_sem, and,
//! when `noise` is set, sigma drawn within that sem.
inline compare::FlowCurve synthetic(const std::function<double(double)>& f, double lo, double hi, int n,
                                    double rel_sem, double abs_sem, core::RandomStream* noise = nullptr) {
  compare::FlowCurve c;
  for (int i = 0; i < n; ++i) {
    const double g = lo * std::pow(hi / lo, double(i) / (n - 1));
    const double s = f(g), e = rel_sem * std::abs(s) + abs_sem;
    c.rate.push_back(g);
    c.sigma.push_back(noise ? s + e * noise->normal() : s);
    c.sem.push_back(e);
    c.std.push_back(10 * e);
  }
  return c;
}

//! A reentrant curve in log rate x: falling as 1 - 0.4 x below x = 0, rising as 1 + 0.8 x^2 + 0.5 x above
//! (its minimum at gdot = 1, sigma = 1).
inline double reentrant(double g) {
  const double x = std::log10(g);
  return x < 0 ? 1.0 - 0.4 * x : 1.0 + 0.8 * x * x + 0.5 * x;
}

}  // namespace compare_test
