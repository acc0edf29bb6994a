// layer_stack/solvers.cpp -- CVODE with a structured (O(N)) linear solver, the dense CVODE
// reference through pt::CvodeIntegrator, and fixed-step implicit Euler.
#include "layer_stack/solvers.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>

#include "core/error.hpp"
#include "pt_model/cvode.hpp"

namespace layer_stack {
namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// ---- CVODE with the matrix-embedded structured linear solver ---------------------------------
//
// A thin adapter, not a second CVODE wrapper: pt::CvodeIntegrator (tier 1) offers only a dense
// linear solver, and the stack's Newton systems need the O(N) solve of PeriodicTridiagonal.
// (Requested from tier 1: a linear-solver hook in pt::CvodeIntegrator::Options; this class then
// reduces to that hook.)
class CvodeStructured final : public Integrator {
 public:
  CvodeStructured(LayerStack& model, const SolverParams& p) : Integrator(model), n_(model.size()) {
    slopes_.assign(std::size_t(n_), 0.0);
    mr_.assign(std::size_t(n_), 0.0);
    found_.assign(std::size_t(2 * n_), 0);
    if (SUNContext_Create(nullptr, &ctx_) != 0 || !ctx_) throw core::Error("CVODE: SUNContext_Create failed");
    y_ = N_VNew_Serial(n_, ctx_);
    if (!y_) throw core::Error("CVODE: N_VNew_Serial failed");
    std::memcpy(N_VGetArrayPointer(y_), x_.data(), sizeof(double) * std::size_t(n_));
    mem_ = CVodeCreate(CV_BDF, ctx_);
    if (!mem_) throw core::Error("CVODE: CVodeCreate failed");
    check(CVodeSetErrHandlerFn(mem_, &error_handler, this), "CVodeSetErrHandlerFn");
    check(CVodeInit(mem_, &rhs, 0.0, y_), "CVodeInit");
    check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    check(CVodeSStolerances(mem_, p.rtol, p.atol), "CVodeSStolerances");
    ls_ = SUNLinSolNewEmpty(ctx_);
    if (!ls_) throw core::Error("CVODE: SUNLinSolNewEmpty failed");
    ls_->content = this;
    ls_->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_MATRIX_EMBEDDED; };
    ls_->ops->setup = &ls_setup;
    ls_->ops->solve = &ls_solve;
    check(CVodeSetLinearSolver(mem_, ls_, nullptr), "CVodeSetLinearSolver");
    check(CVodeSetMaxNumSteps(mem_, 2000000), "CVodeSetMaxNumSteps");
    check(CVodeRootInit(mem_, 2 * n_, &roots), "CVodeRootInit");
    std::vector<int> dir(std::size_t(2 * n_));
    for (int i = 0; i < n_; ++i) {
      dir[std::size_t(2 * i)] = 1;       // right edge: crossed upward
      dir[std::size_t(2 * i + 1)] = -1;  // left edge: crossed downward
    }
    check(CVodeSetRootDirection(mem_, dir.data()), "CVodeSetRootDirection");
    check(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
  }

  ~CvodeStructured() override {
    if (mem_) CVodeFree(&mem_);
    if (ls_) {
      ls_->content = nullptr;
      SUNLinSolFreeEmpty(ls_);
    }
    if (y_) N_VDestroy(y_);
    if (ctx_) SUNContext_Free(&ctx_);
  }

  void advance_to(double tout) override {
    while (t_ < tout) {
      double tret = t_;
      const int flag = CVode(mem_, tout, y_, &tret, CV_NORMAL);
      rethrow();
      check(flag, "CVode");
      t_ = tret;
      std::memcpy(x_.data(), N_VGetArrayPointer(y_), sizeof(double) * std::size_t(n_));
      if (flag != CV_ROOT_RETURN) break;
      check(CVodeGetRootInfo(mem_, found_.data()), "CVodeGetRootInfo");
      for (int i = 0; i < n_; ++i) {
        const auto& w = model_.layer(i).well();
        if (found_[std::size_t(2 * i)] > 0) {
          x_[std::size_t(i)] = w.right;
          model_.cross(i, +1, t_);
          report(i, +1, t_);
        } else if (found_[std::size_t(2 * i + 1)] < 0) {
          x_[std::size_t(i)] = w.left;
          model_.cross(i, -1, t_);
          report(i, -1, t_);
        }
      }
      restart();
    }
  }

  void restart() override {
    accumulate();
    std::memcpy(N_VGetArrayPointer(y_), x_.data(), sizeof(double) * std::size_t(n_));
    check(CVodeReInit(mem_, t_, y_), "CVodeReInit");
    ++stats_.restarts;
  }

