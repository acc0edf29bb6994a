// compare/src/lever.cpp -- the lever rule: the plateau stress of the band regime, gdot_0 on a
// reference curve's rising branch, and the lever rule measured on a banded curve.
#include <algorithm>
#include <cmath>

#include "compare/compare.hpp"

namespace compare {

Plateau plateau_stress(const std::vector<BandPoint>& pts, double share_min, double share_max) {
  Plateau p;
  double s = 0.0, s2 = 0.0, sem2 = 0.0;
  for (const auto& q : pts)
    if (q.share >= share_min && q.share <= share_max && !q.stick_slip) {
      s += q.sigma, s2 += q.sigma * q.sigma, sem2 += q.sem * q.sem;
      ++p.points;
    }
  if (p.points == 0) return p;
  p.ok = true;
  const double n = p.points;
  p.sigma_0.v = s / n;
  const double spread = n > 1 ? std::sqrt(std::max(0.0, (s2 - s * s / n) / (n - 1)) / n) : 0.0;
  p.sigma_0.err = std::max(spread, std::sqrt(sem2) / n);
  return p;
}

Gdot0 gdot_0_on_rising_branch(const std::vector<double>& rate, const std::vector<double>& sigma, double sigma_0,
                              double min_rate, double min_sigma) {
  Gdot0 g;
  if (rate.size() < 2) return g;
  std::size_t imin = 0;
  for (std::size_t i = 1; i < sigma.size(); ++i)
    if (sigma[i] < sigma[imin]) imin = i;
  g.gdot_min = min_rate > 0 ? min_rate : rate[imin];
  g.sigma_min = min_rate > 0 ? min_sigma : sigma[imin];
  g.gdot_0 = g.gdot_min;
  g.ok = true;
  if (sigma_0 <= g.sigma_min) return g;
  g.ok = false;
  for (std::size_t i = imin; i + 1 < rate.size(); ++i) {  // first crossing of sigma_0, log-linear in the rate
    const double a = sigma[i], b = sigma[i + 1];
    if (a <= sigma_0 && b >= sigma_0 && b > a) {
      const double f = (sigma_0 - a) / (b - a);
      g.gdot_0 = std::exp(std::log(rate[i]) + f * (std::log(rate[i + 1]) - std::log(rate[i])));
      g.ok = true;
      break;
    }
  }
  return g;
}

MeasuredLever measured_lever(const FlowCurve& c, double stick_slip_ratio) {
  MeasuredLever m;
  if (c.share.empty()) return m;
  const double share_min = c.system_size > 0 ? 1.0 / c.system_size : 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    BandPoint q;
    q.rate = c.rate[i], q.sigma = c.sigma[i], q.sem = c.sem[i], q.share = c.share[i];
    q.band_rate = !c.band_rate.empty() && std::isfinite(c.band_rate[i]) && c.band_rate[i] > 0
                      ? c.band_rate[i]
                      : (q.share > 0 ? q.rate / q.share : 0.0);
    q.stick_slip = !c.drop_max.empty() ? c.drop_max[i] >= 0.1 * std::abs(c.sigma[i])
                                       : c.std[i] >= stick_slip_ratio * std::abs(c.sigma[i]);
    m.points.push_back(q);
  }
  m.plateau = plateau_stress(m.points, share_min);
  std::vector<double> rates;
  double thinnest = 1.0;
  for (const auto& q : m.points) {
    if (q.share >= share_min && q.share <= kBandMaxShare && !q.stick_slip) rates.push_back(q.band_rate);
    if (q.share > 0 && q.share <= kBandMaxShare) thinnest = std::min(thinnest, q.share);
  }
  if (rates.empty()) return m;
  std::sort(rates.begin(), rates.end());
  const std::size_t n = rates.size();
  m.gdot_0.v = n % 2 ? rates[n / 2] : 0.5 * (rates[n / 2 - 1] + rates[n / 2]);
  m.gdot_0.err = n > 1 ? 0.5 * (rates.back() - rates.front()) / std::sqrt(double(n)) : 0.0;
  m.thinnest_share = thinnest;
  m.gdot_star = m.gdot_0.v * thinnest;
  m.ok = true;
  return m;
}

}  // namespace compare
