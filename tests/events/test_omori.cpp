// tests/events/test_omori.cpp -- the Omori-Utsu MLE on synthetic aftershock sequences of known law.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "events/omori.hpp"

namespace {

// Event times of the Poisson process of rate K / (c + t)^p on [0, T] (p != 1), shifted by t0:
// unit-rate points s of the transformed time Lambda(t) = K ((c+t)^u - c^u) / u, u = 1 - p,
// mapped back by t = (c^u + u s / K)^(1/u) - c.
std::vector<double> omori_sequence(double K, double c, double p, double T, double t0, core::RandomStream& rng) {
  const double u = 1.0 - p, cu = std::pow(c, u);
  const double total = K * (std::pow(c + T, u) - cu) / u;
  std::vector<double> t;
  for (double s = -std::log(1.0 - rng.uniform()); s < total; s -= std::log(1.0 - rng.uniform()))
    t.push_back(t0 + std::pow(cu + u * s / K, 1.0 / u) - c);
  return t;
}

}  // namespace

TEST(EventsOmori, IntegralIsContinuousAtPEqualsOne) {
  const double ln = std::log((0.1 + 100.0) / (0.1 + 1.0));
  EXPECT_NEAR(events::omori_integral(0.1, 1.0, 1.0, 100.0), ln, 1e-12);
  EXPECT_NEAR(events::omori_integral(0.1, 1.0 + 1e-9, 1.0, 100.0), ln, 2e-8);  // dI/dp = -10.6 here
  const double p = 1.3, u = 1.0 - p;
  EXPECT_NEAR(events::omori_integral(0.1, p, 1.0, 100.0), (std::pow(100.1, u) - std::pow(1.1, u)) / u, 1e-12);
}

TEST(EventsOmori, RecoversKcpWithinTwoSigmaInMostDraws) {
  // 200 sequences of about 380 events (K = 50, c = 0.1, p = 1.1 on [0, 1000]): each parameter
  // within 2 of its Hessian errors in >= 85 % of the draws (95 % expected asymptotically).
  core::RandomStream rng(31);
  const double K = 50.0, c = 0.1, p = 1.1;
  int in_p = 0, in_c = 0, in_K = 0, n = 0;
  for (int d = 0; d < 200; ++d) {
    const auto t = omori_sequence(K, c, p, 1000.0, 5.0, rng);
    const auto f = events::fit_omori(t, {5.0, 5.0, 1005.0});
    ASSERT_TRUE(f.converged) << f.note;
    ASSERT_TRUE(std::isfinite(f.p_err)) << f.note;
    n += int(f.n);
    in_p += std::fabs(f.p - p) <= 2.0 * f.p_err;
    in_c += std::fabs(f.c - c) <= 2.0 * f.c_err;
    in_K += std::fabs(f.K - K) <= 2.0 * f.K_err;
  }
  EXPECT_NEAR(n / 200.0, 378.8, 10.0);  // K ((c+T)^(1-p) - c^(1-p)) / (1-p)
  EXPECT_GE(in_p, 170) << "p coverage " << in_p / 2.0 << " %";
  EXPECT_GE(in_c, 170) << "c coverage " << in_c / 2.0 << " %";
  EXPECT_GE(in_K, 170) << "K coverage " << in_K / 2.0 << " %";
}

TEST(EventsOmori, WindowStartingLateStillGivesP) {
  // The first 10 time units left out (the relaxation after a stop, say): c is then poorly known,
  // p still within 2 sigma in >= 85 % of 100 draws.
  core::RandomStream rng(37);
  int in_p = 0;
  for (int d = 0; d < 100; ++d) {
    const auto t = omori_sequence(300.0, 1.0, 1.3, 2000.0, 0.0, rng);
    const auto f = events::fit_omori(t, {0.0, 10.0, 2000.0});
    ASSERT_TRUE(f.converged) << f.note;
    ASSERT_TRUE(std::isfinite(f.p_err)) << f.note;
    in_p += std::fabs(f.p - 1.3) <= 2.0 * f.p_err;
  }
  EXPECT_GE(in_p, 85) << in_p;
}

TEST(EventsOmori, TooFewEventsAndBadWindow) {
  const auto f = events::fit_omori({1.0, 2.0, 3.0}, {0.0, 0.0, 10.0});
  EXPECT_EQ(f.n, 3u);
  EXPECT_FALSE(std::isfinite(f.p));
  EXPECT_NE(f.note.find("too few"), std::string::npos);
  try {
    events::fit_omori({1.0}, {0.0, 0.0, -1.0});
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("events.omori_end"), std::string::npos);
  }
}
