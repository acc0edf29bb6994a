// layer_stack/stack.cpp -- the coupled interfaces: stress, forces, mobility, crossings.
#include "layer_stack/stack.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/validate.hpp"

namespace layer_stack {
using core::require;

std::string to_string(CouplingKind k) { return k == CouplingKind::viscous ? "viscous" : "rejuvenation"; }

CouplingKind parse_coupling(const std::string& name, const std::string& key) {
  return core::choice(key, name, {"viscous", "rejuvenation"}) == 0 ? CouplingKind::viscous
                                                                   : CouplingKind::rejuvenation;
}

void StackParams::validate(const std::string& p) const {
  require(layers >= 1 && layers <= 1000000, p + "layers", layers, "must be in [1, 1e6]");
  interface.validate(p);
  require(std::isfinite(coupling) && coupling >= 0, p + "coupling", coupling, "must be >= 0");
  require(std::isfinite(initial_age) && initial_age >= 0, p + "initial_age", initial_age, "must be >= 0");
  require(weak_layers >= 0 && weak_layers <= layers, p + "weak_layers", weak_layers, "must be in [0, layers]");
  require(rejuvenation >= 0 && rejuvenation <= 1, p + "rejuvenation", rejuvenation, "must be in [0, 1]");
  require(std::isfinite(creep_rejuvenation) && creep_rejuvenation >= 0, p + "creep_rejuvenation",
          creep_rejuvenation, "must be >= 0");
  require(std::isfinite(creep_self) && creep_self >= 0, p + "creep_self", creep_self, "must be >= 0");
  require(std::isfinite(creep_eps) && creep_eps > 0, p + "creep_eps", creep_eps, "must be > 0");
  require(coupling_kind != CouplingKind::rejuvenation || coupling <= 1, p + "coupling", coupling,
          "the rejuvenation strength must be in [0, 1]");
}

LayerStack::LayerStack(const StackParams& params, double rate, const core::RandomStream& root)
    : params_(params), n_(params.layers), k0_(params.interface.k0), rate_(rate),
      eta_(params.coupling_kind == CouplingKind::viscous ? params.coupling : 0.0),
      rejuv_(params.coupling_kind == CouplingKind::rejuvenation ? params.coupling : params.rejuvenation),
      creep_b_(params.creep_rejuvenation), creep_self_(params.creep_self), creep_eps_(params.creep_eps),
      age_states_(params.creep_rejuvenation > 0 || params.creep_self > 0 || params.age_states) {
  require(rate >= 0 && std::isfinite(rate), "stack rate gdot", rate, "must be >= 0");
  layers_.reserve(std::size_t(n_));
  for (int i = 0; i < n_; ++i)
    layers_.emplace_back(params.interface.landscape, params.interface.aging, root.split(std::uint64_t(i)));
  if (params.initial_age > 0)
    for (int i = params.weak_layers; i < n_; ++i) layers_[std::size_t(i)].place(0, -params.initial_age);
  mdiag_.assign(std::size_t(n_), 1.0 + 2.0 * eta_);
  mobility_.factor(n_, mdiag_.data(), eta_, 0.0);
  tmp_.assign(std::size_t(2 * n_), 0.0);
}

std::vector<double> LayerStack::initial_state() const {
  std::vector<double> y(std::size_t(state_size()), 0.0);
  if (age_states_)
    for (int i = params_.weak_layers; i < n_; ++i) y[std::size_t(n_ + i)] = params_.initial_age;
  return y;
}

double LayerStack::g_state(int i, double tau) const {
  const auto& a = layers_[std::size_t(i)].aging();
  return a.value(a.frozen ? 0.0 : tau);
}

double LayerStack::age_of(int i, double t, const double* y) const {
  if (age_states_) return y[n_ + i];
  return clock(t) - layers_[std::size_t(i)].t_entry();
}

void LayerStack::sync_ages(double t, const double* y) {
  if (!age_states_) return;
  const double tc = clock(t);
  for (int i = 0; i < n_; ++i) {
    auto& l = layers_[std::size_t(i)];
    l.place(l.index(), tc - y[n_ + i]);
  }
}

void LayerStack::set_rate(double t, double rate) {
  require(rate >= 0 && std::isfinite(rate), "stack rate gdot", rate, "must be >= 0");
  u0_ = drive(t);
  t_drive_ = t;
  rate_ = rate;
}

double LayerStack::sigma(double t, const double* x) const {
  double sum = 0.0;
  for (int i = 0; i < n_; ++i) sum += x[i];
  return (k0_ / double(n_)) * (drive(t) - sum);
}

void LayerStack::forces(double t, const double* x, double* f) const {
  // the drive's stress on layer i: s + p x_i (series: s = sigma, p = 0; parallel: k0 (U/N - x_i))
  const bool par = params_.drive == DriveKind::parallel;
  const double s = par ? k0_ * drive(t) / double(n_) : sigma(t, x), p = par ? -k0_ : 0.0;
  if (age_states_) {
    // G from the age states, through tier 1's landscape (the same force law as Interface::force)
    for (int i = 0; i < n_; ++i) {
      const auto& l = layers_[std::size_t(i)];
      f[i] = l.landscape().force(l.well(), x[i], g_state(i, x[n_ + i])) + s + p * x[i];
    }
    return;
  }
  const double tc = clock(t);
  for (int i = 0; i < n_; ++i) f[i] = layers_[std::size_t(i)].force(tc, x[i]) + s + p * x[i];
}

void LayerStack::velocity(double t, const double* x, double* v) const {
  forces(t, x, v);
  if (eta_ != 0.0 && n_ > 1) mobility_.solve(v, v);
}

void LayerStack::rejuvenation_rates(const double* v, double* r) const {
  auto mag = [this](double u) { return std::sqrt(u * u + creep_eps_ * creep_eps_) - creep_eps_; };
  for (int i = 0; i < n_; ++i) {
    double s = creep_self_ * mag(v[i]);
    if (n_ > 1) s += creep_b_ * (mag(v[(i + n_ - 1) % n_]) + mag(v[(i + 1) % n_]));
    r[i] = s;
  }
}

void LayerStack::rhs(double t, const double* y, double* ydot) const {
  velocity(t, y, ydot);
  if (!age_states_) return;
  double* a = ydot + n_;
  if (!clocks_run(t)) {
    for (int i = 0; i < n_; ++i) a[i] = 0.0;
    return;
  }
  rejuvenation_rates(ydot, a);
  for (int i = 0; i < n_; ++i) a[i] = 1.0 - y[n_ + i] * a[i];
}

void LayerStack::force_slopes(double t, const double* x, double* s) const {
  if (age_states_) {
    for (int i = 0; i < n_; ++i) {
      const auto& l = layers_[std::size_t(i)];
      s[i] = -l.landscape().curvature(l.well(), x[i], g_state(i, x[n_ + i]));
    }
    return;
  }
  const double tc = clock(t);
  for (int i = 0; i < n_; ++i) s[i] = -layers_[std::size_t(i)].curvature(tc, x[i]);
}

void LayerStack::age_slopes(double t, const double* y, double* d, double* r) const {
  // F_i is linear in G: dF_i/dtau_i = G'(tau_i) F_i|_{G = 1}
  const bool running = clocks_run(t);
  for (int i = 0; i < n_; ++i) {
    r[i] = 0.0;
    if (!d) continue;
    const auto& l = layers_[std::size_t(i)];
    const double gp = (running && !l.aging().frozen) ? l.aging().derivative(y[n_ + i]) : 0.0;
    d[i] = gp * l.landscape().force(l.well(), y[i], 1.0);
  }
  if (!running || (creep_b_ == 0.0 && creep_self_ == 0.0)) return;
  velocity(t, y, tmp_.data());
  rejuvenation_rates(tmp_.data(), r);
}

void LayerStack::factor_newton(double gamma, const double* s, PeriodicTridiagonal& solver) const {
  const bool par = params_.drive == DriveKind::parallel;
  const double d = par ? gamma * k0_ : 0.0;  // parallel: each spring on its own diagonal
  for (int i = 0; i < n_; ++i) tmp_[std::size_t(i)] = 1.0 + 2.0 * eta_ - gamma * s[i] + d;
  solver.factor(n_, tmp_.data(), eta_, par ? 0.0 : gamma * k0_ / double(n_));
}

void LayerStack::apply_mobility_matrix(const double* r, double* y) const {
  if (eta_ == 0.0 || n_ == 1) {
    for (int i = 0; i < n_; ++i) y[i] = r[i];
    return;
  }
  PeriodicTridiagonal::multiply(n_, mdiag_.data(), eta_, 0.0, r, y);
}

void LayerStack::dense_jacobian(double t, const double* x, double* jac) const {
  if (age_states_) {
    // the complete Jacobian of the 2N-state rhs by central differences (the reference: it keeps
    // the terms the structured Newton matrix omits, d(d tau/dt)/dx through the neighbours' rates)
    const int m = 2 * n_;
    std::vector<double> y(x, x + m);
    std::vector<double> fp(static_cast<std::size_t>(m)), fm(static_cast<std::size_t>(m));
    for (int j = 0; j < m; ++j) {
      const double h = 1e-7 * std::max(1.0, std::abs(y[std::size_t(j)]));
      const double y0 = y[std::size_t(j)];
      y[std::size_t(j)] = y0 + h;
      rhs(t, y.data(), fp.data());
      y[std::size_t(j)] = y0 - h;
      rhs(t, y.data(), fm.data());
      y[std::size_t(j)] = y0;
      for (int i = 0; i < m; ++i)
        jac[std::size_t(i) + std::size_t(m) * std::size_t(j)] = (fp[std::size_t(i)] - fm[std::size_t(i)]) / (2 * h);
    }
    return;
  }
  // J = M^{-1} (diag(s) - (k0/N) 1 1^T), column j = M^{-1} (s_j e_j - k0/N 1);
  // parallel drive: J = M^{-1} (diag(s) - k0 I).
  std::vector<double> s(static_cast<std::size_t>(n_)), col(static_cast<std::size_t>(n_));
  force_slopes(t, x, s.data());
  const bool par = params_.drive == DriveKind::parallel;
  const double c = par ? 0.0 : k0_ / double(n_), cd = par ? k0_ : 0.0;
  for (int j = 0; j < n_; ++j) {
    for (int i = 0; i < n_; ++i) col[std::size_t(i)] = (i == j ? s[std::size_t(j)] - cd : 0.0) - c;
    if (eta_ != 0.0 && n_ > 1) mobility_.solve(col.data(), col.data());
    for (int i = 0; i < n_; ++i) jac[std::size_t(i) + std::size_t(n_) * std::size_t(j)] = col[std::size_t(i)];
  }
}

void LayerStack::edge_roots(const double* x, double* r) const {
  for (int i = 0; i < n_; ++i) layers_[std::size_t(i)].edge_roots(x[i], r + 2 * i);
}

void LayerStack::cross(int i, int direction, double t, double* y, double age_after) {
  const double tc = clock(t);
  layers_[std::size_t(i)].enter(direction, tc);
  ++crossings_;
  if (age_states_) {
    if (!y) throw core::Error("LayerStack::cross: the state is needed when the ages are states");
    y[n_ + i] = age_after;
    if (rejuv_ > 0 && n_ > 1) {
      y[n_ + (i + n_ - 1) % n_] *= 1.0 - rejuv_;
      if (n_ > 2) y[n_ + (i + 1) % n_] *= 1.0 - rejuv_;
    }
    sync_ages(t, y);
    return;
  }
  if (rejuv_ > 0 && n_ > 1) {
    const double keep = 1.0 - rejuv_;
    for (int j : {(i + n_ - 1) % n_, (i + 1) % n_}) {
      if (j == i) continue;
      auto& l = layers_[std::size_t(j)];
      const double age = tc - l.t_entry();
      if (age > 0) l.place(l.index(), tc - keep * age);
      if (n_ == 2) break;  // both neighbours are the same layer
    }
  }
}

}  // namespace layer_stack
