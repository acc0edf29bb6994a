// md/src/flowcurve.cpp -- see md/flowcurve.hpp.
#include "md/flowcurve.hpp"
#include "md/profile.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/steady_state.hpp"
#include "core/validate.hpp"
#include "md/protocols.hpp"

namespace md {

void FlowCurveSpec::validate() const {
  if (rates.empty()) throw core::Error("md.rates is empty: give at least one strain rate");
  for (double r : rates)
    core::require(std::isfinite(r) && r > 0.0, "md.rates", r, "every rate must be > 0");
  core::require(check_strain > 0.0, "md.flow_check_strain", check_strain, "must be > 0");
  core::require(strain_min >= 0.0, "md.flow_strain_min", strain_min, "must be >= 0");
  core::require(window_min > 0.0, "md.flow_window_min", window_min, "must be > 0");
  core::require(sem_target > 0.0, "md.flow_sem_target", sem_target, "must be > 0");
  core::require(strain_max > strain_min, "md.flow_strain_max", strain_max, "must be > md.flow_strain_min");
  core::require(strain_max >= window_min, "md.flow_strain_max", strain_max, "must be >= md.flow_window_min (the window cannot be longer than the run)");
  core::require(time_max > 0.0, "md.flow_time_max", time_max, "must be > 0");
  core::require(sample_every >= 1, "md.flow_sample_every", double(sample_every), "must be >= 1");
  core::require(profile_bins >= 4, "md.profile_bins", double(profile_bins), "must be >= 4");
  core::require(band_threshold > 0.0, "md.band_threshold", band_threshold, "must be > 0");
}

std::vector<double> local_rates(const std::vector<double>& u, double rate, double ly) {
  const std::size_t n = u.size();
  std::vector<double> r(n, 0.0);
  const double h = ly / double(n);
  for (std::size_t k = 0; k + 1 < n; ++k) r[k] = (u[k + 1] - u[k]) / h;
  if (n > 0) r[n - 1] = (u[0] + rate * ly - u[n - 1]) / h;  // the image above moves faster by gdot L_y
  return r;
}

BandMeasures band_measures(const std::vector<double>& local, double rate, double ly, double threshold,
                           double mean_diameter) {
  BandMeasures b;
  const std::size_t n = local.size();
  double s1 = 0.0, s2 = 0.0, cx = 0.0, cy = 0.0;
  std::size_t sliding = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = std::max(0.0, local[k]);
    s1 += r, s2 += r * r;
    if (local[k] > threshold * rate) ++sliding;
    const double angle = 2.0 * std::numbers::pi * double(k + 1) / double(n);  // between rows k, k+1
    cx += r * r * std::cos(angle), cy += r * r * std::sin(angle);
  }
  if (n == 0 || s2 <= 0.0) return b;
  b.share = s1 * s1 / (double(n) * s2);
  b.sliding = double(sliding) / double(n);
  b.width = b.share * ly / mean_diameter;
  b.rate = s2 / s1;
  double c = std::atan2(cy, cx) / (2.0 * std::numbers::pi);
  b.centre = c < 0.0 ? c + 1.0 : c;
  return b;
}

FlowCurvePoint flow_curve_point(const Particles& packing, const LeesEdwardsBox& box, const Params& params,
                                const aging::Aging& aging, double rate, const FlowCurveSpec& spec,
                                int threads, const std::function<bool()>& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  FlowCurvePoint pt;
  pt.rate = rate;
  pt.v0 = params.v0;
  Engine e = start_shear(packing, box, params, aging, rate);
  e.set_max_threads(threads);
  const double dt = params.dt, per_step = rate * dt;
  const auto steps_of = [&](double strain) { return std::max<std::int64_t>(1, std::llround(strain / per_step)); };
  const std::int64_t chunk = steps_of(spec.check_strain);
  const std::int64_t first_look = steps_of(spec.strain_min);
  const std::int64_t cap = std::min(steps_of(spec.strain_max), std::max<std::int64_t>(1, std::llround(spec.time_max / dt)));
  const std::size_t nb = static_cast<std::size_t>(spec.profile_bins);
  double mean_radius = 0.0;
  for (double r : packing.radius) mean_radius += r / double(packing.size());

  std::vector<double> sigma;
  std::vector<VelocityProfile> chunks;            // per chunk: the v_x sums per row
  std::vector<std::size_t> chunk_start;           // the chunk's first sample
  core::SteadyWindow w;
  while (true) {
    chunk_start.push_back(sigma.size());
    chunks.emplace_back(nb);
    const std::int64_t end = std::min(cap, e.step_count() + chunk);
    while (e.step_count() < end) {
      e.run(std::min(spec.sample_every, end - e.step_count()), true);
      const auto& o = e.last();
      const Analysis a = e.analyze(false);
      sigma.push_back(o.interaction.xy);
      pt.trace.push_back({e.time(), e.strain(), o.interaction.xy, o.dissipative.xy, o.p_xx(), o.p_yy(),
                          e.box().ly, a.mean_g});
      chunks.back().add(e.particles(), e.box().ly);
    }
    if (stop && stop()) {
      pt.steps = e.step_count();
      pt.stopped = true;
      return pt;
    }
    const bool at_cap = e.step_count() >= cap;
    if (e.step_count() >= first_look || at_cap) {
      w = core::steady_window(sigma);
      const double window_strain = double(w.count) * double(spec.sample_every) * per_step;
      if (window_strain >= spec.window_min && w.sem <= spec.sem_target * std::abs(w.mean)) {
        pt.converged = true;
        break;
      }
    }
    if (at_cap) break;
  }
  pt.steps = e.step_count();
  pt.sigma_mean = w.mean, pt.sigma_std = w.std, pt.sigma_sem = w.sem;
  pt.drift = w.drift, pt.drift_sem = w.drift_sem;
  pt.strain_skipped = double(w.first) * double(spec.sample_every) * per_step;
  pt.strain_used = double(w.count) * double(spec.sample_every) * per_step;
  // window means of the other columns
  double n = 0.0;
  for (std::size_t k = w.first; k < pt.trace.size(); ++k) {
    const auto& r = pt.trace[k];
    pt.sigma_xy_diss += r[3], pt.p_xx += r[4], pt.p_yy += r[5], pt.l_y += r[6], pt.mean_g += r[7];
    n += 1.0;
  }
  if (n > 0) pt.sigma_xy_diss /= n, pt.p_xx /= n, pt.p_yy /= n, pt.l_y /= n, pt.mean_g /= n;
  // the profile over the chunks inside the window (at least the last one)
  VelocityProfile window(nb);
  for (std::size_t c = 0; c < chunk_start.size(); ++c) {
    if (chunk_start[c] < w.first && c + 1 < chunk_start.size()) continue;
    window.add(chunks[c]);
  }
  pt.profile = window.mean();
  pt.local = local_rates(pt.profile, rate, pt.l_y);
  pt.band = band_measures(pt.local, rate, pt.l_y, spec.band_threshold, 2.0 * mean_radius);
  pt.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return pt;
}

}  // namespace md
