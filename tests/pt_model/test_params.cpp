// tests/pt_model/test_params.cpp -- parameter checks name the key; a solver refuses a model it
// cannot solve.
#include <string>

#include "core/config.hpp"
#include "core/error.hpp"
#include "support.hpp"

TEST(Params, BadValuesNameTheKey) {
  auto expect_error = [](const std::string& set, const std::string& key) {
    auto cfg = core::Config::from_defaults(default_toml());
    cfg.set(set);
    try {
      model_from_config(cfg);
      flowcurve_from_config(cfg);
      solver_from_config(cfg);
      FAIL() << set;
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error("pt.delta_min=2.0", "pt.delta_min = 2 > pt.delta_max = 1.5");
  expect_error("pt.k0=0", "pt.k0");
  expect_error("pt.k0=-1", "pt.k0");
  expect_error("pt.rates=[1e-3,-1e-2]", "pt.rates");
  expect_error("pt.solver=rk5", "pt.solver");
  expect_error("pt.dt=0", "pt.dt");
  SolverParams sp;
  ModelParams cos = paper(false);
  cos.landscape.kind = LandscapeKind::cosine;
  EXPECT_THROW(make_solver(sp, cos), core::Error);
}
