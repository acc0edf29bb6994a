// layer_stack/stack.hpp -- tier 2: N aging Prandtl-Tomlinson interfaces in series.
//
// Interface i (i = 0..N-1, periodic: N-1 touches 0, like the Lees-Edwards box of the MD) has
// slip coordinate x_i on its own landscape with its own aging clock (a pt::Interface). All carry
// one shear stress, set by the imposed total displacement U(t) through the drive spring:
//
//   sigma = (k0 / N) (U(t) - X),   X = sum_i x_i,   U(t) = N gdot t while driven
//   (M v)_i = F_i(x_i, t) + sigma,  F_i = -dV_i/dx,  V_i = (x_i - c_i)^2 G(age_i) (parabolic)
//   M = I + eta L,  (L v)_i = 2 v_i - v_{i-1} - v_{i+1}                         (viscous coupling)
//
// N = 1 is exactly tier 1 (sigma = k0 (gdot t - x)); the uniform state x_i = x of any N obeys the
// tier-1 equation at rate gdot, so the stack's uniform branch is the tier-1 flow curve. The same
// sigma enters every layer (force balance), and 1^T L = 0: the coupling forces sum to zero.
//
// Coupling (stack.coupling_kind, strength stack.coupling):
//   viscous       eta >= 0 in M above: a slipping layer drags its neighbours (a rate-gradient
//                 penalty, like the gradient term of continuum shear-banding models);
//   rejuvenation  c in [0, 1]: when layer i enters a new well, the aging clock of i +- 1 is
//                 rewound, age -> (1 - c) age (their wells stay; only their G falls back).
// Zero strength is pure mean field (M = I, no rewinding).
//
// The aging clock of every layer runs on tau(t) = min(t, t_freeze): freeze_aging(t) stops all
// clocks at t (the control run of the aftershock protocol), G staying at its value then.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "layer_stack/tridiagonal.hpp"
#include "pt_model/landscape.hpp"
#include "pt_model/params.hpp"

namespace core {
class Config;
}

namespace layer_stack {

enum class CouplingKind { viscous, rejuvenation };
std::string to_string(CouplingKind k);
CouplingKind parse_coupling(const std::string& name, const std::string& key = "stack.coupling_kind");

//! The stack: N interfaces with the tier-1 per-interface parameters, and the coupling.
struct StackParams {
  int layers = 64;
  pt::ModelParams interface;       //!< k0, landscape and aging law of every interface (tier 1)
  CouplingKind coupling_kind = CouplingKind::viscous;
  double coupling = 1.0;           //!< eta (viscous, >= 0) or c (rejuvenation, in [0, 1])
  double rejuvenation = 0.0;       //!< with viscous coupling: an additional rejuvenation strength c in [0, 1]
  double initial_age = 0.0;        //!< age of every well at t = 0 (0: fresh, as tier 1; large: an aged sample)
  void validate(const std::string& prefix = "stack.") const;
};

//! One well crossing: layer, direction (+1 forward), time.
struct Crossing {
  int layer = 0;
  int direction = 1;
  double t = 0.0;
};

class LayerStack {
 public:
  //! Layer i draws its landscape from root.split(i); every x_i starts at the centre of well 0,
  //! entered at t = -initial_age.
  LayerStack(const StackParams& params, double rate, const core::RandomStream& root);

  int size() const { return n_; }
  const StackParams& params() const { return params_; }
  double k0() const { return k0_; }
  double rate() const { return rate_; }

  //! Imposed total displacement U(t) = U0 + N gdot (t - t0).
  double drive(double t) const { return u0_ + double(n_) * rate_ * (t - t_drive_); }
  //! Changes the drive rate at time t (U stays continuous): gdot = 0 stops the drive.
  void set_rate(double t, double rate);
  //! sigma = (k0/N) (U(t) - sum x).
  double sigma(double t, const double* x) const;
  //! Stops every aging clock at t (tau(t) = min(t, t_freeze)).
  void freeze_aging(double t) { t_freeze_ = t; }
  //! The aging clock time tau(t).
  double clock(double t) const { return t < t_freeze_ ? t : t_freeze_; }

  //! f_i = F_i(x_i, t) + sigma: the force on each layer (the right side of M v = f).
  void forces(double t, const double* x, double* f) const;
  //! v = M^{-1} f: the slip rates dx/dt.
  void velocity(double t, const double* x, double* v) const;
  //! dF_i/dx_i = -V_i''(x_i): the diagonal part of the Jacobian of f (the rest is -k0/N 1 1^T).
  void force_slopes(double t, const double* x, double* s) const;
  //! Factorises A = M - gamma diag(s) + gamma (k0/N) 1 1^T into `solver` (s from force_slopes).
  void factor_newton(double gamma, const double* s, PeriodicTridiagonal& solver) const;
  //! r -> M r (the Newton system of v = M^{-1} f is A z = M r).
  void apply_mobility_matrix(const double* r, double* y) const;
  //! The full Jacobian d v / d x, column-major n x n (for the dense reference solver only).
  void dense_jacobian(double t, const double* x, double* jac) const;

  //! Edge roots: r[2i] = x_i - right_i, r[2i+1] = x_i - left_i.
  void edge_roots(const double* x, double* r) const;
  //! Layer i enters its next (+1) or previous (-1) well at t; rejuvenation (coupling_kind
  //! rejuvenation, or the extra `rejuvenation` strength) rewinds the neighbours' clocks.
  void cross(int i, int direction, double t);

  const pt::Interface& layer(int i) const { return layers_[std::size_t(i)]; }
  //! G of layer i at t.
  double g(int i, double t) const { return layers_[std::size_t(i)].g(clock(t)); }
  std::int64_t crossings() const { return crossings_; }

  //! Initial state: x_i = 0 (centres of the wells 0).
  std::vector<double> initial_state() const { return std::vector<double>(std::size_t(n_), 0.0); }

 private:
  StackParams params_;
  int n_;
  double k0_;
  double rate_;
  double u0_ = 0.0, t_drive_ = 0.0;
  double t_freeze_ = std::numeric_limits<double>::infinity();
  double eta_;  // viscous coupling (0 for rejuvenation)
  double rejuv_;  // rejuvenation strength c
  std::vector<pt::Interface> layers_;
  PeriodicTridiagonal mobility_;  // M, factorised once
  std::vector<double> mdiag_;     // diagonal of M: 1 + 2 eta
  mutable std::vector<double> tmp_;
  std::int64_t crossings_ = 0;
};

//! The documented default configuration of the stack tools ([stack] plus [aging]).
std::string default_toml();
//! Builds and validates the stack parameters from [stack] and [aging].
StackParams stack_from_config(const core::Config& cfg);

}  // namespace layer_stack
