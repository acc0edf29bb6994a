// pt_model/solver.cpp -- exact, cvode, gsl, rk4 and euler solvers of one PT element.
#include "pt_model/solver.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "ode/cvode.hpp"

namespace pt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Numbers in error messages: six significant digits.
std::string num(double v) { return core::format_short(v, 6); }

// Sample times start + k dt, k = 0, 1, ...
struct Sampler {
  double start, dt;
  std::int64_t k = 0;
  Sampler(const RunLimits& l, double t_now) : start(l.sample_start), dt(l.sample_dt) {
    if (dt > 0 && t_now > start) k = std::int64_t(std::ceil((t_now - start) / dt - 1e-9));
  }
  double next() const { return dt > 0 ? start + double(k) * dt : kInf; }
  void advance() { ++k; }
};

Sample make_sample(const PtModel& m, double t, double x) {
  return Sample{t, x, m.sigma(t, x), m.interface().g(t), m.interface().index()};
}

// Solvers that integrate PtModel's state vector y = [x, int sigma, int sigma^2, (W, D, A)].
class StateSolver : public Solver {
 protected:
  std::vector<double> y_;
  std::int64_t y_well_ = std::numeric_limits<std::int64_t>::min();
  double y_t_ = std::numeric_limits<double>::quiet_NaN();

  void begin(PtModel& m) {
    const auto n = std::size_t(m.dimension());
    const bool resume = y_.size() == n && y_well_ == m.interface().index() && y_t_ == m.t;
    if (!resume) y_.assign(n, 0.0);
    y_[0] = m.x;
    if (m.tracks_energy()) {
      y_[3] = m.work;
      y_[4] = m.dissipation;
      y_[5] = m.aging_work;
    }
  }
  void end(PtModel& m, double t) {
    m.t = t;
    m.x = y_[0];
    if (m.tracks_energy()) {
      m.work = y_[3];
      m.dissipation = y_[4];
      m.aging_work = y_[5];
    }
    y_well_ = m.interface().index();
    y_t_ = t;
  }
  // The mass reached the edge in `dir` at time t: report, enter the next well, restart sums.
  void leave(PtModel& m, double t, int dir, Observer& obs) {
    const Well w = m.interface().well();
    const double xe = dir > 0 ? w.right : w.left;
    WellRecord r;
    r.well = m.interface().index();
    r.t_entry = m.interface().t_entry();
    r.t_exit = t;
    r.int_sigma = y_[1];
    r.int_sigma2 = y_[2];
    r.sigma_exit = m.sigma(t, xe);
    r.direction = dir;
    obs.on_well(r);
    m.cross(dir, t, xe);
    y_[0] = xe;
    y_[1] = y_[2] = 0.0;
    ++stats_.wells;
  }
  void check_finite(const PtModel& m, double t, double h, const char* who) const {
    for (double v : y_)
      if (!std::isfinite(v))
        throw core::Error(std::string("pt ") + who + ": non-finite state at t = " + num(t) + " (step " +
                          num(h) + ", well " + std::to_string(m.interface().index()) + ")");
  }
};

// ------------------------------------------------------------------------------- exact
class ExactSolver : public Solver {
 public:
  explicit ExactSolver(std::shared_ptr<AgingPropagator> table) : table_(std::move(table)) {}
  SolverKind kind() const override { return SolverKind::exact; }