  SolverStats stats() const override {
    SolverStats s = stats_;
    long v = 0;
    CVodeGetNumSteps(mem_, &v);
    s.steps += v;
    CVodeGetNumRhsEvals(mem_, &v);
    s.rhs_evals += v;
    return s;
  }

 private:
  void accumulate() {
    long v = 0;
    check(CVodeGetNumSteps(mem_, &v), "CVodeGetNumSteps");
    stats_.steps += v;
    check(CVodeGetNumRhsEvals(mem_, &v), "CVodeGetNumRhsEvals");
    stats_.rhs_evals += v;
  }
  void check(int flag, const char* fn) const {
    if (flag >= 0) return;
    throw core::Error(std::string("CVODE: ") + fn + " failed with code " + std::to_string(flag) + " (" +
                      CVodeGetReturnFlagName(flag) + ") at t = " + num(t_) +
                      (msg_.empty() ? "" : ": " + msg_));
  }
  void rethrow() {
    if (pending_) {
      auto e = pending_;
      pending_ = nullptr;
      std::rethrow_exception(e);
    }
  }
  static CvodeStructured* self(void* p) { return static_cast<CvodeStructured*>(p); }

  static int rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* s = self(user);
    try {
      s->model_.velocity(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
      return 0;
    } catch (...) {
      s->pending_ = std::current_exception();
      return -1;
    }
  }
  static int roots(realtype, N_Vector y, realtype* g, void* user) {
    self(user)->model_.edge_roots(N_VGetArrayPointer(y), g);
    return 0;
  }
  // Setup: the diagonal force slopes at the current state (J = M^{-1}(diag(s) - k0/N 1 1^T)).
  static int ls_setup(SUNLinearSolver ls, SUNMatrix) {
    auto* s = static_cast<CvodeStructured*>(ls->content);
    double t = 0.0;
    N_Vector y = nullptr;
    if (CVodeGetCurrentTime(s->mem_, &t) < 0 || CVodeGetCurrentState(s->mem_, &y) < 0 || !y) return -1;
    s->model_.force_slopes(t, N_VGetArrayPointer(y), s->slopes_.data());
    s->gamma_ = -1.0;  // refactor at the next solve
    return 0;
  }
  // Solve (I - gamma J) x = b  <=>  A x = M b with A = M - gamma diag(s) + gamma k0/N 1 1^T,
  // factorised for the current gamma (O(N), so every gamma change is followed exactly).
  static int ls_solve(SUNLinearSolver ls, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    auto* s = static_cast<CvodeStructured*>(ls->content);
    double gamma = 0.0;
    if (CVodeGetCurrentGamma(s->mem_, &gamma) < 0) return -1;
    try {
      if (gamma != s->gamma_) {
        s->model_.factor_newton(gamma, s->slopes_.data(), s->newton_);
        s->gamma_ = gamma;
      }
      s->model_.apply_mobility_matrix(N_VGetArrayPointer(b), s->mr_.data());
      s->newton_.solve(s->mr_.data(), N_VGetArrayPointer(x));
      return 0;
    } catch (...) {
      return -1;  // a singular Newton matrix: CVODE retries with a smaller step
    }
  }
  static void error_handler(int code, const char* module, const char* fn, char* msg, void* user) {
    auto* s = self(user);
    s->msg_ = std::string(module ? module : "") + "::" + (fn ? fn : "") + ": " + (msg ? msg : "") +
              " (code " + std::to_string(code) + ")";
  }

  int n_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  void* mem_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  std::vector<double> slopes_, mr_;
  std::vector<int> found_;
  PeriodicTridiagonal newton_;
  double gamma_ = -1.0;
  SolverStats stats_;
  std::exception_ptr pending_;
  std::string msg_;
};

// ---- the dense reference: tier 1's CVODE wrapper ----------------------------------------------
class CvodeDense final : public Integrator {
 public:
  CvodeDense(LayerStack& model, const SolverParams& p) : Integrator(model), n_(model.size()) {
    pt::CvodeIntegrator::Options o;
    o.bdf = true;
    o.rtol = p.rtol;
    o.atol = {p.atol};
    o.max_steps = 2000000;
    o.root_direction.resize(std::size_t(2 * n_));
    for (int i = 0; i < n_; ++i) {
      o.root_direction[std::size_t(2 * i)] = 1;
      o.root_direction[std::size_t(2 * i + 1)] = -1;
    }
    cv_ = std::make_unique<pt::CvodeIntegrator>(
        n_, 2 * n_, [this](double t, const double* y, double* yd) { model_.velocity(t, y, yd); },
        [this](double, const double* y, double* g) { model_.edge_roots(y, g); },
        [this](double t, const double* y, double* jac) { model_.dense_jacobian(t, y, jac); }, o);
    cv_->reinit(0.0, x_.data());
  }

