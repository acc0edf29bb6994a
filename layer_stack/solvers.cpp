// layer_stack/solvers.cpp -- CVODE (the shared ode::CvodeIntegrator) with the structured O(N)
// Newton solver or the dense reference, and fixed-step implicit Euler.
#include "layer_stack/solvers.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/validate.hpp"
#include "layer_stack/band.hpp"
#include "ode/cvode.hpp"

namespace layer_stack {
namespace {

// ---- CVODE through the shared wrapper: structured O(N) Newton solves, or dense LU -------------
//
// ode::CvodeIntegrator owns every SUNDIALS object and checks every return code. The structured
// solver plugs the stack's Newton systems into it through Options::linear_solver:
//   setup(t, y, gamma): the diagonal force slopes s at (t, y), J = M^{-1}(diag(s) - k0/N 1 1^T),
//                       and the O(N) factorisation of A = M - gamma diag(s) + gamma k0/N 1 1^T
//                       (the wrapper calls it whenever gamma changes, and after each restart);
//   solve(b, x):        (I - gamma J) x = b  <=>  A x = M b.
// The dense reference hands the wrapper the full N x N Jacobian instead (dense LU, O(N^3) per setup).
class Cvode final : public Integrator {
 public:
  Cvode(LayerStack& model, const SolverParams& p, bool structured)
      : Integrator(model), n_(model.size()), m_(model.state_size()) {
    ode::CvodeIntegrator::Options o;
    o.bdf = true;
    o.rtol = p.rtol;
    o.atol = {p.atol};
    o.max_steps = 2000000;
    o.root_direction.resize(std::size_t(2 * n_));
    for (int i = 0; i < n_; ++i) {
      o.root_direction[std::size_t(2 * i)] = 1;       // right edge: crossed upward
      o.root_direction[std::size_t(2 * i + 1)] = -1;  // left edge: crossed downward
    }
    ode::CvodeIntegrator::Jacobian jac;
    if (structured) {
      slopes_.assign(std::size_t(n_), 0.0);
      mr_.assign(std::size_t(n_), 0.0);
      dage_.assign(std::size_t(n_), 0.0);
      rage_.assign(std::size_t(n_), 0.0);
      o.linear_solver.setup = [this](double t, const double* y, double gamma) {
        model_.force_slopes(t, y, slopes_.data());
        model_.factor_newton(gamma, slopes_.data(), newton_);  // throws core::Error if singular
        gamma_ = gamma;
        if (m_ > n_) model_.age_slopes(t, y, dage_.data(), rage_.data());
      };
      o.linear_solver.solve = [this](const double* b, double* x) {
        model_.apply_mobility_matrix(b, mr_.data());
        if (m_ > n_) {
          // Age states: the Newton matrix is block upper triangular. It keeps the x block, the
          // force's dependence on the ages (dF_i/dtau_i) and d(d tau_i/dt)/dtau_i = -r_i; it omits
          // d(d tau_i/dt)/dx (the ages' dependence on the neighbours' slip rates): modified Newton.
          for (int i = 0; i < n_; ++i) {
            const double zt = b[n_ + i] / (1.0 + gamma_ * rage_[std::size_t(i)]);
            x[n_ + i] = zt;
            mr_[std::size_t(i)] += gamma_ * dage_[std::size_t(i)] * zt;
          }
        }
        newton_.solve(mr_.data(), x);
        return 0;
      };
    } else {
      jac = [this](double t, const double* y, double* J) { model_.dense_jacobian(t, y, J); };
    }
    cv_ = std::make_unique<ode::CvodeIntegrator>(
        m_, 2 * n_, [this](double t, const double* y, double* yd) { model_.rhs(t, y, yd); },
        [this](double, const double* y, double* g) { model_.edge_roots(y, g); }, std::move(jac), o);
    cv_->reinit(0.0, x_.data());
  }

