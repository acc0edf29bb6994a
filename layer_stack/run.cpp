// layer_stack/run.cpp -- the stack driven at one rate: samples, frames, the band, statistics.
#include "layer_stack/run.hpp"

#include <algorithm>
#include <cmath>

#include "core/block_stats.hpp"
#include "core/error.hpp"
#include "core/signals.hpp"
#include "core/validate.hpp"

namespace layer_stack {
namespace {

// Largest monotone descent of a sampled signal.
double largest_drop(const std::vector<double>& s) {
  double best = 0.0, top = s.empty() ? 0.0 : s[0];
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s[i] > s[i - 1]) top = s[i];
    best = std::max(best, top - s[i]);
  }
  return best;
}

}  // namespace

RunResult run_stack(const StackParams& sp, const SolverParams& solver, const RunParams& p,
                    const core::RandomStream& root) {
  LayerStack model(sp, p.rate, root);
  auto integ = make_integrator(model, solver);
  return continue_run(*integ, p);
}

RunResult continue_run(Integrator& integ_ref, const RunParams& p) {
  const double c0 = core::thread_cpu_seconds();
  auto* integ = &integ_ref;
  LayerStack& model = integ->model();
  const auto stats0 = integ->stats();
  const std::int64_t crossings_before = model.crossings();
  if (model.rate() != p.rate) {
    model.set_rate(integ->t(), p.rate);
    integ->restart();
  }
  RunResult res;
  res.rate = p.rate;
  const double start = integ->t();
  const double t0 = start + p.transient_strain / p.rate, t1 = t0 + p.strain / p.rate;
  integ->advance_to(t0);
  const std::int64_t cross0 = model.crossings();
  // merged output times: samples and frame ends
  const int ns = p.samples, nf = p.frames;
  std::vector<double> x_frame = integ->x(), x_start = integ->x();
  const double dfr = (t1 - t0) / nf;
  std::vector<std::vector<double>> window;  // last band_window frame profiles
  int next_frame = 1;
  for (int k = 0; k < ns; ++k) {
    const double ts = t0 + (t1 - t0) * double(k + 1) / double(ns);
    while (next_frame <= nf && t0 + dfr * next_frame <= ts * (1 + 1e-15)) {
      const double tf = next_frame == nf ? t1 : t0 + dfr * next_frame;
      integ->advance_to(tf);
      auto r = slip_rates(integ->x(), x_frame, dfr, model.size());
      x_frame = integ->x();
      window.push_back(r);
      if (int(window.size()) > p.band_window) window.erase(window.begin());
      std::vector<double> avg(r.size(), 0.0);
      for (const auto& w : window)
        for (std::size_t i = 0; i < avg.size(); ++i) avg[i] += w[i] / double(window.size());
      res.frame_bands.push_back(detect_band(avg, p.band_threshold, p.band_threshold * p.rate));
      res.frame_t.push_back(tf);
      if (p.keep_profile) res.profile.push_back(std::move(r));
      ++next_frame;
    }
    integ->advance_to(ts);
    res.t.push_back(ts);
    res.sigma.push_back(model.sigma(ts, integ->x().data()));
    if (core::stop_requested()) throw core::Error("stack run: interrupted");
  }
  res.mean_profile = slip_rates(integ->x(), x_start, t1 - t0, model.size());
  res.band = detect_band(res.mean_profile, p.band_threshold, p.band_threshold * p.rate);
  std::size_t used = 0;
  for (std::size_t f = std::size_t(p.band_window) - 1; f < res.frame_bands.size(); ++f) {
    const auto& b = res.frame_bands[f];
    res.window_width += b.width;
    res.window_rate += b.rate;
    res.window_sliding += b.sliding;
    res.window_clusters += b.clusters;
    ++used;
  }
  if (used > 0) {
    res.window_width /= double(used);
    res.window_rate /= double(used);
    res.window_sliding /= double(used);
    res.window_clusters /= double(used);
  }
  const auto st = core::sample_stats(res.sigma, p.blocks);
  res.sigma_mean = st.mean;
  res.sigma_std = st.std;
  res.sigma_sem = st.sem;
  res.drop_max = largest_drop(res.sigma);
  res.crossings = model.crossings() - cross0;
  res.crossings_total = model.crossings() - crossings_before;
  res.stats = integ->stats();
  res.stats.steps -= stats0.steps;
  res.stats.rhs_evals -= stats0.rhs_evals;
  res.stats.restarts -= stats0.restarts;
  res.cpu_seconds = core::thread_cpu_seconds() - c0;
  return res;
}

}  // namespace layer_stack
