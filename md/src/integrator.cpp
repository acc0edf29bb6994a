// md/src/integrator.cpp -- velocity Verlet steps, the barostat, run() over many steps, and the
// instability checks.
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "md/src/barostat.hpp"
#include "md/src/force_pass.hpp"
#include "md/src/internal.hpp"
#include "md/src/kernel.hpp"
#include "md/src/team.hpp"

namespace md {

// ---------------------------------------------------------------------------------------------
// One step in parts, so that run() can keep one parallel region over many steps:
// step_begin (serial): the cell update (barostat scaling from the stress at t, offset advance),
// the aging clock, the drift done ahead swapped in, the force pass's arguments; step_parallel
// (every thread of the team): the drift unless done ahead, then the force pass unless the move
// check fails or the list must be rebuilt; step_check (serial): the move check, true if the
// list must be rebuilt first (step_rebuild, outside a region: run() leaves its region for it);
// step_end (serial): the reduction and the checks. The operations, and so the bits, are those
// of one step() call each.
struct Engine::StepWork {
  ForcePass f;
  Drift drift;       // the drift in place (when not done ahead)
  bool drifted = false, stress = true;
  double clock_before = 0.0;
  double max_move2 = 0.0, max_disp2 = 0.0;
  bool forces_done = false;  // the force pass ran in step_parallel
  Balance balance;           // the split of the blocks between the threads, kept across steps
};

void Engine::StepWorkDeleter::operator()(StepWork* w) const { delete w; }

void Engine::step_begin(StepWork& w, bool need_stress) {
  const double dt = params_.dt, half = 0.5 * dt;
  w.stress = need_stress || params_.barostat != Barostat::none;

  if (params_.barostat != Barostat::none && stress_step_ != step_)
    throw core::Error("md: the barostat needs the stress of step " + std::to_string(step_) +
                      ", which was stepped without it (Engine::step(false) while the barostat was off)");
  const BarostatStep scale = barostat_step(params_, obs_, dt);
  const double sx = scale.sx, sy = scale.sy;
  if (params_.barostat != Barostat::none) {
    box_.ly *= sy;
    box_.lx *= sx;
    log_scale_since_build_ += scale.log_scale;
  }
  box_.advance_offset(dt);
  const double rdt = box_.rate * dt;
  strain_since_build_ += rdt;
  strain_ += rdt;
  const double hly = 0.5 * box_.ly;

  // The force pass of this step reads the aging clock at t + dt (restored if the step fails).
  w.clock_before = aging_clock_;
  if (!aging_.frozen) aging_clock_ += dt;

  // Half kick, drift, affine scaling, wrap; advect the reference points with the affine flow:
  // done by the last step's gather loop when drifted_ahead_ (no barostat, nothing changed
  // since), else by step_parallel.
  w.max_move2 = 0.0, w.max_disp2 = 0.0;
  w.drifted = drifted_ahead_;
  w.forces_done = false;
  if (w.drifted) {
    p_.x.swap(ahead_.x), p_.y.swap(ahead_.y), p_.vx.swap(ahead_.vx), p_.vy.swap(ahead_.vy);
    refx_.swap(ahead_.refx), refy_.swap(ahead_.refy);
    w.max_move2 = ahead_.max_move2, w.max_disp2 = ahead_.max_disp2;
    drifted_ahead_ = false;  // consumed (end_forces sets it again)
  }
  begin_forces(w.f, true, w.stress, &w.balance);  // after the swap: it points into the arrays
  w.drift = Drift{dt, half, sx, sy, rdt, hly, box_};
}

// Every thread of the team (or the caller alone, outside a region). All threads read the same
// maxima, so all take the same branch.
void Engine::step_parallel(StepWork& w, Team& team) {
  const double lim = params_.max_step_move;
  ForcePass& f = w.f;
  if (w.drifted) {
    if (w.max_move2 <= lim * lim && !needs_rebuild(w.max_disp2)) {
      run_forces(f, team);
      if (team.thread() == 0) w.forces_done = true;
    }
    return;
  }
  // Every per-particle loop runs over the same blocks with the same static schedule, so each
  // thread keeps working on the same particles (their data stay in its core's cache). The
  // maxima are kept per block and reduced by every thread after the barrier.
  const std::size_t n = f.n, nb = f.nb;
  {
    // thread-local copies: the shared originals are memory that the loop's stores of doubles
    // might alias, so their fields would be reloaded for every particle
    const Drift local = w.drift;
    const Drift::Arrays now = f.now;
    const double *fx = p_.fx.data(), *fy = p_.fy.data();
    const double t_start = f.balance ? seconds_now() : 0.0;
    const auto [b0, b1] = f.range(team.thread(), team.size());
    for (std::size_t b = b0; b < b1; ++b) {
      double move2 = 0.0, disp2 = 0.0;
      drift_in_place(b * kBlock, std::min(n, (b + 1) * kBlock), local, fx, fy, now, move2, disp2);
      f.sums[b].move2 = move2, f.sums[b].disp2 = disp2;
    }
    if (f.balance) f.balance->busy[team.thread()].busy += seconds_now() - t_start;
  }
  team.wait(team.size());
  double m = 0.0, d = 0.0;
  for (std::size_t b = 0; b < nb; ++b) m = std::max(m, f.sums[b].move2), d = std::max(d, f.sums[b].disp2);
  const bool go = m <= lim * lim && !needs_rebuild(d);
  if (go) run_forces(f, team);
  if (team.thread() == 0) w.max_move2 = m, w.max_disp2 = d, w.forces_done = go;
}

bool Engine::step_check(StepWork& w) {
  const double dt = params_.dt, lim = params_.max_step_move;
  if (!(w.max_move2 <= lim * lim)) {
    aging_clock_ = w.clock_before;
    throw InstabilityError(
        "md: unstable at step " + std::to_string(step_ + 1) + " (t = " + num(time_ + dt) + "): " +
        (std::isfinite(w.max_move2) ? "a particle moved " + num(std::sqrt(w.max_move2)) +
                                          " in one step (limit md.max_step_move = " + num(lim) + ")"
                                    : std::string("non-finite positions or velocities")) +
        ". " + advice());
  }
  return !w.forces_done;  // the list must be rebuilt before the force pass
}

void Engine::step_rebuild(StepWork& w) {
  build_list(true);
  begin_forces(w.f, true, w.stress, &w.balance);  // the arrays were permuted and reallocated
  parallel_forces(w.f);
}

void Engine::step_end(StepWork& w) {
  end_forces(w.f);
  if (w.f.balance) w.f.balance->rebalance();
  time_ += params_.dt;
  ++step_;
  if (w.stress) stress_step_ = step_;
  if (!std::isfinite(obs_.kinetic_energy) ||
      (w.stress && (!std::isfinite(obs_.interaction.xy) || !std::isfinite(obs_.interaction.yy))))
    throw InstabilityError("md: unstable at step " + std::to_string(step_) + " (t = " + num(time_) +
                           "): non-finite forces or velocities. " + advice());
  const double kinetic_per_disk = obs_.kinetic_energy / static_cast<double>(std::max<std::size_t>(1, p_.size()));
  if (kinetic_per_disk > params_.max_kinetic)
    throw InstabilityError("md: unstable at step " + std::to_string(step_) + " (t = " + num(time_) +
                           "): energy runaway, kinetic energy per disk " + num(kinetic_per_disk) +
                           " relative to the flow (limit md.max_kinetic = " + num(params_.max_kinetic) +
                           "). " + advice());
  if (params_.min_distance_ratio > 0.0 && obs_.min_distance_ratio < params_.min_distance_ratio)
    throw InstabilityError("md: unstable at step " + std::to_string(step_) + " (t = " + num(time_) +
                           "): two disks overlap to d/(R_i+R_j) = " + num(obs_.min_distance_ratio) +
                           " (limit md.min_distance_ratio = " + num(params_.min_distance_ratio) +
                           "). " + advice());
}

void Engine::step(bool need_stress) { run(1, need_stress); }

// k steps. On one thread each step's parts run in turn, with no parallel region at all. On a
// team, one parallel region holds the steps: thread 0 runs the serial parts, then starts the
// step's parallel part for the team; it waits for the others to finish it, and they wait for
// the next start (one spinning signal each way: Team::start, Team::finish). The region is left
// for a list rebuild (its loops are parallel regions of their own) or an error (rethrown here,
// the state as after the failing step).
void Engine::run(std::int64_t k, bool need_stress_last) {
  if (!work_) work_.reset(new StepWork);
  StepWork& w = *work_;
  std::int64_t done = 0;
  const auto need = [&](std::int64_t s) { return s == k - 1 && need_stress_last; };
  while (done < k) {
    const int nt = nthreads_for(p_.size(), max_threads_);
    if (nt == 1) {
      Team solo(1, false);  // no region of its own (maybe inside a caller's)
      step_begin(w, need(done));
      step_parallel(w, solo);
      if (step_check(w)) step_rebuild(w);
      step_end(w);
      ++done;
      continue;
    }
    Team team(nt);
    std::exception_ptr error;
    bool stop = false, rebuild = false;
#pragma omp parallel num_threads(nt)
    {
      const int t = team.thread();
      const bool lead = t == 0;
      for (unsigned it = 1;; ++it) {
        if (lead) {
          if (!stop) {  // stop: set by the last step's end (a rebuild, an error)
            try {
              if (done == k) stop = true;
              else step_begin(w, need(done));
            } catch (...) {
              error = std::current_exception();
              stop = true;
            }
          }
          team.start(it);  // the step's arguments (or the stop) are visible to the team
        } else {
          team.await_start(it);
        }
        if (stop) break;
        step_parallel(w, team);
        if (!lead) {
          team.finish(t, it);
          continue;
        }
        team.await_finish(team.size(), it);  // the step's parallel work is done (the team
                                             // OpenMP gave, which may be smaller than nt)
        try {
          if (step_check(w)) {
            rebuild = stop = true;  // finished outside the region
          } else {
            step_end(w);
            ++done;
          }
        } catch (...) {
          error = std::current_exception();
          stop = true;
        }
      }
    }
    if (error) std::rethrow_exception(error);
    if (rebuild) {
      step_rebuild(w);
      step_end(w);
      ++done;
    }
  }
}

std::string Engine::advice() const {
  double rmin = 1e300;
  for (double r : p_.radius) rmin = std::min(rmin, r);
  double gmax = 0.0;
  if (params_.v0 > 0.0) {
    double amax = 0.0;
    for (double f : formed_)
      if (f != kOpen) amax = std::max(amax, aging_clock_ - f);
    gmax = std::max(aging_.value(amax), aging_.value(0.0));
  }
  const double est = stable_dt_estimate(params_, gmax, 2.0 * rmin);
  std::string s = "Likely cause: the time step dt = " + num(params_.dt);
  if (params_.dt > 0.5 * est)
    s += " is too large for the stiffest contact (estimate: stable below about " + num(est) +
         " with V0 = " + num(params_.v0) + ", alpha = " + num(params_.alpha) + ", G up to " +
         num(gmax) + "; the attractive zone's stiffness grows as G V0/(1-alpha)^2)";
  else
    s += " looks small enough (stable estimate " + num(est) +
         "); check the strain rate, the pressure, the starting configuration, or whether the attraction G V0 is strong enough to collapse the packing";
  return s + ". Reduce md.dt and resume from the last good checkpoint.";
}

}  // namespace md
