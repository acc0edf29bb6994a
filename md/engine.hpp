// md/engine.hpp -- 2D soft-disk molecular dynamics with contact aging under Lees-Edwards shear.
//
// Equations of motion (unit masses), for every pair in contact (d < S = R_i + R_j):
//   m dv_i/dt = sum_j [ (V_el'(d) + G(tau_ij) V_ag'(d)) n_ij + C (v_j - v_i) ] - gamma (v_i - u(y_i))
// with the terms of evaluators.hpp, tau_ij the age of the contact (time since d first fell
// below S; restarted when the pair separates; frozen when aging is frozen), u the imposed flow
// and gamma an optional background drag (preparation only; 0 during shear).
//
// Integrator: velocity Verlet. The dissipative forces at t + dt are evaluated with the
// half-step velocities v(t + dt/2) (the usual treatment, also that of LAMMPS): explicit, one
// force pass per step, exact for the conservative part (time-reversible, symplectic), first
// order in dt for the O(C) dissipative part.
//
// Stress (paper / Cauchy convention, tension positive, sigma_ab = (1/A) sum_pairs f_a (r_j - r_i)_b
// with f the force on i from j, each pair once):
//   interaction  sigma^int  from V_el + G V_ag (central; symmetric)
//   dissipative  sigma^diss from the dashpot (not central: xy and yx differ)
//   kinetic      sigma^kin_ab = -(1/A) sum_i m c_a c_b, c = v - u(y) the velocity relative to the flow
// Pressures (positive under compression): p_aa = -(sigma^int + sigma^diss + sigma^kin)_aa.
// The shear stress of the paper is sigma = sigma^int_xy (> 0 in steady shear).
//
// Barostat (optional): first-order relaxation of the cell,
//   d ln L_y / dt = (p_yy - P) / (M tau_p)            (normal stress; L_x fixed)
//   d ln L   / dt = ((p_xx + p_yy)/2 - P) / (M tau_p) (isotropic, both sides; preparation)
// positions scaled affinely with the cell; M a modulus scale, so the relaxation time is about
// tau_p M / M_true with M_true the packing's uniaxial (or bulk) modulus.
//
// Neighbours: a half Verlet list (pairs i < j after sorting) built from a cell list with cutoff
// S + skin. Each pair is evaluated once; its force is stored per entry and every particle
// gathers the forces of its entries and (negated) of the entries naming it, in a fixed order,
// so results do not depend on the thread count. Rebuilt when 2 max|non-affine displacement| + (accumulated strain + |ln of the
// cell scaling|) * r_list reaches the skin; particles are sorted by cell at each rebuild.
// Contact clocks live in the list entries (the formation time on an aging clock that stops when
// aging is frozen, so only openings and formations write them); a rebuild carries them over by
// looking each old contact up in its (sorted, short) new row, no hash lookups, no sort.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "aging/aging.hpp"
#include "core/error.hpp"
#include "md/box.hpp"
#include "md/evaluators.hpp"
#include "md/observables.hpp"
#include "md/params.hpp"
#include "md/particles.hpp"

namespace md {

//! Raised when the integration becomes unstable; the message names the step and a likely cause.
class InstabilityError : public core::Error {
 public:
  using core::Error::Error;
};

// (The performance knobs of the force pass, for tests and benchmarks: md/tuning.hpp.)

namespace detail {
struct Team;     // md/src/team.hpp: the threads of a step's parallel region
struct Balance;  // md/src/team.hpp: run()'s split of the blocks between the threads
}  // namespace detail

class Engine {
 public:
  //! Takes the particles (positions inside the box) and computes the initial forces; contacts
  //! present now get age 0.
  Engine(Params params, aging::Aging aging, Particles particles, LeesEdwardsBox box);

  //! One velocity Verlet step (see header). Throws InstabilityError (state left as after the
  //! failing step) on non-finite values, a too large move, a kinetic energy beyond
  //! max_kinetic per disk, or (if min_distance_ratio > 0) an overlap beyond that limit.
  //! need_stress = false skips the stress sums (last().interaction, dissipative, kinetic keep
  //! the values of step stress_step()); every other bit of the state and of last() is the same.
  //! With a barostat on the stress is always computed; turning a barostat on right after a step
  //! without stress throws core::Error.
  void step(bool need_stress = true);
  //! k steps, the same as k calls of step(), the stress computed on the last one if
  //! need_stress_last (and on every one with a barostat). On more than one thread it keeps one
  //! parallel region over the steps (left only for list rebuilds), which saves the fork and
  //! join of a region per step. Throws as step() does, the state as after the failing step.
  void run(std::int64_t k, bool need_stress_last = true);
  //! The step whose stress last() holds.
  std::int64_t stress_step() const { return stress_step_; }

  const Params& params() const { return params_; }
  //! Changes the parameters between steps (validated by the caller).
  void set_params(const Params& p);
  const aging::Aging& aging() const { return aging_; }
  void set_aging(const aging::Aging& a) { aging_ = a; }
  const Particles& particles() const { return p_; }
  //! For edits between steps; discards the drift that the last step precomputed for the next
  //! (so edit through the reference before the next step(), not later).
  Particles& mutable_particles() {
    drifted_ahead_ = false;
    return p_;
  }
  const LeesEdwardsBox& box() const { return box_; }
  //! Sets the strain rate (the velocity jump follows at once).
  void set_rate(double rate) {
    box_.rate = rate;
    drifted_ahead_ = false;
  }
  //! At most this many threads for this engine's loops (0, the default: core::threads()), e.g.
  //! 1 for engines that run side by side, one a core. Results do not depend on it.
  void set_max_threads(int n) { max_threads_ = n < 0 ? 0 : n; }
  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  double strain() const { return strain_; }  //!< int gdot dt since construction
  //! Starts the step, time and strain counters again at 0, for a protocol that starts from
  //! another run's state; the contact ages are kept (they run on the aging clock).
  void restart_counters();
  const StepObservables& last() const { return obs_; }
  std::int64_t rebuilds() const { return rebuilds_; }