  void run(PtModel& m, const RunLimits& lim, Observer& obs) override {
    auto& I = m.interface();
    if (!std::isfinite(table_->saturation_age()) && table_.use_count() > 1)
      table_ = std::make_shared<AgingPropagator>(*table_);  // it may grow: own a copy
    ExactWell well(*table_);
    WellEntry e;
    double te = I.t_entry();
    if (have_ && entry_well_ == I.index() && entry_t_ == te && last_t_ == m.t) {
      e = entry_;
    } else if (m.t == te) {
      const Well w = I.well();
      e = WellEntry{m.x - w.centre(), m.rate() * te - w.centre(), m.rate(), 0.5 * w.width()};
    } else {
      throw core::Error("pt exact solver: a run must start at a well entry (t = " + num(m.t) +
                        ", entered at " + num(te) + ")");
    }
    Sampler smp(lim, m.t);
    std::int64_t done = 0;
    while (done < lim.wells) {
      const Well w = I.well();
      const double c = w.centre();
      const WellExit ex = well.solve(e, lim.t_end - te);
      ++stats_.steps;
      const double t_exit = te + ex.s;
      if (!std::isfinite(t_exit) || !std::isfinite(ex.int_sigma) || !std::isfinite(ex.int_sigma2))
        throw core::Error("pt exact solver: non-finite result in well " + std::to_string(I.index()) +
                          " entered at t = " + num(te));
      while (smp.next() < t_exit || (ex.direction == 0 && smp.next() <= t_exit)) {
        const double ts = smp.next();
        if (ts >= m.t) {
          const double x = c + well.y_at(e, ts - te);
          obs.on_sample(make_sample(m, ts, x));
        }
        smp.advance();
      }
      if (ex.direction == 0) {  // stopped at t_end inside the well
        m.t = t_exit;
        m.x = c + ex.y;
        break;
      }
      const double xe = ex.direction > 0 ? w.right : w.left;
      WellRecord r{I.index(), te, t_exit, ex.int_sigma, ex.int_sigma2, m.sigma(t_exit, xe), ex.direction};
      obs.on_well(r);
      m.cross(ex.direction, t_exit, xe);
      ++stats_.wells;
      ++done;
      const Well nw = I.well();
      te = t_exit;
      e = WellEntry{xe - nw.centre(), m.rate() * te - nw.centre(), m.rate(), 0.5 * nw.width()};
      if (te >= lim.t_end) break;
    }
    have_ = true;
    entry_ = e;
    entry_well_ = I.index();
    entry_t_ = te;
    last_t_ = m.t;
  }

 private:
  std::shared_ptr<AgingPropagator> table_;
  bool have_ = false;
  WellEntry entry_;
  std::int64_t entry_well_ = 0;
  double entry_t_ = 0.0, last_t_ = 0.0;
};

// ------------------------------------------------------------------------------- cvode
class CvodeSolver : public StateSolver {
 public:
  explicit CvodeSolver(const SolverParams& p) : p_(p) {}
  SolverKind kind() const override { return SolverKind::cvode; }

  void run(PtModel& m, const RunLimits& lim, Observer& obs) override {
    m_ = &m;
    const int n = m.dimension();
    if (!cv_ || cv_->dimension() != n) {
      ode::CvodeIntegrator::Options o;
      o.rtol = p_.rtol;
      o.atol = {p_.atol};
      o.root_direction = {+1, -1};
      cv_ = std::make_unique<ode::CvodeIntegrator>(
          n, 2, [this](double t, const double* y, double* dy) { m_->rhs(t, y, dy); },
          [this](double, const double* y, double* g) { m_->roots(y, g); },
          [this](double t, const double* y, double* J) { jacobian(t, y, J); }, o);
    }
    begin(m);
    double t = m.t;
    cv_->reinit(t, y_.data());
    Sampler smp(lim, t);
    if (smp.next() == t) {
      obs.on_sample(make_sample(m, t, y_[0]));
      smp.advance();
    }
    std::int64_t done = 0;
    while (done < lim.wells && t < lim.t_end) {
      double tout = std::min(lim.t_end, smp.next());
      if (!std::isfinite(tout)) tout = t + 1e12;
      const auto stop = cv_->advance(tout, t, y_.data());
      check_finite(m, t, cv_->last_step(), "cvode");
      if (stop == ode::CvodeIntegrator::Stop::root) {
        const int dir = cv_->roots_found()[0] != 0 ? +1 : -1;
        leave(m, t, dir, obs);
        cv_->reinit(t, y_.data());
        ++done;
      } else if (t == smp.next()) {
        obs.on_sample(make_sample(m, t, y_[0]));
        smp.advance();
      }
    }
    stats_.steps = cv_->steps();
    stats_.rhs_evals = cv_->rhs_evals();
    end(m, t);
  }

