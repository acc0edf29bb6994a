// tests/compare/test_fits.cpp -- Herschel-Bulkley fits, the reentrant minimum and the affine maps on
// synthetic curves with known answers.
#include <cmath>

#include <gtest/gtest.h>

#include "compare/compare.hpp"
#include "tests/compare/support.hpp"

using compare_test::reentrant;
using compare_test::synthetic;

namespace {

TEST(CompareFits, HerschelBulkleyRecovered) {
  core::RandomStream rng(3);
  const auto c = synthetic([](double g) { return 0.5 + 2.0 * std::pow(g, 0.6); }, 1e-4, 1.0, 12, 0.002, 0.0, &rng);
  const auto hb = compare::fit_herschel_bulkley(c, 100, 7);
  ASSERT_TRUE(hb.ok);
  EXPECT_NEAR(hb.sigma_c.v, 0.5, 3 * hb.sigma_c.err);
  EXPECT_NEAR(hb.A.v, 2.0, 3 * hb.A.err);
  EXPECT_NEAR(hb.n.v, 0.6, 3 * hb.n.err);
  EXPECT_GT(hb.n.err, 0.0);
  EXPECT_LT(hb.n.err, 0.05);
  EXPECT_LT(hb.chi2_dof, 3.0);
}

TEST(CompareFits, LinearCurveHasExponentOne) {  // the PT curve without aging: gdot = C (sigma - sigma_c)
  const auto c = synthetic([](double g) { return 0.975 + g / 2.88; }, 1e-5, 0.1, 9, 1e-4, 0.0);
  const auto hb = compare::fit_herschel_bulkley(c, 20, 1);
  ASSERT_TRUE(hb.ok);
  EXPECT_NEAR(hb.n.v, 1.0, 1e-6);
  EXPECT_NEAR(hb.sigma_c.v, 0.975, 1e-6);
  EXPECT_NEAR(hb.A.v, 1 / 2.88, 1e-6);
}

TEST(CompareFits, ReentrantMinimumAndFallingSpan) {
  const auto c = synthetic(reentrant, 1e-3, 1e2, 21, 1e-3, 0.0);
  const auto m = compare::find_minimum(c, 50, 2);
  ASSERT_TRUE(m.reentrant);
  EXPECT_NEAR(std::log10(m.rate.v), 0.0, 0.25);  // the grid's spacing is 0.25 decades
  EXPECT_NEAR(m.sigma.v, 1.0, 0.05);
  EXPECT_NEAR(m.depth.v, 1.2 - (m.sigma.v - 1.0), 0.05);
  EXPECT_DOUBLE_EQ(m.fall_lo, 1e-3);
  EXPECT_NEAR(m.fall_hi, 1.0, 1e-9);
  EXPECT_GT(m.sigma.err, 0.0);
  // a monotone curve is not reentrant
  const auto mono = synthetic([](double g) { return 1 + g; }, 1e-3, 1.0, 8, 1e-3, 0.0);
  EXPECT_FALSE(compare::find_minimum(mono, 10, 2).reentrant);
}

TEST(CompareFits, SelfMapIsTheIdentity) {
  core::RandomStream rng(5);
  const auto c = synthetic(reentrant, 1e-3, 1e2, 17, 0.01, 0.0, &rng);
  const auto m = compare::fit_map({{&c, &c}}, compare::MapParams{});
  ASSERT_TRUE(m.ok) << m.why;
  EXPECT_NEAR(m.a.v, 1.0, 1e-6);
  EXPECT_NEAR(m.b.v, 0.0, 1e-6);
  EXPECT_NEAR(m.log10_c.v, 0.0, 1e-6);
  EXPECT_NEAR(m.chi2_dof, 0.0, 1e-9);
  EXPECT_EQ(m.points, 17);
  EXPECT_GT(m.a.err, 0.0);
}

TEST(CompareFits, KnownMapRecoveredWithinErrors) {
  // B = a A(gdot / c) + b on its own rates, with noise at its sem
  const double a = 0.04, b = 0.01, c = 0.01;
  const auto A = synthetic(reentrant, 1e-4, 1e3, 36, 1e-4, 0.0);
  core::RandomStream rng(11);
  const auto B = synthetic([&](double g) { return a * reentrant(g / c) + b; }, 3e-5, 0.5, 12, 0.01, 0.0, &rng);
  const auto m = compare::fit_map({{&A, &B}}, compare::MapParams{});
  ASSERT_TRUE(m.ok) << m.why;
  EXPECT_NEAR(m.a.v, a, 3 * m.a.err);
  EXPECT_NEAR(m.b.v, b, 3 * m.b.err);
  EXPECT_NEAR(m.log10_c.v, std::log10(c), 3 * m.log10_c.err);
  EXPECT_LT(m.a.err, 0.2 * a);
  EXPECT_LT(m.log10_c.err, 0.2);
  EXPECT_LT(m.chi2_dof, 3.0);
  // the mapped curve lies on B
  const auto mapped = compare::apply_map(A, m);
  EXPECT_NEAR(compare::sigma_at(mapped, 1e-3), a * reentrant(1e-3 / c) + b, 0.05 * a);
  // a stress and a rate through the map, with errors
  const auto s = compare::map_stress(m, {1.0, 0.0});
  EXPECT_NEAR(s.v, m.a.v + m.b.v, 1e-12);
  EXPECT_GT(s.err, 0.0);
}

TEST(CompareFits, TwoPairsShareOneMap) {
  const double a = 2.0, b = -0.5, c = 100;
  const auto A1 = synthetic(reentrant, 1e-3, 1e2, 21, 1e-3, 0.0);
  const auto A2 = synthetic([](double g) { return 0.2 + std::sqrt(g); }, 1e-3, 1e2, 21, 1e-3, 0.0);
  const auto B1 = synthetic([&](double g) { return a * reentrant(g / c) + b; }, 1e-1, 1e3, 9, 1e-3, 0.0);
  const auto B2 = synthetic([&](double g) { return a * (0.2 + std::sqrt(g / c)) + b; }, 1e-1, 1e3, 9, 1e-3, 0.0);
  const auto m = compare::fit_map({{&A1, &B1}, {&A2, &B2}}, compare::MapParams{});
  ASSERT_TRUE(m.ok) << m.why;
  EXPECT_NEAR(m.a.v, a, 0.01);
  EXPECT_NEAR(m.b.v, b, 0.01);
  EXPECT_NEAR(m.c, c, 1.0);
  EXPECT_EQ(m.points, 18);
}

TEST(CompareFits, NoOverlapNoMap) {
  const auto A = synthetic(reentrant, 1e-3, 1e-2, 5, 1e-3, 0.0);
  const auto B = synthetic(reentrant, 1e5, 1e6, 5, 1e-3, 0.0);
  compare::MapParams p;
  p.scan_decades = 2;
  const auto m = compare::fit_map({{&A, &B}}, p);
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.why.find("fewer than 3 points"), std::string::npos);
}

}  // namespace
