// pt_model/model.hpp -- one aging PT element driven at a fixed rate: right-hand side, events
// and observables. It knows nothing of solvers.
//
//   dx/dt = F(x, t) + sigma,   F = -dV/dx in the current well,   sigma = k0 (gdot t - x)
//
// The generic solvers integrate the state vector
//   y = [x, int sigma dt, int sigma^2 dt]                       (dimension 3)
//   y = [x, int sigma dt, int sigma^2 dt, W, D, A]              (dimension 6, with energy)
// with W' = gdot sigma (work of the drive), D' = (dx/dt)^2 (dissipation) and
// A' = dV/dt|_x (power of the aging potential); the accumulators restart at every well entry.
// Events: the edges of the current well (Interface::edge_roots). At a crossing the potential
// jumps by V_new(x) - V_old(x) (new well, age 0); the model books the jump in its ledger, so
//   E(t1) - E(t0) = W - D + A + sum(jumps),   E = V + sigma^2 / (2 k0).
#pragma once

#include <cstdint>

#include "pt_model/landscape.hpp"
#include "pt_model/params.hpp"

namespace pt {

class PtModel {
 public:
  //! Starts at t = 0 with x = 0 at the centre of well 0 (sigma = 0).
  PtModel(const ModelParams& params, double rate, const core::RandomStream& landscape_stream,
          bool track_energy = false);

  double k0() const { return k0_; }
  double rate() const { return rate_; }
  const ModelParams& params() const { return params_; }
  Interface& interface() { return iface_; }
  const Interface& interface() const { return iface_; }

  //! sigma = k0 (gdot t - x).
  double sigma(double t, double x) const { return k0_ * (rate_ * t - x); }
  //! dx/dt = -dV/dx + sigma.
  double velocity(double t, double x) const { return iface_.force(t, x) + sigma(t, x); }
  //! d(dx/dt)/dx = -(V'' + k0): the (scalar) Jacobian; -1/it is the relaxation time.
  double jacobian(double t, double x) const { return -(iface_.curvature(t, x) + k0_); }
  //! Total energy E = V(x, t) + sigma^2 / (2 k0).
  double energy(double t, double x) const;

  //! Dimension of the generic state vector (3, or 6 with energy tracking).
  int dimension() const { return track_energy_ ? 6 : 3; }
  bool tracks_energy() const { return track_energy_; }
  //! dy/dt of the generic state vector (see the header).
  void rhs(double t, const double* y, double* dy) const;
  //! The two edge roots of the current well.
  void roots(const double* y, double* r) const { iface_.edge_roots(y[0], r); }

  //! Enters the neighbouring well at (t, x): books the potential jump, restarts the clock.
  void cross(int direction, double t, double x);

  // --- the state, advanced by a solver ---
  double t = 0.0;
  double x = 0.0;
  //! Sum of the potential jumps V_new - V_old at the crossings so far.
  double jump_energy = 0.0;
  //! With energy tracking, the totals so far: int gdot sigma dt, int (dx/dt)^2 dt, int dV/dt|_x dt.
  double work = 0.0, dissipation = 0.0, aging_work = 0.0;

 private:
  ModelParams params_;
  double k0_;
  double rate_;
  Interface iface_;
  bool track_energy_;
};

}  // namespace pt
