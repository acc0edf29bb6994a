// pt_model/propagator.hpp -- the exact solution inside one parabolic well, for the exact solver.
//
// With y = x - c (c the well centre), z = gdot t - c and s = t - t_entry the age, the motion
// inside a parabolic well is linear:
//   dy/ds = -lambda(s) y + k0 z(s),   lambda(s) = 2 G(s) + k0,   z(s) = z0 + gdot s,
// so by the integrating factor exp(Phi), Phi(s) = 2 I(s) + k0 s, I(s) = int_0^s G:
//   y(s) = y0 H(s) + k0 z0 P0(s) + k0 gdot P1(s),
//   H(s) = exp(-Phi(s)),  P0(s) = int_0^s e^{Phi(u) - Phi(s)} du,  P1(s) = int_0^s e^{Phi(u) - Phi(s)} u du.
// H, P0 and P1 depend only on the aging law and k0, not on the well, the rate or the entry
// state: AgingPropagator tabulates them once, with the 12 cumulative integrals that give
// int sigma ds and int sigma^2 ds in closed form, as piecewise Chebyshev series (degree 16,
// pieces chosen adaptively so that the series are converged to ~1e-14 relative; nodes from an
// rk8pd integration at rtol 1e-15). H itself is evaluated in closed form from I(s).
// Beyond the saturation age s_sat (G constant to rounding: exp_saturation, none, frozen) the
// solution is the closed form with lambda = 2 G_inf + k0:
//   y(s) = A + B s + D exp(-lambda s),  B = k0 gdot / lambda,  A = (k0 z0 - B) / lambda.
// ExactWell finds the first exit (y = +-Delta/2) and returns int sigma ds and int sigma^2 ds over
// the dwell. The mass can reach the edge on side d only where d y*(s) >= Delta/2, y* = k0 z / lambda
// the force-balance point; these candidate intervals come from the closed-form G (the laws are
// concave, so each side has at most two per window), d y rises monotonically on each while
// inside, and the first one whose end lies beyond the edge holds the exit, found by GSL Brent in
// its table piece. (A scan of y at the piece ends alone misses grazing exits, where y passes the
// edge and comes back inside one piece.)
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include "aging/aging.hpp"

namespace pt {

class AgingPropagator {
 public:
  static constexpr int kDegree = 16;
  static constexpr int kFuncs = 14;  // P0, P1, then the 12 cumulative integrals
  //! Cumulative integrals int_0^s f du, f = H, P0, P1, uH, uP0, uP1, H^2, P0^2, P1^2, H P0, H P1, P0 P1.
  enum Q { qH, qP0, qP1, quH, quP0, quP1, qHH, q00, q11, qH0, qH1, q01, kQ };

  struct Values {
    double h = 1.0, p0 = 0.0, p1 = 0.0;
    std::array<double, kQ> q{};
  };

  //! Tabulates up to s_sat (or lazily, see ensure()).
  AgingPropagator(const aging::Aging& aging, double k0);

  //! Age beyond which G is constant to rounding (0: constant law; inf: never).
  double saturation_age() const { return s_sat_; }
  //! lambda beyond s_sat: 2 G_inf + k0.
  double lambda_inf() const { return lambda_inf_; }
  double k0() const { return k0_; }
  //! lambda(s) = 2 G(s) + k0 and H(s) = exp(-2 I(s) - k0 s), closed form.
  double lambda(double s) const;
  double h(double s) const;
  //! dlambda/ds = 2 G'(s) (0 when aging is frozen).
  double lambda_rate(double s) const;

  //! Extends the table to cover [0, min(s, s_sat)]. Not thread-safe: copy a shared table first.
  void ensure(double s);
  //! The table covers [0, covered()].
  double covered() const { return pieces_.empty() ? 0.0 : pieces_.back().b; }
  std::size_t pieces() const { return pieces_.size(); }
  double piece_start(std::size_t i) const { return pieces_[i].a; }
  double piece_end(std::size_t i) const { return pieces_[i].b; }
  //! Exact values at the end of piece i.
  const Values& end_values(std::size_t i) const { return pieces_[i].end; }
  //! P0(s), P1(s) with s in piece i.
  void eval_p(std::size_t i, double s, double& p0, double& p1) const;
  //! Every tabulated value at s in piece i.
  Values eval(std::size_t i, double s) const;
  //! The piece holding s (s <= covered()).
  std::size_t find_piece(double s) const;

 private:
  struct Piece {
    double a = 0, b = 0;
    std::array<double, kFuncs*(kDegree + 1)> c{};  // Chebyshev coefficients, function-major
    Values end;
  };
  void add_piece();

  aging::Aging aging_;
  double k0_;
  double s_sat_;
  double lambda_inf_;
  std::vector<Piece> pieces_;
  std::array<double, kFuncs> state_{};  // P0, P1, Q... at covered()
  double h_next_;
};

//! One well's entry state, in the well's frame (see the header).
struct WellEntry {
  double y0 = 0.0;    //!< x - c at entry
  double z0 = 0.0;    //!< gdot t_entry - c
  double rate = 0.0;  //!< gdot
  double half = 0.5;  //!< Delta / 2
};

//! The solution over one dwell.
struct WellExit {
  double s = 0.0;          //!< age at exit, or at the limit when direction == 0
  int direction = 0;       //!< +1 exit right, -1 exit left, 0 none before the limit
  double y = 0.0;          //!< y at s
  double int_sigma = 0.0;  //!< int_0^s sigma du
  double int_sigma2 = 0.0; //!< int_0^s sigma^2 du
};

//! Exact dwell in one parabolic well, on a (shared, read-only after ensure) propagator.
class ExactWell {
 public:
  explicit ExactWell(AgingPropagator& prop) : p_(prop) {}
  //! First exit from the well within age s_limit (inf allowed when rate > 0).
  WellExit solve(const WellEntry& e, double s_limit);
  //! y(s), for 0 <= s <= the s of the last solve() of this entry.
  double y_at(const WellEntry& e, double s);

 private:
  AgingPropagator& p_;
};

}  // namespace pt
