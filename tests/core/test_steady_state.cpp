// tests/core/test_steady_state.cpp -- the steady window of a time series (MSER cut, drift).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.hpp"
#include "core/steady_state.hpp"

// The transient cut: an exponential overshoot on noise is cut near its end; a stationary series
// keeps nearly all of its samples; a linear trend shows as the drift between the halves.
TEST(SteadyState, MserCutsTheOvershoot) {
  core::RandomStream rng(5);
  std::vector<double> x(2000), flat(2000), trend(2000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double noise = 0.05 * rng.normal();
    x[i] = 1.0 + 2.0 * std::exp(-double(i) / 60.0) + noise;
    flat[i] = 1.0 + noise;
    trend[i] = 1.0 + 1e-4 * double(i) + noise;
  }
  const std::size_t cut = core::mser_truncation(x);
  EXPECT_GT(cut, 150u);  // the overshoot is 2 e^{-i/60}: below the noise after about 220 samples
  EXPECT_LT(cut, 600u);
  EXPECT_LT(core::mser_truncation(flat), 200u);
  const auto w = core::steady_window(x);
  EXPECT_NEAR(w.mean, 1.0, 0.01);
  EXPECT_NEAR(w.drift, 0.0, 4.0 * w.drift_sem + 1e-3);
  const auto t = core::steady_window(trend);
  EXPECT_NEAR(t.drift, 1e-4 * double(t.count) / 2.0, 4.0 * t.drift_sem);
  EXPECT_GT(t.drift, 3.0 * t.drift_sem);
}
