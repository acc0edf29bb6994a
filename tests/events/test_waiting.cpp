// tests/events/test_waiting.cpp -- waiting times: the CV and its error on known processes.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.hpp"
#include "events/waiting.hpp"

TEST(EventsWaiting, PoissonCvIsOneWithinTwoSigma) {
  core::RandomStream rng(41);
  int inside = 0;
  double mean_err = 0.0;
  for (int d = 0; d < 200; ++d) {
    std::vector<double> t{0.0};
    for (int i = 0; i < 500; ++i) t.push_back(t.back() - 2.0 * std::log(1.0 - rng.uniform()));
    const auto w = events::waiting_stats(t);
    ASSERT_EQ(w.n, 500u);
    mean_err += w.cv_err / 200.0;
    inside += std::fabs(w.cv - 1.0) <= 2.0 * w.cv_err;
  }
  EXPECT_GE(inside, 170) << inside / 2.0 << " %";
  EXPECT_NEAR(mean_err, 1.0 / std::sqrt(500.0), 0.005);  // the delta method's 1 / sqrt(n), from noisy moments
}

TEST(EventsWaiting, PeriodicIsNearZeroAndBurstyAboveOne) {
  core::RandomStream rng(43);
  std::vector<double> per, bur{0.0};
  for (int i = 0; i < 300; ++i) per.push_back(10.0 * i + 0.1 * rng.normal());
  const auto wp = events::waiting_stats(per);
  EXPECT_NEAR(wp.cv, 0.1 * std::sqrt(2.0) / 10.0, 0.005);
  EXPECT_LT(wp.cv_err, 0.002);
  for (int i = 0; i < 300; ++i)  // clusters: 10 quick events, then a long pause
    bur.push_back(bur.back() + (i % 10 == 0 ? 100.0 : 0.5) * -std::log(1.0 - rng.uniform()));
  const auto wb = events::waiting_stats(bur);
  EXPECT_GT(wb.cv, 1.0 + 3.0 * wb.cv_err);
  EXPECT_FALSE(std::isfinite(events::waiting_stats({1.0, 2.0, 3.0}).cv));
}

TEST(EventsWaiting, LogHistogramDensityIntegratesToOne) {
  core::RandomStream rng(47);
  std::vector<double> v(10000);
  for (auto& x : v) x = std::exp(3.0 * rng.normal());
  const auto h = events::log_histogram(v, 30);
  ASSERT_EQ(h.size(), 30u);
  double integral = 0.0;
  std::size_t count = 0;
  for (const auto& b : h) integral += b.density * (b.hi - b.lo), count += b.count;
  EXPECT_EQ(count, v.size());
  EXPECT_NEAR(integral, 1.0, 1e-9);
  EXPECT_NEAR(h.front().lo, *std::min_element(v.begin(), v.end()), 1e-12);
}
