// core/src/steady_state.cpp -- see core/steady_state.hpp.
#include "core/steady_state.hpp"

#include "core/block_stats.hpp"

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

SteadyWindow steady_window(const std::vector<double>& x, std::size_t batch, int blocks) {
  SteadyWindow w;
  w.first = mser_truncation(x, batch);
  const std::vector<double> kept(x.begin() + static_cast<std::ptrdiff_t>(w.first), x.end());
  w.count = kept.size();
  const SampleStats all = sample_stats(kept, blocks);
  w.mean = all.mean, w.std = all.std, w.sem = all.sem;
  const std::size_t h = kept.size() / 2;
  if (h >= 2) {
    const SampleStats a = sample_stats({kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(h)}, blocks / 2);
    const SampleStats b = sample_stats({kept.begin() + static_cast<std::ptrdiff_t>(h), kept.end()}, blocks / 2);
    w.drift = b.mean - a.mean;
    w.drift_sem = std::sqrt(a.sem * a.sem + b.sem * b.sem);
  }
  return w;
}

}  // namespace core