 private:
  void jacobian(double t, const double* y, double* J) const {
    const int n = m_->dimension();
    std::fill(J, J + n * n, 0.0);
    const double x = y[0], k0 = m_->k0();
    const double j00 = m_->jacobian(t, x);
    const double s = m_->sigma(t, x);
    J[0] = j00;
    J[1] = -k0;
    J[2] = -2.0 * k0 * s;
    if (n == 6) {
      const double v = m_->velocity(t, x);
      const auto& I = m_->interface();
      J[3] = -m_->rate() * k0;
      J[4] = 2.0 * v * j00;
      J[5] = I.aging().frozen ? 0.0 : -I.landscape().force(I.well(), x, I.aging().derivative(I.age(t)));
    }
  }
  SolverParams p_;
  PtModel* m_ = nullptr;
  std::unique_ptr<ode::CvodeIntegrator> cv_;
};

// ------------------------------------------------------------------------------- gsl
class GslSolver : public StateSolver {
 public:
  explicit GslSolver(const SolverParams& p) : p_(p) {
    const gsl_odeiv2_step_type* T = gsl_odeiv2_step_rk8pd;
    if (p.gsl_stepper == "rkf45") T = gsl_odeiv2_step_rkf45;
    else if (p.gsl_stepper == "rkck") T = gsl_odeiv2_step_rkck;
    else if (p.gsl_stepper == "rk2") T = gsl_odeiv2_step_rk2;
    else if (p.gsl_stepper == "rk4") T = gsl_odeiv2_step_rk4;
    type_ = T;
  }
  ~GslSolver() override { release(); }
  SolverKind kind() const override { return SolverKind::gsl; }

  void run(PtModel& m, const RunLimits& lim, Observer& obs) override {
    m_ = &m;
    const auto n = std::size_t(m.dimension());
    if (!step_ || dim_ != n) {
      release();
      dim_ = n;
      step_ = gsl_odeiv2_step_alloc(type_, n);
      control_ = gsl_odeiv2_control_standard_new(p_.atol, p_.rtol, 1.0, 0.0);
      evolve_ = gsl_odeiv2_evolve_alloc(n);
      if (!step_ || !control_ || !evolve_) throw core::Error("pt gsl: allocation failed");
    }
    gsl_odeiv2_system sys{&GslSolver::rhs_cb, nullptr, n, this};
    begin(m);
    double t = m.t;
    Sampler smp(lim, t);
    if (smp.next() == t) {
      obs.on_sample(make_sample(m, t, y_[0]));
      smp.advance();
    }
    gsl_odeiv2_evolve_reset(evolve_);
    std::vector<double> yp(n), yt(n), ye(n);
    std::int64_t done = 0;
    while (done < lim.wells && t < lim.t_end) {
      double t1 = std::min(lim.t_end, smp.next());
      if (!std::isfinite(t1)) t1 = t + 1e12;
      const double tp = t;
      yp = y_;
      const int st = gsl_odeiv2_evolve_apply(evolve_, control_, step_, &sys, &t, t1, &h_, y_.data());
      ++stats_.steps;
      if (st != GSL_SUCCESS)
        throw core::Error("pt gsl: gsl_odeiv2_evolve_apply failed (" + std::string(gsl_strerror(st)) +
                          ") at t = " + num(t) + ", step " + num(h_));
      check_finite(m, t, h_, "gsl");
      const Well w = m.interface().well();
      const int dir = y_[0] >= w.right ? +1 : (y_[0] <= w.left ? -1 : 0);
      if (dir != 0) {
        // Illinois iteration on the step size hh in (0, t - tp]: x(tp + hh) = edge.
        const double edge = dir > 0 ? w.right : w.left;
        double a = 0.0, fa = yp[0] - edge, b = t - tp, fb = y_[0] - edge;
        int side = 0;
        for (int it = 0; it < 100 && std::abs(b - a) > 1e-15 * std::max(1.0, std::abs(tp)); ++it) {
          const double c = b - fb * (b - a) / (fb - fa);
          yt = yp;
          if (gsl_odeiv2_step_apply(step_, tp, c, yt.data(), ye.data(), nullptr, nullptr, &sys) != GSL_SUCCESS)
            throw core::Error("pt gsl: gsl_odeiv2_step_apply failed locating a crossing at t = " + num(tp));
          const double fc = yt[0] - edge;
          if (fc == 0.0) {
            a = b = c;
            y_ = yt;
            break;
          }
          if ((fc > 0) == (fb > 0)) {
            b = c;
            fb = fc;
            y_ = yt;  // the exit side
            if (side == +1) fa *= 0.5;
            side = +1;
          } else {
            a = c;
            fa = fc;
            if (side == -1) fb *= 0.5;
            side = -1;
          }
        }
        t = tp + b;
        leave(m, t, dir, obs);
        gsl_odeiv2_evolve_reset(evolve_);
        gsl_odeiv2_step_reset(step_);
        ++done;
      } else if (t == smp.next()) {
        obs.on_sample(make_sample(m, t, y_[0]));
        smp.advance();
      }
    }
    end(m, t);
  }

