// tests/compare/test_lever.cpp -- the lever rule on synthetic curves: gdot_0 on the rising branch, the
// plateau of the band points, the lever rule measured on a banded curve.
#include <cmath>

#include <gtest/gtest.h>

#include "compare/compare.hpp"
#include "tests/compare/support.hpp"

namespace {

// Falling 2 - log10 g below g = 1, rising 2 + 3 log10 g above: the minimum (1, 2).
double vee(double g) {
  const double x = std::log10(g);
  return x < 0 ? 2 - x : 2 + 3 * x;
}

TEST(CompareLever, Gdot0OnTheRisingBranch) {
  const auto c = compare_test::synthetic(vee, 1e-2, 1e2, 17, 0.0, 0.0);  // 0.25 decades: 1 is a grid point
  // sigma_0 = 2.6 meets the rising branch at log10 g = 0.2
  const auto g = compare::gdot_0_on_rising_branch(c.rate, c.sigma, 2.6);
  ASSERT_TRUE(g.ok);
  EXPECT_NEAR(g.gdot_0, std::pow(10.0, 0.2), 1e-9);
  EXPECT_NEAR(g.gdot_min, 1.0, 1e-12);
  EXPECT_NEAR(g.sigma_min, 2.0, 1e-12);
  // a plateau at or below the minimum: the minimum's rate
  const auto h = compare::gdot_0_on_rising_branch(c.rate, c.sigma, 1.5);
  EXPECT_TRUE(h.ok);
  EXPECT_NEAR(h.gdot_0, 1.0, 1e-12);
  // a plateau above the whole rising branch: not determined
  EXPECT_FALSE(compare::gdot_0_on_rising_branch(c.rate, c.sigma, 100).ok);
  // the minimum given from outside is used
  const auto k = compare::gdot_0_on_rising_branch(c.rate, c.sigma, 1.0, 0.9, 1.95);
  EXPECT_DOUBLE_EQ(k.gdot_0, 0.9);
}

TEST(CompareLever, PlateauLeavesOutStickSlipAndUniform) {
  std::vector<compare::BandPoint> pts = {
      {0.01, 5.0, 0.1, 0.05, 0.0, true},   // stick-slip
      {0.1, 2.0, 0.01, 0.1, 1.0, false},   // band
      {0.2, 2.2, 0.01, 0.2, 1.0, false},   // band
      {0.95, 3.0, 0.01, 0.95, 1.0, false}, // nearly uniform
  };
  const auto p = compare::plateau_stress(pts, 1.0 / 64);
  ASSERT_TRUE(p.ok);
  EXPECT_EQ(p.points, 2);
  EXPECT_NEAR(p.sigma_0.v, 2.1, 1e-12);
  EXPECT_NEAR(p.sigma_0.err, 0.1, 1e-12);  // the spread of the two over sqrt(2)
}

TEST(CompareLever, MeasuredOnASyntheticBandedCurve) {
  // a band of share gdot / gdot_0 (gdot_0 = 0.5) sliding at gdot_0, stick-slip below 0.05, uniform above gdot_0
  const double g0 = 0.5;
  auto c = compare_test::synthetic([](double) { return 1.0; }, 0.01, 1.0, 9, 0.001, 0.0);
  c.system_size = 100;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double g = c.rate[i];
    c.share.push_back(compare::lever_share(g, g0));
    c.band_rate.push_back(g < g0 ? g0 : g);
    c.std[i] = g < 0.05 ? 0.5 : 0.01;  // dsigma / sigma = 0.5: stick-slip
  }
  const auto m = compare::measured_lever(c, 0.1);
  ASSERT_TRUE(m.ok);
  EXPECT_NEAR(m.gdot_0.v, g0, 1e-12);
  EXPECT_NEAR(m.plateau.sigma_0.v, 1.0, 1e-12);
  EXPECT_NEAR(m.thinnest_share, 0.02, 1e-12);  // the lowest rate, stick-slip or not
  EXPECT_NEAR(m.gdot_star, g0 * 0.02, 1e-12);
  int band = 0;
  for (const auto& q : m.points) band += !q.stick_slip && q.share <= compare::kBandMaxShare;
  EXPECT_EQ(m.plateau.points, band);
  // without a band-rate column, gdot / share
  c.band_rate.clear();
  EXPECT_NEAR(compare::measured_lever(c, 0.1).gdot_0.v, g0, 1e-12);
}

TEST(CompareLever, ShareSaturatesAtOne) {
  EXPECT_DOUBLE_EQ(compare::lever_share(0.1, 0.5), 0.2);
  EXPECT_DOUBLE_EQ(compare::lever_share(0.7, 0.5), 1.0);
}

}  // namespace
