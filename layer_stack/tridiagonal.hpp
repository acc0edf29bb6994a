// layer_stack/tridiagonal.hpp -- O(N) solver for a periodic tridiagonal matrix plus a rank-one term.
//
//   A = T + c 1 1^T,   (T x)_i = d_i x_i - e (x_{i-1} + x_{i+1})   (indices mod N, periodic;
//                       for N = 1 and 2 the repeated neighbours add up: T = d - 2e, T_01 = -2e)
//
// This is the structure of every linear system of the layer stack: the viscous mobility
// matrix M = I + eta L (L the periodic chain Laplacian, c = 0) and the Newton matrix
// M - gamma dF/dx + gamma (k0/N) 1 1^T of the implicit solvers (dF/dx diagonal). With the
// periodic corners written as a rank-one term u w^T (Numerical Recipes' cyclic trick),
// A = T0 + U W^T with T0 plain tridiagonal and U, W of rank <= 2; A^{-1} b follows from the
// Woodbury identity with one Thomas factorisation of T0 (three back-substitutions, two of which
// are cached per factorisation): O(N) per factorisation and per solve, no N x N storage.
// N = 1 and N = 2 (where the corners coincide with the off-diagonals) are handled exactly.
// T must be diagonally dominant (d_i > 2|e|), which every stack matrix is.
#pragma once

#include <vector>

namespace layer_stack {

class PeriodicTridiagonal {
 public:
  //! Factorises A = T + c 1 1^T for diagonal d[0..n), coupling e and rank-one weight c.
  void factor(int n, const double* d, double e, double c);
  //! Solves A z = b (z and b may alias).
  void solve(const double* b, double* z) const;
  //! y = A x (for tests and for M r).
  static void multiply(int n, const double* d, double e, double c, const double* x, double* y);
  int size() const { return n_; }

 private:
  void thomas(const double* b, double* z) const;  // T0 z = b

  int n_ = 0;
  double e_ = 0.0, c_ = 0.0;
  int rank_ = 0;              // columns of U (corner term and/or the rank-one term)
  std::vector<double> cp_, m_;  // Thomas: modified super-diagonal and pivots of T0
  std::vector<double> u_[2], w_[2], tu_[2];  // U, W and T0^{-1} U
  double cap_[2][2] = {{0, 0}, {0, 0}};      // (I + W^T T0^{-1} U)^{-1}
  mutable std::vector<double> tmp_;
};

}  // namespace layer_stack
