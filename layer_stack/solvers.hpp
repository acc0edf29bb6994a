// layer_stack/solvers.hpp -- integrators of the stack ODE  dx/dt = v(t, x) = M^{-1} f(t, x)
// with its 2N well-edge events (see stack.hpp). A solver knows nothing of the physics beyond the
// model's rhs, the structure of its Jacobian and its edge roots.
//
//   cvode        CVODE BDF with root finding on all 2N edges; the Newton systems
//                (I - gamma J) z = r  <=>  (M - gamma diag(s) + gamma (k0/N) 1 1^T) z = M r
//                are solved through ode::CvodeIntegrator's custom linear-solver hook with
//                PeriodicTridiagonal: O(N) per setup and per solve, no N x N matrix anywhere.
//   cvode_dense  the same through ode::CvodeIntegrator (dense N x N Jacobian and LU): the
//                reference the structured solver is checked against, O(N^3) per setup.
//   euler        fixed-step linearly implicit (backward) Euler, exact backward Euler for
//                parabolic wells:  (M - dt diag(s) + dt (k0/N) 1 1^T) dx = dt f(t + dt, x);
//                a layer found beyond an edge after a step enters the next well at the time
//                interpolated linearly between the two steps (first order, O(N) per step).
// At a crossing the solver calls LayerStack::cross, then restarts (CVODE: reinit), exactly as
// tier 1 does: the force is discontinuous there and no step may straddle it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "layer_stack/observer.hpp"
#include "layer_stack/stack.hpp"

namespace layer_stack {

enum class SolverKind { cvode, cvode_dense, euler };
std::string to_string(SolverKind k);
SolverKind parse_solver(const std::string& name, const std::string& key = "stack.solver");

struct SolverParams {
  SolverKind kind = SolverKind::cvode;
  double rtol = 1e-7;    //!< relative tolerance of cvode / cvode_dense
  double atol = 1e-9;    //!< absolute tolerance of cvode / cvode_dense
  double dt = 0.02;      //!< step of euler
  void validate(const std::string& prefix = "stack.") const;
};

//! Work counters of one integration.
struct SolverStats {
  std::int64_t steps = 0;       //!< internal steps
  std::int64_t rhs_evals = 0;   //!< right-hand side evaluations
  std::int64_t restarts = 0;    //!< restarts at discontinuities (crossings, drive changes)
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  //! Advances to tout, handling every crossing on the way (each reported to the observer of a
  //! run in progress).
  virtual void advance_to(double tout) = 0;
  //! Restarts from the current state after an external change of the model (drive, clocks).
  virtual void restart() = 0;
  virtual SolverStats stats() const = 0;

  double t() const { return t_; }
  const std::vector<double>& x() const { return x_; }
  LayerStack& model() { return model_; }

  //! Advances from the current state through the frames and samples of `limits`, handing each
  //! frame (the slip rates since the last frame, or since the start), each sample and every
  //! crossing on the way to `observer`.
  void run(const RunLimits& limits, Observer& observer);

 protected:
  explicit Integrator(LayerStack& model) : model_(model), x_(model.initial_state()) {}
  //! Reports one crossing, after the model has entered the new well, to the observer of a run.
  void report(int layer, int direction, double tc) {
    if (observer_) observer_->on_crossing(Crossing{layer, direction, tc, model_.sigma(tc, x_.data())});
  }
  LayerStack& model_;
  double t_ = 0.0;
  std::vector<double> x_;

 private:
  Observer* observer_ = nullptr;  // during run()
};

//! The integrator selected by `params` for `model`, starting at t = 0 from its initial state.
std::unique_ptr<Integrator> make_integrator(LayerStack& model, const SolverParams& params);

}  // namespace layer_stack
