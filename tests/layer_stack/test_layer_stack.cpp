// tests/layer_stack/test_layer_stack.cpp -- tier 2: linear algebra, force balance, N = 1 = tier 1,
// structured vs dense CVODE vs implicit Euler, uniform flow without aging, band detection,
// thread independence, the stop protocol's frozen control, and parameter validation.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/threads.hpp"
#include "layer_stack/band.hpp"
#include "layer_stack/drivers.hpp"
#include "layer_stack/solvers.hpp"
#include "layer_stack/stack.hpp"
#include "layer_stack/tridiagonal.hpp"
#include "pt_model/drivers.hpp"

namespace ls = layer_stack;

namespace {

ls::StackParams small_stack(int n, double eta, bool aging = true) {
  auto cfg = core::Config::from_defaults(ls::default_toml());
  cfg.set("stack.layers=" + std::to_string(n));
  cfg.set("stack.coupling=" + std::to_string(eta));
  cfg.set("stack.initial_age=0");
  if (!aging) cfg.set("aging.kind=none");
  return ls::stack_from_config(cfg);
}

Eigen::MatrixXd dense_of(int n, const std::vector<double>& d, double e, double c) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Constant(n, n, c);
  for (int i = 0; i < n; ++i) {
    A(i, i) += d[std::size_t(i)];
    A(i, (i + 1) % n) -= e;
    A(i, (i + n - 1) % n) -= e;
  }
  return A;
}

