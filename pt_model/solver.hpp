// pt_model/solver.hpp -- the solvers of one PT element behind one interface (`pt.solver`).
//
//   exact  event-driven: per well the integrating-factor solution (AgingPropagator), exit by
//          GSL Brent; closed form without aging. Parabolic landscape only.
//   cvode  SUNDIALS CVODE BDF, roots on the well edges, CVodeReInit at every crossing.
//   gsl    adaptive explicit GSL odeiv2 stepper (rk8pd by default); a crossing found in a step
//          is located by re-stepping from the step's start (Illinois iteration on the step size).
//   rk4, euler  fixed step dt; a crossing is located on the step's interpolant (linear for
//          euler, cubic Hermite for rk4) and the step is redone up to it.
// All solvers integrate dx/dt = -dV/dx + k0 (gdot t - x) and the dwell integrals of sigma and
// sigma^2 (PtModel's state vector), report every well left (WellRecord) and samples at a fixed
// interval to an Observer, and stop with core::Error on a non-finite or runaway state, naming the
// time, the step and (fixed-step solvers) the stable step |R(h lambda)| <= 1 would need.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pt_model/model.hpp"
#include "pt_model/params.hpp"
#include "pt_model/propagator.hpp"

namespace pt {

//! One well left: dwell [t_entry, t_exit] and the dwell integrals.
struct WellRecord {
  std::int64_t well = 0;
  double t_entry = 0.0, t_exit = 0.0;
  double int_sigma = 0.0;   //!< int sigma dt over the dwell (from the run's start if it began mid-well)
  double int_sigma2 = 0.0;  //!< int sigma^2 dt
  double sigma_exit = 0.0;  //!< stress at exit (the escape stress)
  int direction = +1;       //!< +1 right, -1 left
};

//! The state at one sample time.
struct Sample {
  double t = 0.0, x = 0.0, sigma = 0.0, g = 1.0;
  std::int64_t well = 0;
};

//! Receives what a run produces. Models and solvers never open files.
class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_well(const WellRecord&) {}
  virtual void on_sample(const Sample&) {}
};

//! When a run stops: after `wells` wells left, or at t_end, whichever first. Samples every
//! sample_dt (0: none) from sample_start on.
struct RunLimits {
  std::int64_t wells = std::numeric_limits<std::int64_t>::max();
  double t_end = std::numeric_limits<double>::infinity();
  double sample_dt = 0.0;
  double sample_start = 0.0;
};

struct SolverStats {
  std::int64_t steps = 0;      //!< accepted steps (exact: wells solved)
  std::int64_t rhs_evals = 0;  //!< right-hand side evaluations (exact: 0)
  std::int64_t wells = 0;      //!< wells left
};

class Solver {
 public:
  virtual ~Solver() = default;
  //! Advances model.t, model.x and the model's well until a limit is reached.
  virtual void run(PtModel& model, const RunLimits& limits, Observer& observer) = 0;
  virtual SolverKind kind() const = 0;
  const SolverStats& stats() const { return stats_; }

 protected:
  SolverStats stats_;
};

//! The propagator table of the exact solver for (aging, k0); share one across tasks (read-only
//! once built for saturating laws; the solver copies it when it must extend it).
std::shared_ptr<AgingPropagator> make_propagator(const aging::Aging& aging, double k0);

//! A solver of the given kind for `model`'s parameters; `table` (exact only) may be shared.
//! Throws core::Error naming pt.solver when the kind cannot handle the model (exact + cosine).
std::unique_ptr<Solver> make_solver(const SolverParams& params, const ModelParams& model,
                                    std::shared_ptr<AgingPropagator> table = nullptr);

//! Largest stable step of a fixed-step method on dx/dt = -lambda x: 2/lambda (euler),
//! 2.785293563405/lambda (rk4), inf for the others.
double stable_step(SolverKind kind, double lambda);

}  // namespace pt
