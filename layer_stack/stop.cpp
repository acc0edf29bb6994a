// layer_stack/stop.cpp -- the stop-driving protocol: relaxation, aftershocks, events.
#include "layer_stack/stop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/error.hpp"
#include "core/signals.hpp"

namespace layer_stack {
namespace {

// A well crossing after the stop: time since the stop, layer, stress just after it.
struct Hit {
  double t;
  int layer;
  double sigma;
};

// The observer of the wait after the stop: per sample (times since the stop) the stress, the
// largest slip rate and the static margin; per frame the slip rates; every crossing.
struct AfterTheStop : Observer {
  AfterTheStop(const LayerStack& m, StopResult& r) : model(m), res(r), ts(r.t_stop), v(std::size_t(m.size())) {}
  const LayerStack& model;
  StopResult& res;
  double ts;
  std::vector<Hit> hits;
  std::vector<double> v;
  void on_crossing(const Crossing& c) override { hits.push_back({c.t - ts, c.layer, c.sigma}); }
  void on_frame(const Frame& f) override {
    res.profile.push_back(f.rates);
    res.frame_t.push_back(f.t - ts);
  }
  void on_sample(const Sample& s) override {
    res.t.push_back(s.t - ts);
    res.sigma.push_back(model.sigma(s.t, s.x.data()));
    model.velocity(s.t, s.x.data(), v.data());
    double vmax = 0.0;
    for (double vi : v) vmax = std::max(vmax, std::abs(vi));
    res.max_rate.push_back(vmax);
    res.margin.push_back(static_margin(model, s.t));
    if (core::stop_requested()) throw core::Error("stack stop: interrupted");
  }
};

// The aftershocks of a stop run: every monotone descent of the sampled stress after res.t_rest by
// more than min_drop, with the largest slip rate in it and the crossings (hits) it contains.
std::vector<SlipEvent> stress_drops(const StopResult& res, const std::vector<Hit>& hits, double min_drop) {
  std::vector<SlipEvent> out;
  std::size_t k = 0;
  while (k < res.t.size() && res.t[k] <= res.t_rest) ++k;
  while (k + 1 < res.t.size()) {
    if (!(res.sigma[k + 1] < res.sigma[k])) {
      ++k;
      continue;
    }
    std::size_t j = k;
    double vmax = 0.0;
    while (j + 1 < res.t.size() && res.sigma[j + 1] < res.sigma[j]) vmax = std::max(vmax, res.max_rate[++j]);
    const double drop = res.sigma[k] - res.sigma[j];
    if (drop > min_drop) {
      SlipEvent e;
      e.t_start = res.t[k];
      e.t_end = res.t[j];
      e.sigma_start = res.sigma[k];
      e.sigma_end = res.sigma[j];
      e.drop = drop;
      e.rate_max = vmax;
      e.rate_before = res.max_rate[k];
      e.margin_before = res.margin[k];
      e.aftershock = true;
      std::set<int> in;
      for (const auto& h : hits)
        if (h.t > e.t_start && h.t <= e.t_end) {
          ++e.crossings;
          if (in.empty()) e.first_layer = h.layer;
          in.insert(h.layer);
        }
      e.layers = int(in.size());
      out.push_back(e);
    }
    k = j;
  }
  return out;
}

}  // namespace

double static_margin(const LayerStack& model, double t) {
  // At rest 2 G_i (x_i - c_i) = sigma for every i, and sigma = (k0/N)(U - sum x), so
  // sigma_eq = (k0/N)(U - sum c) / (1 + (k0/N) sum 1/(2 G_i)). Layer i holds it iff |sigma_eq| < G_i Delta_i.
  const int n = model.size();
  double sum_c = 0.0, compliance = 0.0;
  for (int i = 0; i < n; ++i) {
    sum_c += model.layer(i).well().centre();
    compliance += 1.0 / (2.0 * model.g(i, t));
  }
  const double kn = model.k0() / double(n);
  const double s_eq = kn * (model.drive(t) - sum_c) / (1.0 + kn * compliance);
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i)
    m = std::min(m, model.g(i, t) * model.layer(i).well().width() / std::max(std::abs(s_eq), 1e-300));
  return m;
}

