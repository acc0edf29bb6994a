// events/src/waiting.cpp -- inter-event times, their CV, log-binned histograms.
#include "events/waiting.hpp"

#include <algorithm>
#include <cmath>

namespace events {

std::vector<double> intervals(const std::vector<double>& times) {
  std::vector<double> d;
  if (times.size() < 2) return d;
  d.reserve(times.size() - 1);
  for (std::size_t i = 1; i < times.size(); ++i) d.push_back(times[i] - times[i - 1]);
  return d;
}

WaitingStats waiting_stats(const std::vector<double>& times) {
  WaitingStats w;
  const auto d = intervals(times);
  w.n = d.size();
  if (w.n < 3) return w;
  const double n = double(w.n);
  double m = 0.0;
  for (double x : d) m += x;
  m /= n;
  double m2 = 0.0, m3 = 0.0, m4 = 0.0;  // central moments
  for (double x : d) {
    const double e = x - m, e2 = e * e;
    m2 += e2, m3 += e2 * e, m4 += e2 * e2;
  }
  m2 /= n, m3 /= n, m4 /= n;
  w.mean = m;
  w.std = std::sqrt(m2 * n / (n - 1.0));
  if (!(m > 0.0)) return w;
  w.cv = w.std / m;
  if (m2 > 0.0) {
    const double rel = m2 / (n * m * m) + (m4 - m2 * m2) / (4.0 * n * m2 * m2) - m3 / (n * m * m2);
    w.cv_err = w.cv * std::sqrt(std::max(rel, 0.0));
  }
  return w;
}

std::vector<LogBin> log_histogram(const std::vector<double>& values, std::size_t bins, double lo, double hi) {
  std::vector<LogBin> h;
  std::size_t total = 0;
  double vmin = std::numeric_limits<double>::infinity(), vmax = 0.0;
  for (double v : values)
    if (v > 0.0 && std::isfinite(v)) ++total, vmin = std::min(vmin, v), vmax = std::max(vmax, v);
  if (total == 0 || bins == 0) return h;
  if (!(lo > 0.0)) lo = vmin;
  if (!(hi > 0.0)) hi = vmax;
  if (!(hi > lo)) hi = lo * 1.0001 + 1e-300;
  const double l0 = std::log(lo), dl = (std::log(hi) - l0) / double(bins);
  h.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    h[k].lo = std::exp(l0 + dl * double(k));
    h[k].hi = k + 1 == bins ? hi : std::exp(l0 + dl * double(k + 1));
    h[k].centre = std::sqrt(h[k].lo * h[k].hi);
  }
  h.front().lo = lo;
  for (double v : values) {
    if (!(v >= lo && v <= hi)) continue;
    auto k = std::size_t((std::log(v) - l0) / dl);
    if (k >= bins) k = bins - 1;
    ++h[k].count;
  }
  for (auto& b : h) {
    const double w = b.hi - b.lo;
    b.rate = double(b.count) / w;
    b.density = b.rate / double(total);
  }
  return h;
}

}  // namespace events
