// core/src/block_stats.cpp -- standard error of a mean from block averages.
#include "core/block_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace core {

double block_sem(const std::vector<double>& means, const std::vector<double>& weights, double mean) {
  const std::size_t nb = means.size();
  if (nb < 2) return std::numeric_limits<double>::quiet_NaN();
  double w = 0.0, v = 0.0;
  for (std::size_t b = 0; b < nb; ++b) {
    w += weights[b];
    v += weights[b] * (means[b] - mean) * (means[b] - mean);
  }
  return std::sqrt(v / w / double(nb - 1));
}

double block_sem(const std::vector<double>& means) {
  const std::size_t nb = means.size();
  if (nb < 2) return std::numeric_limits<double>::quiet_NaN();
  double m = 0.0, q = 0.0;
  for (double x : means) m += x;
  m /= double(nb);
  for (double x : means) q += (x - m) * (x - m);
  return std::sqrt(q / double(nb - 1) / double(nb));
}

SampleStats sample_stats(const std::vector<double>& v, int blocks) {
  SampleStats r;
  const std::size_t n = v.size();
  if (n == 0) return r;
  double s = 0.0, s2 = 0.0;
  for (double x : v) s += x;
  r.mean = s / double(n);
  for (double x : v) s2 += (x - r.mean) * (x - r.mean);
  r.std = std::sqrt(s2 / double(n));
  const std::size_t b = std::min<std::size_t>(std::size_t(std::max(blocks, 2)), n);
  const std::size_t per = n / b;
  if (per == 0 || b < 2) return r;
  std::vector<double> bm(b, 0.0);
  for (std::size_t k = 0; k < b; ++k) {
    for (std::size_t i = k * per; i < (k + 1) * per; ++i) bm[k] += v[i];
    bm[k] /= double(per);
  }
  r.sem = block_sem(bm);
  return r;
}

}  // namespace core