 private:
  static int rhs_cb(double t, const double y[], double dy[], void* self) {
    static_cast<GslSolver*>(self)->m_->rhs(t, y, dy);
    return GSL_SUCCESS;
  }
  void release() {
    if (evolve_) gsl_odeiv2_evolve_free(evolve_);
    if (control_) gsl_odeiv2_control_free(control_);
    if (step_) gsl_odeiv2_step_free(step_);
    evolve_ = nullptr;
    control_ = nullptr;
    step_ = nullptr;
  }
  SolverParams p_;
  const gsl_odeiv2_step_type* type_;
  PtModel* m_ = nullptr;
  std::size_t dim_ = 0;
  gsl_odeiv2_step* step_ = nullptr;
  gsl_odeiv2_control* control_ = nullptr;
  gsl_odeiv2_evolve* evolve_ = nullptr;
  double h_ = 1e-3;
};

// ------------------------------------------------------------------------------- rk4 / euler
class FixedStepSolver : public StateSolver {
 public:
  FixedStepSolver(const SolverParams& p, bool rk4) : dt_(p.dt), rk4_(rk4) {}
  SolverKind kind() const override { return rk4_ ? SolverKind::rk4 : SolverKind::euler; }

  void run(PtModel& m, const RunLimits& lim, Observer& obs) override {
    const auto n = std::size_t(m.dimension());
    begin(m);
    k1_.resize(n);
    k2_.resize(n);
    k3_.resize(n);
    k4_.resize(n);
    tmp_.resize(n);
    yn_.resize(n);
    yc_.resize(n);
    double t = m.t;
    Sampler smp(lim, t);
    std::int64_t done = 0;
    while (done < lim.wells && t < lim.t_end) {
      if (smp.next() <= t) {
        obs.on_sample(make_sample(m, t, y_[0]));
        smp.advance();
        continue;
      }
      double h = dt_;
      const double stop = std::min(lim.t_end, smp.next());
      if (t + h > stop) h = stop - t;
      step(m, t, y_, h, yn_);
      ++stats_.steps;
      const Well w = m.interface().well();
      watch(m, t, h, y_[0], yn_[0], w);
      watch_drift(m, t, h, y_[0], k1_[0]);
      const int dir = yn_[0] >= w.right ? +1 : (yn_[0] <= w.left ? -1 : 0);
      if (dir != 0) {
        // an exit taken with a locally unstable step is the unstable mode expelling the mass
        const double lam = -m.jacobian(t, y_[0]);
        if (amplification(h * lam) > 1.0 + 1e-12)
          throw core::Error(std::string("pt ") + (rk4_ ? "rk4" : "euler") + ": the integration ran away at t = " +
                            num(t) + " (step " + std::to_string(stats_.steps) + ", dt = " + num(h) +
                            "): the mass left well " + std::to_string(m.interface().index()) +
                            " in an unstable step (|R(-dt lambda)| = " + num(amplification(h * lam)) +
                            " > 1); the stable step here is dt < " + num(stable_step(kind(), lam)) +
                            " (lambda = 2G + k0 = " + num(lam) + ", G = " + num(m.interface().g(t)) + ")");
        const double edge = dir > 0 ? w.right : w.left;
        const double th = locate(m, t, h, edge);
        const double hc = th * h;
        step(m, t, y_, hc, yc_);
        y_ = yc_;
        y_[0] = edge;
        t += hc;
        leave(m, t, dir, obs);
        osc_ = 0;
        last_dx_ = 0.0;
        grow_ = 0;
        d_start_ = d_last_ = 0.0;
        ++done;
      } else {
        std::swap(y_, yn_);
        t = (h == stop - t) ? stop : t + h;
      }
    }
    end(m, t);
  }

