// md/evaluators.hpp -- the three pair terms of the soft-disk model, each for one pair.
//
// Notation: d = |r_j - r_i|, S = R_i + R_j, n = (r_j - r_i)/d. A pair interacts while d < S.
//   SoftDiskElastic  V_el(d) = (d - S)^2                                  (eps = r0 = 1)
//   AgingWell        V_ag(d) = -V0                                        d < alpha S
//                            = -V0 (1/2 + 3/4 u - 1/4 u^3),  alpha S <= d < S,
//                              u = ((1 + alpha) S - 2 d) / ((1 - alpha) S)   (u: 1 -> -1)
//                            = 0                                          d >= S
//                    the aging attraction is G(tau_ij) V_ag(d), G from aging/.
//   ContactDashpot   f_i = -C (v_i - v_j)  while d < S (v_j of the image across the boundary).
// For a central term of energy V(d), the force on i is f_i = V'(d) n (V' < 0: pushes i away).
// Each evaluator is stateless: parameters in, (V, V') out. The engine's force loop inlines them.
#pragma once

namespace md {

//! Energy and radial derivative of a central pair term.
struct PairTerm {
  double energy = 0.0;  //!< V(d)
  double dvdd = 0.0;    //!< V'(d); force on i is dvdd * n, on j the opposite
};

//! Harmonic repulsion V = (d - S)^2 for d < S: force magnitude 2 (S - d).
struct SoftDiskElastic {
  static PairTerm evaluate(double d, double s) {
    if (d >= s) return {};
    const double h = d - s;
    return {h * h, derivative(d, s)};
  }
  //! V'(d) = 2 (d - S) for d < S.
  static double derivative(double d, double s) { return 2.0 * (d - s); }
  //! V'(d)/d for d < S (the pair kernel multiplies the separation vector by it).
  static double radial_factor(double d, double s) { return derivative(d, s) / d; }
};

//! The aging well V_ag(d) (not yet multiplied by G): a cubic blend of depth V0 between
//! alpha S and S, with continuous force, zero force below alpha S.
struct AgingWell {
  double v0 = 0.01;
  double alpha = 0.99;

  PairTerm evaluate(double d, double s) const {
    if (d >= s) return {};
    if (d <= alpha * s) return {-v0, 0.0};
    const double w = (1.0 - alpha) * s;
    const double u = ((1.0 + alpha) * s - 2.0 * d) / w;
    // V = -V0 (1/2 + 3u/4 - u^3/4); dV/dd = -V0 (3/4)(1 - u^2) du/dd, du/dd = -2/w.
    return {-v0 * (0.5 + 0.75 * u - 0.25 * u * u * u), radial_factor(d, s) * d};
  }
  //! V_ag'(d)/d = 1.5 V0 (1 - u^2) / (w d) inside the blend, alpha S < d < S, w = (1 - alpha) S
  //! (the pair kernel multiplies the separation vector by G times this; outside the blend the
  //! caller takes 0).
  double radial_factor(double d, double s) const {
    const double w = (1.0 - alpha) * s;
    const double u = ((1.0 + alpha) * s - 2.0 * d) / w;
    return 1.5 * v0 * (1.0 - u * u) / (w * d);
  }
  //! Largest curvature |V_ag''| = 6 V0 / ((1 - alpha) S)^2, reached at the ends of the blend.
  double max_curvature(double s) const {
    const double w = (1.0 - alpha) * s;
    return 6.0 * v0 / (w * w);
  }
};

//! Dissipation f_i = -C (v_i - v_j) while in contact; dvx, dvy are v_j - v_i.
struct ContactDashpot {
  double c = 0.3;
  void evaluate(double dvx, double dvy, double& fx, double& fy) const {
    fx = c * dvx;
    fy = c * dvy;
  }
};

}  // namespace md
