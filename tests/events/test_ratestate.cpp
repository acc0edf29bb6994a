// tests/events/test_ratestate.cpp -- the Dieterich-Ruina fit on synthetic rate-step traces.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.hpp"
#include "events/ratestate.hpp"

namespace {

const std::vector<events::RateSegment> kSteps = {
    {0, 1000, 0.001}, {1000, 1200, 0.01}, {1200, 2200, 0.001}, {2200, 2400, 0.01}};
const events::RateStateParams kTrue{0.02, 0.03, 0.05, 0.5, 1.0};  // velocity weakening, k > (b - a) / D_c = 0.2

std::vector<double> times(double dt) {
  std::vector<double> t;
  for (double x = 0.0; x < 2400.0; x += dt) t.push_back(x);
  return t;
}

}  // namespace

TEST(EventsRateState, SteadyStateSlopeIsAMinusB) {
  // Long steps: the stress settles at sigma0 + (a - b) ln(V / v0).
  const std::vector<events::RateSegment> seg = {{0, 3000, 0.001}};
  const auto s = events::rate_state_response(seg, kTrue, 0.01, {0.0, 3000.0});
  EXPECT_DOUBLE_EQ(s[0], 1.0);
  EXPECT_NEAR(s[1], 1.0 + (0.02 - 0.03) * std::log(0.1), 1e-6);
}

TEST(EventsRateState, FitRecoversTheLawWithinItsErrors) {
  // Steps 0.01 -> 0.001 -> 0.01 twice, 600 samples with noise 0.002 (the overshoot is 0.03):
  // 3 draws (each fit is an ODE solve per Jacobian column, ~0.3 s), every parameter within
  // 3 of its errors in each, a - b within 3 errors of -0.01.
  core::RandomStream rng(53);
  const auto t = times(4.0);
  const auto clean = events::rate_state_response(kSteps, kTrue, 0.01, t);
  for (int d = 0; d < 3; ++d) {
    auto y = clean;
    for (auto& v : y) v += 0.002 * rng.normal();
    const auto f = events::fit_rate_state(kSteps, t, y, {0.03, 0.02, 0.1, 1.0, 1.0}, 0.01);
    ASSERT_TRUE(f.converged) << f.note;
    EXPECT_NEAR(f.p.a, kTrue.a, 3.0 * f.err.a);
    EXPECT_NEAR(f.p.b, kTrue.b, 3.0 * f.err.b);
    EXPECT_NEAR(f.p.dc, kTrue.dc, 3.0 * f.err.dc);
    EXPECT_NEAR(f.p.k, kTrue.k, 3.0 * f.err.k);
    EXPECT_NEAR(f.a_minus_b, -0.01, 3.0 * f.a_minus_b_err);
    EXPECT_NEAR(f.rms, 0.002, 0.0003);
    EXPECT_LT(f.err.a, 0.1 * kTrue.a);
  }
}
