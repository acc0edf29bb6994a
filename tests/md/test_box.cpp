// tests/md/test_box.cpp -- the Lees-Edwards box: boundary pairs, antisymmetry, the sheared ideal gas.
#include "support.hpp"

// ---- Lees-Edwards -----------------------------------------------------------------------------
TEST(LeesEdwards, StraddlingPairEqualsInteriorPair) {
  core::set_threads(1);
  core::RandomStream rng(11);
  const double lx = 20.0, ly = 18.0, rate = 0.05;
  for (int trial = 0; trial < 50; ++trial) {
    const double offset = rng.uniform(-10.0, 10.0);
    const double dx = rng.uniform(-1.5, 1.5), dy = rng.uniform(-1.5, 1.5);
    const double vxi = rng.normal(), vyi = rng.normal(), vxj = rng.normal(), vyj = rng.normal();
    // interior: i at the centre, j at i + (dx, dy)
    auto run = [&](double xi, double yi, double xj, double yj, double vxj_img_shift) {
      Particles p;
      p.resize(2);
      p.radius = {1.1, 0.9};
      p.x = {xi, xj}, p.y = {yi, yj};
      p.vx = {vxi, vxj + vxj_img_shift}, p.vy = {vyi, vyj};
      Params q;
      q.alpha = 0.8;
      q.min_distance_ratio = 0.0;
      Engine e(q, const_aging(1.7), p, LeesEdwardsBox{lx, ly, offset, rate});
      double ddx = e.particles().x[1] - e.particles().x[0], ddy = e.particles().y[1] - e.particles().y[0];
      e.box().minimum_image(ddx, ddy);
      const auto& pp = e.particles();
      const int a = pp.id[0] == 0 ? 0 : 1;
      return std::array<double, 6>{ddx * (a == 0 ? 1 : -1), ddy * (a == 0 ? 1 : -1), pp.fx[a], pp.fy[a],
                                   e.last().interaction.xy, e.last().dissipative.xy};
    };
    const auto in = run(10.0, 9.0, 10.0 + dx, 9.0 + dy, 0.0);
    // straddling: i just above the bottom edge, j's image below the edge; j stored at the top,
    // shifted by the offset, moving with the velocity jump of its row.
    const double yi = 0.3, xi = rng.uniform(0.0, lx);
    double xj = xi + dx, yj = yi + dy;
    double shift = 0.0;
    if (yj < 0.0) {
      yj += ly;
      xj += offset;  // the image above of (xj, yj - ly)... stored in the primary cell
      shift = rate * ly;
    }
    xj -= lx * std::floor(xj / lx);
    const auto out = run(xi, yi, xj, yj, shift);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(in[k], out[k], 1e-12) << "trial " << trial << " k " << k;
  }
}

TEST(LeesEdwards, MinimumImageIsAntisymmetric) {
  core::RandomStream rng(5);
  LeesEdwardsBox b{30.0, 25.0, 7.3, 0.1};
  for (int t = 0; t < 1000; ++t) {
    double dx = rng.uniform(-30, 30), dy = rng.uniform(-25, 25);
    double ex = -dx, ey = -dy;
    const int s = b.minimum_image(dx, dy), r = b.minimum_image(ex, ey);
    EXPECT_EQ(dx, -ex);
    EXPECT_EQ(dy, -ey);
    EXPECT_EQ(s, -r);
    EXPECT_LE(std::abs(dy), 12.5);
    EXPECT_LE(std::abs(dx), 15.0);
  }
}

// An ideal gas (no contacts): every lab velocity stays constant except for the jump -+gdot L_y
// at each crossing of the y boundary, so the mean profile stays the imposed linear one, with no
// kink at the boundary.
TEST(LeesEdwards, IdealGasKeepsLinearProfile) {
  core::set_threads(1);
  core::RandomStream rng(2);
  const std::size_t n = 1000;
  Particles p;
  p.resize(n);
  LeesEdwardsBox box{40.0, 30.0, 0.0, 0.05};
  for (std::size_t i = 0; i < n; ++i) {
    p.radius[i] = 1e-6;
    p.x[i] = rng.uniform(0, box.lx);
    p.y[i] = rng.uniform(0, box.ly);
    p.vx[i] = box.flow(p.y[i]) + 0.3 * rng.normal();
    p.vy[i] = 0.3 * rng.normal();
  }
  Params q;
  q.skin = 0.3;
  q.max_step_move = 1.0;
  Engine e(q, log_aging(), p, box);
  const int steps = 2000;
  for (int s = 0; s < steps; ++s) e.step();
  const auto& pp = e.particles();
  const double t = steps * q.dt;
  int crossed = 0;
  std::vector<double> prof(6, 0.0), cnt(6, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const int i = pp.id[k];
    const double yu = p.y[i] + p.vy[i] * t;  // unwrapped height
    const long ncross = std::lround((yu - pp.y[k]) / box.ly);
    if (ncross != 0) ++crossed;
    EXPECT_NEAR(pp.vx[k], p.vx[i] - ncross * box.velocity_jump(), 1e-9);
    EXPECT_EQ(pp.vy[k], p.vy[i]);
    const int b = std::min(5, static_cast<int>(pp.y[k] / e.box().ly * 6));
    prof[b] += pp.vx[k] - e.box().flow(pp.y[k]);
    cnt[b] += 1;
  }
  EXPECT_GT(crossed, 30);
  for (int b = 0; b < 6; ++b) EXPECT_NEAR(prof[b] / cnt[b], 0.0, 0.1) << "bin " << b;  // linear, no kink
  EXPECT_EQ(e.last().contacts, 0);
}

