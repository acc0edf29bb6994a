// tests/layer_stack/test_solvers.cpp -- the integrators: structured CVODE against the dense reference,
// implicit Euler converging; Integrator::run hands frames, samples and crossings to its observer.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "support.hpp"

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

TEST(Solvers, RunHandsFramesSamplesAndCrossingsToTheObserver) {
  // Integrator::run from t = 5 over 40 time units, 7 samples and 3 frames (the last at an exact
  // end): the frames' slip rates and the samples' states are those of plain advance_to calls at
  // the same times on a twin stack; every crossing of the run, and only those, is reported.
  auto sp = small_stack(8, 3.0);
  struct Keep : ls::Observer {
    std::vector<double> sample_t, frame_t;
    std::vector<std::vector<double>> x, rates;
    std::vector<ls::Crossing> crossings;
    void on_crossing(const ls::Crossing& c) override { crossings.push_back(c); }
    void on_frame(const ls::Frame& f) override {
      frame_t.push_back(f.t);
      rates.push_back(f.rates);
    }
    void on_sample(const ls::Sample& s) override {
      sample_t.push_back(s.t);
      x.push_back(s.x);
    }
  } keep;
  ls::LayerStack m(sp, 0.4, core::RandomStream(7)), twin(sp, 0.4, core::RandomStream(7));
  auto integ = ls::make_integrator(m, ls::SolverParams{});
  auto ref = ls::make_integrator(twin, ls::SolverParams{});
  integ->advance_to(5.0);
  ref->advance_to(5.0);
  const std::int64_t before = m.crossings();
  ls::RunLimits lim{.start = 5.0, .span = 40.0, .samples = 7, .frames = 3, .end = 45.0};
  integ->run(lim, keep);
  ASSERT_EQ(keep.sample_t.size(), 7u);
  ASSERT_EQ(keep.frame_t.size(), 3u);
  EXPECT_EQ(keep.frame_t.back(), 45.0);
  std::vector<double> x_frame = ref->x();
  std::size_t f = 0;
  for (std::size_t k = 0; k < 7; ++k) {
    const double ts = 5.0 + 40.0 * double(k + 1) / 7.0;
    while (f < 3 && 5.0 + (40.0 / 3) * double(f + 1) <= ts * (1 + 1e-15)) {  // frames first at a tie
      ref->advance_to(keep.frame_t[f]);
      EXPECT_EQ(keep.rates[f], ls::slip_rates(ref->x(), x_frame, 40.0 / 3, 8)) << "frame " << f;
      x_frame = ref->x();
      ++f;
    }
    EXPECT_EQ(keep.sample_t[k], ts);
    ref->advance_to(ts);
    EXPECT_EQ(keep.x[k], ref->x()) << "sample " << k;
  }
  EXPECT_GT(keep.crossings.size(), 3u);
  EXPECT_EQ(std::int64_t(keep.crossings.size()), m.crossings() - before);
  for (const auto& c : keep.crossings) {
    EXPECT_GT(c.t, 5.0);
    EXPECT_LE(c.t, 45.0);
  }
  // after the run the observer hears nothing more
  const std::size_t heard = keep.crossings.size();
  integ->advance_to(100.0);
  EXPECT_GT(m.crossings() - before, std::int64_t(heard));
  EXPECT_EQ(keep.crossings.size(), heard);
}
