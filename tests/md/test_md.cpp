// tests/md/test_md.cpp -- invariants of the MD engine (small N, few steps: fast, sanitizer-friendly).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "core/rng.hpp"
#include "core/threads.hpp"
#include "md/engine.hpp"
#include "md/evaluators.hpp"
#include "md/fast_log.hpp"
#include "md/io.hpp"
#include "md/protocols.hpp"
#include "md/tuning.hpp"

using namespace md;

namespace {

aging::Aging log_aging() { return aging::Aging{aging::Logarithmic{30.0, 0.0}, false}; }
aging::Aging const_aging(double g) { return aging::Aging{aging::Constant{g}, false}; }

// A dense random liquid (overlapping disks) with random velocities.
void liquid(std::size_t n, double phi, std::uint64_t seed, double vscale, Particles& p,
            LeesEdwardsBox& box) {
  core::RandomStream rng(seed);
  random_disks(n, phi, rng, p, box);
  for (std::size_t i = 0; i < n; ++i) {
    p.vx[i] = vscale * rng.normal();
    p.vy[i] = vscale * rng.normal();
  }
}

Params conservative() {
  Params q;
  q.damping = 0.0;
  q.v0 = 0.0;
  q.min_distance_ratio = 0.0;
  return q;
}

double total_energy(const Engine& e) {
  const Analysis a = e.analyze();
  return a.potential_energy + a.kinetic_energy;
}

// A small sheared packing, shared by several tests (prepared once).
struct Packing {
  Particles p;
  LeesEdwardsBox box;
};
const Packing& packing200() {
  static Packing pk = [] {
    Packing k;
    core::RandomStream rng(7);
    PrepareSpec s;
    s.max_steps = 60000;
    s.pressure_tol = 0.01;
    s.energy_tol = 1e-4;
    s.ke_tol = 1e-7;
    prepare_packing(200, Params{}, s, rng, k.p, k.box);
    return k;
  }();
  return pk;
}

}  // namespace