  void advance_to(double tout) override {
    while (t_ < tout) {
      const auto stop = cv_->advance(tout, t_, x_.data());
      if (stop != pt::CvodeIntegrator::Stop::root) break;
      const auto& found = cv_->roots_found();
      for (int i = 0; i < n_; ++i) {
        const auto& w = model_.layer(i).well();
        if (found[std::size_t(2 * i)] > 0) {
          x_[std::size_t(i)] = w.right;
          model_.cross(i, +1, t_);
          report(i, +1, t_);
        } else if (found[std::size_t(2 * i + 1)] < 0) {
          x_[std::size_t(i)] = w.left;
          model_.cross(i, -1, t_);
          report(i, -1, t_);
        }
      }
      restart();
    }
  }
  void restart() override {
    cv_->reinit(t_, x_.data());
    ++restarts_;
  }
  SolverStats stats() const override { return {cv_->steps(), cv_->rhs_evals(), restarts_}; }

 private:
  int n_;
  std::unique_ptr<pt::CvodeIntegrator> cv_;
  std::int64_t restarts_ = 0;
};

// ---- fixed-step linearly implicit Euler -------------------------------------------------------
class ImplicitEuler final : public Integrator {
 public:
  ImplicitEuler(LayerStack& model, const SolverParams& p) : Integrator(model), n_(model.size()), dt_(p.dt) {
    f_.assign(std::size_t(n_), 0.0);
    s_.assign(std::size_t(n_), 0.0);
  }

  void advance_to(double tout) override {
    while (t_ < tout) {
      double h = dt_;
      if (t_ + h > tout - 1e-12 * dt_) h = tout - t_;
      step(h);
    }
  }
  void restart() override { ++stats_.restarts; }
  SolverStats stats() const override { return stats_; }

 private:
  void step(double h) {
    const double t1 = t_ + h;
    model_.forces(t1, x_.data(), f_.data());
    model_.force_slopes(t1, x_.data(), s_.data());
    model_.factor_newton(h, s_.data(), newton_);
    for (auto& v : f_) v *= h;
    newton_.solve(f_.data(), f_.data());  // f_ now holds the increment dx
    ++stats_.steps;
    ++stats_.rhs_evals;
    for (int i = 0; i < n_; ++i) {
      const double x0 = x_[std::size_t(i)], dx = f_[std::size_t(i)], x1 = x0 + dx;
      x_[std::size_t(i)] = x1;
      for (;;) {  // every edge passed during the step, at the linearly interpolated time
        const auto& w = model_.layer(i).well();
        int dir = 0;
        double edge = 0.0;
        if (x1 > w.right) {
          dir = +1;
          edge = w.right;
        } else if (x1 < w.left) {
          dir = -1;
          edge = w.left;
        } else {
          break;
        }
        const double theta = dx != 0.0 ? std::clamp((edge - x0) / dx, 0.0, 1.0) : 1.0;
        const double tc = t_ + theta * h;
        model_.cross(i, dir, tc);
        report(i, dir, tc);
      }
    }
    t_ = t1;
  }

  int n_;
  double dt_;
  std::vector<double> f_, s_;
  PeriodicTridiagonal newton_;
  SolverStats stats_;
};

}  // namespace

std::string to_string(SolverKind k) {
  switch (k) {
    case SolverKind::cvode: return "cvode";
    case SolverKind::cvode_dense: return "cvode_dense";
    case SolverKind::euler: return "euler";
  }
  return "?";
}

SolverKind parse_solver(const std::string& name, const std::string& key) {
  for (auto k : {SolverKind::cvode, SolverKind::cvode_dense, SolverKind::euler})
    if (name == to_string(k)) return k;
  throw core::Error(key + " = \"" + name + "\" is unknown: must be cvode, cvode_dense or euler");
}

void SolverParams::validate(const std::string& p) const {
  if (!(rtol > 0 && rtol < 1)) throw core::Error(p + "rtol = " + num(rtol) + " is out of range: must be in (0, 1)");
  if (!(atol > 0) || !std::isfinite(atol))
    throw core::Error(p + "atol = " + num(atol) + " is out of range: must be > 0");
  if (!(dt > 0) || !std::isfinite(dt)) throw core::Error(p + "dt = " + num(dt) + " is out of range: must be > 0");
}

std::unique_ptr<Integrator> make_integrator(LayerStack& model, const SolverParams& params) {
  switch (params.kind) {
    case SolverKind::cvode: return std::make_unique<CvodeStructured>(model, params);
    case SolverKind::cvode_dense: return std::make_unique<CvodeDense>(model, params);
    case SolverKind::euler: return std::make_unique<ImplicitEuler>(model, params);
  }
  throw core::Error("stack.solver: unknown solver");
}

}  // namespace layer_stack