 private:
  void step(const PtModel& m, double t, const std::vector<double>& y, double h, std::vector<double>& out) {
    const std::size_t n = y.size();
    m.rhs(t, y.data(), k1_.data());
    stats_.rhs_evals += 1;
    if (!rk4_) {
      for (std::size_t i = 0; i < n; ++i) out[i] = y[i] + h * k1_[i];
      return;
    }
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = y[i] + 0.5 * h * k1_[i];
    m.rhs(t + 0.5 * h, tmp_.data(), k2_.data());
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = y[i] + 0.5 * h * k2_[i];
    m.rhs(t + 0.5 * h, tmp_.data(), k3_.data());
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = y[i] + h * k3_[i];
    m.rhs(t + h, tmp_.data(), k4_.data());
    stats_.rhs_evals += 3;
    for (std::size_t i = 0; i < n; ++i) out[i] = y[i] + h / 6.0 * (k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
  }

  // Fraction th in (0, 1] of the step at which the interpolant reaches `edge`: linear (euler)
  // or cubic Hermite through (x0, f0), (x1, f1) (rk4), by bisection.
  double locate(const PtModel& m, double t, double h, double edge) {
    const double x0 = y_[0], x1 = yn_[0];
    if (!rk4_) return std::clamp((edge - x0) / (x1 - x0), 0.0, 1.0);
    const double f0 = m.velocity(t, x0) * h, f1 = m.velocity(t + h, x1) * h;
    auto p = [&](double s) {
      const double s2 = s * s, s3 = s2 * s;
      return (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * f0 + (-2 * s3 + 3 * s2) * x1 + (s3 - s2) * f1 - edge;
    };
    double lo = 0.0, hi = 1.0;
    const double sgn = p(hi) >= 0 ? 1.0 : -1.0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (p(mid) * sgn >= 0) hi = mid;
      else lo = mid;
    }
    return hi;
  }

  // Runaway detection: a non-finite state, a step longer than the well, or increments that
  // alternate in sign with growing size for 8 steps in a row.
  void watch(const PtModel& m, double t, double h, double x0, double x1, const Well& w) {
    const char* who = rk4_ ? "rk4" : "euler";
    const double dx = x1 - x0;
    std::string why;
    if (!std::isfinite(x1)) why = "the state is not finite";
    else if (std::abs(dx) > w.width() && amplification(h * -m.jacobian(t, x0)) > 1.0)
      why = "one unstable step moved the mass by " + num(std::abs(dx)) + ", more than the well width";
    else {
      if (dx * last_dx_ < 0 && std::abs(dx) > std::abs(last_dx_)) ++osc_;
      else osc_ = 0;
      last_dx_ = dx;
      if (osc_ >= 8) why = "x oscillates from step to step with growing amplitude";
    }
    if (why.empty()) return;
    const double lam = -m.jacobian(t, x0);
    throw core::Error(std::string("pt ") + who + ": the integration ran away at t = " + num(t) + " (step " +
                      std::to_string(stats_.steps) + ", dt = " + num(h) + "): " + why +
                      "; the stable step here is dt < " + num(stable_step(kind(), lam)) +
                      " (lambda = 2G + k0 = " + num(lam) + ", G = " + num(m.interface().g(t)) + ")");
  }

  // Runaway without oscillation (rk4 beyond its bound has R(-h lambda) > 1): the distance to
  // force balance, d = (dx/dt) / lambda, grows in one direction by a factor 1e3 over >= 20 steps.
  void watch_drift(const PtModel& m, double t, double h, double x0, double v0) {
    const double lam = -m.jacobian(t, x0);
    if (!(lam > 0)) {
      grow_ = 0;
      d_last_ = 0.0;
      return;
    }
    const double d = v0 / lam;
    if (d_last_ != 0.0 && d * d_last_ > 0 && std::abs(d) > std::abs(d_last_)) {
      if (grow_++ == 0) d_start_ = d_last_;
    } else {
      grow_ = 0;
    }
    d_last_ = d;
    // the scale excludes the slaved lag of a stable stick phase, |d| ~ gdot / lambda
    const double scale = 1e-2 * m.interface().well().width() + 10.0 * m.rate() / lam;
    if (grow_ >= 20 && std::abs(d) > 1e3 * std::abs(d_start_) && std::abs(d) > scale) {
      const char* who = rk4_ ? "rk4" : "euler";
      throw core::Error(std::string("pt ") + who + ": the integration ran away at t = " + num(t) + " (step " +
                        std::to_string(stats_.steps) + ", dt = " + num(h) +
                        "): the distance to force balance grew " + num(std::abs(d / d_start_)) + "-fold in " +
                        std::to_string(grow_) + " steps; the stable step here is dt < " +
                        num(stable_step(kind(), lam)) + " (lambda = 2G + k0 = " + num(lam) +
                        ", G = " + num(m.interface().g(t)) + ")");
    }
  }

  // |R(-z)| of the method on dx/dt = -lambda x, z = h lambda.
  double amplification(double z) const {
    if (!rk4_) return std::abs(1.0 - z);
    return std::abs(1.0 - z + z * z / 2.0 - z * z * z / 6.0 + z * z * z * z / 24.0);
  }

  double dt_;
  bool rk4_;
  int osc_ = 0;
  double last_dx_ = 0.0;
  int grow_ = 0;
  double d_start_ = 0.0, d_last_ = 0.0;
  std::vector<double> k1_, k2_, k3_, k4_, tmp_, yn_, yc_;
};

}  // namespace

