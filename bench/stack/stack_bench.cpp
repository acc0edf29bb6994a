// bench/stack/stack_bench.cpp -- the stack's structured Newton solve against a dense LU, and the
// cost per well crossing of each solver (N = 64 band regime, gdot = 0.3).
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cmath>

#include "core/config.hpp"
#include "layer_stack/solvers.hpp"
#include "layer_stack/stack.hpp"
#include "layer_stack/tridiagonal.hpp"

namespace ls = layer_stack;

static void newton_inputs(int n, std::vector<double>& d, std::vector<double>& b) {
  d.resize(std::size_t(n));
  b.resize(std::size_t(n));
  for (int i = 0; i < n; ++i) {
    d[std::size_t(i)] = 7.0 + 0.5 * std::sin(0.3 * i);
    b[std::size_t(i)] = std::cos(0.7 * i);
  }
}

// (M - gamma diag(s) + gamma k0/N 1 1^T) z = r: factor + solve, structured.
static void BM_NewtonStructured(benchmark::State& st) {
  const int n = int(st.range(0));
  std::vector<double> d, b, z(static_cast<std::size_t>(n));
  newton_inputs(n, d, b);
  ls::PeriodicTridiagonal t;
  for (auto _ : st) {
    t.factor(n, d.data(), 3.0, 0.3 / n);
    t.solve(b.data(), z.data());
    benchmark::DoNotOptimize(z.data());
  }
}
BENCHMARK(BM_NewtonStructured)->RangeMultiplier(4)->Range(16, 1024);

// The same system through a dense LU (what a dense SUNDIALS solver does at every setup).
static void BM_NewtonDenseLU(benchmark::State& st) {
  const int n = int(st.range(0));
  std::vector<double> d, b;
  newton_inputs(n, d, b);
  Eigen::MatrixXd A = Eigen::MatrixXd::Constant(n, n, 0.3 / n);
  for (int i = 0; i < n; ++i) {
    A(i, i) += d[std::size_t(i)];
    A(i, (i + 1) % n) -= 3.0;
    A(i, (i + n - 1) % n) -= 3.0;
  }
  const Eigen::Map<Eigen::VectorXd> rhs(b.data(), n);
  for (auto _ : st) {
    Eigen::VectorXd z = A.partialPivLu().solve(rhs);
    benchmark::DoNotOptimize(z.data());
  }
}
BENCHMARK(BM_NewtonDenseLU)->RangeMultiplier(4)->Range(16, 1024);

// Stack at N = 64, gdot = 0.3 (band regime) over t in [0, 150]: time per crossing.
static void BM_StackSolver(benchmark::State& st) {
  auto cfg = core::Config::from_defaults(ls::default_toml());
  const auto sp = ls::stack_from_config(cfg);
  ls::SolverParams so;
  so.kind = static_cast<ls::SolverKind>(st.range(0));
  so.dt = 0.005;
  std::int64_t crossings = 0;
  for (auto _ : st) {
    ls::LayerStack m(sp, 0.3, core::RandomStream(1));
    auto integ = ls::make_integrator(m, so);
    integ->advance_to(150.0);
    crossings += m.crossings();
  }
  st.SetLabel(ls::to_string(so.kind));
  st.counters["us_per_crossing"] =
      benchmark::Counter(double(crossings) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_StackSolver)->Arg(int(ls::SolverKind::cvode))->Arg(int(ls::SolverKind::cvode_dense))
    ->Arg(int(ls::SolverKind::euler))->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