// ---- evaluators -------------------------------------------------------------------------------
TEST(Evaluators, ForceIsMinusEnergyDerivative) {
  const AgingWell well{0.01, 0.99};
  const AgingWell well8{0.01, 0.8};
  for (double s : {1.6, 2.0, 2.4}) {
    // sample the repulsion everywhere and the aging blend densely (both alphas), ends included
    std::vector<double> ds;
    for (int k = 1; k < 100; ++k) ds.push_back(s * (0.5 + 0.5 * k / 100.0));
    for (double alpha : {0.99, 0.8})
      for (int k = 0; k <= 40; ++k) ds.push_back(s * (alpha + (1 - alpha) * (0.001 + 0.998 * k / 40.0)));
    for (double d : ds) {
      const double h = 1e-7 * s;
      // finite differences straddling the curvature jumps at alpha S and S are not derivatives
      if (std::abs(d - 0.99 * s) < 10 * h || std::abs(d - 0.8 * s) < 10 * h || std::abs(d - s) < 10 * h) continue;
      auto fd = [&](auto f) { return (f(d + h) - f(d - h)) / (2 * h); };
      const double el = fd([&](double x) { return SoftDiskElastic::evaluate(x, s).energy; });
      EXPECT_NEAR(SoftDiskElastic::evaluate(d, s).dvdd, el, 1e-6) << d;
      for (const AgingWell* w : {&well, &well8}) {
        const double ag = fd([&](double x) { return w->evaluate(x, s).energy; });
        EXPECT_NEAR(w->evaluate(d, s).dvdd, ag, 1e-6 * (1 + std::abs(ag))) << "alpha " << w->alpha << " d " << d;
      }
    }
    // continuity of the aging force at both ends of the blend, depth V0
    EXPECT_NEAR(well.evaluate(0.99 * s * (1 + 1e-12), s).dvdd, 0.0, 1e-9);
    EXPECT_NEAR(well.evaluate(s * (1 - 1e-12), s).dvdd, 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(well.evaluate(0.9 * s, s).energy, -0.01);
    EXPECT_NEAR(well.evaluate(s * (1 - 1e-12), s).energy, 0.0, 1e-12);
    EXPECT_NEAR(well.evaluate(0.995 * s, s).energy, -0.005, 1e-12);  // midpoint u = 0
  }
  double fx, fy;
  ContactDashpot{0.3}.evaluate(1.0, -2.0, fx, fy);
  EXPECT_DOUBLE_EQ(fx, 0.3);
  EXPECT_DOUBLE_EQ(fy, -0.6);
}

// The engine's force loop (all three terms, constant G) against finite differences of its
// energy, for a dense configuration with many pairs in the aging blend zone.
TEST(Engine, ForcesAreMinusGradientOfEnergy) {
  core::set_threads(1);
  Particles p;
  LeesEdwardsBox box;
  liquid(120, 0.9, 3, 0.0, p, box);
  Params q = conservative();
  q.v0 = 0.01;
  q.alpha = 0.8;  // a wide blend zone: many pairs inside it
  box.offset = 3.7;
  Engine e(q, const_aging(2.5), p, box);
  int checked = 0;
  for (std::size_t i = 0; i < e.particles().size(); i += 7) {
    for (int c = 0; c < 2; ++c) {
      const double h = 1e-6;
      auto energy_at = [&](double delta) {
        Particles pp = e.particles();
        (c == 0 ? pp.x : pp.y)[i] += delta;
        Engine f(q, const_aging(2.5), pp, e.box());
        return f.analyze().potential_energy;
      };
      const double fd = -(energy_at(h) - energy_at(-h)) / (2 * h);
      const double f = (c == 0 ? e.particles().fx : e.particles().fy)[i];
      EXPECT_NEAR(f, fd, 1e-6 * (1 + std::abs(f)));
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
}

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

// ---- neighbour list ---------------------------------------------------------------------------
// The list holds exactly the pairs within R_i + R_j + skin (brute force), at arbitrary offsets,
// after shearing, rebuilds and sorting.
TEST(NeighbourList, MatchesBruteForceAtAnyOffset) {
  core::set_threads(2);
  Particles p;
  LeesEdwardsBox box;
  liquid(300, 0.85, 9, 0.05, p, box);
  Params q;
  q.v0 = 0.0;
  q.min_distance_ratio = 0.0;
  for (double offset : {0.0, 0.37, -5.1, 11.9, 0.5 * box.lx - 1e-9}) {
    box.offset = offset;
    box.rate = 0.01;
    Engine e(q, log_aging(), p, box);
    for (int round = 0; round < 3; ++round) {
      const auto pairs = e.list_pairs();
      std::vector<std::pair<std::int32_t, std::int32_t>> ref;
      const auto& pp = e.particles();
      for (std::size_t i = 0; i < pp.size(); ++i)
        for (std::size_t j = i + 1; j < pp.size(); ++j) {
          double dx = pp.x[j] - pp.x[i], dy = pp.y[j] - pp.y[i];
          e.box().minimum_image(dx, dy);
          const double c = pp.radius[i] + pp.radius[j] + q.skin;
          if (dx * dx + dy * dy < c * c) ref.emplace_back(i, j);
        }
      if (round == 0) {
        EXPECT_EQ(pairs, ref) << "offset " << offset;
      } else {
        // between rebuilds the list is a superset of the contacts: every pair with d < S is in it
        for (std::size_t i = 0; i < pp.size(); ++i)
          for (std::size_t j = i + 1; j < pp.size(); ++j) {
            double dx = pp.x[j] - pp.x[i], dy = pp.y[j] - pp.y[i];
            e.box().minimum_image(dx, dy);
            const double c = pp.radius[i] + pp.radius[j];
            if (dx * dx + dy * dy < c * c) {
              EXPECT_TRUE(std::binary_search(pairs.begin(), pairs.end(), std::make_pair<std::int32_t, std::int32_t>(i, j)));
            }
          }
      }
      for (int s = 0; s < 300; ++s) e.step();
    }
    EXPECT_GT(e.rebuilds(), 1);
  }
}

// ---- contact clocks ----------------------------------------------------------------------------
// Ages checked against an independent brute-force tracker keyed by particle ids, every step,
// through many list rebuilds (small skin) and sortings, under shear.
TEST(ContactClocks, KeptAcrossRebuildsAndRestartedOnOpening) {
  core::set_threads(2);
  const Packing& pk = packing200();
  Params q;
  q.skin = 0.1;
  q.barostat = Barostat::normal;
  Engine e = start_shear(pk.p, pk.box, q, log_aging(), 0.02);
  std::map<std::pair<int, int>, double> ref;
  for (const auto& c : e.contacts()) ref[{c.i, c.j}] = c.age;
  int opened = 0, formed = 0;
  for (int s = 0; s < 700; ++s) {
    e.step();
    const auto& pp = e.particles();
    std::map<std::pair<int, int>, double> now;
    for (std::size_t i = 0; i < pp.size(); ++i)
      for (std::size_t j = 0; j < pp.size(); ++j) {
        if (pp.id[i] >= pp.id[j]) continue;
        double dx = pp.x[j] - pp.x[i], dy = pp.y[j] - pp.y[i];
        e.box().minimum_image(dx, dy);
        const double c = pp.radius[i] + pp.radius[j];
        if (dx * dx + dy * dy < c * c) {
          auto it = ref.find({pp.id[i], pp.id[j]});
          now[{pp.id[i], pp.id[j]}] = it == ref.end() ? (++formed, 0.0) : it->second + q.dt;
        }
      }
    opened += static_cast<int>(ref.size() + formed) - static_cast<int>(now.size());
    formed = 0;
    ref = now;
    const auto got = e.contacts();
    ASSERT_EQ(got.size(), ref.size()) << "step " << s;
    for (const auto& c : got) ASSERT_NEAR(c.age, (ref[{c.i, c.j}]), 1e-9) << "step " << s;
  }
  EXPECT_GT(e.rebuilds(), 5);
  EXPECT_GT(opened, 0);
}

TEST(ContactClocks, FrozenAgingKeepsAges) {
  core::set_threads(1);
  const Packing& pk = packing200();
  Params q;
  Engine e = start_shear(pk.p, pk.box, q, log_aging(), 0.0);
  for (int s = 0; s < 100; ++s) e.step();
  auto a = e.aging();
  a.frozen = true;
  e.set_aging(a);
  const auto before = e.contacts();
  for (int s = 0; s < 100; ++s) e.step();
  const auto after = e.contacts();
  std::map<std::pair<int, int>, double> b;
  for (const auto& c : before) b[{c.i, c.j}] = c.age;
  int same = 0;
  for (const auto& c : after) {
    auto it = b.find({c.i, c.j});
    if (it != b.end()) {
      EXPECT_EQ(c.age, it->second);
      ++same;
    }
  }
  EXPECT_GT(same, 100);
  EXPECT_NEAR(before.front().age, 100 * q.dt, 1e-9);
}

// ---- stress ------------------------------------------------------------------------------------
TEST(Stress, MatchesBruteForcePairSum) {
  core::set_threads(2);
  Particles p;
  LeesEdwardsBox box;
  liquid(300, 0.88, 4, 0.1, p, box);
  box.offset = -4.2;
  box.rate = 0.03;
  Params q;
  q.alpha = 0.9;
  q.min_distance_ratio = 0.0;
  Engine e(q, const_aging(3.0), p, box);
  const auto& pp = e.particles();
  const AgingWell w{q.v0, q.alpha};
  double sxx = 0, sxy = 0, syy = 0, dxy = 0, dyx = 0;
  std::vector<double> fx(pp.size()), fy(pp.size());
  for (std::size_t i = 0; i < pp.size(); ++i)
    for (std::size_t j = i + 1; j < pp.size(); ++j) {
      double dx, dy, dvx, dvy;
      e.box().pair(pp.x[i], pp.y[i], pp.vx[i], pp.vy[i], pp.x[j], pp.y[j], pp.vx[j], pp.vy[j], dx, dy, dvx, dvy);
      const double d = std::hypot(dx, dy), s = pp.radius[i] + pp.radius[j];
      if (d >= s) continue;
      const double dv = SoftDiskElastic::evaluate(d, s).dvdd + 3.0 * w.evaluate(d, s).dvdd;
      const double fxi = dv * dx / d, fyi = dv * dy / d;  // on i from j
      sxx += fxi * dx, sxy += fxi * dy, syy += fyi * dy;
      double gx, gy;
      ContactDashpot{q.damping}.evaluate(dvx, dvy, gx, gy);
      dxy += gx * dy, dyx += gy * dx;
      fx[i] += fxi + gx, fy[i] += fyi + gy, fx[j] -= fxi + gx, fy[j] -= fyi + gy;
    }
  const double a = e.box().area();
  EXPECT_NEAR(e.last().interaction.xx, sxx / a, 1e-12);
  EXPECT_NEAR(e.last().interaction.xy, sxy / a, 1e-12);
  EXPECT_NEAR(e.last().interaction.yy, syy / a, 1e-12);
  EXPECT_NEAR(e.last().dissipative.xy, dxy / a, 1e-12);
  EXPECT_NEAR(e.last().dissipative.yx, dyx / a, 1e-12);
  EXPECT_LT(e.last().interaction.xx, 0.0);  // compressed: p_xx > 0
  for (std::size_t i = 0; i < pp.size(); ++i) {
    EXPECT_NEAR(pp.fx[i], fx[i], 1e-10);
    EXPECT_NEAR(pp.fy[i], fy[i], 1e-10);
  }
}

// ---- integrator --------------------------------------------------------------------------------
// NVE (no dissipation, aging or shear): relative energy drift below 1e-5 over 1e4 steps at
// dt = 0.01 (see docs/md.md for the bound), momentum conserved to round-off.
TEST(Integrator, EnergyAndMomentumConserved) {
  core::set_threads(2);
  // the prepared packing (P = 0.2) with thermal velocities: a dense, jammed solid that rattles
  Particles p = packing200().p;
  const LeesEdwardsBox box = packing200().box;
  core::RandomStream rng(12);
  for (std::size_t i = 0; i < p.size(); ++i) p.vx[i] = 0.05 * rng.normal(), p.vy[i] = 0.05 * rng.normal();
  double px0 = 0, py0 = 0;
  for (std::size_t i = 0; i < p.size(); ++i) px0 += p.vx[i], py0 += p.vy[i];
  Engine e(conservative(), log_aging(), p, box);
  const double e0 = total_energy(e);
  double worst = 0.0, first = 0.0, last = 0.0;
  for (int s = 1; s <= 10000; ++s) {
    e.step();
    if (s % 10) continue;
    const double en = total_energy(e);
    worst = std::max(worst, std::abs(en - e0) / e0);
    if (s <= 1000) first += en / 100;
    if (s > 9000) last += en / 100;
  }
  const double drift = std::abs(last - first) / e0;
  std::printf("NVE: relative energy drift over 1e4 steps = %.3g, largest deviation %.3g (E0 = %.4g, rebuilds %lld)\n",
              drift, worst, e0, static_cast<long long>(e.rebuilds()));
  EXPECT_LT(drift, 1e-5);
  EXPECT_LT(worst, 1e-3);
  double px = 0, py = 0;
  for (std::size_t i = 0; i < p.size(); ++i) px += e.particles().vx[i], py += e.particles().vy[i];
  EXPECT_NEAR(px, px0, 1e-11);
  EXPECT_NEAR(py, py0, 1e-11);
}

TEST(Integrator, TimeReversible) {
  core::set_threads(1);
  Particles p;
  LeesEdwardsBox box;
  liquid(150, 0.85, 13, 0.05, p, box);
  Engine e(conservative(), log_aging(), p, box);
  const Particles start = p;  // indexed by id
  for (int s = 0; s < 500; ++s) e.step();
  for (auto& v : e.mutable_particles().vx) v = -v;
  for (auto& v : e.mutable_particles().vy) v = -v;
  for (int s = 0; s < 500; ++s) e.step();
  const auto& pp = e.particles();
  double worst = 0;
  for (std::size_t k = 0; k < pp.size(); ++k) {
    const int i = pp.id[k];
    double dx = pp.x[k] - start.x[i], dy = pp.y[k] - start.y[i];
    e.box().minimum_image(dx, dy);
    worst = std::max(worst, std::hypot(dx, dy));
  }
  EXPECT_LT(worst, 1e-8);
}

namespace {
// The 200-disk packing tiled k x k.
std::pair<Particles, LeesEdwardsBox> tiled_packing(int k) {
  const Packing& pk = packing200();
  Particles p;
  const std::size_t n0 = pk.p.size();
  p.resize(static_cast<std::size_t>(k * k) * n0);
  for (int t = 0; t < k * k; ++t)
    for (std::size_t i = 0; i < n0; ++i) {
      const std::size_t m = t * n0 + i;
      p.x[m] = pk.p.x[i] + (t % k) * pk.box.lx;
      p.y[m] = pk.p.y[i] + (t / k) * pk.box.ly;
      p.radius[m] = pk.p.radius[i];
    }
  LeesEdwardsBox box = pk.box;
  box.lx *= k;
  box.ly *= k;
  return {p, box};
}

// 300 steps of shear: the stress, L_y and one force per step.
std::vector<double> shear_trace(const Particles& p, const LeesEdwardsBox& box, Barostat baro, int threads) {
  core::set_threads(threads);
  Params q;
  q.barostat = baro;
  Engine e = start_shear(p, box, q, log_aging(), 0.01);
  std::vector<double> trace;
  for (int s = 0; s < 300; ++s) {
    e.step();
    trace.push_back(e.last().interaction.xy);
    trace.push_back(e.box().ly);
    trace.push_back(e.particles().fx[1234]);
  }
  core::set_threads(1);
  return trace;
}

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << k;
}
}  // namespace

// Results do not depend on the thread count (bit for bit). The packing is tiled 4 x 4 (3200
// disks) so that the engine really runs its loops on two threads, and 7 x 7 (9800 disks, above
// the scatter threshold: one thread scatters every pair force, two store those that cross
// between the threads' ranges), with the barostat and without it (two threads drift ahead).
TEST(Integrator, IndependentOfThreadCount) {
  ASSERT_LT(3200u, scatter_threshold());
  ASSERT_GE(9800u, scatter_threshold());
  for (int k : {4, 7}) {
    const auto [p, box] = tiled_packing(k);
    for (Barostat baro : {Barostat::normal, Barostat::none}) {
      SCOPED_TRACE(std::to_string(p.size()) + " disks, barostat " + (baro == Barostat::none ? "none" : "normal"));
      expect_same_bits(shear_trace(p, box, baro, 1), shear_trace(p, box, baro, 2));
    }
  }
}

// Engine::run(k) keeps one parallel region over k steps, leaving it for each list rebuild: the
// same bits as k calls of step() on one thread, across several rebuilds (a fast shear), with and
// without the barostat, in chunks of several lengths (1, a few, longer than a rebuild interval).
TEST(Integrator, RunEqualsStepsAcrossRebuilds) {
  const auto [p, box] = tiled_packing(4);  // 3200 disks: two threads really run
  for (Barostat baro : {Barostat::none, Barostat::normal}) {
    SCOPED_TRACE(baro == Barostat::none ? "barostat none" : "barostat normal");
    Params q;
    q.barostat = baro;
    core::set_threads(1);
    Engine a = start_shear(p, box, q, log_aging(), 0.2);
    core::set_threads(2);
    Engine b = start_shear(p, box, q, log_aging(), 0.2);
    const std::int64_t r0 = b.rebuilds();
    std::vector<double> ta, tb;
    for (int chunk : {1, 7, 150, 2, 240, 1, 100}) {
      core::set_threads(1);
      for (int s = 0; s < chunk; ++s) a.step(s == chunk - 1);
      core::set_threads(2);
      b.run(chunk, true);
      ASSERT_EQ(a.step_count(), b.step_count());
      ASSERT_EQ(b.stress_step(), b.step_count());
      for (Engine* e : {&a, &b}) {
        auto& t = e == &a ? ta : tb;
        t.push_back(e->last().interaction.xy), t.push_back(e->box().ly);
        t.push_back(e->last().kinetic_energy), t.push_back(e->particles().x[777]);
      }
    }
    core::set_threads(1);
    EXPECT_GE(b.rebuilds() - r0, 3) << "the run should cross several list rebuilds";
    EXPECT_EQ(a.rebuilds(), b.rebuilds());
    expect_same_bits(ta, tb);
    EXPECT_EQ(a.particles().x, b.particles().x);
    EXPECT_EQ(a.particles().vy, b.particles().vy);
  }
}

// Any split of the blocks between two threads gives the same bits (run() moves the split to
// balance the threads' measured work): forced splits far from even (and all blocks on one
// thread, the other only signalling), below the scatter threshold
// (3200 disks, 13 blocks) and above it (9800 disks), with and without the barostat.
TEST(Integrator, AnyThreadSplitGivesTheSameBits) {
  for (int k : {4, 7}) {
    const auto [p, box] = tiled_packing(k);
    const std::ptrdiff_t nb = static_cast<std::ptrdiff_t>((p.size() + 255) / 256);
    for (Barostat baro : {Barostat::none, Barostat::normal}) {
      const auto ref = shear_trace(p, box, baro, 1);
      for (std::ptrdiff_t first : {std::ptrdiff_t{0}, std::ptrdiff_t{1}, nb / 3, nb - 2, nb}) {
        SCOPED_TRACE(std::to_string(p.size()) + " disks, thread 1 from block " + std::to_string(first));
        std::vector<double> split;
        {
          const ScopedThreadSplit forced(first);
          split = shear_trace(p, box, baro, 2);
        }
        expect_same_bits(ref, split);
      }
    }
  }
}

// An instability inside run() is reported as by step(): the same step, the same state after it.
TEST(Integrator, RunReportsAnInstabilityAsStepDoes) {
  const auto [p, box] = tiled_packing(4);
  Params q;
  q.dt = 0.14;  // unstable for G = 5 (estimate ~0.05): fails at step 40 here
  q.alpha = 0.99;
  q.barostat = Barostat::none;
  auto fail_at = [&](int threads, bool chunked) {
    core::set_threads(threads);
    Engine e = start_shear(p, box, q, const_aging(5.0), 0.01);
    std::string what;
    try {
      if (chunked) e.run(2000);
      else
        for (int s = 0; s < 2000; ++s) e.step();
    } catch (const InstabilityError& err) {
      what = err.what();
    }
    core::set_threads(1);
    return std::make_pair(what, e.particles().x);
  };
  const auto stepped = fail_at(1, false);
  ASSERT_FALSE(stepped.first.empty()) << "no instability detected";
  EXPECT_EQ(stepped.first.find("unstable at step 1 "), std::string::npos) << "should fail inside the run";
  const auto ran = fail_at(2, true);
  EXPECT_EQ(ran.first, stepped.first);
  EXPECT_EQ(ran.second, stepped.second);
}

// The pair-force scatter (set_scatter_threshold) changes no bit: the same sums in the same order.
TEST(Integrator, ScatterAndGatherGiveTheSameBits) {
  const auto [p, box] = tiled_packing(4);
  std::vector<double> scattered, scattered2, gathered;
  {
    const ScopedScatterThreshold always(0);
    scattered = shear_trace(p, box, Barostat::none, 1);
    scattered2 = shear_trace(p, box, Barostat::none, 2);
  }
  {
    const ScopedScatterThreshold never(std::size_t(1) << 40);
    gathered = shear_trace(p, box, Barostat::none, 1);
  }
  expect_same_bits(scattered, gathered);
  expect_same_bits(scattered2, gathered);
}

// ---- barostat -----------------------------------------------------------------------------------
TEST(Barostat, HoldsNormalStressInSteadyShear) {
  core::set_threads(2);
  const Packing& pk = packing200();
  Params q;
  q.barostat = Barostat::normal;
  q.v0 = 0.0;  // aging keeps compacting the layer for ever; the barostat is tested in steady state
  Engine e = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
  const double lx = e.box().lx;
  for (int s = 0; s < 4000; ++s) e.step();  // transient (strain 0.4)
  double sum = 0;
  const int m = 16000;
  for (int s = 0; s < m; ++s) {
    e.step();
    sum += e.last().p_yy();
  }
  const double mean = sum / m;
  std::printf("barostat: mean p_yy = %.5f (target 0.2), L_y = %.3f\n", mean, e.box().ly);
  EXPECT_NEAR(mean, 0.2, 0.002);
  EXPECT_EQ(e.box().lx, lx);
  EXPECT_GT(e.last().interaction.xy, 0.0);
}

TEST(Prepare, ReachesTargetPressure) {
  const Packing& pk = packing200();
  core::set_threads(1);
  Params q;
  q.v0 = 0.0;
  Engine e(q, log_aging(), pk.p, pk.box);
  const double p = 0.5 * (e.last().p_xx() + e.last().p_yy());
  EXPECT_NEAR(p, 0.2, 0.004);
  EXPECT_GT(packing_fraction(pk.p, pk.box), 0.84);
  EXPECT_NEAR(pk.box.lx, pk.box.ly, 1e-9);
}

// ---- stress on demand ---------------------------------------------------------------------------
TEST(Engine, StressOnDemandLeavesTrajectoryBitIdentical) {
  core::set_threads(2);
  const Packing& pk = packing200();
  Params q;
  q.barostat = Barostat::none;
  q.skin = 0.2;
  Engine a = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
  Engine b = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
  std::string sa, sb;
  for (int s = 1; s <= 700; ++s) {
    a.step();
    const bool need = s % 7 == 0;
    b.step(need);
    ASSERT_EQ(a.last().kinetic_energy, b.last().kinetic_energy) << s;
    ASSERT_EQ(a.last().contacts, b.last().contacts) << s;
    if (need) {
      EXPECT_EQ(b.stress_step(), s);
      ASSERT_EQ(a.last().interaction.xy, b.last().interaction.xy) << s;
      ASSERT_EQ(a.last().dissipative.yx, b.last().dissipative.yx) << s;
      ASSERT_EQ(a.last().kinetic.xy, b.last().kinetic.xy) << s;
      a.save_state(sa), b.save_state(sb);
      ASSERT_EQ(sa, sb) << s;  // every bit of the state, the stress included
    }
  }
  EXPECT_GT(a.rebuilds(), 1);
  // a barostat switched on right after a step without stress is refused
  b.step(false);
  Params on = q;
  on.barostat = Barostat::normal;
  b.set_params(on);
  EXPECT_THROW(b.step(), core::Error);
}

// ---- checkpoints --------------------------------------------------------------------------------
TEST(Checkpoint, ResumeIsBitIdentical) {
  core::set_threads(2);
  const Packing& pk = packing200();
  Params q;
  q.barostat = Barostat::normal;
  q.skin = 0.2;
  std::vector<double> full, resumed;
  {
    Engine e = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
    for (int s = 0; s < 1200; ++s) e.step(), full.push_back(e.last().interaction.xy), full.push_back(e.box().ly);
  }
  const auto path = std::filesystem::temp_directory_path() / "agingshear_test_md_ck.bin";
  {
    Engine e = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
    for (int s = 0; s < 537; ++s) e.step(), resumed.push_back(e.last().interaction.xy), resumed.push_back(e.box().ly);
    std::string st;
    e.save_state(st);
    write_checkpoint(path, "meta", st);
  }
  {
    core::set_threads(1);
    const auto ck = read_checkpoint(path);
    EXPECT_EQ(ck.meta, "meta");
    Engine e = Engine::load_state(ck.state, log_aging());
    for (int s = 537; s < 1200; ++s) e.step(), resumed.push_back(e.last().interaction.xy), resumed.push_back(e.box().ly);
  }
  ASSERT_EQ(full.size(), resumed.size());
  for (std::size_t k = 0; k < full.size(); ++k) ASSERT_EQ(full[k], resumed[k]) << k;

  // corrupt and truncated files are refused with a clear message
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto write = [&](const std::string& b) { std::ofstream(path, std::ios::binary) << b; };
  std::string bad = bytes;
  bad[bad.size() / 2] ^= 0x10;
  write(bad);
  try {
    read_checkpoint(path);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
  }
  write(bytes.substr(0, bytes.size() - 100));
  try {
    read_checkpoint(path);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  write("not a checkpoint");
  EXPECT_THROW(read_checkpoint(path), core::Error);
  std::filesystem::remove(path);
}

// ---- stability ----------------------------------------------------------------------------------
TEST(Stability, LargeTimeStepIsCaught) {
  core::set_threads(1);
  const Packing& pk = packing200();
  Params q;
  q.dt = 0.6;  // above the aging-zone limit for G = 5 (estimate ~0.05), below the repulsion's ~1
  q.alpha = 0.99;
  Engine ok = start_shear(pk.p, pk.box, Params{}, const_aging(5.0), 0.01);
  for (int s = 0; s < 200; ++s) ok.step();  // dt = 0.01 is fine
  Engine e = start_shear(pk.p, pk.box, q, const_aging(5.0), 0.01);
  try {
    for (int s = 0; s < 2000; ++s) e.step();
    FAIL() << "no instability detected";
  } catch (const InstabilityError& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find("step"), std::string::npos) << m;
    EXPECT_NE(m.find("time step"), std::string::npos) << m;
  }
  EXPECT_NEAR(stable_dt_estimate(Params{}, 0.0, 2.0), 1.0, 1e-12);
}

// ---- files ----------------------------------------------------------------------------------------
TEST(Files, XyzRoundTripAndLammpsExport) {
  core::set_threads(1);
  const Packing& pk = packing200();
  Engine e = start_shear(pk.p, pk.box, Params{}, log_aging(), 0.01);
  for (int s = 0; s < 300; ++s) e.step();
  const auto path = std::filesystem::temp_directory_path() / "agingshear_test_md.xyz";
  {
    std::ofstream out(path);
    write_xyz(out, e);
  }
  const Snapshot s = read_xyz(path);
  EXPECT_EQ(s.box.lx, e.box().lx);
  EXPECT_EQ(s.box.ly, e.box().ly);
  EXPECT_EQ(s.box.offset, e.box().offset);
  const auto& pp = e.particles();
  for (std::size_t k = 0; k < pp.size(); ++k) {
    const int i = pp.id[k];
    EXPECT_EQ(s.particles.x[i], pp.x[k]);
    EXPECT_EQ(s.particles.vy[i], pp.vy[k]);
    EXPECT_EQ(s.particles.radius[i], pp.radius[k]);
  }
  std::ostringstream lmp;
  write_lammps_data(lmp, pp, e.box());
  EXPECT_NE(lmp.str().find("xy xz yz"), std::string::npos);
  EXPECT_NE(lmp.str().find("Velocities"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(Memory, UnderOneKibPerParticle) {
  const Packing& pk = packing200();
  Engine e(Params{}, log_aging(), pk.p, pk.box);
  EXPECT_LT(e.bytes_per_particle(), 1024.0);
}

// The engine inlines the logarithmic law; it must agree with aging::value (here through a
// bounded log with tau1 = 1e300, which takes the generic path) for aged contacts.
TEST(Engine, InlinedLogLawMatchesAgingLibrary) {
  core::set_threads(1);
  const Packing& pk = packing200();
  Params q;
  q.alpha = 0.9;  // many contacts in the blend zone
  auto run = [&](const aging::Aging& ag) {
    Engine e = start_shear(pk.p, pk.box, q, ag, 0.01);
    e.set_all_ages(500.0);
    return e;
  };
  const Engine a = run(log_aging());
  const Engine b = run(aging::Aging{aging::BoundedLog{30.0, 1e300, 0.0}, false});
  double worst = 0.0;
  for (std::size_t i = 0; i < a.particles().size(); ++i)
    worst = std::max(worst, std::abs(a.particles().fx[i] - b.particles().fx[i]));
  EXPECT_LT(worst, 1e-13);
  EXPECT_NE(a.last().interaction.xy, Engine(q, const_aging(0.0), pk.p, pk.box).last().interaction.xy);
}

// md::fast_log (the force pass's vectorisable logarithm) against std::log: within 1 ulp over the
// whole normal range, exact at 1, and G(0) = g0 exactly in the engine (log_tau0 by fast_log).
TEST(FastLog, WithinOneUlpOfStdLog) {
  auto ulps = [](double a, double b) {
    std::int64_t x, y;
    std::memcpy(&x, &a, 8);
    std::memcpy(&y, &b, 8);
    return std::abs(x - y);
  };
  core::RandomStream rng(7);
  std::int64_t worst = 0;
  double worst_x = 0.0;
  auto check = [&](double x) {
    const std::int64_t u = ulps(fast_log(x), std::log(x));
    if (u > worst) worst = u, worst_x = x;
  };
  for (int k = 0; k < 200000; ++k) check(std::exp(rng.uniform(-708.0, 709.0)));  // log-uniform
  for (int k = 0; k < 200000; ++k) check(rng.uniform(0.5, 2.0));                 // near 1
  for (int k = 0; k < 100000; ++k) check(30.0 + rng.uniform(0.0, 1e8));          // tau0 + age
  for (double x : {std::numeric_limits<double>::min(), std::numeric_limits<double>::max(), 2.0, 0.5,
                   std::sqrt(2.0), std::nextafter(std::sqrt(2.0), 2.0), std::nextafter(std::sqrt(2.0), 1.0),
                   std::nextafter(1.0, 2.0), std::nextafter(1.0, 0.0), 30.0, 1e8})
    check(x);
  EXPECT_LE(worst, 1) << "at x = " << worst_x;
  EXPECT_EQ(fast_log(1.0), 0.0);
}

// The saved state is a function of the state alone (no indeterminate padding bytes): a state
// loaded and saved again gives the same bytes, and so do two engines built the same way.
TEST(Checkpoint, StateBytesAreDeterministic) {
  core::set_threads(1);
  const Packing& pk = packing200();
  Params q;
  q.barostat = Barostat::normal;
  Engine a = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
  Engine b = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
  for (int s = 0; s < 50; ++s) a.step(), b.step();
  std::string sa, sb, sc;
  a.save_state(sa);
  b.save_state(sb);
  EXPECT_EQ(sa, sb);
  Engine::load_state(sa, log_aging()).save_state(sc);
  EXPECT_EQ(sa, sc);
  EXPECT_EQ(Engine::load_state(sa, log_aging()).params().barostat, Barostat::normal);
  std::string bad = sa;
  bad[6 * 8] = 7;  // the barostat field
  EXPECT_THROW(Engine::load_state(bad, log_aging()), core::Error);
}

// ---- instability detection: stop blow-ups only (docs/md.md, "Instability detection") ----------
namespace {
Engine aged_run_state() {
  const auto ck = read_checkpoint(std::filesystem::path(AGINGSHEAR_MD_TEST_DATA) /
                                  "aged_n3000_rate0.01_step14000.bin");
  Engine e = Engine::load_state(ck.state, log_aging());
  e.set_rate(0.01);
  return e;
}
}  // namespace

// The paper's aged run at gdot = 0.01 reaches d/S < 0.5 at step ~14500 through a force chain,
// with nothing blowing up: the old default stop (min_distance_ratio 0.5) ended it there; the
// default detection lets it run on, with sane energy and normal stress.
TEST(Stability, AgedForceChainRunsThrough) {
  core::set_threads(1);
  {
    Engine e = aged_run_state();
    Params q = e.params();
    q.min_distance_ratio = 0.5;  // the former default
    e.set_params(q);
    EXPECT_THROW(
        {
          try {
            e.run(700);
          } catch (const InstabilityError& err) {
            EXPECT_NE(std::string(err.what()).find("overlap"), std::string::npos) << err.what();
            throw;
          }
        },
        InstabilityError);
  }
  Engine e = aged_run_state();
  Params q = e.params();
  const Params defaults;
  q.min_distance_ratio = defaults.min_distance_ratio;
  q.max_step_move = defaults.max_step_move;
  q.max_kinetic = defaults.max_kinetic;
  e.set_params(q);
  EXPECT_EQ(q.min_distance_ratio, 0.0) << "the overlap stop is off by default";
  double smallest = 1.0, pyy = 0.0;
  for (int chunk = 0; chunk < 7; ++chunk) {
    ASSERT_NO_THROW(e.run(100));
    smallest = std::min(smallest, e.analyze().min_distance_ratio);
    pyy += e.last().p_yy() / 7.0;
  }
  EXPECT_LT(smallest, 0.5) << "the deep overlap of the recorded event";
  EXPECT_GT(smallest, 0.3);
  EXPECT_LT(e.last().kinetic_energy / 3000.0, 0.02);  // as in steady shear (0.006 here)
  EXPECT_NEAR(pyy, 0.2, 0.02);
}

// An energy runaway (every disk moving fast, no single step too long) is caught by md.max_kinetic.
TEST(Stability, EnergyRunawayIsCaught) {
  core::set_threads(1);
  const Packing& pk = packing200();
  Particles p = pk.p;
  core::RandomStream rng(3);
  for (std::size_t i = 0; i < p.size(); ++i) p.vx[i] = 2.0 * rng.normal(), p.vy[i] = 2.0 * rng.normal();
  Params q;
  q.barostat = Barostat::none;
  Engine e(q, const_aging(1.0), p, pk.box);  // kinetic energy ~4 per disk; a step moves ~0.03
  try {
    e.step();
    FAIL() << "no instability detected";
  } catch (const InstabilityError& err) {
    EXPECT_NE(std::string(err.what()).find("md.max_kinetic"), std::string::npos) << err.what();
  }
  q.max_kinetic = 100.0;
  Engine calm(q, const_aging(1.0), p, pk.box);
  EXPECT_NO_THROW(calm.step());
}
