// tests/md/test_ratemap.cpp -- md ratemap on synthetic snapshots: uniform shear gives gdot in
// every cell (the boundary row and wrapped images included), a band gives its band measures,
// windows take the run's last snapshots and refuse what they cannot hold.
#include <cmath>

#include "core/error.hpp"
#include "md/ratemap.hpp"
#include "support.hpp"

namespace {
constexpr double kRate = 0.01, kLx = 20.0, kLy = 30.0;

// A snapshot with 2 disks per cell of an nx x ny grid, at the cell's x quarter points and at
// the row centre y, moving with u(row); one extra disk is given outside the cell (below y = 0,
// beyond x = L_x) as a sheared image of a disk of the top row.
md::Snapshot synthetic(int nx, int ny, double strain, const std::vector<double>& u, bool image) {
  md::Snapshot s;
  s.box.lx = kLx, s.box.ly = kLy, s.box.rate = kRate;
  s.box.offset = std::fmod(strain * kLy + 0.5 * kLx, kLx) - 0.5 * kLx;
  s.strain = strain, s.time = strain / kRate, s.step = std::llround(s.time / 0.01);
  const double h = kLy / ny, w = kLx / nx;
  const std::size_t n = std::size_t(2 * nx * ny) + (image ? 1 : 0);
  s.particles.resize(n);
  std::size_t i = 0;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix)
      for (double q : {0.25, 0.75}) {
        s.particles.x[i] = (ix + q) * w, s.particles.y[i] = (iy + 0.5) * h;
        s.particles.vx[i] = u[std::size_t(iy)], s.particles.radius[i] = 0.5;
        ++i;
      }
  if (image) {  // the image below of a disk at (x0, L_y - h/2) in the top row: x - offset, v_x - gdot L_y
    const double x0 = 0.5 * w;
    s.particles.x[i] = x0 - s.box.offset + kLx, s.particles.y[i] = -0.5 * h;
    s.particles.vx[i] = u[std::size_t(ny - 1)] - kRate * kLy, s.particles.radius[i] = 0.5;
  }
  return s;
}

std::vector<double> uniform_u(int ny) {
  std::vector<double> u(static_cast<std::size_t>(ny));
  for (int k = 0; k < ny; ++k) u[std::size_t(k)] = kRate * ((k + 0.5) * kLy / ny - 0.5 * kLy);
  return u;
}
}  // namespace

TEST(RateMap, UniformShearIsGdotInEveryCell) {
  const int nx = 8, ny = 10;
  std::vector<md::BinnedSnapshot> snaps;
  for (int k = 0; k < 4; ++k) snaps.push_back(md::bin_snapshot(synthetic(nx, ny, 0.01 * k, uniform_u(ny), true), nx, ny));
  const std::size_t first = md::window_first(snaps, 0.02);
  EXPECT_EQ(first, 1u);  // the last 3 snapshots span 0.02
  const auto m = md::rate_map(snaps, first, 0.02);
  EXPECT_EQ(m.count, 3u);
  EXPECT_NEAR(m.strain_start, 0.01, 1e-12);
  EXPECT_NEAR(m.strain_end, 0.03, 1e-12);
  ASSERT_EQ(m.rate.size(), std::size_t(nx * ny));
  for (double r : m.rate) EXPECT_NEAR(r, kRate, 1e-12);  // the boundary row (iy = ny - 1) included
  EXPECT_EQ(m.empty, 0u);
  EXPECT_NEAR(m.uniformity, 1.0, 1e-12);
  EXPECT_NEAR(m.cv, 0.0, 1e-6);
  EXPECT_NEAR(m.mean_rate, kRate, 1e-12);
  // The wrapped image landed in the top row's first cell, with its v_x raised by the jump.
  EXPECT_EQ(snaps[0].count[std::size_t(nx * (ny - 1))], 3.0);
  const auto p = md::rate_profile(snaps, 0.0, 0.5);
  for (double r : p.local) EXPECT_NEAR(r, kRate, 1e-12);
  EXPECT_NEAR(p.band.share, 1.0, 1e-12);
  EXPECT_NEAR(p.band.rate, kRate, 1e-12);
  EXPECT_NEAR(p.band.width, kLy, 1e-9);  // L_y in diameters of 1
}

