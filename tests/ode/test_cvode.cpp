// tests/ode/test_cvode.cpp -- the CVODE wrapper: the custom linear-solver hook against the dense
// LU and the exact solution, and its errors (checked at construction, carried out of callbacks).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "ode/cvode.hpp"

namespace {
// y' = A y with A = [[-a, b], [0, -c]]: exact y2 = y2(0) e^{-c t},
// y1 = e^{-a t} (y1(0) + b y2(0) (1 - e^{-(c - a) t}) / (c - a)).
struct Linear2 {
  double a = 1.0, b = 0.5, c = 30.0;
  void rhs(const double* y, double* yd) const {
    yd[0] = -a * y[0] + b * y[1];
    yd[1] = -c * y[1];
  }
};
}  // namespace

TEST(CvodeIntegrator, CustomLinearSolverMatchesDenseAndExact) {
  const Linear2 m;
  ode::CvodeIntegrator::Options o;
  o.rtol = 1e-10;
  o.atol = {1e-12};
  int setups = 0, solves = 0;
  double gamma = 0.0;
  auto run = [&](bool custom) {
    ode::CvodeIntegrator::Options oo = o;
    if (custom) {
      // (I - gamma A) x = b, upper triangular: back substitution with the gamma of the setup.
      oo.linear_solver.setup = [&](double, const double*, double g) {
        ++setups;
        gamma = g;
      };
      oo.linear_solver.solve = [&](const double* r, double* x) {
        ++solves;
        x[1] = r[1] / (1.0 + gamma * m.c);
        x[0] = (r[0] + gamma * m.b * x[1]) / (1.0 + gamma * m.a);
        return 0;
      };
    }
    ode::CvodeIntegrator cv(
        2, 1, [&](double, const double* y, double* yd) { m.rhs(y, yd); },
        [](double, const double* y, double* g) { g[0] = y[0] - 0.5; }, {}, oo);
    const double y0[2] = {1.0, 1.0};
    cv.reinit(0.0, y0);
    double t = 0.0, y[2] = {0, 0};
    EXPECT_EQ(cv.advance(10.0, t, y), ode::CvodeIntegrator::Stop::root);  // y1 falls through 0.5
    const double troot = t;
    cv.reinit(t, y);
    EXPECT_EQ(cv.advance(2.0, t, y), ode::CvodeIntegrator::Stop::reached);
    return std::array<double, 3>{troot, y[0], y[1]};
  };
  const auto dense = run(false);
  const auto custom = run(true);
  EXPECT_GT(setups, 0);
  EXPECT_GT(solves, setups);
  const double t = 2.0;
  const double y2 = std::exp(-m.c * t);
  const double y1 = std::exp(-m.a * t) * (1.0 + m.b * (1.0 - std::exp(-(m.c - m.a) * t)) / (m.c - m.a));
  EXPECT_NEAR(custom[1], y1, 1e-8);
  EXPECT_NEAR(custom[2], y2, 1e-8);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(custom[std::size_t(k)], dense[std::size_t(k)], 1e-8);
}

TEST(CvodeIntegrator, CustomLinearSolverErrorsAreCarriedAndCheckedAtConstruction) {
  ode::CvodeIntegrator::Options o;
  o.linear_solver.setup = [](double, const double*, double) {};
  auto rhs = [](double, const double* y, double* yd) { yd[0] = -y[0]; };
  EXPECT_THROW(ode::CvodeIntegrator(1, 0, rhs, {}, {}, o), core::Error);  // solve missing
  o.linear_solver.solve = [](const double*, double*) -> int { throw std::runtime_error("solve failed"); };
  EXPECT_THROW(ode::CvodeIntegrator(1, 0, rhs, {}, [](double, const double*, double* j) { j[0] = -1; }, o),
               core::Error);  // both a Jacobian and a custom solver
  ode::CvodeIntegrator cv(1, 0, rhs, {}, {}, o);
  const double y0 = 1.0;
  cv.reinit(0.0, &y0);
  double t = 0.0, y = 0.0;
  EXPECT_THROW(cv.advance(1.0, t, &y), std::runtime_error);
}
