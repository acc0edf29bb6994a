// md/src/barostat.hpp -- the barostat's cell scaling for one step.
//
// First-order relaxation of the cell towards the target pressure (md/engine.hpp):
//   d ln L_y / dt = (p_yy - P) / (M tau_p)            (normal stress; L_x fixed)
//   d ln L   / dt = ((p_xx + p_yy)/2 - P) / (M tau_p) (isotropic, both sides; preparation)
// integrated over one step as the factor exp(dt d ln L/dt), its logarithm clamped.
#pragma once

#include <algorithm>
#include <cmath>

#include "md/engine.hpp"

namespace md::detail {

// Largest |ln| of the cell's scaling in one step: a fresh random start (preparation) is far from
// its pressure, and an unclamped step would scale the cell by more than the list's skin allows
// (the rebuild test counts the scaling against the skin); 1e-3 lets the cell change by 10 % in
// 100 steps, far faster than any relaxation the barostat is meant to follow.
inline constexpr double kMaxLogScalePerStep = 1e-3;

struct BarostatStep {
  double sx = 1.0, sy = 1.0;  //!< scaling factors of x and y
  double log_scale = 0.0;     //!< the step's |ln| scaling summed over the scaled sides
};

//! The cell scaling of a step of length dt from the stress of the step before (obs).
inline BarostatStep barostat_step(const Params& p, const StepObservables& obs, double dt) {
  BarostatStep s;
  if (p.barostat == Barostat::none) return s;
  const double pressure = p.barostat == Barostat::normal ? obs.p_yy() : 0.5 * (obs.p_xx() + obs.p_yy());
  double rate_ln = (pressure - p.pressure) / (p.barostat_modulus * p.barostat_tau);
  rate_ln = std::clamp(rate_ln * dt, -kMaxLogScalePerStep, kMaxLogScalePerStep);
  s.sy = std::exp(rate_ln);
  if (p.barostat == Barostat::isotropic) s.sx = s.sy;
  s.log_scale = std::abs(rate_ln) * (p.barostat == Barostat::isotropic ? 2.0 : 1.0);
  return s;
}

}  // namespace md::detail
