// core/src/steady_state.cpp -- see core/steady_state.hpp.
#include "core/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace core {

std::size_t mser_truncation(const std::vector<double>& x, std::size_t batch) {
  batch = std::max<std::size_t>(1, batch);
  const std::size_t k = x.size() / batch;
  if (k < 4) return 0;
  std::vector<double> b(k, 0.0);
  for (std::size_t j = 0; j < k; ++j) {
    for (std::size_t i = j * batch; i < (j + 1) * batch; ++i) b[j] += x[i];
    b[j] /= double(batch);
  }
  // suffix sums: the mean and the spread of b[d..k) for every d
  std::vector<double> s(k + 1, 0.0), s2(k + 1, 0.0);
  for (std::size_t j = k; j-- > 0;) s[j] = s[j + 1] + b[j], s2[j] = s2[j + 1] + b[j] * b[j];
  std::size_t best = 0;
  double best_mse = std::numeric_limits<double>::infinity();
  for (std::size_t d = 0; d <= k / 2; ++d) {
    const double n = double(k - d), mean = s[d] / n;
    const double ss = std::max(0.0, s2[d] - n * mean * mean);
    const double mse = ss / (n * n);
    if (mse < best_mse) best_mse = mse, best = d;
  }
  return best * batch;
}

void block_statistics(const std::vector<double>& v, int blocks, double& mean, double& std, double& sem) {
  mean = std = sem = 0.0;
  const std::size_t n = v.size();
  if (n == 0) return;
  double s = 0.0, s2 = 0.0;
  for (double x : v) s += x;
  mean = s / double(n);
  for (double x : v) s2 += (x - mean) * (x - mean);
  std = std::sqrt(s2 / double(n));
  const std::size_t b = std::min<std::size_t>(std::size_t(std::max(blocks, 2)), n);
  const std::size_t per = n / b;
  if (per == 0 || b < 2) return;
  std::vector<double> bm(b, 0.0);
  for (std::size_t k = 0; k < b; ++k) {
    for (std::size_t i = k * per; i < (k + 1) * per; ++i) bm[k] += v[i];
    bm[k] /= double(per);
  }
  double m = 0.0, q = 0.0;
  for (double x : bm) m += x;
  m /= double(b);
  for (double x : bm) q += (x - m) * (x - m);
  sem = std::sqrt(q / double(b - 1) / double(b));
}

SteadyWindow steady_window(const std::vector<double>& x, std::size_t batch, int blocks) {
  SteadyWindow w;
  w.first = mser_truncation(x, batch);
  const std::vector<double> kept(x.begin() + static_cast<std::ptrdiff_t>(w.first), x.end());
  w.count = kept.size();
  block_statistics(kept, blocks, w.mean, w.std, w.sem);
  const std::size_t h = kept.size() / 2;
  if (h >= 2) {
    double m1, s1, e1, m2, s2, e2;
    block_statistics({kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(h)}, blocks / 2, m1, s1, e1);
    block_statistics({kept.begin() + static_cast<std::ptrdiff_t>(h), kept.end()}, blocks / 2, m2, s2, e2);
    w.drift = m2 - m1;
    w.drift_sem = std::sqrt(e1 * e1 + e2 * e2);
  }
  return w;
}

}  // namespace core