// Two rows of ten carry the whole jump gdot L_y (rows 0..3 at -gdot L_y / 2, row 4 at rest,
// rows 5..9 at +gdot L_y / 2): share 0.2, width 0.2 L_y, inner rate 5 gdot, centre 0.45.
TEST(RateMap, BandGivesItsBandMeasures) {
  const int nx = 4, ny = 10;
  std::vector<double> u(static_cast<std::size_t>(ny));
  for (int k = 0; k < ny; ++k) u[std::size_t(k)] = k < 4 ? -0.5 * kRate * kLy : (k == 4 ? 0.0 : 0.5 * kRate * kLy);
  std::vector<md::BinnedSnapshot> snaps;
  for (int k = 0; k < 3; ++k) snaps.push_back(md::bin_snapshot(synthetic(nx, ny, 0.1 * k, u, false), nx, ny));
  const auto p = md::rate_profile(snaps, 0.05, 0.5);
  EXPECT_EQ(p.count, 2u);
  EXPECT_NEAR(p.band.share, 0.2, 1e-12);
  EXPECT_NEAR(p.band.sliding, 0.2, 1e-12);
  EXPECT_NEAR(p.band.width, 0.2 * kLy, 1e-9);
  EXPECT_NEAR(p.band.rate, 5.0 * kRate, 1e-12);
  EXPECT_NEAR(p.band.centre, 0.45, 1e-9);
  const auto m = md::rate_map(snaps, md::window_first(snaps, 0.2), 0.2);
  EXPECT_NEAR(m.uniformity, 0.2, 1e-12);
  EXPECT_NEAR(m.rate[std::size_t(nx * 3)], 5.0 * kRate, 1e-12);
  EXPECT_NEAR(m.rate[std::size_t(nx * (ny - 1))], 0.0, 1e-12);  // across the boundary: no slip
  EXPECT_THROW(md::rate_profile(snaps, 1.0, 0.5), core::Error);
}

TEST(RateMap, WindowsTheRunCannotHoldAreRefused) {
  const int nx = 2, ny = 2;
  std::vector<md::BinnedSnapshot> snaps;
  for (int k = 0; k < 3; ++k) snaps.push_back(md::bin_snapshot(synthetic(nx, ny, 0.1 * k, uniform_u(ny), false), nx, ny));
  EXPECT_THROW(md::window_first(snaps, 0.5), core::Error);   // longer than the run
  EXPECT_THROW(md::window_first(snaps, 0.05), core::Error);  // one snapshot only
  EXPECT_EQ(md::window_first(snaps, 0.1), 1u);
  EXPECT_EQ(md::window_first(snaps, 0.2), 0u);
  EXPECT_THROW(md::window_first({snaps[0]}, 0.1), core::Error);
  md::RateMapSpec s;
  EXPECT_NO_THROW(s.validate());
  s.bins_x = 1;
  EXPECT_THROW(s.validate(), core::Error);
  s.bins_x = 50, s.windows = {0.1, 0.0};
  EXPECT_THROW(s.validate(), core::Error);
}

// A cell no disk visited gives no rate (NaN) beside it, and is counted.
TEST(RateMap, EmptyCellsGiveNoRate) {
  const int nx = 3, ny = 4;
  std::vector<md::BinnedSnapshot> snaps;
  for (int k = 0; k < 2; ++k) {
    auto b = md::bin_snapshot(synthetic(nx, ny, 0.1 * k, uniform_u(ny), false), nx, ny);
    b.sum_vx[1 + nx * 2] = 0.0, b.count[1 + nx * 2] = 0.0;  // cell (1, 2) empty
    snaps.push_back(b);
  }
  const auto m = md::rate_map(snaps, 0, 0.1);
  EXPECT_EQ(m.empty, 2u);  // the rates below and above the empty cell
  EXPECT_TRUE(std::isnan(m.rate[1 + nx * 1]));
  EXPECT_TRUE(std::isnan(m.rate[1 + nx * 2]));
  EXPECT_NEAR(m.uniformity, 1.0, 1e-12);
}

