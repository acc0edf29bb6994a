// ode/cvode.hpp -- a generic RAII wrapper of SUNDIALS CVODE for y' = f(t, y) with roots.
//
// Solves an N-dimensional system dy/dt = f(t, y) with BDF (stiff) or Adams, a dense direct
// linear solver with a user Jacobian (or CVODE's difference quotients) or a caller-supplied
// structured linear solver (Options::linear_solver, e.g. an O(N) banded solve), and M root
// functions g_i(t, y) located to rounding by CVODE's root finder. advance() stops at tout or at
// the first root; the caller handles the event (typically a jump of f) and calls reinit() so the
// integrator restarts from the discontinuity instead of stepping over it. It knows nothing of
// the system it integrates: f, g, the Jacobian and the linear solver are the caller's.
//
// Every SUNDIALS return code is checked: a failure throws core::Error naming the function,
// the code, CVODE's own message, t and the step size. Exceptions thrown inside the callbacks
// are carried across the C code and rethrown.
#pragma once

#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace ode {

class CvodeIntegrator {
 public:
  //! dy/dt = f(t, y): writes ydot[0..n).
  using Rhs = std::function<void(double t, const double* y, double* ydot)>;
  //! Root functions g_i(t, y), i in [0, m): writes g[0..m).
  using Roots = std::function<void(double t, const double* y, double* g)>;
  //! J_ij = d f_i / d y_j, written column-major: jac[i + n * j]. Optional.
  using Jacobian = std::function<void(double t, const double* y, double* jac)>;

  //! A caller-supplied solver of CVODE's Newton systems (I - gamma J) x = b, in place of the
  //! dense LU (the Jacobian callback must then be empty). Plugged in as a matrix-embedded
  //! SUNLinearSolver: no N x N matrix is formed. CVODE never asks a matrix-embedded solver for
  //! a setup, so the wrapper does:
  //!   setup(t, y, gamma)  is called before a solve whenever CVODE's gamma differs from the last
  //!                       setup's, and at the first solve after construction or reinit(), with
  //!                       CVODE's current t and state: linearise there and factorise
  //!                       I - gamma J (J may be approximate: CVODE's Newton iteration corrects);
  //!   solve(b, x)         x = (I - gamma J)^{-1} b with the last setup. Return 0 on success,
  //!                       > 0 for a recoverable failure (CVODE retries with a smaller step).
  //! setup may throw core::Error for a singular matrix (treated as recoverable); any other
  //! exception from either is carried across CVODE and rethrown by advance().
  struct LinearSolver {
    std::function<void(double t, const double* y, double gamma)> setup;
    std::function<int(const double* b, double* x)> solve;
  };

  struct Options {
    bool bdf = true;               //!< BDF (stiff) or Adams-Moulton
    double rtol = 1e-8;            //!< relative tolerance
    std::vector<double> atol = {1e-10};  //!< absolute tolerance: one value or one per component
    long max_steps = 1000000;      //!< steps allowed per advance() call
    double max_step = 0.0;         //!< largest step (0: no limit)
    std::vector<int> root_direction;  //!< per root: +1 rising only, -1 falling only, 0 both
    LinearSolver linear_solver;    //!< custom Newton solver (both callables set) or dense LU (both empty)
  };

  enum class Stop { reached, root };

  CvodeIntegrator(int n, int n_roots, Rhs rhs, Roots roots, Jacobian jac, const Options& options);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  //! Restarts at (t0, y0): forgets the step history (use after every discontinuity).
  void reinit(double t0, const double* y0);
  //! Integrates toward tout; returns at tout (Stop::reached) or at the first root (Stop::root),
  //! with t and y[0..n) the state there.
  Stop advance(double tout, double& t, double* y);
  //! After Stop::root: per root, +1 (rising) or -1 (falling) if it fired, else 0.
  const std::vector<int>& roots_found() const { return found_; }
  //! CVODE's counters since construction.
  long steps() const;
  long rhs_evals() const;
  int dimension() const { return n_; }
  //! The last step size CVODE used.
  double last_step() const;

 private:
  void check(int flag, const char* function) const;
  friend struct CvodeCallbacks;

  int n_, m_;
  Rhs rhs_;
  Roots roots_;
  Jacobian jac_;
  LinearSolver lin_;
  double lin_gamma_ = 0.0;   // gamma of the last custom setup
  bool lin_stale_ = true;    // custom setup needed before the next solve
  void* ctx_ = nullptr;   // SUNContext
  void* y_ = nullptr;     // N_Vector
  void* atol_ = nullptr;  // N_Vector
  void* A_ = nullptr;     // SUNMatrix
  void* LS_ = nullptr;    // SUNLinearSolver
  void* mem_ = nullptr;   // CVODE memory
  std::vector<int> found_;
  std::vector<double> jac_buf_;
  std::exception_ptr pending_;
  std::string last_message_;
  double t_ = 0.0;
  long steps_acc_ = 0, rhs_acc_ = 0;  // counters of the runs before the last reinit
};

}  // namespace ode
