// md/src/protocols.cpp -- preparation and shear drivers.
#include "md/protocols.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "core/signals.hpp"

namespace md {

void random_disks(std::size_t n, double phi, core::RandomStream& rng, Particles& p,
                  LeesEdwardsBox& box, double rmin, double rmax) {
  p.resize(n);
  double area = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    p.radius[i] = rng.uniform(rmin, rmax);
    area += std::numbers::pi * p.radius[i] * p.radius[i];
  }
  const double l = std::sqrt(area / phi);
  box = LeesEdwardsBox{l, l, 0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = rng.uniform(0.0, l);
    p.y[i] = rng.uniform(0.0, l);
  }
}

double packing_fraction(const Particles& p, const LeesEdwardsBox& box) {
  double a = 0.0;
  for (double r : p.radius) a += std::numbers::pi * r * r;
  return a / box.area();
}

PrepareResult prepare_packing(std::size_t n, const Params& params, const PrepareSpec& spec,
                              core::RandomStream& rng, Particles& out, LeesEdwardsBox& out_box,
                              const std::function<void(const Engine&, const Analysis&)>& progress) {
  Particles p;
  LeesEdwardsBox box;
  random_disks(n, spec.phi0, rng, p, box);
  Params q = params;
  q.v0 = 0.0;
  q.drag = spec.drag;
  q.barostat = Barostat::isotropic;
  q.barostat_tau = spec.tau;
  q.min_distance_ratio = 0.0;  // random starts overlap a lot
  q.max_kinetic = std::numeric_limits<double>::max();  // and push disks apart fast at first
  Engine e(q, aging::Aging{aging::Constant{0.0}, false}, std::move(p), box);
  PrepareResult r;
  double e_prev = -1.0;
  while (e.step_count() < spec.max_steps) {
    e.run(spec.check_every);
    const Analysis a = e.analyze(false);
    if (progress) progress(e, a);
    const double pr = 0.5 * (e.last().p_xx() + e.last().p_yy());
    const double ke = e.last().kinetic_energy / static_cast<double>(n);
    const bool ok = std::abs(pr - q.pressure) < spec.pressure_tol * q.pressure && ke < spec.ke_tol &&
                    e_prev > 0.0 && std::abs(a.potential_energy - e_prev) < spec.energy_tol * e_prev;
    e_prev = a.potential_energy;
    r = {e.step_count(), ok, pr, a.potential_energy / n, ke, packing_fraction(e.particles(), e.box())};
    if (ok) break;
    if (core::stop_requested()) break;
  }
  out = e.particles();
  out_box = e.box();
  out_box.offset = 0.0;
  out_box.rate = 0.0;
  return r;
}

Engine start_shear(Particles p, LeesEdwardsBox box, const Params& params, const aging::Aging& aging,
                   double rate) {
  box.rate = rate;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] += box.flow(p.y[i]);
    p.tracer[i] = std::abs(p.x[i] - 0.5 * box.lx) < p.radius[i] ? 1 : 0;
  }
  return Engine(params, aging, std::move(p), box);
}

std::int64_t target_steps(const ShearSpec& spec, double dt, double rate) {
  if (spec.time > 0.0) return std::llround(spec.time / dt);
  if (rate <= 0.0) throw core::Error("md.strain needs md.rate > 0 (or give md.time)");
  return std::llround(spec.strain / (rate * dt));
}

// The most particle-steps one Engine::run of run_shear does between two looks at the stop flag
// (a tenth of a second or so: Ctrl-C is answered at once).
constexpr std::int64_t kParticleStepsPerChunk = 4'000'000;

ShearEnd run_shear(Engine& e, const ShearSpec& spec, ShearObserver& obs) {
  const std::int64_t last = target_steps(spec, e.params().dt, e.box().rate);
  std::string good, scratch;
  e.save_state(good);
  auto at = [&](std::int64_t every) { return every > 0 && e.step_count() % every == 0; };
  if (e.step_count() == 0) obs.sample(e, e.analyze(false));
  while (e.step_count() < last) {
    if (core::stop_requested()) {
      e.save_state(scratch);
      obs.checkpoint(e, scratch);
      return ShearEnd::stopped;
    }
    // The steps up to the next one where something is read or written (a sample, a snapshot, a
    // state, a checkpoint, the end) run as one Engine::run, at most about 4e6 particle-steps
    // (a tenth of a second or so), so that a stop request is still answered at once. The stress
    // only where it is read (samples) or stored (states, the last step); the barostat computes
    // it on every step anyway, and the trajectory does not depend on it.
    const std::int64_t now = e.step_count();
    auto until = [&](std::int64_t every) { return every > 0 ? every - now % every : last - now; };
    const auto n = static_cast<std::int64_t>(e.particles().size());
    const std::int64_t cap = std::max<std::int64_t>(1, kParticleStepsPerChunk / std::max<std::int64_t>(1, n));
    const std::int64_t chunk =
        std::min({last - now, until(spec.sample_every), until(spec.snapshot_every),
                  until(spec.good_state_every), until(spec.checkpoint_every), cap});
    const std::int64_t next = now + chunk;
    auto at_next = [&](std::int64_t every) { return every > 0 && next % every == 0; };
    const bool need_stress = next == last || at_next(spec.sample_every) ||
                             at_next(spec.good_state_every) || at_next(spec.checkpoint_every);
    try {
      e.run(chunk, need_stress);
    } catch (const InstabilityError&) {
      obs.unstable(good);
      throw;
    }
    if (at(spec.sample_every)) obs.sample(e, e.analyze(false));
    if (at(spec.snapshot_every)) obs.snapshot(e);
    if (at(spec.good_state_every)) e.save_state(good);
    if (at(spec.checkpoint_every) && e.step_count() < last) {
      e.save_state(scratch);
      obs.checkpoint(e, scratch);
    }
  }
  e.save_state(scratch);
  obs.checkpoint(e, scratch);
  return ShearEnd::done;
}

}  // namespace md
