// tests/layer_stack/test_params.cpp -- bad values are rejected with the key named.
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/error.hpp"
#include "support.hpp"

namespace {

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
