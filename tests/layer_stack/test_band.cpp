// tests/layer_stack/test_band.cpp -- band detection on synthetic slip-rate profiles.
#include <vector>

#include "core/error.hpp"
#include "support.hpp"

TEST(BandDetection, SyntheticProfiles) {
  std::vector<double> r(20, 0.01);
  for (int i = 5; i < 11; ++i) r[std::size_t(i)] = 2.0;
  auto b = ls::detect_band(r, 0.5);
  EXPECT_EQ(b.width, 6);
  EXPECT_DOUBLE_EQ(b.centre, 7.5);
  EXPECT_NEAR(b.rate, 2.0, 1e-12);
  EXPECT_EQ(b.clusters, 1);
  // wrapping around the periodic boundary: layers 17..19 and 0..1
  std::vector<double> w(20, 0.0);
  for (int i : {17, 18, 19, 0, 1}) w[std::size_t(i)] = 1.0;
  b = ls::detect_band(w, 0.5);
  EXPECT_EQ(b.width, 5);
  EXPECT_DOUBLE_EQ(b.centre, 19.0);
  EXPECT_EQ(b.clusters, 1);
  // two bands: the larger is the band, two clusters
  std::vector<double> two(30, 0.0);
  for (int i = 2; i < 5; ++i) two[std::size_t(i)] = 1.0;
  for (int i = 12; i < 20; ++i) two[std::size_t(i)] = 1.2;
  b = ls::detect_band(two, 0.5);
  EXPECT_EQ(b.width, 8);
  EXPECT_EQ(b.clusters, 2);
  EXPECT_EQ(b.sliding, 11);
  // scattered single layers (mean field)
  std::vector<double> sc(30, 0.0);
  for (int i = 0; i < 30; i += 5) sc[std::size_t(i)] = 1.0;
  b = ls::detect_band(sc, 0.5);
  EXPECT_EQ(b.width, 1);
  EXPECT_EQ(b.clusters, 6);
  // uniform, all zero, and below the floor
  b = ls::detect_band(std::vector<double>(10, 0.3), 0.5);
  EXPECT_EQ(b.width, 10);
  b = ls::detect_band(std::vector<double>(10, 0.0), 0.5);
  EXPECT_EQ(b.width, 0);
  b = ls::detect_band(std::vector<double>(10, 1e-4), 0.5, 0.01);
  EXPECT_EQ(b.width, 0);
  EXPECT_THROW(ls::detect_band(r, 1.5), core::Error);
}
