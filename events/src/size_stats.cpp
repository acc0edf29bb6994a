// events/src/size_stats.cpp -- power-law and Gutenberg-Richter statistics of event sizes.
#include "events/size_stats.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "core/threads.hpp"
#include "core/validate.hpp"

namespace events {
namespace {

constexpr double kLog10e = 0.43429448190325182765;  // log10(e) = 1 / ln 10
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The fit of the tail sorted[i0..] at xmin, given sum_j>=i0 ln x_j and the logs of the sizes.
PowerLawFit fit_tail(const std::vector<double>& logs, std::size_t i0, double log_sum, double xmin) {
  PowerLawFit f;
  f.xmin = xmin;
  f.n_tail = logs.size() - i0;
  if (f.n_tail == 0) return f;
  const double n = double(f.n_tail);
  const double lx = std::log(xmin);
  const double s = log_sum - n * lx;  // sum ln(x / xmin)
  if (!(s > 0.0)) return f;           // all tail sizes equal xmin: no exponent
  f.tau = 1.0 + n / s;
  f.tau_err = (f.tau - 1.0) / std::sqrt(n);
  double d = 0.0;
  const double a = 1.0 - f.tau;
  for (std::size_t j = i0; j < logs.size(); ++j) {
    const double F = -std::expm1(a * (logs[j] - lx));  // 1 - (x / xmin)^(1 - tau)
    const double k = double(j - i0);
    d = std::max({d, std::fabs(F - k / n), std::fabs((k + 1.0) / n - F)});
  }
  f.ks = d;
  return f;
}

std::vector<double> logs_of(const std::vector<double>& sorted) {
  std::vector<double> l(sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) l[i] = std::log(sorted[i]);
  return l;
}

// Linear-interpolated quantile q of v (sorted in place).
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const std::size_t i = std::size_t(pos);
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (pos - double(i)) * (v[i + 1] - v[i]);
}

PowerLawFit ks_fit_with_logs(const std::vector<double>& sorted, const std::vector<double>& logs, std::size_t min_tail,
                             std::size_t max_candidates) {
  PowerLawFit best;
  const std::size_t n = sorted.size();
  if (n < min_tail || min_tail == 0) return best;
  std::vector<std::size_t> cand;  // first index of each distinct value with a tail >= min_tail
  for (std::size_t i = 0; i + min_tail <= n; ++i)
    if (i == 0 || sorted[i] != sorted[i - 1]) cand.push_back(i);
  if (cand.empty()) return best;
  if (max_candidates > 0 && cand.size() > max_candidates) {
    std::vector<std::size_t> pick(max_candidates);
    for (std::size_t k = 0; k < max_candidates; ++k)
      pick[k] = cand[k * (cand.size() - 1) / (max_candidates - 1 > 0 ? max_candidates - 1 : 1)];
    pick.erase(std::unique(pick.begin(), pick.end()), pick.end());
    cand = std::move(pick);
  }
  std::vector<double> suffix(n + 1, 0.0);  // suffix[i] = sum_{j >= i} ln x_j
  for (std::size_t i = n; i-- > 0;) suffix[i] = suffix[i + 1] + logs[i];
  for (std::size_t i0 : cand) {
    const PowerLawFit f = fit_tail(logs, i0, suffix[i0], sorted[i0]);
    if (!f.ok()) continue;
    if (!best.ok() || f.ks < best.ks) best = f;
  }
  return best;
}

}  // namespace

std::vector<CcdfPoint> ccdf(std::vector<double> sizes) {
  sizes.erase(std::remove_if(sizes.begin(), sizes.end(), [](double s) { return !(s > 0.0); }), sizes.end());
  std::sort(sizes.begin(), sizes.end());
  std::vector<CcdfPoint> c(sizes.size());
  const double n = double(sizes.size());
  for (std::size_t i = 0; i < sizes.size(); ++i) c[i] = {sizes[i], (n - double(i)) / n};
  return c;
}

PowerLawFit fit_power_law(const std::vector<double>& sorted, double xmin) {
  const auto i0 = std::size_t(std::lower_bound(sorted.begin(), sorted.end(), xmin) - sorted.begin());
  std::vector<double> logs(sorted.size(), 0.0);
  double sum = 0.0;
  for (std::size_t j = i0; j < sorted.size(); ++j) sum += (logs[j] = std::log(sorted[j]));
  return fit_tail(logs, i0, sum, xmin);
}

PowerLawFit fit_power_law_ks(const std::vector<double>& sorted, std::size_t min_tail, std::size_t max_candidates) {
  return ks_fit_with_logs(sorted, logs_of(sorted), min_tail, max_candidates);
}

