// tests/layer_stack/test_creep.cpp -- creep rejuvenation, the ages as ODE states: b = 0 is the clock
// model bit for bit, structured CVODE against dense and Euler, the rate law itself.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/config.hpp"
#include "support.hpp"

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
