// tests/layer_stack/test_stack.cpp -- the model: force balance and one shared stress, N = 1 is tier 1
// (trace and flow-curve point), uniform flow without aging, the parallel drive, the weak zone.
#include <algorithm>
#include <cmath>
#include <vector>

#include "pt_model/drivers.hpp"
#include "support.hpp"

TEST(LayerStack, ForceBalanceAndCouplingForcesSumToZero) {
  auto sp = small_stack(9, 3.0);
  ls::LayerStack m(sp, 0.2, core::RandomStream(5));
  std::vector<double> x(9), f(9), v(9), mv(9);
  for (int i = 0; i < 9; ++i) x[std::size_t(i)] = 0.2 * std::sin(double(i));
  const double t = 3.0;
  m.forces(t, x.data(), f.data());
  const double s = m.sigma(t, x.data());
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(f[std::size_t(i)] - m.layer(i).force(t, x[std::size_t(i)]), s, 1e-14);
  m.velocity(t, x.data(), v.data());
  m.apply_mobility_matrix(v.data(), mv.data());
  double sum_coupling = 0.0, sum_v = 0.0;
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(mv[std::size_t(i)], f[std::size_t(i)], 1e-12);  // M v = f: every layer feels the same sigma
    sum_coupling += mv[std::size_t(i)] - v[std::size_t(i)];         // eta (L v)_i
    sum_v += std::abs(v[std::size_t(i)]);
  }
  EXPECT_GT(sum_v, 0.1);
  EXPECT_NEAR(sum_coupling, 0.0, 1e-12);
}

TEST(LayerStack, StressIsTheSameInEveryLayerThroughARun) {
  auto sp = small_stack(6, 3.0);
  ls::LayerStack m(sp, 0.5, core::RandomStream(2));
  ls::SolverParams so;
  auto integ = ls::make_integrator(m, so);
  for (int k = 1; k <= 20; ++k) {
    integ->advance_to(2.0 * k);
    std::vector<double> f(6), v(6), mv(6);
    m.forces(integ->t(), integ->x().data(), f.data());
    m.velocity(integ->t(), integ->x().data(), v.data());
    m.apply_mobility_matrix(v.data(), mv.data());
    const double s = m.sigma(integ->t(), integ->x().data());
    for (int i = 0; i < 6; ++i) {
      const double on_layer = mv[std::size_t(i)] - m.layer(i).force(integ->t(), integ->x()[std::size_t(i)]);
      EXPECT_NEAR(on_layer, s, 1e-9);
    }
  }
  EXPECT_GT(m.crossings(), 10);
}

TEST(LayerStack, SingleLayerReproducesTierOneOnTheSameLandscape) {
  // N = 1: sigma = k0 (gdot t - x), the tier-1 equation; compare with tier 1's exact solver.
  for (double rate : {0.05, 1.0}) {
    auto sp = small_stack(1, 3.0);
    const core::RandomStream root(11);
    pt::TraceParams tp;
    tp.rates = {rate};
    tp.strain = 20.0;
    tp.transient_strain = 2.0;
    tp.samples = 200;
    pt::SolverParams exact;
    const auto ref = pt::trace(sp.interface, exact, rate, tp, root.split(0));
    ASSERT_GT(ref.size(), 100u);
    ls::LayerStack m(sp, rate, root);
    ls::SolverParams so;
    so.rtol = 1e-10;
    so.atol = 1e-12;
    auto integ = ls::make_integrator(m, so);
    double worst = 0.0;
    for (const auto& s : ref) {
      integ->advance_to(s.t);
      worst = std::max(worst, std::abs(m.sigma(s.t, integ->x().data()) - s.sigma));
    }
    EXPECT_LT(worst, 1e-5) << "rate " << rate;
    EXPECT_GT(m.crossings(), 10);
  }
}

TEST(LayerStack, SingleLayerFlowCurveMatchesTierOne) {
  auto sp = small_stack(1, 0.0);
  const core::RandomStream root(3);
  const ls::RunParams rp{.rate = 0.3, .strain = 300.0, .transient_strain = 30.0, .samples = 20000, .frames = 10, .band_window = 1};
  const auto r = ls::run_stack(sp, ls::SolverParams{}, rp, root);
  const auto single = ls::single_interface_curve(sp, {0.3}, 300.0, root);
  ASSERT_EQ(single.size(), 1u);
  EXPECT_NEAR(r.sigma_mean, single[0].sigma_mean, 4.0 * (r.sigma_sem + single[0].sigma_sem) + 0.02);
}

