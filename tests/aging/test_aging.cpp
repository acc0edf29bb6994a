// tests/aging/test_aging.cpp -- every aging law: value at 0, derivative against finite
// differences, integral against GSL quadrature, validation of bad parameters.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "aging/aging.hpp"
#include "core/config.hpp"
#include "core/error.hpp"

namespace {

struct NamedLaw {
  std::string name;
  aging::Law law;
  double g_at_0;  // stated in aging.hpp
};

void PrintTo(const NamedLaw& l, std::ostream* os) { *os << l.name; }

std::vector<NamedLaw> all_laws() {
  return {
      {"none_pt", aging::Constant{1.0}, 1.0},
      {"none_md", aging::Constant{0.0}, 0.0},
      {"exp_saturation", aging::ExpSaturation{4.0, 10.0}, 1.0},
      {"exp_saturation_strong", aging::ExpSaturation{25.0, 0.3}, 1.0},
      {"log", aging::Logarithmic{30.0, 0.0}, 0.0},
      {"log_offset", aging::Logarithmic{2.0, 1.0}, 1.0},
      {"bounded_log", aging::BoundedLog{30.0, 3.0e4, 0.0}, 0.0},
      {"bounded_log_offset", aging::BoundedLog{1.0, 50.0, 1.0}, 1.0},
      {"power", aging::PowerLaw{30.0, 0.5, 0.0}, 0.0},
      {"power_linear", aging::PowerLaw{5.0, 1.0, 1.0}, 1.0},
      {"power_small", aging::PowerLaw{1.0, 0.1, 0.0}, 0.0},
  };
}

// Ages spanning the small-s series branches, the switch points and large ages.
const std::vector<double> kAges = {1e-9, 1e-6, 1e-3, 0.04, 0.3, 1.0, 1.5, 2.9,
                                   10.0, 31.0, 77.7, 300.0, 1e3, 2.5e4, 1e6};

double gsl_integral(const aging::Law& law, double s) {
  gsl_set_error_handler_off();
  auto f = [](double u, void* p) { return aging::value(*static_cast<const aging::Law*>(p), u); };
  gsl_function F;
  F.function = +f;
  F.params = const_cast<aging::Law*>(&law);
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(2000);
  double result = 0, err = 0;
  // Split at points where the law changes scale, so the adaptive rule sees smooth pieces.
  std::vector<double> pts = {0.0};
  for (double b : {1e-3, 1e-1, 1.0, 10.0, 100.0, 1e3, 1e4, 1e5}) {
    if (b < s) pts.push_back(b);
  }
  pts.push_back(s);
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    gsl_integration_qag(&F, pts[i], pts[i + 1], 0.0, 1e-13, 2000, GSL_INTEG_GAUSS61, w, &result,
                        &err);
    total += result;
  }
  gsl_integration_workspace_free(w);
  return total;
}

class AgingLaws : public ::testing::TestWithParam<NamedLaw> {};

TEST_P(AgingLaws, ValueAtZeroIsStated) {
  const auto& p = GetParam();
  EXPECT_DOUBLE_EQ(aging::value(p.law, 0.0), p.g_at_0);
  EXPECT_EQ(aging::integral(p.law, 0.0), 0.0);
}

TEST_P(AgingLaws, DerivativeMatchesFiniteDifferences) {
  const auto& p = GetParam();
  for (double s : kAges) {
    // Richardson-extrapolated central difference: error O(h^4).
    const double h = std::max(1e-4, 1e-3 * s);
    auto d = [&](double hh) {
      return (aging::value(p.law, s + hh) - aging::value(p.law, s - hh)) / (2 * hh);
    };
    double fd = s > h ? (4 * d(h / 2) - d(h)) / 3
                      : (aging::value(p.law, s + h) - aging::value(p.law, s)) / h;  // one-sided
    double exact = aging::derivative(p.law, s);
    double scale = std::max(std::abs(exact), 1e-12);
    double tol = s > h ? 1e-7 : 1e-2;  // the one-sided difference is only first order
    EXPECT_NEAR(fd, exact, tol * scale + 1e-12) << p.name << " at s = " << s;
  }
}

