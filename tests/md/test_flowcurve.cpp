// tests/md/test_flowcurve.cpp -- the flow curve's measures: local rates across the periodic
// boundary, band measures of known profiles, and one short point from a packing.
#include "md/flowcurve.hpp"
#include "support.hpp"

namespace {
// The mean v_x of n rows for uniform shear at gdot in a cell of height ly.
std::vector<double> uniform_profile(std::size_t n, double rate, double ly) {
  std::vector<double> u(n);
  for (std::size_t k = 0; k < n; ++k) u[k] = rate * ((double(k) + 0.5) * ly / double(n) - 0.5 * ly);
  return u;
}
}  // namespace

// Uniform shear: every local rate is gdot, across the boundary row too (the image above moves
// faster by gdot L_y); the band share is 1 and the inner rate gdot.
TEST(FlowCurve, UniformShearHasUnitShare) {
  const double rate = 0.01, ly = 90.0;
  const auto r = local_rates(uniform_profile(50, rate, ly), rate, ly);
  for (double x : r) EXPECT_NEAR(x, rate, 1e-12);
  const auto b = band_measures(r, rate, ly, 0.5, 2.0);
  EXPECT_NEAR(b.share, 1.0, 1e-12);
  EXPECT_NEAR(b.sliding, 1.0, 1e-12);
  EXPECT_NEAR(b.rate, rate, 1e-12);
  EXPECT_NEAR(b.width, ly / 2.0, 1e-9);
}

// A band of 5 rows of 50 (the rest at rest) carrying the whole velocity jump: share 0.1, inner
// rate 10 gdot, centre in the band, also when the band straddles the periodic boundary.
TEST(FlowCurve, BandOfFiveRows) {
  const double rate = 0.01, ly = 100.0, h = ly / 50.0;
  for (std::size_t first : {20u, 47u}) {
    std::vector<double> local(50, 0.0);
    for (std::size_t k = 0; k < 5; ++k) local[(first + k) % 50] = rate * 10.0;
    // the profile these rates come from (u_0 fixed), and back
    std::vector<double> u(50, 0.0);
    for (std::size_t k = 0; k + 1 < 50; ++k) u[k + 1] = u[k] + local[k] * h;
    const auto r = local_rates(u, rate, ly);
    for (std::size_t k = 0; k < 50; ++k) EXPECT_NEAR(r[k], local[k], 1e-12) << k;
    const auto b = band_measures(r, rate, ly, 0.5, 2.0);
    EXPECT_NEAR(b.share, 0.1, 1e-12);
    EXPECT_NEAR(b.sliding, 0.1, 1e-12);
    EXPECT_NEAR(b.rate, 10.0 * rate, 1e-12);
    EXPECT_NEAR(b.width, 5.0, 1e-9);  // 10 of 100 length units in diameters of 2
    const double centre = std::fmod((double(first) + 3.0) / 50.0, 1.0);  // between rows first+2, first+3
    EXPECT_NEAR(std::remainder(b.centre - centre, 1.0), 0.0, 1e-9) << first;
  }
}

// One short point of a 200-disk packing: the window is cut after the start, its statistics
// are those of the trace's samples from the cut on, and the band measures lie in range.
TEST(FlowCurve, ShortPointIsConsistentWithItsTrace) {
  core::set_threads(1);
  const Packing& pk = packing200();
  FlowCurveSpec spec;
  spec.rates = {0.02};
  spec.check_strain = 0.1;
  spec.strain_min = 0.3;
  spec.window_min = 0.2;
  spec.sem_target = 1e-9;  // never met: the point runs to the cap
  spec.strain_max = 0.6;
  spec.sample_every = 20;
  spec.profile_bins = 10;
  const FlowCurvePoint p = flow_curve_point(pk.p, pk.box, Params{}, log_aging(), 0.02, spec, 1, {});
  EXPECT_FALSE(p.converged);
  EXPECT_EQ(p.steps, 3000);  // strain 0.6 at gdot dt = 2e-4
  ASSERT_EQ(p.trace.size(), 150u);
  const double skipped = p.strain_skipped, used = p.strain_used;
  EXPECT_NEAR(skipped + used, 0.6, 1e-9);
  const auto first = static_cast<std::size_t>(std::llround(skipped / (20 * 2e-4)));
  double mean = 0.0;
  for (std::size_t k = first; k < p.trace.size(); ++k) mean += p.trace[k][2];
  mean /= double(p.trace.size() - first);
  EXPECT_NEAR(p.sigma_mean, mean, 1e-12);
  EXPECT_GT(p.sigma_mean, 0.0);
  EXPECT_GT(p.band.share, 0.0);
  EXPECT_LE(p.band.share, 1.0);
  EXPECT_NEAR(p.p_yy, 0.2, 0.05);
}
