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
// Creep rejuvenation (stack.creep_rejuvenation = b >= 0, default 0: off), a slip-rate law in the
// spirit of rate-and-state friction: the age tau_i of layer i becomes an ODE state beside x,
//   d tau_i / dt = 1 - b tau_i (a(v_{i-1}) + a(v_{i+1})),   a(v) = sqrt(v^2 + eps^2) - eps,
// (eps = stack.creep_eps), reset to 0 when layer i enters a new well; G_i = G(tau_i). The slip of a
// layer, crossing or not, shakes its neighbours' contacts. Frozen clocks (freeze_aging) mean
// d tau / dt = 0. With b = 0 the ages are not states and the model is exactly the one above.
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

//! How the drive reaches the interfaces. series: one spring on the whole stack, one shared stress
//! sigma = (k0/N)(U - X) (the model). parallel: each interface on its own spring,
//! sigma_i = k0 (U/N - x_i), every interface driven at gdot: the homogeneous state of the coupled
//! stack, kept homogeneous (no band can form). Its flow curve is the single-interface flow curve of
//! an interface inside the stack, coupling included: the reference curve of the lever rule.
//! The reported sigma is the mean stress (k0/N)(U - X) in both cases.
enum class DriveKind { series, parallel };

//! The stack: N interfaces with the tier-1 per-interface parameters, and the coupling.
struct StackParams {
  int layers = 64;
  pt::ModelParams interface;       //!< k0, landscape and aging law of every interface (tier 1)
  CouplingKind coupling_kind = CouplingKind::viscous;
  DriveKind drive = DriveKind::series;
  double coupling = 1.0;           //!< eta (viscous, >= 0) or c (rejuvenation, in [0, 1])
  double rejuvenation = 0.0;       //!< with viscous coupling: an additional rejuvenation strength c in [0, 1]
  double initial_age = 0.0;        //!< age of every well at t = 0 (0: fresh, as tier 1; large: an aged sample)
  int weak_layers = 0;             //!< layers 0..weak_layers-1 start fresh (age 0): a weak zone that seeds one band
  double creep_rejuvenation = 0.0; //!< b >= 0: d tau_i/dt = 1 - b tau_i (|v_{i-1}| + |v_{i+1}|) (0: off)
  double creep_self = 0.0;         //!< b_s >= 0: adds - b_s tau_i |v_i| (own slip: Dieterich's aging law)
  double creep_eps = 1e-6;         //!< eps > 0 of the smooth |v| = sqrt(v^2 + eps^2) - eps
  //! Ages as ODE states even when b = 0 (automatic for b > 0); for the test that the state form
  //! with b = 0 is the clock form.
  bool age_states = false;
  void validate(const std::string& prefix = "stack.") const;
};

//! One well crossing: layer, direction (+1 forward), time, and the stress just after it.
struct Crossing {
  int layer = 0;
  int direction = 1;
  double t = 0.0;
  double sigma = 0.0;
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
  //! sigma = (k0/N) (U(t) - sum x): the shared stress (series drive), the mean stress (parallel).
  double sigma(double t, const double* x) const;
  //! Stops every aging clock at t (tau(t) = min(t, t_freeze)).
  void freeze_aging(double t) { t_freeze_ = t; }
  //! True while the aging clocks run (t before the freeze).
  bool clocks_run(double t) const { return t < t_freeze_; }
  //! The aging clock time tau(t).
  double clock(double t) const { return t < t_freeze_ ? t : t_freeze_; }

  //! True when the ages are ODE states (creep rejuvenation on, or StackParams::age_states).
  bool age_states() const { return age_states_; }
  //! Size of the ODE state: N (x only) or 2N (x, then the ages tau).
  int state_size() const { return age_states_ ? 2 * n_ : n_; }
  //! The full right side: dx/dt (= velocity) and, with age states, d tau/dt.
  void rhs(double t, const double* y, double* ydot) const;