double mc_max_curvature(const std::vector<double>& magnitudes, double dm, double offset) {
  if (magnitudes.empty() || !(dm > 0.0)) return kNaN;
  std::map<long long, std::size_t> count;
  for (double m : magnitudes) ++count[std::llround(std::floor(m / dm + 0.5))];
  long long best = count.begin()->first;
  std::size_t most = 0;
  for (const auto& [k, c] : count)
    if (c > most) most = c, best = k;
  return double(best) * dm + offset;
}

BValue b_aki_utsu(const std::vector<double>& magnitudes, double mc, double dm) {
  BValue r;
  r.mc = mc;
  const double tol = dm > 0.0 ? 1e-6 * dm : 0.0;  // binned magnitudes at mc itself are in
  double sum = 0.0;
  for (double m : magnitudes)
    if (m >= mc - tol) sum += m, ++r.n;
  if (r.n < 2) return r;
  const double denom = sum / double(r.n) - (mc - 0.5 * dm);
  if (!(denom > 0.0)) return r;
  r.b = kLog10e / denom;
  r.b_err = r.b / std::sqrt(double(r.n));
  return r;
}

BValue b_positive(const std::vector<double>& mags, double delta, double dm) {
  BValue r;
  const double d0 = std::max(delta, dm);
  r.mc = d0;
  const double tol = dm > 0.0 ? 1e-6 * dm : 0.0;
  double sum = 0.0;
  for (std::size_t i = 1; i < mags.size(); ++i) {
    const double d = mags[i] - mags[i - 1];
    if ((d0 > 0.0 && d >= d0 - tol) || (d0 == 0.0 && d > 0.0)) sum += d, ++r.n;
  }
  if (r.n < 2) return r;
  const double denom = sum / double(r.n) - (d0 - 0.5 * dm);
  if (!(denom > 0.0)) return r;
  r.b = kLog10e / denom;
  r.b_err = r.b / std::sqrt(double(r.n));
  return r;
}

LikelihoodRatio lr_power_law_vs_exponential(const std::vector<double>& sorted, double xmin, double tau) {
  LikelihoodRatio r;
  const auto i0 = std::size_t(std::lower_bound(sorted.begin(), sorted.end(), xmin) - sorted.begin());
  r.n = sorted.size() - i0;
  if (r.n < 2 || !(tau > 1.0)) return r;
  double mean = 0.0;
  for (std::size_t j = i0; j < sorted.size(); ++j) mean += sorted[j];
  mean /= double(r.n);
  if (!(mean > xmin)) return r;
  r.lambda = 1.0 / (mean - xmin);
  const double c_pl = std::log(tau - 1.0) - std::log(xmin), c_exp = std::log(r.lambda);
  double s = 0.0, s2 = 0.0;
  for (std::size_t j = i0; j < sorted.size(); ++j) {
    const double x = sorted[j];
    const double d = (c_pl - tau * std::log(x / xmin)) - (c_exp - r.lambda * (x - xmin));
    s += d;
    s2 += d * d;
  }
  const double n = double(r.n);
  r.r = s;
  const double var = s2 / n - (s / n) * (s / n);
  if (var > 0.0) {
    r.z = s / (std::sqrt(n) * std::sqrt(var));
    r.p = std::erfc(std::fabs(r.z) / std::sqrt(2.0));
  }
  return r;
}

void SizeStatsSpec::validate() const {
  core::choice("events.xmin_method", xmin_method, {"ks", "maxc", "fixed"});
  if (xmin_method == "fixed") core::require(xmin > 0.0 && std::isfinite(xmin), "events.xmin", xmin, "must be > 0 for xmin_method = fixed");
  core::require(min_tail >= 2 && min_tail <= 1000000, "events.min_tail", double(min_tail), "must be in [2, 1e6]");
  core::require(mag_bin >= 0.0 && mag_bin <= 10.0, "events.mag_bin", mag_bin, "must be in [0, 10]");
  core::require(std::isfinite(maxc_offset) && std::fabs(maxc_offset) <= 10.0, "events.maxc_offset", maxc_offset,
                "must be in [-10, 10]");
  core::require(bootstrap <= 100000, "events.bootstrap", double(bootstrap), "must be in [0, 1e5]");
  core::require(bpos_delta >= 0.0 && bpos_delta <= 10.0, "events.bpos_delta", bpos_delta, "must be in [0, 10]");
}