TEST_P(AgingLaws, DerivativeToRelative1e10) {
  // A sharper check at well-conditioned ages: the complex-step-free 8th-order stencil.
  const auto& p = GetParam();
  for (double s : {0.5, 3.0, 20.0, 200.0}) {
    const double h = 1e-2 * std::max(1.0, s * 0.05);
    auto G = [&](double x) { return aging::value(p.law, x); };
    double fd = (672 * (G(s + h) - G(s - h)) - 168 * (G(s + 2 * h) - G(s - 2 * h)) +
                 32 * (G(s + 3 * h) - G(s - 3 * h)) - 3 * (G(s + 4 * h) - G(s - 4 * h))) /
                (840 * h);
    double exact = aging::derivative(p.law, s);
    // 1e-10 relative, plus the stencil's round-off floor ~ eps |G| / h (it dominates only
    // where G has saturated and G' is tiny next to G).
    double floor = 1e-14 * std::abs(G(s)) / h;
    EXPECT_NEAR(fd, exact, 1e-10 * std::abs(exact) + floor) << p.name << " at s = " << s;
  }
}

TEST_P(AgingLaws, IntegralMatchesQuadrature) {
  const auto& p = GetParam();
  for (double s : kAges) {
    double exact = aging::integral(p.law, s);
    double quad = gsl_integral(p.law, s);
    if (quad == 0.0) {
      EXPECT_EQ(exact, 0.0) << p.name;
      continue;
    }
    EXPECT_NEAR(exact / quad, 1.0, 1e-10) << p.name << " at s = " << s;
  }
}

TEST_P(AgingLaws, IntegralIsAntiderivative) {
  // d/ds int_0^s G = G(s), checked by a central difference of the integral.
  const auto& p = GetParam();
  for (double s : {0.7, 5.0, 60.0}) {
    const double h = 1e-4 * s;
    double d = (aging::integral(p.law, s + h) - aging::integral(p.law, s - h)) / (2 * h);
    double g = aging::value(p.law, s);
    EXPECT_NEAR(d, g, 1e-6 * std::max(1.0, std::abs(g))) << p.name;
  }
}

INSTANTIATE_TEST_SUITE_P(All, AgingLaws, ::testing::ValuesIn(all_laws()),
                         [](const auto& info) { return info.param.name; });

TEST(Aging, ExpSaturationLimits) {
  aging::ExpSaturation l{4.0, 10.0};
  EXPECT_NEAR(aging::value(l, 1e4), 4.0, 1e-12);
  EXPECT_NEAR(aging::value(l, 10.0), 4.0 - 3.0 * std::exp(-1.0), 1e-14);
}

TEST(Aging, BoundedLogSaturates) {
  aging::BoundedLog l{30.0, 3.0e4, 0.0};
  EXPECT_NEAR(aging::value(l, 1e12), std::log(1000.0), 1e-6);
  // Logarithmic in the middle: close to the plain log law for s << tau1.
  EXPECT_NEAR(aging::value(l, 300.0), std::log1p(10.0), 0.011);
}

TEST(Aging, FrozenClocksDoNotAdvance) {
  aging::Aging a{aging::Logarithmic{30.0, 0.0}, false};
  EXPECT_DOUBLE_EQ(a.advance(5.0, 0.5), 5.5);
  a.frozen = true;
  EXPECT_DOUBLE_EQ(a.advance(5.0, 0.5), 5.0);
}

// ---- construction from configuration -------------------------------------------------------

