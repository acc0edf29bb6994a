// layer_stack/run.cpp -- the stack driven at one rate: samples, frames, the band, statistics.
#include "layer_stack/run.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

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

// The observer of a run: the stress samples, and the band (BandMeter) frame by frame.
struct StressAndBand : Observer {
  StressAndBand(const LayerStack& m, BandMeter b) : model(m), band(std::move(b)) {}
  const LayerStack& model;
  BandMeter band;
  std::vector<double> t, sigma;
  void on_frame(const Frame& f) override { band.on_frame(f); }
  void on_sample(const Sample& s) override {
    t.push_back(s.t);
    sigma.push_back(model.sigma(s.t, s.x.data()));
    if (core::stop_requested()) throw core::Error("stack run: interrupted");
  }
};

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
  const std::vector<double> x_start = integ->x();
  RunLimits lim;
  lim.start = t0;
  lim.span = t1 - t0;
  lim.samples = p.samples;
  lim.frames = p.frames;
  lim.end = t1;
  StressAndBand obs(model, BandMeter(p.band_window, p.band_threshold, p.band_threshold * p.rate, p.keep_profile));
  integ->run(lim, obs);
  const auto w = obs.band.average();
  res.window_width = w.width;
  res.window_rate = w.rate;
  res.window_sliding = w.sliding;
  res.window_clusters = w.clusters;
  res.t = std::move(obs.t);
  res.sigma = std::move(obs.sigma);
  res.frame_t = std::move(obs.band.frame_t);
  res.frame_bands = std::move(obs.band.frame_bands);
  res.profile = std::move(obs.band.profiles);
  res.mean_profile = slip_rates(integ->x(), x_start, t1 - t0, model.size());
  res.band = detect_band(res.mean_profile, p.band_threshold, p.band_threshold * p.rate);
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
