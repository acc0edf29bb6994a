// tests/events/test_size_stats.cpp -- the size statistics on synthetic catalogues with known laws:
// each estimator's value within its stated error in the large majority of seeded draws.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "core/threads.hpp"
#include "events/size_stats.hpp"

namespace {

// n sizes of the power law p(S) ~ S^-tau on S >= xmin (inversion: S = xmin U^(-1/(tau-1))).
std::vector<double> pareto(std::size_t n, double tau, double xmin, core::RandomStream& rng) {
  std::vector<double> s(n);
  for (auto& x : s) x = xmin * std::pow(1.0 - rng.uniform(), -1.0 / (tau - 1.0));
  return s;
}

// n magnitudes with P(m >= M) = 10^(-b (M - m0)), M >= m0; binned to dm (round to the nearest
// multiple) when dm > 0.
std::vector<double> gr_magnitudes(std::size_t n, double b, double m0, double dm, core::RandomStream& rng) {
  std::vector<double> m(n);
  const double beta = b * std::log(10.0);
  for (auto& x : m) {
    x = m0 - std::log(1.0 - rng.uniform()) / beta;
    if (dm > 0.0) x = std::round(x / dm) * dm;
  }
  return m;
}

std::vector<double> sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST(EventsSizeStats, CcdfIsTheFractionAtOrAbove) {
  const auto c = events::ccdf({3.0, 1.0, -1.0, 2.0, 2.0});
  ASSERT_EQ(c.size(), 4u);
  EXPECT_DOUBLE_EQ(c[0].x, 1.0);
  EXPECT_DOUBLE_EQ(c[0].p, 1.0);
  EXPECT_DOUBLE_EQ(c[1].p, 0.75);
  EXPECT_DOUBLE_EQ(c[3].x, 3.0);
  EXPECT_DOUBLE_EQ(c[3].p, 0.25);
}

TEST(EventsSizeStats, PowerLawMleWithinTwoSigmaInMostDraws) {
  // 200 draws of 500 sizes, tau = 1.5 (mean-field), xmin known: 95 % expected within 2 sigma.
  core::RandomStream rng(17);
  int inside = 0;
  double mean = 0.0;
  for (int d = 0; d < 200; ++d) {
    const auto f = events::fit_power_law(sorted(pareto(500, 1.5, 1.0, rng)), 1.0);
    ASSERT_TRUE(f.ok());
    EXPECT_EQ(f.n_tail, 500u);
    inside += std::fabs(f.tau - 1.5) <= 2.0 * f.tau_err;
    mean += f.tau / 200.0;
  }
  EXPECT_GE(inside, 180) << "coverage " << inside / 2.0 << " %";
  EXPECT_NEAR(mean, 1.5, 0.01);  // bias (tau - 1) / n = 0.001
}

TEST(EventsSizeStats, AkiUtsuEqualsThePowerLawMleOnUnbinnedMagnitudes) {
  core::RandomStream rng(3);
  const auto s = pareto(300, 2.0, 0.5, rng);
  std::vector<double> m;
  for (double x : s) m.push_back(std::log10(x));
  const auto f = events::fit_power_law(sorted(s), 0.5);
  const auto b = events::b_aki_utsu(m, std::log10(0.5));
  EXPECT_NEAR(b.b, f.tau - 1.0, 1e-12);
  EXPECT_NEAR(b.b_err, f.tau_err, 1e-12);
}

TEST(EventsSizeStats, AkiUtsuBinnedWithCorrectionWithinTwoSigma) {
  // b = 1, magnitudes from 1.95 binned to 0.1 (so m_c = 2.0 is the lowest bin): with Utsu's
  // dm/2 correction 2 sigma covers >= 90 %; without it the mean is off by about b^2 ln(10) dm / 2 = 0.11.
  core::RandomStream rng(5);
  int inside = 0;
  double mean_raw = 0.0;
  for (int d = 0; d < 200; ++d) {
    const auto m = gr_magnitudes(500, 1.0, 1.95, 0.1, rng);
    const auto b = events::b_aki_utsu(m, 2.0, 0.1);
    ASSERT_EQ(b.n, 500u);
    inside += std::fabs(b.b - 1.0) <= 2.0 * b.b_err;
    mean_raw += events::b_aki_utsu(m, 2.0, 0.0).b / 200.0;
  }
  EXPECT_GE(inside, 180) << "coverage " << inside / 2.0 << " %";
  EXPECT_GT(mean_raw, 1.08);  // the uncorrected estimate is biased high
}

TEST(EventsSizeStats, BPositiveWithinTwoSigmaUnbinnedAndBinned) {
  core::RandomStream rng(7);
  int in_c = 0, in_b = 0;
  for (int d = 0; d < 200; ++d) {
    const auto mc = gr_magnitudes(500, 1.2, 0.0, 0.0, rng);
    const auto bc = events::b_positive(mc);
    in_c += std::fabs(bc.b - 1.2) <= 2.0 * bc.b_err;
    const auto mb = gr_magnitudes(500, 1.2, 0.0, 0.1, rng);
    const auto bb = events::b_positive(mb, 0.0, 0.1);
    in_b += std::fabs(bb.b - 1.2) <= 2.0 * bb.b_err;
  }
  EXPECT_GE(in_c, 180) << "unbinned coverage " << in_c / 2.0 << " %";
  EXPECT_GE(in_b, 170) << "binned coverage " << in_b / 2.0 << " %";
}

TEST(EventsSizeStats, BPositiveIsRobustToShortTermIncompleteness) {
  // After each event of magnitude >= 1, the next 3 events below 0.8 are lost (short-term
  // aftershock incompleteness): Aki-Utsu at m_c = 0 is biased low; b-positive much less.
  core::RandomStream rng(9);
  double mean_pos = 0.0, mean_aki = 0.0;
  for (int d = 0; d < 50; ++d) {
    const auto all = gr_magnitudes(3000, 1.0, 0.0, 0.0, rng);
    std::vector<double> seen;
    int blind = 0;
    for (double m : all) {
      if (blind > 0 && m < 0.8) { --blind; continue; }
      seen.push_back(m);
      if (m >= 1.0) blind = 3;
    }
    mean_pos += events::b_positive(seen).b / 50.0;
    mean_aki += events::b_aki_utsu(seen, 0.0).b / 50.0;
  }
  EXPECT_NEAR(mean_pos, 1.0, 0.05);
  EXPECT_LT(mean_aki, 0.95);
}

TEST(EventsSizeStats, KsThresholdFindsTheTailAboveAFlatBody) {
  // 150 sizes uniform on [0.05, 1) (density 160, below the tail's 280 at 1) under a tail of 400
  // from tau = 1.7 above 1: the KS threshold
  // lands near 1 and the tail's tau is recovered within 2 sigma in >= 85 % of 100 draws.
  core::RandomStream rng(11);
  int inside = 0;
  std::vector<double> xm;
  for (int d = 0; d < 100; ++d) {
    auto s = pareto(400, 1.7, 1.0, rng);
    for (int i = 0; i < 150; ++i) s.push_back(rng.uniform(0.05, 1.0));
    const auto f = events::fit_power_law_ks(sorted(s), 10);
    ASSERT_TRUE(f.ok());
    xm.push_back(f.xmin);
    inside += std::fabs(f.tau - 1.7) <= 2.0 * f.tau_err;
  }
  std::sort(xm.begin(), xm.end());
  EXPECT_GT(xm[50], 0.85);
  EXPECT_LT(xm[50], 1.5);
  EXPECT_GE(inside, 85) << "coverage " << inside << " %";
}

TEST(EventsSizeStats, MaxCurvatureIsTheModalBin) {
  // Complete above 2.0, thinned below (a taper): the modal 0.1-bin is 2.0.
  core::RandomStream rng(13);
  auto m = gr_magnitudes(3000, 1.0, 1.95, 0.1, rng);
  for (int i = 0; i < 600; ++i) m.push_back(std::round(rng.uniform(1.0, 1.95) / 0.1) * 0.1);
  EXPECT_NEAR(events::mc_max_curvature(m, 0.1), 2.0, 1e-9);
  EXPECT_NEAR(events::mc_max_curvature(m, 0.1, 0.2), 2.2, 1e-9);
}

TEST(EventsSizeStats, BootstrapIntervalCoversTauWithTheThresholdReestimated) {
  // 40 draws of 300 sizes (tau = 1.5, xmin = 1, a flat body of 100 below), 100 resamples each
  // with the KS threshold re-chosen: the 95 % interval covers 1.5 in >= 85 % of the draws.
  core::RandomStream rng(19);
  events::SizeStatsSpec spec;
  spec.bootstrap = 100;
  int covered = 0;
  for (int d = 0; d < 40; ++d) {
    auto s = pareto(300, 1.5, 1.0, rng);
    for (int i = 0; i < 100; ++i) s.push_back(rng.uniform(0.1, 1.0));
    spec.seed = 100 + std::uint64_t(d);
    const auto st = events::size_statistics(s, spec);
    ASSERT_TRUE(st.fit.ok()) << st.note;
    ASSERT_GE(st.bootstrap_ok, 90u);
    EXPECT_LT(st.tau_lo, st.fit.tau);
    EXPECT_GT(st.tau_hi, st.fit.tau);
    covered += st.tau_lo <= 1.5 && 1.5 <= st.tau_hi;
  }
  EXPECT_GE(covered, 34) << covered << " of 40";
}

TEST(EventsSizeStats, LikelihoodRatioTellsPowerLawFromExponential) {
  core::RandomStream rng(23);
  int pl_right = 0, exp_right = 0;
  for (int d = 0; d < 100; ++d) {
    const auto s = sorted(pareto(500, 2.0, 1.0, rng));
    const auto f = events::fit_power_law(s, 1.0);
    const auto lr = events::lr_power_law_vs_exponential(s, 1.0, f.tau);
    pl_right += lr.r > 0.0 && lr.p < 0.05;
    std::vector<double> e(500);
    for (auto& x : e) x = 1.0 - std::log(1.0 - rng.uniform());  // exponential above 1
    const auto se = sorted(e);
    const auto fe = events::fit_power_law(se, 1.0);
    const auto le = events::lr_power_law_vs_exponential(se, 1.0, fe.tau);
    exp_right += le.r < 0.0 && le.p < 0.05;
  }
  EXPECT_GE(pl_right, 90);
  EXPECT_GE(exp_right, 90);
}

TEST(EventsSizeStats, SizeStatisticsReportsTooFewEventsAndBadKeys) {
  events::SizeStatsSpec spec;
  const auto st = events::size_statistics({1.0, 2.0, 3.0}, spec);
  EXPECT_FALSE(st.fit.ok());
  EXPECT_NE(st.note.find("too few"), std::string::npos);
  spec.xmin_method = "median";
  try {
    spec.validate();
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("events.xmin_method"), std::string::npos);
  }
  spec.xmin_method = "fixed";
  spec.xmin = 0.0;
  EXPECT_THROW(spec.validate(), core::Error);
  spec.xmin = 1.0;
  spec.min_tail = 1;
  EXPECT_THROW(spec.validate(), core::Error);
}