  //! Recomputes forces, stress and the neighbour list from scratch (after editing particles);
  //! contact ages are kept for pairs still in contact.
  void refresh();
  //! Energies, mean G and per-particle G_tot from the current state.
  Analysis analyze(bool per_particle = false) const;

  //! Ages of the contacts, as (id_i, id_j, age) with id_i < id_j, sorted (for tests and output).
  struct Contact {
    std::int32_t i, j;
    double age;
  };
  std::vector<Contact> contacts() const;
  //! Neighbour-list pairs (i < j, current indices), for tests.
  std::vector<std::pair<std::int32_t, std::int32_t>> list_pairs() const;
  //! Sets the age of every current contact (md forces --age).
  void set_all_ages(double age);

  //! Bytes of memory held per particle (arrays, lists, cells), for the memory budget.
  double bytes_per_particle() const;

  //! Binary state (everything needed for an exact continuation), without header or checksum.
  void save_state(std::string& out) const;
  static Engine load_state(const std::string& in, const aging::Aging& aging);

 private:
  Engine() = default;
  void build_list(bool sort);
  struct ForcePass;  // engine.cpp
  void begin_forces(ForcePass& f, bool kick, bool stress, detail::Balance* balance = nullptr);
  struct StepWork;  // engine.cpp: one step's arguments and results, between its parts
  void step_begin(StepWork& w, bool need_stress);
  void run_forces(ForcePass& f, detail::Team& team);
  void step_parallel(StepWork& w, detail::Team& team);
  bool step_check(StepWork& w);
  void step_rebuild(StepWork& w);
  void step_end(StepWork& w);
  void parallel_forces(ForcePass& f);  // run_forces in a region of nthreads_for(f.n) threads
  void end_forces(const ForcePass& f);
  void compute_forces_and_kick(bool kick, bool stress = true);
  bool needs_rebuild(double max_disp2) const;
  std::string advice() const;
  double smallest_distance_ratio() const;
  void build_reverse();

  Params params_;
  aging::Aging aging_;
  Particles p_;
  LeesEdwardsBox box_;
  double time_ = 0.0;
  std::int64_t step_ = 0;
  double strain_ = 0.0;

  // neighbour list (CSR, full) and the contact clock of each entry: the aging-clock time at
  // which the contact formed (+inf: not in contact); its age is aging_clock_ - formed_[k]
  std::vector<std::int32_t> nbr_start_, nbr_;
  std::vector<double> formed_;
  // The deterministic Newton-third-law gather: the sum, in entry order, of the pair forces of the
  // entries naming a particle as partner. For a block whose naming entries are all owned in the
  // same thread's range (every block on one thread), the pair pass adds them up in accx_/accy_
  // (zero between passes); for the other blocks it stores them per entry (pfx_/pfy_), gathered
  // through the transpose of the half list (rev_start_/rev_) after the wait.
  std::vector<std::int32_t> rev_start_, rev_;
  std::vector<double> pfx_, pfy_;
  std::vector<double> accx_, accy_;
  // per block of kBlock particles: the lowest particle owning an entry that names one of them
  // (which blocks a thread may gather before the threads below it finish their pair pass)
  std::vector<std::int32_t> block_min_owner_;
  double aging_clock_ = 0.0;  //!< advances by dt per step unless aging is frozen
  // Without a barostat, the gather loop of a step also does the next step's half kick and drift
  // (one barrier fewer per step): into these arrays, swapped into p_ (and refx_, refy_) by the
  // next step. Valid while drifted_ahead_; anything that changes the drift's inputs between
  // steps (parameters, rate, particles, a force pass without kick) clears it. Not state: a
  // step without it drifts in place, with the same operations.
  struct DriftAhead {
    std::vector<double> x, y, vx, vy, refx, refy;
    double max_move2 = 0.0, max_disp2 = 0.0;  // the drift's maxima (as the drift loop reduces them)
  };
  DriftAhead ahead_;
  bool drifted_ahead_ = false;
  // Verlet bookkeeping: reference positions advected by the affine flow since the last build
  std::vector<double> refx_, refy_;
  double strain_since_build_ = 0.0;
  double log_scale_since_build_ = 0.0;
  double list_cutoff_max_ = 0.0;  //!< 2 R_max + skin
  std::int64_t rebuilds_ = 0;
  // Buffers of build_list and build_reverse, kept between rebuilds so that a rebuild allocates
  // (and page-faults) nothing once they have grown; not part of the state.
  struct ListScratch {
    std::vector<std::int32_t> cell, cell_start, order, inv, fill, members, count, rows, i32;
    std::vector<std::int32_t> old_start, old_nbr;  // the previous list, until its clocks are carried
    std::vector<double> old_formed, dbl;
    std::vector<std::uint8_t> u8;
    std::size_t row_cap = 32;  // row width of `rows` (doubled on overflow, then kept)
  };
  ListScratch scratch_;

  // the buffers of the steps' force passes, kept between steps (not state)
  struct StepWorkDeleter {
    void operator()(StepWork* w) const;
  };
  std::unique_ptr<StepWork, StepWorkDeleter> work_;

  StepObservables obs_;
  int max_threads_ = 0;            //!< set_max_threads (not state)
  std::int64_t stress_step_ = 0;  //!< the step whose stress obs_ holds (not serialised)
};

}  // namespace md
