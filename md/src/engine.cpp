// md/src/engine.cpp -- the engine's construction and parameters. The rest of the engine:
// neighbour_list.cpp (cells, list, contact clocks), pair_kernel.cpp (+ _avx512: the pair forces),
// drift.cpp (the first half step), team.hpp (threads), force_pass.cpp, integrator.cpp (steps,
// barostat, checks), analysis.cpp, state_io.cpp (checkpoints).
#include "md/engine.hpp"

#include <cmath>
#include <numeric>

#include "core/validate.hpp"
#include "md/src/internal.hpp"
#include "md/tuning.hpp"

namespace md {

// ---------------------------------------------------------------------------------------------
void Params::validate(const std::string& prefix) const {
  core::require(std::isfinite(dt) && dt > 0.0, prefix + "dt", dt, "must be > 0");
  core::require(std::isfinite(damping) && damping >= 0.0, prefix + "damping", damping, "must be >= 0");
  core::require(std::isfinite(v0) && v0 >= 0.0, prefix + "v0", v0, "must be >= 0");
  core::require(std::isfinite(alpha) && alpha > 0.0 && alpha < 1.0, prefix + "alpha", alpha, "must be in (0, 1)");
  core::require(std::isfinite(skin) && skin > 0.0, prefix + "skin", skin, "must be > 0");
  core::require(std::isfinite(drag) && drag >= 0.0, prefix + "drag", drag, "must be >= 0");
  core::require(std::isfinite(pressure) && pressure > 0.0, prefix + "pressure", pressure, "must be > 0");
  core::require(std::isfinite(barostat_tau) && barostat_tau > 0.0, prefix + "barostat_tau", barostat_tau, "must be > 0");
  core::require(std::isfinite(barostat_modulus) && barostat_modulus > 0.0, prefix + "barostat_modulus", barostat_modulus, "must be > 0");
  core::require(std::isfinite(max_step_move) && max_step_move > 0.0, prefix + "max_step_move", max_step_move, "must be > 0");
  core::require(std::isfinite(max_kinetic) && max_kinetic > 0.0, prefix + "max_kinetic", max_kinetic, "must be > 0");
  core::require(min_distance_ratio >= 0.0 && min_distance_ratio < 1.0, prefix + "min_distance_ratio", min_distance_ratio, "must be in [0, 1)");
}

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &vx, &vy, &fx, &fy, &radius}) v->assign(n, 0.0);
  id.resize(n);
  std::iota(id.begin(), id.end(), 0);
  tracer.assign(n, 0);
}

void set_scatter_threshold(std::size_t n) { g_scatter_min.store(n); }
void set_thread_split(std::ptrdiff_t first_of_thread1) { g_split.store(first_of_thread1); }
std::size_t scatter_threshold() { return g_scatter_min.load(); }
std::ptrdiff_t thread_split() { return g_split.load(); }

double stable_dt_estimate(const Params& p, double g_max, double s_min) {
  AgingWell w{p.v0, p.alpha};
  const double k = 2.0 + g_max * w.max_curvature(s_min);
  return std::sqrt(2.0 / k);
}

// ---------------------------------------------------------------------------------------------
Engine::Engine(Params params, aging::Aging aging, Particles particles, LeesEdwardsBox box)
    : params_(params), aging_(std::move(aging)), p_(std::move(particles)), box_(box) {
  const std::size_t n = p_.size();
  if (p_.radius.size() != n || p_.vx.size() != n || p_.id.size() != n)
    throw core::Error("md: particle arrays of unequal length");
  p_.fx.assign(n, 0.0);
  p_.fy.assign(n, 0.0);
  if (p_.tracer.size() != n) p_.tracer.assign(n, 0);
  box_.offset -= box_.lx * std::floor(box_.offset / box_.lx + 0.5);
  for (std::size_t i = 0; i < n; ++i) {
    double sx, sy;
    box_.wrap(p_.x[i], p_.y[i], p_.vx[i], sx, sy);
  }
#ifdef _OPENMP
  omp_set_dynamic(0);  // the step's single parallel region needs its full team
#endif
  formed_.clear();
  build_list(true);
  compute_forces_and_kick(false);
}

void Engine::set_params(const Params& p) {
  const bool cutoff_changed = p.skin != params_.skin;
  params_ = p;
  drifted_ahead_ = false;  // dt or the barostat may have changed
  if (cutoff_changed) build_list(true);
}

void Engine::refresh() {
  build_list(true);
  compute_forces_and_kick(false);
}

void Engine::restart_counters() {
  stress_step_ = stress_step_ == step_ ? 0 : -1;
  time_ = 0.0;
  step_ = 0;
  strain_ = 0.0;
}


}  // namespace md
