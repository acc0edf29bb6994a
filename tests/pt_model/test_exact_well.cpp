// tests/pt_model/test_exact_well.cpp -- one well solved exactly (propagator.hpp): the closed form
// without aging, the integrating-factor solution with aging, the continuation past saturation.
#include <cmath>
#include <limits>

#include "support.hpp"

TEST(ExactWell, ClosedFormWithoutAging) {
  AgingPropagator prop(aging::Aging{aging::Constant{1.0}, false}, 0.3);
  ExactWell ew(prop);
  const double k0 = 0.3, lam = 2.0 + k0, rate = 0.01, half = 0.6;
  const WellEntry e{-half, 2.0, rate, half};
  auto y = [&](double s) {  // independent: y = A + B s + (y0 - A) e^{-lam s}
    const double B = k0 * rate / lam, A = (k0 * e.z0 - B) / lam;
    return A + B * s + (e.y0 - A) * std::exp(-lam * s);
  };
  const auto ex = ew.solve(e, std::numeric_limits<double>::infinity());
  ASSERT_EQ(ex.direction, +1);
  EXPECT_NEAR(y(ex.s), half, 1e-13);
  EXPECT_LT(y(ex.s * (1 - 1e-9)), half);
  auto sig = [&](double s) { return k0 * (e.z0 + rate * s - y(s)); };
  EXPECT_NEAR(ex.int_sigma, quad(sig, 0, ex.s), 1e-11 * std::abs(ex.int_sigma));
  EXPECT_NEAR(ex.int_sigma2, quad([&](double s) { return sig(s) * sig(s); }, 0, ex.s), 1e-11 * ex.int_sigma2);
}

TEST(ExactWell, AgingMatchesIntegratingFactorQuadrature) {
  const aging::Aging ag{aging::ExpSaturation{4.0, 10.0}, false};
  AgingPropagator prop(ag, 0.3);
  ExactWell ew(prop);
  const double k0 = 0.3;
  const WellEntry e{-0.5, 1.0, 0.02, 0.5};
  auto phi = [&](double s) { return 2.0 * ag.integral(s) + k0 * s; };
  // y(s) = e^{-Phi(s)} [y0 + k0 int_0^s e^{Phi(u)} z(u) du], evaluated directly (s small: no overflow)
  auto y = [&](double s) {
    const double I = quad([&](double u) { return std::exp(phi(u) - phi(s)) * (e.z0 + e.rate * u); }, 0, s);
    return std::exp(-phi(s)) * e.y0 + k0 * I;
  };
  for (double s : {0.01, 0.3, 2.0, 7.5, 25.0, 60.0}) EXPECT_NEAR(ew.y_at(e, s), y(s), 2e-13) << "s = " << s;
  const auto ex = ew.solve(e, 30.0);  // stops at the age limit inside the well
  ASSERT_EQ(ex.direction, 0);
  auto sig = [&](double s) { return k0 * (e.z0 + e.rate * s - y(s)); };
  EXPECT_NEAR(ex.int_sigma, quad(sig, 0, 30.0), 1e-11 * std::abs(ex.int_sigma));
  EXPECT_NEAR(ex.int_sigma2, quad([&](double s) { return sig(s) * sig(s); }, 0, 30.0), 1e-11 * ex.int_sigma2);
  // beyond saturation the closed form continues smoothly
  const double ss = prop.saturation_age();
  EXPECT_GT(ss, 300.0);
  EXPECT_NEAR(ew.y_at(e, ss * (1 - 1e-12)), ew.y_at(e, ss * (1 + 1e-12)), 1e-11);
}
