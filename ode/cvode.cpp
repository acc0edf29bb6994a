// ode/cvode.cpp -- RAII wrapper of CVODE (SUNDIALS 6.x).
#include "ode/cvode.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstdio>
#include <cstring>

#include "core/error.hpp"

namespace ode {

struct CvodeCallbacks {
  static CvodeIntegrator* self(void* p) { return static_cast<CvodeIntegrator*>(p); }

  static int rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* s = self(user);
    try {
      s->rhs_(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
      return 0;
    } catch (...) {
      s->pending_ = std::current_exception();
      return -1;
    }
  }

  static int roots(realtype t, N_Vector y, realtype* g, void* user) {
    auto* s = self(user);
    try {
      s->roots_(t, N_VGetArrayPointer(y), g);
      return 0;
    } catch (...) {
      s->pending_ = std::current_exception();
      return -1;
    }
  }

  static int jac(realtype t, N_Vector y, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector) {
    auto* s = self(user);
    try {
      s->jac_(t, N_VGetArrayPointer(y), s->jac_buf_.data());
      const int n = s->n_;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) SM_ELEMENT_D(J, i, j) = s->jac_buf_[std::size_t(i + n * j)];
      return 0;
    } catch (...) {
      s->pending_ = std::current_exception();
      return -1;
    }
  }

  // The custom linear solver (Options::linear_solver), matrix-embedded. SUNDIALS 6 never calls
  // lsetup for such a solver, so solve runs the caller's setup itself whenever gamma changed
  // (or after a reinit), at CVODE's current time and state.
  static SUNLinearSolver_Type ls_type(SUNLinearSolver) { return SUNLINEARSOLVER_MATRIX_EMBEDDED; }

  static int ls_setup(SUNLinearSolver ls, SUNMatrix) {
    self(ls->content)->lin_stale_ = true;
    return 0;
  }

  static int ls_solve(SUNLinearSolver ls, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    auto* s = self(ls->content);
    try {
      double gamma = 0.0;
      if (CVodeGetCurrentGamma(s->mem_, &gamma) < 0) return -1;
      if (s->lin_stale_ || gamma != s->lin_gamma_) {
        double t = 0.0;
        N_Vector y = nullptr;
        if (CVodeGetCurrentTime(s->mem_, &t) < 0 || CVodeGetCurrentState(s->mem_, &y) < 0 || !y) return -1;
        try {
          s->lin_.setup(t, N_VGetArrayPointer(y), gamma);
        } catch (const core::Error&) {
          s->lin_stale_ = true;
          return 1;  // singular: recoverable, CVODE retries with a smaller step
        }
        s->lin_gamma_ = gamma;
        s->lin_stale_ = false;
      }
      const int r = s->lin_.solve(N_VGetArrayPointer(b), N_VGetArrayPointer(x));
      return r > 0 ? r : 0;
    } catch (...) {
      s->pending_ = std::current_exception();
      return -1;
    }
  }

  static void error_handler(int code, const char* module, const char* function, char* msg, void* user) {
    auto* s = self(user);
    char buf[64];
    std::snprintf(buf, sizeof buf, " (code %d)", code);
    s->last_message_ = std::string(module ? module : "") + "::" + (function ? function : "") + ": " +
                       (msg ? msg : "") + buf;
  }
};

void CvodeIntegrator::check(int flag, const char* function) const {
  if (flag >= 0) return;
  double h = 0.0;
  if (mem_) CVodeGetLastStep(mem_, &h);
  throw core::Error(std::string("CVODE: ") + function + " failed with code " + std::to_string(flag) + " (" +
                    CVodeGetReturnFlagName(flag) + ") at t = " + std::to_string(t_) + ", last step " +
                    std::to_string(h) + (last_message_.empty() ? "" : ": " + last_message_));
}

