// layer_stack/band.cpp -- longest periodic run of sliding layers; slip-rate profiles; the band
// measured through a run.
#include "layer_stack/band.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace layer_stack {

Band detect_band(const std::vector<double>& r, double threshold, double floor) {
  if (!(threshold > 0 && threshold < 1)) throw core::Error("band threshold must be in (0, 1)");
  Band b;
  const int n = int(r.size());
  if (n == 0) return b;
  const double rmax = *std::max_element(r.begin(), r.end());
  double sum = 0.0, sum2 = 0.0;
  for (double v : r) {
    sum += v;
    sum2 += v * v;
  }
  b.participation = sum2 > 0 ? sum * sum / sum2 : 0.0;
  if (!(rmax > 0) || !(rmax > floor)) return b;
  const double cut = std::max(threshold * rmax, floor);
  std::vector<char> s(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) s[std::size_t(i)] = r[std::size_t(i)] > cut;
  b.sliding = int(std::count(s.begin(), s.end(), 1));
  if (b.sliding == n) {
    b.width = n;
    b.clusters = 1;
    b.centre = 0.5 * double(n - 1);
    b.rate = sum / double(n);
    return b;
  }
  // Start the scan just after a stuck layer, so that a run wrapping around is seen whole.
  int start = 0;
  while (s[std::size_t(start)]) ++start;
  int best_len = 0, best_first = 0, len = 0, first = 0;
  for (int k = 1; k <= n; ++k) {
    const int i = (start + k) % n;
    if (s[std::size_t(i)]) {
      if (len == 0) first = i;
      ++len;
      if (len > best_len) {
        best_len = len;
        best_first = first;
      }
    } else if (len > 0) {
      ++b.clusters;
      len = 0;
    }
  }
  b.width = best_len;
  double rs = 0.0;
  for (int k = 0; k < best_len; ++k) rs += r[std::size_t((best_first + k) % n)];
  b.rate = rs / double(best_len);
  double c = double(best_first) + 0.5 * double(best_len - 1);
  if (c >= double(n)) c -= double(n);
  b.centre = c;
  return b;
}

std::vector<double> slip_rates(const std::vector<double>& x1, const std::vector<double>& x0, double dt, int n) {
  std::vector<double> r(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = (x1[i] - x0[i]) / dt;
  return r;
}

BandMeter::BandMeter(int window, double threshold, double floor, bool keep_profiles)
    : window_(window), threshold_(threshold), floor_(floor), keep_(keep_profiles) {}

void BandMeter::on_frame(const Frame& f) {
  recent_.push_back(f.rates);
  if (int(recent_.size()) > window_) recent_.erase(recent_.begin());
  std::vector<double> avg(f.rates.size(), 0.0);
  for (const auto& w : recent_)
    for (std::size_t i = 0; i < avg.size(); ++i) avg[i] += w[i] / double(recent_.size());
  frame_bands.push_back(detect_band(avg, threshold_, floor_));
  frame_t.push_back(f.t);
  if (keep_) profiles.push_back(f.rates);
}

BandMeter::Average BandMeter::average() const {
  Average a;
  std::size_t used = 0;
  for (std::size_t f = std::size_t(window_) - 1; f < frame_bands.size(); ++f) {
    const auto& b = frame_bands[f];
    a.width += b.width;
    a.rate += b.rate;
    a.sliding += b.sliding;
    a.clusters += b.clusters;
    ++used;
  }
  if (used > 0) {
    a.width /= double(used);
    a.rate /= double(used);
    a.sliding /= double(used);
    a.clusters /= double(used);
  }
  return a;
}

}  // namespace layer_stack
