// tests/layer_stack/test_flowcurve.cpp -- the rate sweep: thread independence, the continuation
// sweep, the refined reference curves, the lever rule's plateau, the lever-rule scene.
#include <cmath>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/threads.hpp"
#include "support.hpp"

TEST(FlowCurve, IdenticalForOneAndTwoThreads) {
  auto sp = small_stack(8, 3.0);
  const ls::RunParams rp{.strain = 10.0, .transient_strain = 2.0, .samples = 200, .frames = 10, .band_window = 2};
  ls::FlowCurveParams fp{.rates = {0.2, 0.6, 2.0}, .single_rates = 4, .single_strain = 64};
  core::set_threads(1);
  const auto a = ls::flow_curve(sp, ls::SolverParams{}, rp, fp, core::RandomStream(9));
  core::set_threads(2);
  const auto b = ls::flow_curve(sp, ls::SolverParams{}, rp, fp, core::RandomStream(9));
  core::set_threads(0);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].sigma_mean, b.points[i].sigma_mean);
    EXPECT_EQ(a.points[i].sigma_std, b.points[i].sigma_std);
    EXPECT_EQ(a.points[i].band.width, b.points[i].band.width);
    EXPECT_EQ(a.points[i].mean_profile, b.points[i].mean_profile);
  }
  for (std::size_t i = 0; i < a.single.size(); ++i) EXPECT_EQ(a.single[i].sigma_mean, b.single[i].sigma_mean);
}

TEST(FlowCurve, ContinuationOfOneRateEqualsAnIndependentRun) {
  auto sp = small_stack(8, 3.0);
  const ls::RunParams rp{.strain = 8.0, .transient_strain = 2.0, .samples = 100, .frames = 4, .band_window = 1};
  ls::FlowCurveParams fp{.rates = {0.4}, .single_rates = 3, .single_strain = 64};
  const auto a = ls::flow_curve(sp, ls::SolverParams{}, rp, fp, core::RandomStream(4));
  fp.continuation = true;
  const auto b = ls::flow_curve(sp, ls::SolverParams{}, rp, fp, core::RandomStream(4));
  EXPECT_EQ(a.points[0].sigma_mean, b.points[0].sigma_mean);
  EXPECT_EQ(a.points[0].mean_profile, b.points[0].mean_profile);
  // a ramp 0.4 -> 0.8 goes on from the first state: its transient starts where the first run ended
  fp.rates = {0.4, 0.8};
  const auto c = ls::flow_curve(sp, ls::SolverParams{}, rp, fp, core::RandomStream(4));
  EXPECT_EQ(c.points[0].sigma_mean, a.points[0].sigma_mean);
  EXPECT_GT(c.points[1].crossings_total, 0);
}

TEST(FlowCurve, ReferenceCurvesAreRefinedAndSorted) {
  auto sp = small_stack(4, 0.0);
  sp.coupling_kind = ls::CouplingKind::rejuvenation;
  const ls::RunParams rp{.strain = 10.0, .transient_strain = 2.0, .samples = 200, .frames = 10, .band_window = 2};
  ls::FlowCurveParams fp{.rates = {0.4, 2.0}, .single_rates = 6, .single_strain = 64, .refine = 4,
                         .reference = ls::LeverReference::coupled, .reference_layers = 2};
  const auto r = ls::flow_curve(sp, ls::SolverParams{}, rp, fp, core::RandomStream(3));
  for (const auto* c : {&r.single, &r.coupled}) {
    ASSERT_GE(c->size(), 6u);
    EXPECT_LE(c->size(), 6u + 8u);
    for (std::size_t i = 1; i < c->size(); ++i) EXPECT_LT((*c)[i - 1].rate, (*c)[i].rate);
  }
  EXPECT_GE(r.single.size(), 10u);  // the aging curve is reentrant over [0.13, 6]: its minimum got 4 more rates
}

// sigma_0 is the mean stress of the band-regime points only: not stick-slip, not nearly uniform
TEST(LeverRule, PlateauFromBandPointsOnly) {
  // a reference curve with its minimum 1.0 at rate 1, rising linearly in log rate to 2.0 at rate 4
  std::vector<ls::SinglePoint> ref;
  for (double r : {0.25, 0.5, 1.0, 2.0, 4.0})
    ref.push_back({r, r <= 1.0 ? 1.0 + (1.0 - r) : 1.0 + std::log2(r) / 2.0, 0.0, 0.0});
  auto pt = [](double sliding, double sigma, double drop) {
    ls::RunResult r;
    r.window_sliding = sliding, r.sigma_mean = sigma, r.drop_max = drop;
    return r;
  };
  const int n = 64;
  std::vector<ls::RunResult> pts = {pt(5, 1.6, 0.9),     // stick-slip: left out
                                    pt(10, 1.49, 0.01), pt(30, 1.51, 0.01),  // the band plateau
                                    pt(60, 1.9, 0.01),   // nearly uniform (60 of 64 sliding): left out
                                    pt(64, 2.0, 0.0)};   // uniform: left out
  const auto lr = ls::lever_rule(ref, pts, n);
  ASSERT_TRUE(lr.ok);
  EXPECT_EQ(lr.band_points, 2);
  EXPECT_NEAR(lr.sigma_0, 1.5, 1e-12);
  EXPECT_NEAR(lr.gdot_0, 2.0, 1e-12);  // sigma 1.5 is reached at rate 2 on the rising branch
  EXPECT_NEAR(lr.gdot_min, 1.0, 1e-12);
  pts[3].window_sliding = 0.9 * n;  // at the share limit: counted
  EXPECT_EQ(ls::lever_rule(ref, pts, n).band_points, 3);
}

TEST(FlowCurve, LeverRuleSceneIsAValidConfig) {
  auto cfg = core::Config::from_defaults(ls::default_toml());
  cfg.merge_file(std::string(AGINGSHEAR_TEST_DATA) + "/../../scenes/stack_lever_rule.toml");
  const auto sp = ls::stack_from_config(cfg);
  const auto fc = ls::flowcurve_from_config(cfg);
  EXPECT_EQ(sp.layers, 128);
  EXPECT_EQ(sp.coupling_kind, ls::CouplingKind::rejuvenation);
  EXPECT_EQ(fc.reference, ls::LeverReference::coupled);
  ASSERT_EQ(fc.rates.size(), 8u);
  EXPECT_NEAR(fc.rates.back() / fc.rates.front(), 10.0, 1e-12);  // exactly a decade
}
