// md/params.hpp -- the MD engine's parameters (validated once at the boundary).
#pragma once

#include <string>

namespace md {

enum class Barostat : int { none = 0, normal = 1, isotropic = 2 };

//! Parameters of the engine (validated by validate(); inner code trusts them).
struct Params {
  double dt = 0.01;            //!< time step
  double damping = 0.3;        //!< C of the contact dashpot
  double v0 = 0.01;            //!< depth V0 of the aging well
  double alpha = 0.99;         //!< inner edge of the aging well, in units of S
  double skin = 0.5;           //!< Verlet skin
  double drag = 0.0;           //!< background drag gamma on v - u(y) (preparation)
  Barostat barostat = Barostat::none;
  double pressure = 0.2;       //!< target P of the barostat
  double barostat_tau = 10.0;  //!< tau_p
  double barostat_modulus = 4.0;  //!< M, a modulus scale (see header)
  // instability detection: only what a blow-up shows (docs/md.md, "Instability detection")
  double max_step_move = 0.2;  //!< largest |v dt| allowed in one step
  double max_kinetic = 1.0;    //!< largest kinetic energy per disk relative to the flow (runaway)
  //! Smallest d/S allowed for a pair in contact (0: off, the default). Deep overlaps are not a
  //! blow-up in this model: aged contacts in tension let force chains carry several times the
  //! mean contact force (docs/md.md); a user may still want a geometric stop.
  double min_distance_ratio = 0.0;

  //! Throws core::Error naming the key (prefix + field) of the first invalid value.
  void validate(const std::string& prefix = "md.") const;
};

//! Rough largest stable time step of velocity Verlet for the stiffest contact:
//! dt_max = sqrt(2 / k_max), k_max = 2 + G_max * 6 V0 / ((1 - alpha) S_min)^2 (pair of reduced
//! mass 1/2, omega^2 = 2 k_max); g_max is the largest G expected, s_min the smallest R_i + R_j.
double stable_dt_estimate(const Params& p, double g_max, double s_min);

}  // namespace md