TEST(EventsSizeStats, FixedAndMaxcMethodsFit) {
  core::RandomStream rng(29);
  auto s = pareto(1000, 1.6, 1.0, rng);
  events::SizeStatsSpec spec;
  spec.bootstrap = 0;
  spec.xmin_method = "fixed";
  spec.xmin = 1.0;
  const auto a = events::size_statistics(s, spec);
  EXPECT_NEAR(a.fit.tau, 1.6, 2.5 * a.fit.tau_err);
  EXPECT_NEAR(a.b.b, a.fit.tau - 1.0, 1e-12);
  spec.xmin_method = "maxc";
  const auto c = events::size_statistics(s, spec);
  ASSERT_TRUE(c.fit.ok());
  EXPECT_NEAR(c.fit.xmin, 1.0, 1e-9);  // the modal 0.1-bin of log10 S is [0, 0.1): lower edge 10^-0.05 .. 10^0.05 centre 0
}

TEST(EventsSizeStats, BootstrapIsTheSameOnOneAndTwoThreads) {
  core::RandomStream rng(31);
  const auto s = pareto(400, 1.8, 1.0, rng);
  events::SizeStatsSpec spec;
  spec.bootstrap = 50;
  spec.seed = 7;
  const int before = core::threads();
  core::set_threads(1);
  const auto a = events::size_statistics(s, spec);
  core::set_threads(2);
  const auto b = events::size_statistics(s, spec);
  core::set_threads(before);
  EXPECT_EQ(a.tau_lo, b.tau_lo);
  EXPECT_EQ(a.tau_hi, b.tau_hi);
  EXPECT_EQ(a.xmin_hi, b.xmin_hi);
  EXPECT_EQ(a.bootstrap_ok, 50u);
}