StopResult stop_protocol(const StackParams& sp, const SolverParams& solver, const StopParams& p,
                         double band_threshold, bool freeze, const core::RandomStream& root) {
  if (sp.drive != DriveKind::series)
    throw core::Error("stack.drive = \"parallel\" is not for the stop protocol: with gdot = 0 the held stress "
                      "of a series stack is what relaxes (use stack.drive = \"series\")");
  StopResult res;
  res.frozen = freeze;
  LayerStack model(sp, p.rate, root);
  auto integ = make_integrator(model, solver);
  const double ts = p.drive_strain / p.rate;
  res.t_stop = ts;
  integ->advance_to(0.8 * ts);
  const auto x08 = integ->x();
  integ->advance_to(ts);
  res.band_at_stop = detect_band(slip_rates(integ->x(), x08, 0.2 * ts, model.size()), band_threshold, band_threshold * p.rate);
  model.set_rate(ts, 0.0);
  if (freeze) model.freeze_aging(ts);
  integ->restart();
  RunLimits lim;
  lim.start = ts;
  lim.span = p.wait;
  lim.samples = p.samples;
  lim.frames = p.frames;
  AfterTheStop obs(model, res);
  integ->run(lim, obs);
  const std::vector<Hit>& hits = obs.hits;
  // The relaxation runs out the drive's motion; it ends at the first sample at rest: every slip
  // rate below rest_rate and the stack statically stable (margin > 1: the equilibrium of the
  // current wells and depths holds every layer inside its well). With frozen clocks G, the wells
  // and U are then fixed, the energy is convex, and nothing can move any more. An aftershock is an
  // abrupt drop of the held stress after that: a monotone descent of the sampled sigma by more
  // than aftershock_drop (the paper's observable). Whatever moves after t_rest moves because of
  // aging. Crossings are grouped into events (gaps > event_gap) as well (events_*.csv).
  for (std::size_t k = 0; k < res.t.size(); ++k)
    if (res.max_rate[k] < p.rest_rate && res.margin[k] > 1.0) {
      res.t_rest = res.t[k];
      break;
    }
  std::vector<SlipEvent> all;
  std::set<int> layers;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    if (i == 0 || hits[i].t - hits[i - 1].t > p.event_gap) {
      if (i > 0) all.back().layers = int(layers.size());
      layers.clear();
      SlipEvent e;
      e.t_start = hits[i].t;
      e.first_layer = hits[i].layer;
      e.sigma_start = hits[i].sigma;
      all.push_back(e);
    }
    auto& e = all.back();
    e.t_end = hits[i].t;
    e.sigma_end = hits[i].sigma;
    ++e.crossings;
    layers.insert(hits[i].layer);
  }
  if (!all.empty()) all.back().layers = int(layers.size());
  if (res.t_rest >= 0) res.events = stress_drops(res, hits, p.aftershock_drop);
  for (auto& e : all) {
    e.margin_before = std::numeric_limits<double>::infinity();
    double s_low = e.sigma_end;
    for (std::size_t k = 0; k < res.t.size() && res.t[k] <= e.t_end + 1e-12; ++k) {
      if (res.t[k] >= e.t_start) s_low = std::min(s_low, res.sigma[k]);
      if (res.t[k] >= e.t_start || res.t[k] < e.t_start - p.event_gap) continue;
      e.rate_before = std::max(e.rate_before, res.max_rate[k]);
      e.margin_before = std::min(e.margin_before, res.margin[k]);
    }
    e.drop = e.sigma_start - s_low;
    for (const auto& a : res.events)
      if (e.t_start <= a.t_end && e.t_end > a.t_start) e.aftershock = true;
    res.all_events.push_back(e);
    if (res.t_rest < 0 || e.t_start <= res.t_rest) {
      res.relaxation.crossings += e.crossings;
      res.relaxation.t_end = e.t_end;
      res.relaxation.layers = std::max(res.relaxation.layers, e.layers);
    }
  }
  return res;
}

}  // namespace layer_stack