double stable_step(SolverKind kind, double lambda) {
  if (!(lambda > 0)) return kInf;
  if (kind == SolverKind::euler) return 2.0 / lambda;
  if (kind == SolverKind::rk4) return 2.785293563405282 / lambda;
  return kInf;
}

std::shared_ptr<AgingPropagator> make_propagator(const aging::Aging& aging, double k0) {
  return std::make_shared<AgingPropagator>(aging, k0);
}

std::unique_ptr<Solver> make_solver(const SolverParams& p, const ModelParams& model,
                                    std::shared_ptr<AgingPropagator> table) {
  switch (p.kind) {
    case SolverKind::exact:
      if (model.landscape.kind != LandscapeKind::parabolic)
        throw core::Error("pt.solver = \"exact\" needs pt.landscape = \"parabolic\" (the cosine landscape is "
                          "not linear inside a well): use pt.solver = \"cvode\"");
      if (!table) table = make_propagator(model.aging, model.k0);
      return std::make_unique<ExactSolver>(std::move(table));
    case SolverKind::cvode: return std::make_unique<CvodeSolver>(p);
    case SolverKind::gsl: return std::make_unique<GslSolver>(p);
    case SolverKind::rk4: return std::make_unique<FixedStepSolver>(p, true);
    case SolverKind::euler: return std::make_unique<FixedStepSolver>(p, false);
  }
  throw core::Error("pt.solver: unknown kind");
}

}  // namespace pt
