// tests/layer_stack/test_tridiagonal.cpp -- the periodic tridiagonal plus rank-one solver of the
// Newton systems, against Eigen's dense LU.
#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "layer_stack/tridiagonal.hpp"
#include "support.hpp"

namespace {

Eigen::MatrixXd dense_of(int n, const std::vector<double>& d, double e, double c) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Constant(n, n, c);
  for (int i = 0; i < n; ++i) {
    A(i, i) += d[std::size_t(i)];
    A(i, (i + 1) % n) -= e;
    A(i, (i + n - 1) % n) -= e;
  }
  return A;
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