std::string error_of(const std::vector<std::string>& sets) {
  try {
    auto cfg = core::Config::from_defaults(ls::default_toml());
    for (const auto& s : sets) cfg.set(s);
    ls::stack_from_config(cfg);
    ls::solver_from_config(cfg);
    ls::run_from_config(cfg);
    ls::flowcurve_from_config(cfg);
    ls::stop_from_config(cfg);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PeriodicTridiagonal, MatchesDenseSolveForEverySize) {
  for (int n : {1, 2, 3, 4, 7, 64}) {
    for (double e : {0.0, 2.5}) {
      for (double c : {0.0, 0.37}) {
        std::vector<double> d(static_cast<std::size_t>(n)), b(static_cast<std::size_t>(n)), z(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) {
          d[std::size_t(i)] = 1.0 + 2.0 * e + 0.3 * std::sin(1.7 * i) + 0.5;
          b[std::size_t(i)] = std::cos(0.9 * i) + 0.1 * i;
        }
        ls::PeriodicTridiagonal t;
        t.factor(n, d.data(), e, c);
        t.solve(b.data(), z.data());
        const Eigen::MatrixXd A = dense_of(n, d, e, c);
        const Eigen::VectorXd ref = A.lu().solve(Eigen::Map<Eigen::VectorXd>(b.data(), n));
        for (int i = 0; i < n; ++i) EXPECT_NEAR(z[std::size_t(i)], ref(i), 1e-12) << "n=" << n << " e=" << e << " c=" << c;
        std::vector<double> y(static_cast<std::size_t>(n));
        ls::PeriodicTridiagonal::multiply(n, d.data(), e, c, z.data(), y.data());
        for (int i = 0; i < n; ++i) EXPECT_NEAR(y[std::size_t(i)], b[std::size_t(i)], 1e-11);
      }
    }
  }
}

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

TEST(Solvers, StructuredCvodeMatchesDenseAndEulerConverges) {
  auto sp = small_stack(8, 3.0);
  const core::RandomStream root(7);
  auto final_state = [&](ls::SolverParams so, std::int64_t& crossings) {
    ls::LayerStack m(sp, 0.4, root);
    auto integ = ls::make_integrator(m, so);
    integ->advance_to(60.0);
    crossings = m.crossings();
    return integ->x();
  };
  ls::SolverParams cv;
  cv.rtol = 1e-10;
  cv.atol = 1e-12;
  ls::SolverParams dense = cv;
  dense.kind = ls::SolverKind::cvode_dense;
  ls::SolverParams eu;
  eu.kind = ls::SolverKind::euler;
  std::int64_t c1 = 0, c2 = 0, c3 = 0, c4 = 0;
  const auto a = final_state(cv, c1);
  const auto b = final_state(dense, c2);
  EXPECT_EQ(c1, c2);
  EXPECT_GT(c1, 5);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(a[std::size_t(i)], b[std::size_t(i)], 1e-6);
  double err_coarse = 0.0, err_fine = 0.0;
  eu.dt = 0.01;
  const auto e1 = final_state(eu, c3);
  eu.dt = 0.0025;
  const auto e2 = final_state(eu, c4);
  for (int i = 0; i < 8; ++i) {
    err_coarse = std::max(err_coarse, std::abs(e1[std::size_t(i)] - a[std::size_t(i)]));
    err_fine = std::max(err_fine, std::abs(e2[std::size_t(i)] - a[std::size_t(i)]));
  }
  EXPECT_EQ(c4, c1);
  EXPECT_LT(err_fine, 0.6 * err_coarse);  // first order: the error falls with the step
  EXPECT_LT(err_fine, 0.05);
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

TEST(BandDetection, SyntheticProfiles) {
  std::vector<double> r(20, 0.01);
  for (int i = 5; i < 11; ++i) r[std::size_t(i)] = 2.0;
  auto b = ls::detect_band(r, 0.5);
  EXPECT_EQ(b.width, 6);
  EXPECT_DOUBLE_EQ(b.centre, 7.5);
  EXPECT_NEAR(b.rate, 2.0, 1e-12);
  EXPECT_EQ(b.clusters, 1);
  // wrapping around the periodic boundary: layers 17..19 and 0..1
  std::vector<double> w(20, 0.0);
  for (int i : {17, 18, 19, 0, 1}) w[std::size_t(i)] = 1.0;
  b = ls::detect_band(w, 0.5);
  EXPECT_EQ(b.width, 5);
  EXPECT_DOUBLE_EQ(b.centre, 19.0);
  EXPECT_EQ(b.clusters, 1);
  // two bands: the larger is the band, two clusters
  std::vector<double> two(30, 0.0);
  for (int i = 2; i < 5; ++i) two[std::size_t(i)] = 1.0;
  for (int i = 12; i < 20; ++i) two[std::size_t(i)] = 1.2;
  b = ls::detect_band(two, 0.5);
  EXPECT_EQ(b.width, 8);
  EXPECT_EQ(b.clusters, 2);
  EXPECT_EQ(b.sliding, 11);
  // scattered single layers (mean field)
  std::vector<double> sc(30, 0.0);
  for (int i = 0; i < 30; i += 5) sc[std::size_t(i)] = 1.0;
  b = ls::detect_band(sc, 0.5);
  EXPECT_EQ(b.width, 1);
  EXPECT_EQ(b.clusters, 6);
  // uniform, all zero, and below the floor
  b = ls::detect_band(std::vector<double>(10, 0.3), 0.5);
  EXPECT_EQ(b.width, 10);
  b = ls::detect_band(std::vector<double>(10, 0.0), 0.5);
  EXPECT_EQ(b.width, 0);
  b = ls::detect_band(std::vector<double>(10, 1e-4), 0.5, 0.01);
  EXPECT_EQ(b.width, 0);
  EXPECT_THROW(ls::detect_band(r, 1.5), core::Error);
}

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

TEST(StopProtocol, FrozenAgingGivesNoAftershocks) {
  auto sp = small_stack(16, 3.0);
  const ls::StopParams p{.rate = 0.3, .drive_strain = 15.0, .wait = 300.0, .samples = 300, .frames = 10};
  const auto frozen = ls::stop_protocol(sp, ls::SolverParams{}, p, 0.5, true, core::RandomStream(1));
  EXPECT_TRUE(frozen.events.empty());
  // once the relaxation has run out nothing moves: the stress is constant
  const double s_settled = frozen.sigma[std::size_t(frozen.sigma.size() / 2)];
  EXPECT_NEAR(frozen.sigma.back(), s_settled, 1e-6);
  EXPECT_LT(frozen.max_rate.back(), 1e-6);
  const auto aging = ls::stop_protocol(sp, ls::SolverParams{}, p, 0.5, false, core::RandomStream(1));
  // with aging the deepening wells pull every layer back toward its well centre: with the drive
  // held, the stress rises after the relaxation (the loading that can trigger aftershocks)
  const double s_min = *std::min_element(aging.sigma.begin(), aging.sigma.end());
  EXPECT_GT(aging.sigma.back() - s_min, 1e-3);
  // the static margin: frozen, constant once at rest; aging after the relaxation: it rises here
  ASSERT_EQ(frozen.margin.size(), frozen.sigma.size());
  EXPECT_GT(frozen.margin.back(), 1.0);
  EXPECT_NEAR(frozen.margin.back(), frozen.margin[frozen.margin.size() / 2], 1e-9 * frozen.margin.back());
}

TEST(StopProtocol, StaticMarginIsTheEquilibriumStrengthRatioAtRest) {
  // held drive, frozen clocks: the stack settles; then 2 G_i (x_i - c_i) = sigma for every layer
  // and static_margin = min_i G_i Delta_i / |sigma| computed from the state itself
  auto sp = small_stack(8, 1.0);
  ls::LayerStack model(sp, 0.3, core::RandomStream(3));
  auto integ = ls::make_integrator(model, ls::SolverParams{});
  integ->advance_to(40.0);
  model.set_rate(40.0, 0.0);
  model.freeze_aging(40.0);
  integ->restart();
  integ->advance_to(400.0);
  const auto& x = integ->x();
  const double sig = model.sigma(400.0, x.data());
  double direct = 1e300;
  for (int i = 0; i < model.size(); ++i) {
    const auto& w = model.layer(i).well();
    EXPECT_NEAR(2.0 * model.g(i, 400.0) * (x[std::size_t(i)] - w.centre()), sig, 1e-6);
    direct = std::min(direct, model.g(i, 400.0) * w.width() / std::abs(sig));
  }
  EXPECT_NEAR(ls::static_margin(model, 400.0), direct, 1e-6 * direct);
  EXPECT_GT(direct, 1.0);
}

TEST(Params, BadValuesAreRejectedWithTheKeyNamed) {
  EXPECT_EQ(error_of({}), "");
  EXPECT_NE(error_of({"stack.layers=0"}).find("stack.layers"), std::string::npos);
  EXPECT_NE(error_of({"stack.coupling=-1"}).find("stack.coupling"), std::string::npos);
  EXPECT_NE(error_of({"stack.coupling_kind=rejuvenation", "stack.coupling=2"}).find("stack.coupling"),
            std::string::npos);
  EXPECT_NE(error_of({"stack.coupling_kind=glue"}).find("stack.coupling_kind"), std::string::npos);
  EXPECT_NE(error_of({"stack.k0=0"}).find("stack.k0"), std::string::npos);
  EXPECT_NE(error_of({"stack.delta_min=2"}).find("stack.delta_min"), std::string::npos);
  EXPECT_NE(error_of({"stack.solver=rk45"}).find("stack.solver"), std::string::npos);
  EXPECT_NE(error_of({"stack.rtol=2"}).find("stack.rtol"), std::string::npos);
  EXPECT_NE(error_of({"stack.rate=0"}).find("stack.rate"), std::string::npos);
  EXPECT_NE(error_of({"stack.band_threshold=1"}).find("stack.band_threshold"), std::string::npos);
  EXPECT_NE(error_of({"stack.rates=[0.1, -1]"}).find("stack.rates"), std::string::npos);
  EXPECT_NE(error_of({"stack.initial_age=-1"}).find("stack.initial_age"), std::string::npos);
  EXPECT_NE(error_of({"stack.rejuvenation=1.5"}).find("stack.rejuvenation"), std::string::npos);
  EXPECT_NE(error_of({"stack.sweep=sideways"}).find("stack.sweep"), std::string::npos);
  EXPECT_NE(error_of({"stack.rest_rate=0"}).find("stack.rest_rate"), std::string::npos);
  EXPECT_NE(error_of({"stack.stop_wait=-3"}).find("stack.stop_wait"), std::string::npos);
  EXPECT_NE(error_of({"stack.creep_rejuvenation=-1"}).find("stack.creep_rejuvenation"), std::string::npos);
  EXPECT_NE(error_of({"stack.creep_self=-0.5"}).find("stack.creep_self"), std::string::npos);
  EXPECT_NE(error_of({"stack.creep_eps=0"}).find("stack.creep_eps"), std::string::npos);
  EXPECT_NE(error_of({"aging.tau=-1"}).find("aging.tau"), std::string::npos);
  EXPECT_NE(error_of({"stack.drive=diagonal"}).find("stack.drive"), std::string::npos);
  EXPECT_NE(error_of({"stack.weak_layers=65"}).find("stack.weak_layers"), std::string::npos);
  EXPECT_NE(error_of({"stack.lever_reference=mine"}).find("stack.lever_reference"), std::string::npos);
  EXPECT_NE(error_of({"stack.reference_layers=0"}).find("stack.reference_layers"), std::string::npos);
  EXPECT_NE(error_of({"stack.refine=-1"}).find("stack.refine"), std::string::npos);
  EXPECT_NE(error_of({"stack.single_landscapes=-2"}).find("stack.single_landscapes"), std::string::npos);
  EXPECT_THROW(ls::LayerStack(small_stack(4, 1.0), -1.0, core::RandomStream(1)), core::Error);
  auto par = small_stack(4, 1.0);
  par.drive = ls::DriveKind::parallel;  // the stop protocol needs the series drive
  EXPECT_THROW(ls::stop_protocol(par, ls::SolverParams{}, ls::StopParams{}, 0.5, false, core::RandomStream(1)),
               core::Error);
}

// ---- the parallel drive (the homogeneous reference) and the weak zone ----------------------------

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

// ---- creep rejuvenation: the ages as ODE states ------------------------------------------------

namespace {

ls::StackParams creep_stack(int n, double b, bool age_states = false) {
  auto cfg = core::Config::from_defaults(ls::default_toml());
  cfg.set("stack.layers=" + std::to_string(n));
  cfg.set("stack.creep_rejuvenation=" + std::to_string(b));
  auto sp = ls::stack_from_config(cfg);
  sp.age_states = age_states;
  return sp;
}

struct Trajectory {
  std::vector<double> x, sigma;
  std::int64_t crossings = 0;
};

Trajectory trajectory(const ls::StackParams& sp, const ls::SolverParams& so, double rate, double t_end) {
  ls::LayerStack m(sp, rate, core::RandomStream(5));
  auto integ = ls::make_integrator(m, so);
  Trajectory tr;
  for (int k = 1; k <= 20; ++k) {
    integ->advance_to(t_end * k / 20.0);
    tr.sigma.push_back(m.sigma(integ->t(), integ->x().data()));
  }
  tr.x.assign(integ->x().begin(), integ->x().begin() + m.size());
  tr.crossings = m.crossings();
  return tr;
}

}  // namespace

TEST(CreepRejuvenation, ZeroStrengthIsTheOldModelExactly) {
  // b = 0 (the default): no age states, the clock model, bitwise the same run as without the key
  const auto plain = small_stack(8, 3.0);
  auto cfg = core::Config::from_defaults(ls::default_toml());
  cfg.set("stack.layers=8");
  cfg.set("stack.coupling=3.0");
  cfg.set("stack.initial_age=0");
  cfg.set("stack.creep_rejuvenation=0");
  const auto zero = ls::stack_from_config(cfg);
  ls::LayerStack probe(zero, 0.3, core::RandomStream(1));
  EXPECT_FALSE(probe.age_states());
  EXPECT_EQ(probe.state_size(), 8);
  for (auto kind : {ls::SolverKind::cvode, ls::SolverKind::euler}) {
    ls::SolverParams so;
    so.kind = kind;
    const auto a = trajectory(plain, so, 0.4, 60.0), b = trajectory(zero, so, 0.4, 60.0);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.sigma, b.sigma);
    EXPECT_EQ(a.crossings, b.crossings);
  }
  // the state form (ages integrated as ODE states, d tau/dt = 1) with b = 0 is the same model
  ls::SolverParams cv;
  cv.rtol = 1e-10;
  cv.atol = 1e-12;
  const auto clock = trajectory(creep_stack(8, 0.0), cv, 0.4, 60.0);
  const auto state = trajectory(creep_stack(8, 0.0, true), cv, 0.4, 60.0);
  EXPECT_EQ(clock.crossings, state.crossings);
  EXPECT_GT(clock.crossings, 5);
  for (std::size_t i = 0; i < clock.x.size(); ++i) EXPECT_NEAR(clock.x[i], state.x[i], 1e-6);
  ls::SolverParams eu;
  eu.kind = ls::SolverKind::euler;
  eu.dt = 0.005;
  const auto ce = trajectory(creep_stack(8, 0.0), eu, 0.4, 60.0);
  const auto se = trajectory(creep_stack(8, 0.0, true), eu, 0.4, 60.0);
  EXPECT_EQ(ce.crossings, se.crossings);
  for (std::size_t i = 0; i < ce.x.size(); ++i) EXPECT_NEAR(ce.x[i], se.x[i], 1e-8);
}

TEST(CreepRejuvenation, StructuredCvodeMatchesDenseAndEulerConverges) {
  // b > 0: the structured Newton matrix omits d(d tau/dt)/dx; the dense reference has the whole
  // Jacobian (central differences). Both converge to the same trajectory.
  const auto sp = creep_stack(8, 3.0);
  ls::SolverParams cv;
  cv.rtol = 1e-10;
  cv.atol = 1e-12;
  ls::SolverParams dense = cv;
  dense.kind = ls::SolverKind::cvode_dense;
  const auto a = trajectory(sp, cv, 0.4, 40.0), b = trajectory(sp, dense, 0.4, 40.0);
  EXPECT_EQ(a.crossings, b.crossings);
  EXPECT_GT(a.crossings, 5);
  for (std::size_t i = 0; i < a.x.size(); ++i) EXPECT_NEAR(a.x[i], b.x[i], 1e-6);
  ls::SolverParams eu;
  eu.kind = ls::SolverKind::euler;
  double err[2] = {0, 0};
  int k = 0;
  for (double dt : {0.01, 0.0025}) {
    eu.dt = dt;
    const auto e = trajectory(sp, eu, 0.4, 40.0);
    for (std::size_t i = 0; i < a.x.size(); ++i) err[k] = std::max(err[k], std::abs(e.x[i] - a.x[i]));
    ++k;
  }
  EXPECT_LT(err[1], 0.6 * err[0]);
  EXPECT_LT(err[1], 0.05);
}

TEST(CreepRejuvenation, NeighbourSlipLowersTheAge) {
  // the rate law itself: d tau_i/dt = 1 - b tau_i (a(v_{i-1}) + a(v_{i+1})), 0 when frozen
  const auto sp = creep_stack(4, 2.0);
  ls::LayerStack m(sp, 0.3, core::RandomStream(2));
  std::vector<double> y = m.initial_state(), yd(8), v(4);
  ASSERT_EQ(y.size(), 8u);
  y[0] = 0.2;  // displaced: layers move
  y[5] = 3.0;
  m.rhs(1.0, y.data(), yd.data());
  m.velocity(1.0, y.data(), v.data());
  auto a = [](double u) { return std::sqrt(u * u + 1e-12) - 1e-6; };
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(yd[std::size_t(4 + i)], 1.0 - 2.0 * y[std::size_t(4 + i)] * (a(v[std::size_t((i + 3) % 4)]) + a(v[std::size_t((i + 1) % 4)])), 1e-12);
  EXPECT_NEAR(m.age_of(1, 1.0, y.data()), 3.0, 0.0);
  m.freeze_aging(0.5);
  m.rhs(1.0, y.data(), yd.data());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(yd[std::size_t(4 + i)], 0.0);
}

TEST(StopProtocol, CreepRejuvenationGivesAftershocksAndFrozenNone) {
  // scenes/stack_aftershocks.toml in small (N = 24): creep rejuvenation b = 70, G = 2 + log(1 + s/10)
  auto cfg = core::Config::from_defaults(ls::default_toml());
  for (const char* s : {"stack.layers=24", "stack.creep_rejuvenation=70", "aging.kind=\"log\"", "aging.g0=2",
                        "aging.tau0=10"})
    cfg.set(s);
  const auto sp = ls::stack_from_config(cfg);
  const ls::StopParams p{.rate = 0.3, .drive_strain = 15.0, .wait = 200.0, .rest_rate = 0.01, .samples = 400,
                         .frames = 10};
  const core::RandomStream root(2);
  const auto aging = ls::stop_protocol(sp, ls::SolverParams{}, p, 0.5, false, root);
  const auto frozen = ls::stop_protocol(sp, ls::SolverParams{}, p, 0.5, true, root);
  ASSERT_GE(aging.t_rest, 0.0);
  ASSERT_GE(frozen.t_rest, 0.0);
  EXPECT_GT(aging.events.size(), 0u);
  EXPECT_EQ(frozen.events.size(), 0u);
  for (const auto& e : aging.events) {
    EXPECT_GT(e.t_start, aging.t_rest);
    EXPECT_GT(e.drop, p.aftershock_drop);
  }
  // frozen: at rest for good, the stress flat after the relaxation
  EXPECT_LT(frozen.max_rate.back(), 1e-6);
  EXPECT_NEAR(frozen.sigma.back(), frozen.sigma[frozen.sigma.size() / 2], 1e-6);
}

TEST(StopProtocol, AftershockSceneIsAValidConfig) {
  auto cfg = core::Config::from_defaults(ls::default_toml());
  cfg.merge_file(std::string(AGINGSHEAR_TEST_DATA) + "/../../scenes/stack_aftershocks.toml");
  const auto sp = ls::stack_from_config(cfg);
  const auto stop = ls::stop_from_config(cfg);
  EXPECT_EQ(sp.creep_rejuvenation, 70.0);
  EXPECT_EQ(aging::kind_name(sp.interface.aging.law), "log");
  EXPECT_NEAR(sp.interface.aging.value(0.0), 2.0, 1e-12);
  EXPECT_EQ(stop.rest_rate, 0.01);
  ls::LayerStack m(sp, stop.rate, core::RandomStream(1));
  EXPECT_TRUE(m.age_states());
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
