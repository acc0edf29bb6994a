// md/protocols.hpp -- preparation of a packing and the shear run, with observers for output.
//
// Preparation: N disks with radii uniform in [0.8, 1.2] at random positions in a square cell at
// packing fraction phi0, then damped MD (dashpot C, background drag gamma, aging off) with the
// isotropic barostat d ln L/dt = (p - P)/(M tau_p) until the pressure p = (p_xx + p_yy)/2 is
// within pressure_tol of P, the potential energy changes by less than energy_tol (relative)
// over check_every steps and the kinetic energy per particle is below ke_tol.
//
// Shear: from a packing, the imposed flow u_x = gdot (y - L_y/2) is added to the velocities,
// contacts start unaged (age 0), tracers are the disks crossing the line x = L_x/2; then
// velocity Verlet steps until the strain (or time) target, with the normal-stress barostat on
// L_y (or fixed volume). Observers get samples, snapshots and checkpoints; on a stop request
// (SIGINT/SIGTERM) the driver checkpoints and returns; on an instability it hands the last good
// state (kept in memory every good_state_every steps) to the observer, then rethrows.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "core/rng.hpp"
#include "md/engine.hpp"

namespace md {

//! n disks, radii uniform in [rmin, rmax], uniformly random in a square cell of packing
//! fraction phi = sum pi R^2 / L^2.
void random_disks(std::size_t n, double phi, core::RandomStream& rng, Particles& p,
                  LeesEdwardsBox& box, double rmin = 0.8, double rmax = 1.2);

struct PrepareSpec {
  double phi0 = 0.8;               //!< initial packing fraction
  double drag = 0.1;               //!< background drag during preparation
  double tau = 5.0;                //!< barostat tau_p during preparation
  std::int64_t max_steps = 300000;
  std::int64_t check_every = 1000;
  double pressure_tol = 0.002;     //!< |p - P| / P
  double energy_tol = 1e-5;        //!< |dE_pot| / E_pot over check_every steps
  double ke_tol = 1e-9;            //!< kinetic energy per particle
};

struct PrepareResult {
  std::int64_t steps = 0;
  bool settled = false;
  double pressure = 0.0, potential_energy = 0.0, kinetic_energy = 0.0, phi = 0.0;
};

//! Prepares a packing at params.pressure (aging and attraction off). `progress` is called at
//! every check with the engine and its analysis.
PrepareResult prepare_packing(std::size_t n, const Params& params, const PrepareSpec& spec,
                              core::RandomStream& rng, Particles& out, LeesEdwardsBox& out_box,
                              const std::function<void(const Engine&, const Analysis&)>& progress = {});

//! Packing fraction sum pi R_i^2 / (L_x L_y).
double packing_fraction(const Particles& p, const LeesEdwardsBox& box);

//! An engine ready to shear a packing at `rate`: flow added to the velocities, tracers marked.
Engine start_shear(Particles p, LeesEdwardsBox box, const Params& params, const aging::Aging& aging,
                   double rate);

struct ShearSpec {
  double strain = 1.0;               //!< target strain (used when time <= 0)
  double time = 0.0;                 //!< target time since the shear start, if > 0
  std::int64_t sample_every = 100;   //!< steps between samples
  std::int64_t snapshot_every = 0;   //!< steps between snapshots (0: none but the last)
  std::int64_t checkpoint_every = 0; //!< steps between checkpoints (0: only at the end)
  std::int64_t good_state_every = 1000;
};

class ShearObserver {
 public:
  virtual ~ShearObserver() = default;
  virtual void sample(const Engine&, const Analysis&) {}
  virtual void snapshot(const Engine&) {}
  //! Called with the serialized state at the checkpoint interval, at the end and on a stop.
  virtual void checkpoint(const Engine&, const std::string& state) { (void)state; }
  //! Called on an instability with the last good state, before the error propagates.
  virtual void unstable(const std::string& last_good_state) { (void)last_good_state; }
  //! md::run_schedule: segment k has ended (called just before the checkpoint at its end).
  virtual void segment_done(const Engine&, std::size_t k) { (void)k; }
};

enum class ShearEnd { done, stopped };

//! The number of steps after which the target of `spec` is reached (from step 0).
std::int64_t target_steps(const ShearSpec& spec, double dt, double rate);

//! Runs the shear to the target (continuing from e.step_count()).
ShearEnd run_shear(Engine& e, const ShearSpec& spec, ShearObserver& obs);

}  // namespace md
