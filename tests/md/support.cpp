// tests/md/support.cpp -- see support.hpp.
#include "support.hpp"

namespace md::test {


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
  std::vector<double> trace = step_trace(e, 300);
  core::set_threads(1);
  return trace;
}

std::vector<double> step_trace(Engine& e, int steps) {
  std::vector<double> trace;
  for (int s = 0; s < steps; ++s) {
    e.step();
    trace.push_back(e.last().interaction.xy);
    trace.push_back(e.box().ly);
    trace.push_back(e.particles().fx[1234]);
  }
  return trace;
}

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << k;
}

}  // namespace md::test