CvodeIntegrator::CvodeIntegrator(int n, int n_roots, Rhs rhs, Roots roots, Jacobian jac, const Options& opt)
    : n_(n), m_(n_roots), rhs_(std::move(rhs)), roots_(std::move(roots)), jac_(std::move(jac)),
      lin_(opt.linear_solver) {
  if (n <= 0) throw core::Error("CvodeIntegrator: dimension must be > 0");
  if (bool(lin_.setup) != bool(lin_.solve))
    throw core::Error("CvodeIntegrator: linear_solver needs both setup and solve (or neither)");
  if (lin_.solve && jac_)
    throw core::Error("CvodeIntegrator: a custom linear_solver replaces the dense Jacobian: pass no Jacobian");
  if (opt.atol.size() != 1 && opt.atol.size() != std::size_t(n))
    throw core::Error("CvodeIntegrator: atol must have 1 or n entries");
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0 || !ctx) throw core::Error("CVODE: SUNContext_Create failed");
  ctx_ = ctx;
  N_Vector y = N_VNew_Serial(n, ctx);
  if (!y) throw core::Error("CVODE: N_VNew_Serial failed");
  y_ = y;
  N_VConst(0.0, y);
  mem_ = CVodeCreate(opt.bdf ? CV_BDF : CV_ADAMS, ctx);
  if (!mem_) throw core::Error("CVODE: CVodeCreate failed");
  check(CVodeSetErrHandlerFn(mem_, &CvodeCallbacks::error_handler, this), "CVodeSetErrHandlerFn");
  check(CVodeInit(mem_, &CvodeCallbacks::rhs, 0.0, y), "CVodeInit");
  check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
  if (opt.atol.size() == 1) {
    check(CVodeSStolerances(mem_, opt.rtol, opt.atol[0]), "CVodeSStolerances");
  } else {
    N_Vector a = N_VNew_Serial(n, ctx);
    if (!a) throw core::Error("CVODE: N_VNew_Serial failed");
    atol_ = a;
    std::memcpy(N_VGetArrayPointer(a), opt.atol.data(), sizeof(double) * std::size_t(n));
    check(CVodeSVtolerances(mem_, opt.rtol, a), "CVodeSVtolerances");
  }
  if (lin_.solve) {
    SUNLinearSolver LS = SUNLinSolNewEmpty(ctx);
    if (!LS) throw core::Error("CVODE: SUNLinSolNewEmpty failed");
    LS_ = LS;
    LS->content = this;
    LS->ops->gettype = &CvodeCallbacks::ls_type;
    LS->ops->setup = &CvodeCallbacks::ls_setup;
    LS->ops->solve = &CvodeCallbacks::ls_solve;
    check(CVodeSetLinearSolver(mem_, LS, nullptr), "CVodeSetLinearSolver");
  } else {
    SUNMatrix A = SUNDenseMatrix(n, n, ctx);
    if (!A) throw core::Error("CVODE: SUNDenseMatrix failed");
    A_ = A;
    SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
    if (!LS) throw core::Error("CVODE: SUNLinSol_Dense failed");
    LS_ = LS;
    check(CVodeSetLinearSolver(mem_, LS, A), "CVodeSetLinearSolver");
  }
  if (jac_) {
    jac_buf_.assign(std::size_t(n) * std::size_t(n), 0.0);
    check(CVodeSetJacFn(mem_, &CvodeCallbacks::jac), "CVodeSetJacFn");
  }
  check(CVodeSetMaxNumSteps(mem_, opt.max_steps), "CVodeSetMaxNumSteps");
  if (opt.max_step > 0) check(CVodeSetMaxStep(mem_, opt.max_step), "CVodeSetMaxStep");
  if (m_ > 0) {
    check(CVodeRootInit(mem_, m_, &CvodeCallbacks::roots), "CVodeRootInit");
    if (!opt.root_direction.empty()) {
      if (opt.root_direction.size() != std::size_t(m_))
        throw core::Error("CvodeIntegrator: root_direction must have one entry per root");
      std::vector<int> dir = opt.root_direction;
      check(CVodeSetRootDirection(mem_, dir.data()), "CVodeSetRootDirection");
    }
    // A root exactly at the start (the state sits on the surface it just crossed) is not an event.
    check(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
  }
  found_.assign(std::size_t(m_), 0);
}

CvodeIntegrator::~CvodeIntegrator() {
  if (mem_) CVodeFree(&mem_);
  if (LS_) {
    auto* ls = static_cast<SUNLinearSolver>(LS_);
    if (lin_.solve) {
      ls->content = nullptr;  // this object, not SUNDIALS', owns nothing there
      SUNLinSolFreeEmpty(ls);
    } else {
      SUNLinSolFree(ls);
    }
  }
  if (A_) SUNMatDestroy(static_cast<SUNMatrix>(A_));
  if (atol_) N_VDestroy(static_cast<N_Vector>(atol_));
  if (y_) N_VDestroy(static_cast<N_Vector>(y_));
  if (ctx_) {
    SUNContext c = static_cast<SUNContext>(ctx_);
    SUNContext_Free(&c);
  }
}

void CvodeIntegrator::reinit(double t0, const double* y0) {
  auto* y = static_cast<N_Vector>(y_);
  std::memcpy(N_VGetArrayPointer(y), y0, sizeof(double) * std::size_t(n_));
  long v = 0;
  check(CVodeGetNumSteps(mem_, &v), "CVodeGetNumSteps");
  steps_acc_ += v;
  check(CVodeGetNumRhsEvals(mem_, &v), "CVodeGetNumRhsEvals");
  rhs_acc_ += v;
  t_ = t0;
  lin_stale_ = true;
  check(CVodeReInit(mem_, t0, y), "CVodeReInit");
}

CvodeIntegrator::Stop CvodeIntegrator::advance(double tout, double& t, double* yout) {
  auto* y = static_cast<N_Vector>(y_);
  double tret = t_;
  last_message_.clear();
  const int flag = CVode(mem_, tout, y, &tret, CV_NORMAL);
  if (pending_) {
    auto e = pending_;
    pending_ = nullptr;
    std::rethrow_exception(e);
  }
  t_ = tret;
  check(flag, "CVode");
  t = tret;
  std::memcpy(yout, N_VGetArrayPointer(y), sizeof(double) * std::size_t(n_));
  if (flag == CV_ROOT_RETURN) {
    check(CVodeGetRootInfo(mem_, found_.data()), "CVodeGetRootInfo");
    return Stop::root;
  }
  return Stop::reached;
}

long CvodeIntegrator::steps() const {
  long v = 0;
  check(CVodeGetNumSteps(mem_, &v), "CVodeGetNumSteps");
  return steps_acc_ + v;
}

long CvodeIntegrator::rhs_evals() const {
  long v = 0;
  check(CVodeGetNumRhsEvals(mem_, &v), "CVodeGetNumRhsEvals");
  return rhs_acc_ + v;
}

double CvodeIntegrator::last_step() const {
  double h = 0.0;
  check(CVodeGetLastStep(mem_, &h), "CVodeGetLastStep");
  return h;
}

}  // namespace ode