TEST(LayerStack, WithoutAgingTheTimeAveragedProfileIsUniform) {
  auto sp = small_stack(16, 3.0, false);
  const ls::RunParams rp{.rate = 0.3, .strain = 150.0, .transient_strain = 10.0, .samples = 1000, .frames = 10, .band_window = 1};
  ls::SolverParams eu;
  eu.kind = ls::SolverKind::euler;
  eu.dt = 0.02;
  const auto r = ls::run_stack(sp, eu, rp, core::RandomStream(4));
  for (double v : r.mean_profile) EXPECT_NEAR(v / rp.rate, 1.0, 0.1);
  EXPECT_EQ(r.band.width, 16);
  EXPECT_EQ(r.band.clusters, 1);
}

TEST(ParallelDrive, WithoutCouplingEveryLayerIsTierOneOnItsLandscape) {
  // each interface on its own spring at gdot and no coupling: layer i follows the tier-1
  // equation on landscape root.split(i); layer 0 is checked against the N = 1 stack (tier 1)
  auto sp = small_stack(3, 0.0);
  sp.drive = ls::DriveKind::parallel;
  ls::SolverParams so;
  so.rtol = 1e-10, so.atol = 1e-12;
  const core::RandomStream root(11);
  ls::LayerStack m(sp, 0.5, root);
  auto integ = ls::make_integrator(m, so);
  integ->advance_to(80.0);
  EXPECT_GT(m.crossings(), 30);
  // layer 0 against tier 1 on root.split(0): the N = 1 stack of the same root
  ls::StackParams one = sp;
  one.layers = 1;
  one.drive = ls::DriveKind::series;
  ls::LayerStack m1(one, 0.5, root);
  auto i1 = ls::make_integrator(m1, so);
  i1->advance_to(80.0);
  EXPECT_EQ(m1.layer(0).index(), m.layer(0).index());
  EXPECT_NEAR(i1->x()[0], integ->x()[0], 1e-6);
  // and the stress the parallel stack reports is the mean of the springs' stresses
  double mean = 0.0;
  for (int i = 0; i < 3; ++i) mean += 0.3 * (0.5 * 80.0 - integ->x()[std::size_t(i)]) / 3.0;
  EXPECT_NEAR(m.sigma(80.0, integ->x().data()), mean, 1e-12);
}

TEST(ParallelDrive, StructuredNewtonMatchesDenseWithViscousCoupling) {
  auto sp = small_stack(8, 2.0);
  sp.drive = ls::DriveKind::parallel;
  ls::SolverParams cv;
  cv.rtol = 1e-10, cv.atol = 1e-12;
  ls::SolverParams dense = cv;
  dense.kind = ls::SolverKind::cvode_dense;
  auto run = [&](const ls::SolverParams& so, std::int64_t& crossings) {
    ls::LayerStack m(sp, 0.4, core::RandomStream(7));
    auto integ = ls::make_integrator(m, so);
    integ->advance_to(60.0);
    crossings = m.crossings();
    return integ->x();
  };
  std::int64_t c1 = 0, c2 = 0;
  const auto a = run(cv, c1), b = run(dense, c2);
  EXPECT_EQ(c1, c2);
  EXPECT_GT(c1, 20);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(a[std::size_t(i)], b[std::size_t(i)], 1e-6);
}

TEST(WeakZone, OnlyTheWeakLayersStartFresh) {
  auto sp = small_stack(8, 1.0);
  sp.initial_age = 500.0;
  sp.weak_layers = 3;
  const ls::LayerStack m(sp, 0.3, core::RandomStream(2));
  for (int i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(m.layer(i).t_entry(), i < 3 ? 0.0 : -500.0) << i;
  // with age states the same ages start the ODE
  sp.age_states = true;
  const ls::LayerStack ms(sp, 0.3, core::RandomStream(2));
  const auto y = ms.initial_state();
  for (int i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(y[std::size_t(8 + i)], i < 3 ? 0.0 : 500.0) << i;
}
