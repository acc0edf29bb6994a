// tests/events/test_noise_floor.cpp -- the measured noise floor: white noise, drift, outliers,
// bounded memory, and the error of a noiseless trace.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "events/catalogue.hpp"
#include "events/noise_floor.hpp"
#include "support.hpp"

using namespace events_test;

TEST(EventsNoiseFloor, WhiteNoiseGivesSqrt2Sigma) {
  const double s = 0.01;
  const auto nf = events::measure_noise_floor(sigmas(white(40000, s, 3)));
  EXPECT_NEAR(nf.floor, std::sqrt(2.0) * s, 0.03 * std::sqrt(2.0) * s);
  EXPECT_NEAR(nf.baseline, 0.0, 0.05 * s);
  EXPECT_EQ(nf.increments, 39999u);
  EXPECT_EQ(nf.used, 39999u);
  EXPECT_EQ(nf.stride, 1u);
}

TEST(EventsNoiseFloor, DriftMovesTheBaselineNotTheFloor) {
  const double s = 0.01, rate = 0.02;  // loading of 2 noise sigmas per sample
  auto tr = white(40000, s, 4);
  for (std::size_t i = 0; i < tr.size(); ++i) tr[i].sigma += rate * double(i);
  const auto nf = events::measure_noise_floor(sigmas(tr));
  EXPECT_NEAR(nf.baseline, rate, 0.05 * s);
  EXPECT_NEAR(nf.floor, std::sqrt(2.0) * s, 0.03 * std::sqrt(2.0) * s);
}

TEST(EventsNoiseFloor, RareDropsDoNotMoveIt) {
  // A sawtooth with a drop every 50 samples (2% of the increments are outliers of 40 floors).
  const double s = 0.01;
  const auto nf = events::measure_noise_floor(sigmas(sawtooth(40000, 50, 0.005, 0.6, s, 5)));
  EXPECT_NEAR(nf.floor, std::sqrt(2.0) * s, 0.06 * std::sqrt(2.0) * s);
}

TEST(EventsNoiseFloor, MemoryIsBoundedAndTheSubsampleAgrees) {
  const double s = 0.01;
  const auto tr = sigmas(white(1000000, s, 6));
  events::NoiseFloorMeter small(4096);
  for (double x : tr) {
    small.add(x);
    ASSERT_LE(small.stored(), 4096u);
  }
  const auto a = small.result();
  const auto b = events::measure_noise_floor(tr);  // 2^17 kept
  EXPECT_GE(a.stride, 256u);
  EXPECT_GE(a.used, 2048u);
  EXPECT_EQ(a.increments, 999999u);
  EXPECT_NEAR(a.floor, std::sqrt(2.0) * s, 0.05 * std::sqrt(2.0) * s);
  EXPECT_NEAR(b.floor, std::sqrt(2.0) * s, 0.01 * std::sqrt(2.0) * s);
}

TEST(EventsNoiseFloor, StreamingEqualsBatch) {
  const auto tr = sigmas(sawtooth(5000, 40, 0.01, 0.5, 0.01, 7));
  events::NoiseFloorMeter m(1024);
  for (double x : tr) m.add(x);
  const auto a = m.result(), b = events::measure_noise_floor(tr, 1024);
  EXPECT_EQ(a.floor, b.floor);
  EXPECT_EQ(a.baseline, b.baseline);
  EXPECT_EQ(a.used, b.used);
}

TEST(EventsNoiseFloor, NoiselessTraceNeedsAnAbsoluteMinimum) {
  std::vector<double> flat(100, 2.0);
  const auto nf = events::measure_noise_floor(flat);
  EXPECT_EQ(nf.floor, 0.0);
  events::CatalogueSpec spec;
  EXPECT_THROW(events::detector_params(spec, nf), core::Error);
  spec.min_drop = 0.1;
  const auto p = events::detector_params(spec, nf);
  EXPECT_EQ(p.threshold, 0.1);
  EXPECT_EQ(p.step, 0.0);
}

TEST(EventsNoiseFloor, TooSmallCapacityIsAnError) { EXPECT_THROW(events::NoiseFloorMeter(4), core::Error); }