namespace {

// The maximum-curvature threshold: binned magnitudes (dm > 0): the modal bin's centre (the Aki-Utsu
// m_c), xmin = 10^(m_c - dm/2); unbinned: 0.1-wide bins [0.1 k, 0.1 (k + 1)), m_c = xmin's
// magnitude = the modal bin's lower edge.
double maxc_threshold(const std::vector<double>& mags, double dm, double offset, double* xmin) {
  if (dm > 0.0) {
    const double m = mc_max_curvature(mags, dm, offset);
    *xmin = std::pow(10.0, m - 0.5 * dm);
    return m;
  }
  constexpr double w = 0.1;
  std::vector<double> shifted(mags.size());
  for (std::size_t i = 0; i < mags.size(); ++i) shifted[i] = mags[i] - 0.5 * w;
  const double m = mc_max_curvature(shifted, w, offset);
  *xmin = std::pow(10.0, m);
  return m;
}

// The threshold and fit of one sample of sizes (sorted) by the spec's method; mc = the magnitude
// threshold for Aki-Utsu.
PowerLawFit choose_and_fit(const std::vector<double>& sorted, const std::vector<double>& logs,
                           const SizeStatsSpec& spec, double* mc) {
  const double dm = spec.mag_bin;
  if (spec.xmin_method == "ks") {
    PowerLawFit f = ks_fit_with_logs(sorted, logs, spec.min_tail, 128);
    if (mc) *mc = dm > 0.0 ? std::round(std::log10(f.xmin) / dm) * dm : std::log10(f.xmin);
    return f;
  }
  double xmin = spec.xmin, m = std::log10(spec.xmin);
  if (spec.xmin_method == "maxc") {
    std::vector<double> mags(logs.size());
    for (std::size_t i = 0; i < logs.size(); ++i) mags[i] = logs[i] * kLog10e;
    m = maxc_threshold(mags, dm, spec.maxc_offset, &xmin);
  } else if (dm > 0.0) {
    m = std::round(m / dm) * dm;
  }
  if (mc) *mc = m;
  PowerLawFit f = fit_power_law(sorted, xmin);
  if (f.n_tail < spec.min_tail) f.tau = kNaN;
  return f;
}

}  // namespace

SizeStats size_statistics(const std::vector<double>& sizes, const SizeStatsSpec& spec) {
  spec.validate();
  SizeStats st;
  std::vector<double> pos, mags;
  for (double s : sizes)
    if (s > 0.0 && std::isfinite(s)) pos.push_back(s), mags.push_back(std::log10(s));
  st.n = pos.size();
  st.b_pos = b_positive(mags, spec.bpos_delta, spec.mag_bin);
  double xmin_maxc = 0.0;
  st.mc_maxc = mags.empty() ? kNaN : maxc_threshold(mags, spec.mag_bin, spec.maxc_offset, &xmin_maxc);
  if (st.n < spec.min_tail) {
    st.note = std::to_string(st.n) + " events: too few for a size fit (events.min_tail = " +
              std::to_string(spec.min_tail) + ")";
    return st;
  }
  std::vector<double> sorted = pos;
  std::sort(sorted.begin(), sorted.end());
  const std::vector<double> logs = logs_of(sorted);
  double mc = kNaN;
  st.fit = choose_and_fit(sorted, logs, spec, &mc);
  if (!st.fit.ok()) {
    st.note = "no power-law fit: the tail has fewer than events.min_tail distinct-valued events";
    return st;
  }
  st.b = b_aki_utsu(mags, mc, spec.mag_bin);
  st.lr = lr_power_law_vs_exponential(sorted, st.fit.xmin, st.fit.tau);

  if (spec.bootstrap > 0) {
    // Resample b draws from its own stream split(b): the same numbers on any number of threads.
    const core::RandomStream root(spec.seed);
    std::vector<double> taus(spec.bootstrap, kNaN), xmins(spec.bootstrap, kNaN);
    core::parallel_for(spec.bootstrap, [&](std::size_t b) {
      core::RandomStream rng = root.split(b);
      std::vector<std::size_t> idx(st.n);
      std::vector<double> res(st.n), rlogs(st.n);
      for (auto& i : idx) i = std::size_t(rng.next_u64() % st.n);
      std::sort(idx.begin(), idx.end());  // sorted indices of sorted sizes: the resample sorted
      for (std::size_t i = 0; i < st.n; ++i) res[i] = sorted[idx[i]], rlogs[i] = logs[idx[i]];
      const PowerLawFit f = choose_and_fit(res, rlogs, spec, nullptr);
      if (f.ok()) taus[b] = f.tau, xmins[b] = f.xmin;
    });
    std::vector<double> t_ok, x_ok;
    for (std::size_t b = 0; b < spec.bootstrap; ++b)
      if (taus[b] == taus[b]) t_ok.push_back(taus[b]), x_ok.push_back(xmins[b]);
    st.bootstrap_ok = t_ok.size();
    if (t_ok.size() >= 10) {
      st.tau_lo = quantile(t_ok, 0.025);
      st.tau_hi = quantile(t_ok, 0.975);
      st.xmin_lo = quantile(x_ok, 0.025);
      st.xmin_hi = quantile(x_ok, 0.975);
    }
  }
  return st;
}

}  // namespace events
