// layer_stack/tridiagonal.cpp -- Thomas algorithm with a Woodbury correction for corners and 1 1^T.
#include "layer_stack/tridiagonal.hpp"

#include <cmath>

#include "core/error.hpp"

namespace layer_stack {

void PeriodicTridiagonal::factor(int n, const double* d, double e, double c) {
  if (n < 1) throw core::Error("PeriodicTridiagonal: size must be >= 1");
  n_ = n;
  e_ = e;
  c_ = c;
  rank_ = 0;
  tmp_.assign(std::size_t(n), 0.0);
  if (n <= 2) {  // direct: the 1x1 or 2x2 matrix with the repeated neighbours summed
    m_.assign(4, 0.0);
    if (n == 1) {
      m_[0] = d[0] - 2.0 * e + c;
      if (!(m_[0] != 0.0)) throw core::Error("PeriodicTridiagonal: singular 1x1 matrix");
    } else {
      m_[0] = d[0] + c;
      m_[1] = -2.0 * e + c;
      m_[2] = d[1] + c;
      m_[3] = m_[0] * m_[2] - m_[1] * m_[1];
      if (!(m_[3] != 0.0)) throw core::Error("PeriodicTridiagonal: singular 2x2 matrix");
    }
    return;
  }
  // T0: the plain tridiagonal part; the periodic corners (-e) become u w^T (cyclic trick).
  std::vector<double> diag(d, d + n);
  if (e != 0.0) {
    const double g = -d[0];
    diag[0] = d[0] - g;
    diag[std::size_t(n - 1)] = d[n - 1] - (e * e) / g;
    u_[rank_].assign(std::size_t(n), 0.0);
    w_[rank_].assign(std::size_t(n), 0.0);
    u_[rank_][0] = g;
    u_[rank_][std::size_t(n - 1)] = -e;
    w_[rank_][0] = 1.0;
    w_[rank_][std::size_t(n - 1)] = -e / g;
    ++rank_;
  }
  if (c != 0.0) {
    u_[rank_].assign(std::size_t(n), 1.0);
    w_[rank_].assign(std::size_t(n), c);
    ++rank_;
  }
  // Thomas factorisation of T0: sub- and super-diagonal -e.
  cp_.assign(std::size_t(n), 0.0);
  m_.assign(std::size_t(n), 0.0);
  m_[0] = diag[0];
  for (int i = 1; i < n; ++i) {
    if (!(m_[std::size_t(i - 1)] != 0.0)) throw core::Error("PeriodicTridiagonal: zero pivot");
    cp_[std::size_t(i - 1)] = -e / m_[std::size_t(i - 1)];
    m_[std::size_t(i)] = diag[std::size_t(i)] + e * cp_[std::size_t(i - 1)];
  }
  if (!(m_[std::size_t(n - 1)] != 0.0)) throw core::Error("PeriodicTridiagonal: zero pivot");
  // Woodbury capacitance (I + W^T T0^{-1} U)^{-1}.
  double cap[2][2] = {{1, 0}, {0, 1}};
  for (int a = 0; a < rank_; ++a) {
    tu_[a].assign(std::size_t(n), 0.0);
    thomas(u_[a].data(), tu_[a].data());
  }
  for (int a = 0; a < rank_; ++a)
    for (int b = 0; b < rank_; ++b) {
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += w_[a][std::size_t(i)] * tu_[b][std::size_t(i)];
      cap[a][b] += s;
    }
  if (rank_ == 1) {
    cap_[0][0] = 1.0 / cap[0][0];
  } else if (rank_ == 2) {
    const double det = cap[0][0] * cap[1][1] - cap[0][1] * cap[1][0];
    if (!(det != 0.0)) throw core::Error("PeriodicTridiagonal: singular capacitance matrix");
    cap_[0][0] = cap[1][1] / det;
    cap_[0][1] = -cap[0][1] / det;
    cap_[1][0] = -cap[1][0] / det;
    cap_[1][1] = cap[0][0] / det;
  }
}

void PeriodicTridiagonal::thomas(const double* b, double* z) const {
  const int n = n_;
  // forward sweep: z holds the modified right-hand side, then back substitution
  z[0] = b[0] / m_[0];
  for (int i = 1; i < n; ++i) z[i] = (b[i] + e_ * z[i - 1]) / m_[std::size_t(i)];
  for (int i = n - 2; i >= 0; --i) z[i] -= cp_[std::size_t(i)] * z[i + 1];
}

void PeriodicTridiagonal::solve(const double* b, double* z) const {
  if (n_ == 1) {
    z[0] = b[0] / m_[0];
    return;
  }
  if (n_ == 2) {
    const double b0 = b[0], b1 = b[1];
    z[0] = (m_[2] * b0 - m_[1] * b1) / m_[3];
    z[1] = (m_[0] * b1 - m_[1] * b0) / m_[3];
    return;
  }
  thomas(b, z);
  if (rank_ == 0) return;
  double p[2] = {0, 0}, q[2] = {0, 0};
  for (int a = 0; a < rank_; ++a) {
    double s = 0.0;
    for (int i = 0; i < n_; ++i) s += w_[a][std::size_t(i)] * z[i];
    p[a] = s;
  }
  for (int a = 0; a < rank_; ++a)
    for (int b2 = 0; b2 < rank_; ++b2) q[a] += cap_[a][b2] * p[b2];
  for (int a = 0; a < rank_; ++a)
    for (int i = 0; i < n_; ++i) z[i] -= tu_[a][std::size_t(i)] * q[a];
}

void PeriodicTridiagonal::multiply(int n, const double* d, double e, double c, const double* x, double* y) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += x[i];
  for (int i = 0; i < n; ++i) {
    const int l = (i + n - 1) % n, r = (i + 1) % n;
    y[i] = d[i] * x[i] - e * (x[l] + x[r]) + c * sum;
  }
}

}  // namespace layer_stack
