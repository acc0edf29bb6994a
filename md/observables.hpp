// md/observables.hpp -- what a step measures (stress in the paper's convention, contacts,
// kinetic energy) and the costlier observables computed on demand.
#pragma once

#include <cstdint>
#include <vector>

namespace md {

//! A stress tensor in the paper's convention (see header). xy = sum f_x dy, yx = sum f_y dx.
struct Tensor {
  double xx = 0.0, xy = 0.0, yx = 0.0, yy = 0.0;
};

//! What one step measures (from the force pass and the second half kick).
struct StepObservables {
  Tensor interaction, dissipative, kinetic;
  std::int64_t contacts = 0;       //!< pairs with d < S
  double kinetic_energy = 0.0;     //!< (1/2) sum m c^2, c relative to the flow
  double min_distance_ratio = 1.0; //!< smallest d/S among contacts if below the limit, else 1
  double p_xx() const { return -(interaction.xx + dissipative.xx + kinetic.xx); }
  double p_yy() const { return -(interaction.yy + dissipative.yy + kinetic.yy); }
};

//! Costlier observables, computed on demand from the current state (no state change).
struct Analysis {
  double potential_energy = 0.0;  //!< sum over pairs of V_el + G V_ag
  double kinetic_energy = 0.0;    //!< (1/2) sum m v^2 (lab frame)
  double mean_g = 0.0;            //!< mean G(tau) over contacts
  std::int64_t contacts = 0;
  double min_distance_ratio = 1.0; //!< smallest d/S over the contacts (1 with none)
  std::vector<double> g_tot;      //!< per particle (current order): mean G over its contacts
};

}  // namespace md
