// tests/core/test_validate.cpp -- the shared validation helpers.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/validate.hpp"

namespace {

TEST(Validate, RequireNamesKeyValueAndRange) {
  EXPECT_NO_THROW(core::require(true, "pt.k0", -1.0, "must be > 0"));
  try {
    core::require(false, "pt.k0", -0.25, "must be > 0");
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_STREQ(e.what(), "pt.k0 = -0.25 is out of range: must be > 0");
  }
}

TEST(Validate, ChoiceListsTheAllowedValues) {
  EXPECT_EQ(core::choice("pt.solver", "cvode", {"exact", "cvode", "gsl"}), 1u);
  try {
    core::choice("pt.solver", "rk45", {"exact", "cvode", "gsl"});
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_STREQ(e.what(), "pt.solver = \"rk45\" is unknown: must be exact, cvode or gsl");
  }
}

TEST(Validate, LogRangeHitsBothEnds) {
  auto r = core::log_range(1e-5, 10.0, 13);
  ASSERT_EQ(r.size(), 13u);
  EXPECT_DOUBLE_EQ(r.front(), 1e-5);
  EXPECT_NEAR(r.back(), 10.0, 1e-12);
  EXPECT_NEAR(r[4] / r[3], r[1] / r[0], 1e-12);
  EXPECT_EQ(core::log_range(3.0, 5.0, 1), std::vector<double>{3.0});
}

}  // namespace