core::Config aging_config(const std::string& kind) {
  auto cfg = core::Config::from_defaults(aging::default_toml(kind));
  return cfg;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(AgingConfig, DefaultsBuildThePapersLaws) {
  auto pt = aging::from_config(aging_config("exp_saturation"), 1.0);
  ASSERT_TRUE(std::holds_alternative<aging::ExpSaturation>(pt.law));
  EXPECT_EQ(std::get<aging::ExpSaturation>(pt.law).gmax, 4.0);
  EXPECT_EQ(std::get<aging::ExpSaturation>(pt.law).tau, 10.0);
  auto md = aging::from_config(aging_config("log"), 0.0);
  ASSERT_TRUE(std::holds_alternative<aging::Logarithmic>(md.law));
  EXPECT_EQ(std::get<aging::Logarithmic>(md.law).tau0, 30.0);
  auto none_md = aging::from_config(aging_config("none"), 0.0);
  EXPECT_EQ(none_md.value(100.0), 0.0);
  auto none_pt = aging::from_config(aging_config("none"), 1.0);
  EXPECT_EQ(none_pt.value(100.0), 1.0);
  EXPECT_TRUE(none_pt.is_constant());
}

TEST(AgingConfig, BadValuesNameTheKeyAndRange) {
  {
    auto cfg = aging_config("exp_saturation");
    cfg.set("aging.gmax=0.5");
    auto msg = error_of([&] { aging::from_config(cfg, 1.0); });
    EXPECT_NE(msg.find("aging.gmax"), std::string::npos) << msg;
    EXPECT_NE(msg.find(">= 1"), std::string::npos) << msg;
  }
  {
    auto cfg = aging_config("exp_saturation");
    cfg.set("aging.tau=0");
    auto msg = error_of([&] { aging::from_config(cfg, 1.0); });
    EXPECT_NE(msg.find("aging.tau "), std::string::npos) << msg;
    EXPECT_NE(msg.find("> 0"), std::string::npos) << msg;
  }
  {
    auto cfg = aging_config("log");
    cfg.set("aging.tau0=-3");
    auto msg = error_of([&] { aging::from_config(cfg, 0.0); });
    EXPECT_NE(msg.find("aging.tau0"), std::string::npos) << msg;
  }
  {
    auto cfg = aging_config("bounded_log");
    cfg.set("aging.tau1=10");  // below tau0 = 30
    auto msg = error_of([&] { aging::from_config(cfg, 0.0); });
    EXPECT_NE(msg.find("aging.tau1"), std::string::npos) << msg;
  }
  {
    auto cfg = aging_config("power");
    cfg.set("aging.exponent=1.5");
    auto msg = error_of([&] { aging::from_config(cfg, 0.0); });
    EXPECT_NE(msg.find("aging.exponent"), std::string::npos) << msg;
  }
  {
    auto cfg = aging_config("sqrt");
    auto msg = error_of([&] { aging::from_config(cfg, 0.0); });
    EXPECT_NE(msg.find("aging.kind"), std::string::npos) << msg;
    EXPECT_NE(msg.find("exp_saturation"), std::string::npos) << msg;  // lists the valid kinds
  }
}

TEST(Aging, LogarithmicFastPathMatchesValue) {
  for (const aging::Logarithmic l : {aging::Logarithmic{30.0, 0.0}, aging::Logarithmic{2.0, 1.0},
                                     aging::Logarithmic{1e-3, 0.5}, aging::Logarithmic{1e4, 0.0}}) {
    const aging::Law law = l;
    const double lt = std::log(l.tau0);
    for (double s = 0.0; s <= 1e8; s = s < 1e-6 ? s + 1e-7 : s * 1.37) {
      EXPECT_NEAR(l.value_fast(s), aging::value(law, s), 1e-14) << "tau0 " << l.tau0 << " s " << s;
      EXPECT_EQ(l.value_fast(s), l.value_fast(s, lt));
    }
    EXPECT_NEAR(l.value_fast(1e8), aging::value(law, 1e8), 1e-14);
    EXPECT_EQ(l.value_fast(0.0), l.g0);
  }
}

}  // namespace