// The band of BandGivesItsBandMeasures (the boundaries between rows 3|4 and 4|5 slide) in a
// snapshot whose disks near those boundaries have G_tot = 1 and all others G_tot = 4: the disks
// nearest a sliding boundary are the inside ones, ratio 1/4; the periodic images count too.
TEST(RateMap, BandAgeComparesTheSlidingRowsWithTheRest) {
  const int ny = 10;
  const double h = kLy / ny;
  std::vector<double> local(ny, 0.0);
  local[3] = local[4] = 5.0 * kRate;  // the rates at y = 4 h and 5 h
  md::Snapshot s;
  s.box.lx = kLx, s.box.ly = kLy, s.box.rate = kRate;
  std::vector<double> ys, gs;
  for (int k = 0; k < ny; ++k)
    for (double dy : {-0.3, 0.2}) {  // two disks near each boundary y = (k + 1) h
      ys.push_back((k + 1 + dy) * h);
      gs.push_back(k == 3 || k == 4 ? 1.0 : 4.0);
    }
  ys.push_back(-0.2 * h), gs.push_back(4.0);          // an image below: nearest the top boundary, 9
  ys.push_back(kLy + 4.9 * h), gs.push_back(1.0);     // an image above: nearest y = 5 h, inside
  s.particles.resize(ys.size());
  for (std::size_t i = 0; i < ys.size(); ++i) {
    s.particles.x[i] = 0.37 * kLx, s.particles.y[i] = ys[i], s.particles.radius[i] = 0.5;
  }
  s.g_tot = gs;
  const auto a = md::band_age(s, md::sliding_rows(local, kRate, 0.5));
  EXPECT_EQ(a.inside, 5u);
  EXPECT_EQ(a.outside, 17u);
  EXPECT_NEAR(a.g_inside, 1.0, 1e-12);
  EXPECT_NEAR(a.g_outside, 4.0, 1e-12);
  EXPECT_NEAR(a.ratio, 0.25, 1e-12);
  ASSERT_EQ(a.in_band.size(), ys.size());
  EXPECT_EQ(a.in_band[6], 1);  // (4 - 0.3) h: nearest y = 4 h
  EXPECT_EQ(a.in_band[5], 0);  // (3 + 0.2) h: nearest y = 3 h
  EXPECT_EQ(a.in_band.back(), 1);
  // Uniform flow: every row slides, nothing is outside, no ratio.
  const auto u = md::band_age(s, md::sliding_rows(std::vector<double>(ny, kRate), kRate, 0.5));
  EXPECT_EQ(u.outside, 0u);
  EXPECT_TRUE(std::isnan(u.ratio));
  EXPECT_TRUE(std::isnan(u.g_outside));
}

// The core of the band is the connected run of sliding boundaries through the fastest one
// (periodic), without a sliding boundary elsewhere.
TEST(RateMap, BandCoreIsTheConnectedRunThroughTheFastestBoundary) {
  std::vector<double> local(10, 0.1 * kRate);
  local[9] = 6.0 * kRate, local[0] = 2.0 * kRate, local[8] = 0.8 * kRate;  // a run across the boundary
  local[4] = 0.9 * kRate;                                                  // noise above the threshold
  EXPECT_EQ(md::sliding_rows(local, kRate, 0.5), (std::vector<std::uint8_t>{1, 0, 0, 0, 1, 0, 0, 0, 1, 1}));
  EXPECT_EQ(md::band_core(local, kRate, 0.5), (std::vector<std::uint8_t>{1, 0, 0, 0, 0, 0, 0, 0, 1, 1}));
  EXPECT_EQ(md::band_core(std::vector<double>(4, kRate), kRate, 0.5), (std::vector<std::uint8_t>{1, 1, 1, 1}));
  EXPECT_EQ(md::band_core(std::vector<double>(3, 0.0), kRate, 0.5), (std::vector<std::uint8_t>{0, 0, 0}));
}