  void advance_to(double tout) override {
    while (t_ < tout) {
      const auto stop = cv_->advance(tout, t_, x_.data());
      if (stop != ode::CvodeIntegrator::Stop::root) break;
      const auto& found = cv_->roots_found();
      for (int i = 0; i < n_; ++i) {
        const auto& w = model_.layer(i).well();
        if (found[std::size_t(2 * i)] > 0) {
          x_[std::size_t(i)] = w.right;
          model_.cross(i, +1, t_, x_.data());
          report(i, +1, t_);
        } else if (found[std::size_t(2 * i + 1)] < 0) {
          x_[std::size_t(i)] = w.left;
          model_.cross(i, -1, t_, x_.data());
          report(i, -1, t_);
        }
      }
      restart();
    }
    model_.sync_ages(t_, x_.data());
  }
  void restart() override {
    cv_->reinit(t_, x_.data());
    ++restarts_;
  }
  SolverStats stats() const override { return {cv_->steps(), cv_->rhs_evals(), restarts_}; }

 private:
  int n_, m_;  // layers, state size (n_ or 2 n_ with age states)
  std::unique_ptr<ode::CvodeIntegrator> cv_;
  std::vector<double> slopes_, mr_, dage_, rage_;
  double gamma_ = 0.0;
  PeriodicTridiagonal newton_;
  std::int64_t restarts_ = 0;
};

// ---- fixed-step linearly implicit Euler -------------------------------------------------------
class ImplicitEuler final : public Integrator {
 public:
  ImplicitEuler(LayerStack& model, const SolverParams& p) : Integrator(model), n_(model.size()), dt_(p.dt) {
    f_.assign(std::size_t(n_), 0.0);
    s_.assign(std::size_t(n_), 0.0);
    r_.assign(std::size_t(n_), 0.0);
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
    const bool ages = model_.age_states();
    const bool running = model_.clocks_run(t1);
    if (ages) {
      // ages first, implicit in tau with the neighbours' rates r_i of the step's start:
      // tau1 = (tau0 + h) / (1 + h r_i); then x by the linearly implicit step with G(tau1)
      model_.age_slopes(t1, x_.data(), nullptr, r_.data());
      if (running)
        for (int i = 0; i < n_; ++i) {
          double& tau = x_[std::size_t(n_ + i)];
          tau = (tau + h) / (1.0 + h * r_[std::size_t(i)]);
        }
    }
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
        model_.cross(i, dir, tc, ages ? x_.data() : nullptr, running ? (1.0 - theta) * h : 0.0);
        report(i, dir, tc);
      }
    }
    t_ = t1;
    model_.sync_ages(t_, x_.data());
  }

  int n_;
  double dt_;
  std::vector<double> f_, s_, r_;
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
  core::require(rtol > 0 && rtol < 1, p + "rtol", rtol, "must be in (0, 1)");
  core::require(atol > 0 && std::isfinite(atol), p + "atol", atol, "must be > 0");
  core::require(dt > 0 && std::isfinite(dt), p + "dt", dt, "must be > 0");
}

void Integrator::run(const RunLimits& lim, Observer& obs) {
  observer_ = &obs;
  struct Detach {  // the observer receives the crossings of this run only, even if it throws
    Observer*& slot;
    ~Detach() { slot = nullptr; }
  } detach{observer_};
  const int n = model_.size();
  const bool exact_end = !std::isnan(lim.end);
  const double dfr = lim.span / lim.frames;
  std::vector<double> x_frame = x_;
  int next_frame = 1;
  for (int k = 0; k < lim.samples; ++k) {
    const double ts = lim.start + lim.span * double(k + 1) / double(lim.samples);
    while (next_frame <= lim.frames && lim.start + dfr * next_frame <= ts * (1 + 1e-15)) {
      const double tf = exact_end && next_frame == lim.frames ? lim.end : lim.start + dfr * next_frame;
      advance_to(tf);
      const auto rates = slip_rates(x_, x_frame, dfr, n);
      x_frame = x_;
      obs.on_frame(Frame{tf, rates});
      ++next_frame;
    }
    advance_to(ts);
    obs.on_sample(Sample{ts, x_});
  }
}

std::unique_ptr<Integrator> make_integrator(LayerStack& model, const SolverParams& params) {
  switch (params.kind) {
    case SolverKind::cvode: return std::make_unique<Cvode>(model, params, true);
    case SolverKind::cvode_dense: return std::make_unique<Cvode>(model, params, false);
    case SolverKind::euler: return std::make_unique<ImplicitEuler>(model, params);
  }
  throw core::Error("stack.solver: unknown solver");
}

}  // namespace layer_stack