  //! f_i = F_i(x_i, t) + sigma: the force on each layer (the right side of M v = f). y is the
  //! state (x, and the ages when they are states).
  void forces(double t, const double* y, double* f) const;
  //! v = M^{-1} f: the slip rates dx/dt.
  void velocity(double t, const double* y, double* v) const;
  //! dF_i/dx_i = -V_i''(x_i): the diagonal part of the Jacobian of f (the rest is -k0/N 1 1^T).
  void force_slopes(double t, const double* y, double* s) const;
  //! With age states: dF_i/dtau_i (d), and the rejuvenation rate r_i = b (a(v_{i-1}) + a(v_{i+1}))
  //! at (t, y), so d tau_i/dt = 1 - r_i tau_i (0 for t past the freeze, r_i = 0 there). d may be
  //! null (only r wanted).
  void age_slopes(double t, const double* y, double* d, double* r) const;
  //! Age of layer i in state y at t (the state's tau_i, or the clock age).
  double age_of(int i, double t, const double* y) const;
  //! With age states: writes the ages of y into the interfaces (entry time = clock(t) - tau_i), so
  //! that g(i, t) and layer(i).t_entry() describe the state at t.
  void sync_ages(double t, const double* y);
  //! Factorises A = M - gamma diag(s) + gamma (k0/N) 1 1^T into `solver` (s from force_slopes);
  //! with the parallel drive the last term is gamma k0 I.
  void factor_newton(double gamma, const double* s, PeriodicTridiagonal& solver) const;
  //! r -> M r (the Newton system of v = M^{-1} f is A z = M r).
  void apply_mobility_matrix(const double* r, double* y) const;
  //! The full Jacobian d v / d x, column-major n x n (for the dense reference solver only).
  void dense_jacobian(double t, const double* x, double* jac) const;

  //! Edge roots: r[2i] = x_i - right_i, r[2i+1] = x_i - left_i.
  void edge_roots(const double* x, double* r) const;
  //! Layer i enters its next (+1) or previous (-1) well at t; rejuvenation (coupling_kind
  //! rejuvenation, or the extra `rejuvenation` strength) rewinds the neighbours' clocks. With age
  //! states, y (the state) must be given: tau_i -> age_after (the age of the new well at the
  //! state's time: 0 when the state is at t) and the neighbours' ages are rewound in y.
  void cross(int i, int direction, double t, double* y = nullptr, double age_after = 0.0);

  const pt::Interface& layer(int i) const { return layers_[std::size_t(i)]; }
  //! G of layer i at t.
  double g(int i, double t) const { return layers_[std::size_t(i)].g(clock(t)); }
  std::int64_t crossings() const { return crossings_; }

  //! Initial state: x_i = 0 (centres of the wells 0); with age states, tau_i = initial_age.
  std::vector<double> initial_state() const;

 private:
  StackParams params_;
  int n_;
  double k0_;
  double rate_;
  double u0_ = 0.0, t_drive_ = 0.0;
  double t_freeze_ = std::numeric_limits<double>::infinity();
  double eta_;  // viscous coupling (0 for rejuvenation)
  double rejuv_;  // rejuvenation strength c
  double creep_b_, creep_self_, creep_eps_;  // creep rejuvenation b (neighbours), b_s (own), smoothing eps
  void rejuvenation_rates(const double* v, double* r) const;  // r_i: d tau_i/dt = 1 - r_i tau_i
  bool age_states_;
  double g_state(int i, double tau) const;  // G_i(tau) (G(0) under aging.frozen, as tier 1)
  std::vector<pt::Interface> layers_;
  PeriodicTridiagonal mobility_;  // M, factorised once
  std::vector<double> mdiag_;     // diagonal of M: 1 + 2 eta
  mutable std::vector<double> tmp_;
  std::int64_t crossings_ = 0;
};

//! The documented default configuration of the stack tools ([stack] plus [aging]); config.cpp.
std::string default_toml();
//! Builds and validates the stack parameters from [stack] and [aging] (config.cpp, with the drivers' keys).
StackParams stack_from_config(const core::Config& cfg);

}  // namespace layer_stack
