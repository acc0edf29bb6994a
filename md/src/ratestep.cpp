// md/src/ratestep.cpp -- see md/ratestep.hpp.
#include "md/ratestep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/validate.hpp"

namespace md {

void RateStepSpec::validate() const {
  if (rates.size() != 2) throw core::Error("ratestep.rates must hold two rates, e.g. [0.01, 0.001]");
  for (double r : rates) core::require(r > 0.0, "ratestep.rates", r, "must be > 0");
  core::require(rates[0] != rates[1], "ratestep.rates", rates[1], "must differ from the first rate");
  core::require(cycles >= 1, "ratestep.cycles", double(cycles), "must be >= 1");
  core::require(step_strain > 0.0, "ratestep.step_strain", step_strain, "must be > 0");
  core::require(warmup_strain >= 0.0, "ratestep.warmup_strain", warmup_strain, "must be >= 0");
  core::require(bins >= 4, "ratestep.bins", double(bins), "must be >= 4");
}

Schedule rate_step_schedule(const RateStepSpec& spec) {
  const char* into1 = spec.rates[1] > spec.rates[0] ? "up" : "down";
  const char* into0 = spec.rates[1] > spec.rates[0] ? "down" : "up";
  Schedule s{{"warmup", spec.rates[0], spec.warmup_strain, 0.0, false}};
  for (int c = 0; c < spec.cycles; ++c) {
    s.push_back({into1, spec.rates[1], spec.step_strain, 0.0, false});
    s.push_back({into0, spec.rates[0], spec.step_strain, 0.0, false});
  }
  return s;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// sigma_ss, the extremum in the first half and the relaxation strain of a binned curve.
void measure(RateStepCurve& c) {
  const std::size_t n = c.sigma.size();
  double ss = 0.0, m = 0.0;
  for (std::size_t k = n / 2; k < n; ++k)
    if (std::isfinite(c.sigma[k])) ss += c.sigma[k], m += 1.0;
  c.sigma_ss = m > 0 ? ss / m : kNaN;
  const bool up = c.up();
  std::size_t at = n;
  for (std::size_t k = 0; k < n / 2; ++k) {
    if (!std::isfinite(c.sigma[k])) continue;
    if (at == n || (up ? c.sigma[k] > c.sigma[at] : c.sigma[k] < c.sigma[at])) at = k;
  }
  if (at == n) {
    c.extremum = c.extremum_strain = c.excess = c.relax_strain = kNaN;
    return;
  }
  c.extremum = c.sigma[at];
  c.extremum_strain = c.strain[at];
  c.excess = up ? c.extremum - c.sigma_ss : c.sigma_ss - c.extremum;
  c.relax_strain = kNaN;
  const double within = std::abs(c.excess) / std::exp(1.0);
  for (std::size_t k = at; k < n; ++k)
    if (std::isfinite(c.sigma[k]) && std::abs(c.sigma[k] - c.sigma_ss) <= within) {
      c.relax_strain = c.strain[k];
      break;
    }
}

void mean_sem(const std::vector<double>& v, double& mean, double& sem) {
  double s = 0.0, n = 0.0;
  for (double x : v)
    if (std::isfinite(x)) s += x, n += 1.0;
  mean = n > 0 ? s / n : kNaN;
  double q = 0.0;
  for (double x : v)
    if (std::isfinite(x)) q += (x - mean) * (x - mean);
  sem = n > 1 ? std::sqrt(q / (n - 1.0) / n) : kNaN;
}

}  // namespace

RateStepResult analyze_rate_steps(const std::vector<double>& step, const std::vector<double>& strain,
                                  const std::vector<double>& sigma, const RateStepSpec& spec, double dt) {
  const Schedule sched = rate_step_schedule(spec);
  const auto ends = segment_ends(sched, dt);
  const auto nb = static_cast<std::size_t>(spec.bins);
  const double width = spec.step_strain / double(nb);
  RateStepResult r;
  std::size_t row = 0;
  for (std::size_t k = 1; k < sched.size(); ++k) {
    RateStepCurve c;
    c.cycle = int((k - 1) / 2);
    c.rate = sched[k].rate;
    c.rate_before = sched[k - 1].rate;
    c.strain.resize(nb);
    for (std::size_t b = 0; b < nb; ++b) c.strain[b] = (double(b) + 0.5) * width;
    std::vector<double> sum(nb, 0.0), count(nb, 0.0);
    const double begin = double(ends[k - 1]), end = double(ends[k]);
    // the strain at the step: of the last sample at or before it (strain is linear in between)
    double strain0 = kNaN;
    while (row < step.size() && step[row] < begin) ++row;
    if (row < step.size()) strain0 = strain[row] - (step[row] - begin) * dt * c.rate;
    // the sample at the step itself is the state before it (the old rate's): not in the curve
    if (row < step.size() && step[row] == begin) ++row;
    for (; row < step.size() && step[row] < end; ++row) {
      const double x = strain[row] - strain0;
      const auto b = std::min(nb - 1, static_cast<std::size_t>(std::max(0.0, x / width)));
      sum[b] += sigma[row], count[b] += 1.0;
    }
    c.sigma.resize(nb);
    for (std::size_t b = 0; b < nb; ++b) c.sigma[b] = count[b] > 0 ? sum[b] / count[b] : kNaN;
    measure(c);
    r.halves.push_back(std::move(c));
  }
  // the means over the cycles, bin by bin
  for (int which = 0; which < 2; ++which) {
    RateStepCurve m;
    m.rate = spec.rates[which == 0 ? 1 : 0];
    m.rate_before = spec.rates[which == 0 ? 0 : 1];
    m.strain = r.halves.empty() ? std::vector<double>{} : r.halves.front().strain;
    m.sigma.assign(nb, kNaN);
    m.sigma_std.assign(nb, kNaN);
    for (std::size_t b = 0; b < nb; ++b) {
      std::vector<double> v;
      for (const auto& h : r.halves)
        if (h.rate == m.rate && std::isfinite(h.sigma[b])) v.push_back(h.sigma[b]);
      if (v.empty()) continue;
      double s = 0.0;
      for (double x : v) s += x;
      m.sigma[b] = s / double(v.size());
      double q = 0.0;
      for (double x : v) q += (x - m.sigma[b]) * (x - m.sigma[b]);
      m.sigma_std[b] = v.size() > 1 ? std::sqrt(q / double(v.size() - 1)) : 0.0;
    }
    measure(m);
    (m.rate < m.rate_before ? r.mean_slow : r.mean_fast) = m;
  }
  // over the cycles
  std::vector<double> ss_slow, ss_fast, over, under, weak;
  for (const auto& h : r.halves) {
    if (h.rate < h.rate_before) {
      ss_slow.push_back(h.sigma_ss);
      under.push_back(h.excess);
    } else {
      ss_fast.push_back(h.sigma_ss);
      over.push_back(h.excess);
    }
  }
  for (std::size_t c = 0; c < std::min(ss_slow.size(), ss_fast.size()); ++c) weak.push_back(ss_slow[c] - ss_fast[c]);
  mean_sem(ss_slow, r.ss_slow, r.ss_slow_sem);
  mean_sem(ss_fast, r.ss_fast, r.ss_fast_sem);
  mean_sem(over, r.overshoot, r.overshoot_sem);
  mean_sem(under, r.undershoot, r.undershoot_sem);
  mean_sem(weak, r.weakening, r.weakening_sem);
  const double slow = std::min(spec.rates[0], spec.rates[1]), fast = std::max(spec.rates[0], spec.rates[1]);
  r.a_minus_b = -r.weakening / std::log(fast / slow);
  r.a_minus_b_sem = r.weakening_sem / std::log(fast / slow);
  return r;
}

}  // namespace md
