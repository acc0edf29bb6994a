// tests/layer_stack/test_stop.cpp -- the stop protocol: the frozen control, the static margin at
// rest, aftershocks with creep rejuvenation and none frozen, the aftershock scene.
#include <algorithm>
#include <cmath>
#include <string>

#include "core/config.hpp"
#include "support.hpp"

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
