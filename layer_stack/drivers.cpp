// layer_stack/drivers.cpp -- run, flow curve with the lever rule, stop protocol.
#include "layer_stack/drivers.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <set>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/signals.hpp"
#include "core/threads.hpp"
#include "core/validate.hpp"
#include "pt_model/drivers.hpp"

namespace layer_stack {
namespace {

using core::require;

// Largest monotone descent of a sampled signal.
double largest_drop(const std::vector<double>& s) {
  double best = 0.0, top = s.empty() ? 0.0 : s[0];
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s[i] > s[i - 1]) top = s[i];
    best = std::max(best, top - s[i]);
  }
  return best;
}

// Slip rates of the n layers (the first n components of the state; the ages follow with age states).
std::vector<double> slip_rates(const std::vector<double>& x1, const std::vector<double>& x0, double dt, int n) {
  std::vector<double> r(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = (x1[i] - x0[i]) / dt;
  return r;
}

// A well crossing after the stop: time since the stop, layer, stress just after it.
struct Hit {
  double t;
  int layer;
  double sigma;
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

void RunParams::validate(const std::string& p) const {
  require(rate > 0 && std::isfinite(rate), p + "rate", rate, "must be > 0");
  require(strain > 0 && std::isfinite(strain), p + "strain", strain, "must be > 0");
  require(transient_strain >= 0 && std::isfinite(transient_strain), p + "transient_strain", transient_strain,
          "must be >= 0");
  require(samples >= 2 && samples <= 10000000, p + "samples", samples, "must be in [2, 1e7]");
  require(frames >= 1 && frames <= 100000, p + "frames", frames, "must be in [1, 1e5]");
  require(band_window >= 1 && band_window <= frames, p + "band_window", band_window, "must be in [1, frames]");
  require(band_threshold > 0 && band_threshold < 1, p + "band_threshold", band_threshold, "must be in (0, 1)");
  require(blocks >= 2 && blocks <= samples, p + "blocks", blocks, "must be in [2, samples]");
}

void FlowCurveParams::validate(const std::string& p) const {
  if (rates.empty()) throw core::Error(p + "rates is empty: give at least one rate");
  for (double r : rates) require(r > 0 && std::isfinite(r), p + "rates", r, "every rate must be > 0");
  require(single_rates >= 2 && single_rates <= 1000, p + "single_rates", single_rates, "must be in [2, 1000]");
  require(single_strain > 0 && std::isfinite(single_strain), p + "single_strain", single_strain, "must be > 0");
  require(single_landscapes >= 0 && single_landscapes <= 1000000, p + "single_landscapes", single_landscapes,
          "must be in [0, 1e6] (0: every layer's)");
  require(refine >= 0 && refine <= 1000, p + "refine", refine, "must be in [0, 1000]");
  require(reference_layers >= 1 && reference_layers <= 1000000, p + "reference_layers", reference_layers,
          "must be in [1, 1e6]");
}

void StopParams::validate(const std::string& p) const {
  require(rate > 0 && std::isfinite(rate), p + "stop_rate", rate, "must be > 0");
  require(drive_strain > 0 && std::isfinite(drive_strain), p + "stop_strain", drive_strain, "must be > 0");
  require(wait > 0 && std::isfinite(wait), p + "stop_wait", wait, "must be > 0");
  require(event_gap > 0 && std::isfinite(event_gap), p + "event_gap", event_gap, "must be > 0");
  require(rest_rate > 0 && std::isfinite(rest_rate), p + "rest_rate", rest_rate, "must be > 0");
  require(aftershock_drop > 0 && std::isfinite(aftershock_drop), p + "aftershock_drop", aftershock_drop, "must be > 0");
}

void sample_statistics(const std::vector<double>& v, int blocks, double& mean, double& std, double& sem) {
  mean = std = sem = 0.0;
  const std::size_t n = v.size();
  if (n == 0) return;
  double s = 0.0, s2 = 0.0;
  for (double x : v) s += x;
  mean = s / double(n);
  for (double x : v) s2 += (x - mean) * (x - mean);
  std = std::sqrt(s2 / double(n));
  const std::size_t b = std::min<std::size_t>(std::size_t(std::max(blocks, 2)), n);
  const std::size_t per = n / b;
  if (per == 0 || b < 2) return;
  std::vector<double> bm(b, 0.0);
  for (std::size_t k = 0; k < b; ++k) {
    for (std::size_t i = k * per; i < (k + 1) * per; ++i) bm[k] += v[i];
    bm[k] /= double(per);
  }
  double m = 0.0, q = 0.0;
  for (double x : bm) m += x;
  m /= double(b);
  for (double x : bm) q += (x - m) * (x - m);
  sem = std::sqrt(q / double(b - 1) / double(b));
}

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
  sample_statistics(res.sigma, p.blocks, res.sigma_mean, res.sigma_std, res.sigma_sem);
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

std::vector<SinglePoint> single_interface_curve(const StackParams& sp, const std::vector<double>& rates,
                                                double strain, const core::RandomStream& root, double* min_rate,
                                                double* min_sigma, int landscapes) {
  pt::SolverParams s;  // tier 1's default: the exact event-driven solver
  if (sp.interface.landscape.kind != pt::LandscapeKind::parabolic) s.kind = pt::SolverKind::cvode;
  pt::FlowCurveParams f;
  f.rates = rates;
  f.wells = std::max<std::int64_t>(64, std::int64_t(strain));
  f.transient_wells = std::max<std::int64_t>(8, f.wells / 5);
  f.seeds = std::max(1, landscapes);  // seed i = root.split(i): the landscape of layer i
  f.blocks = 16;
  f.reference = false;
  const auto curve = pt::flow_curve(sp.interface, s, f, root);
  const auto m = pt::find_minimum(curve);
  if (min_rate) *min_rate = m.reentrant ? m.rate : 0.0;
  if (min_sigma) *min_sigma = m.reentrant ? m.sigma : 0.0;
  std::vector<SinglePoint> out;
  for (const auto& q : curve.points) out.push_back({q.rate, q.sigma_mean, q.sigma_std, q.sigma_sem});
  return out;
}

std::vector<SinglePoint> coupled_interface_curve(const StackParams& sp, const SolverParams& solver,
                                                 const RunParams& run, const std::vector<double>& rates,
                                                 int layers, const core::RandomStream& root) {
  StackParams h = sp;
  h.drive = DriveKind::parallel;
  h.layers = std::max(1, std::min(sp.layers, layers));
  h.weak_layers = 0;  // the homogeneous state: every interface starts as the stack's aged layers
  std::vector<SinglePoint> out(rates.size());
  core::parallel_for(rates.size(), [&](std::size_t i) {
    RunParams p = run;
    p.rate = rates[i];
    p.keep_profile = false;
    const auto r = run_stack(h, solver, p, root);
    out[i] = {rates[i], r.sigma_mean, r.sigma_std, r.sigma_sem};
  });
  return out;
}

namespace {

// The minimum of a reference curve (points by rate) through tier 1's estimate.
pt::ReentrantMinimum curve_minimum(const std::vector<SinglePoint>& c) {
  pt::FlowCurve fc;
  for (const auto& q : c) {
    pt::FlowCurvePoint p;
    p.rate = q.rate, p.sigma_mean = q.sigma_mean, p.sigma_std = q.sigma_std, p.sigma_sem = q.sigma_sem;
    fc.points.push_back(p);
  }
  return pt::find_minimum(fc);
}

// `n` rates strictly inside (a, b), log-spaced.
std::vector<double> rates_inside(double a, double b, int n) {
  auto r = core::log_range(a, b, n + 2);
  return std::vector<double>(r.begin() + 1, r.end() - 1);
}

// Adds the points of `more` to the curve `c`, keeping it sorted by rate.
void merge_points(std::vector<SinglePoint>& c, const std::vector<SinglePoint>& more) {
  c.insert(c.end(), more.begin(), more.end());
  std::sort(c.begin(), c.end(), [](const SinglePoint& a, const SinglePoint& b) { return a.rate < b.rate; });
}

}  // namespace

LeverRule lever_rule(const std::vector<SinglePoint>& single, const std::vector<RunResult>& stack, int layers,
                     double min_rate, double min_sigma) {
  LeverRule lr;
  if (single.size() < 2) return lr;
  std::size_t imin = 0;
  for (std::size_t i = 1; i < single.size(); ++i)
    if (single[i].sigma_mean < single[imin].sigma_mean) imin = i;
  lr.gdot_min = min_rate > 0 ? min_rate : single[imin].rate;
  lr.sigma_min = min_rate > 0 ? min_sigma : single[imin].sigma_mean;
  double s0 = 0.0;
  for (const auto& r : stack)
    if (r.window_sliding >= 1 && r.window_sliding <= kBandMaxShare * layers && r.drop_max < 0.1 * r.sigma_mean) {
      s0 += r.sigma_mean;
      ++lr.band_points;
    }
  if (lr.band_points == 0) return lr;
  lr.sigma_0 = s0 / lr.band_points;
  // the rising branch above the minimum: first crossing of sigma_0, log-linear in the rate
  lr.gdot_0 = lr.gdot_min;
  lr.ok = true;
  if (lr.sigma_0 <= lr.sigma_min) return lr;
  lr.ok = false;
  for (std::size_t i = imin; i + 1 < single.size(); ++i) {
    const double a = single[i].sigma_mean, b = single[i + 1].sigma_mean;
    if (a <= lr.sigma_0 && b >= lr.sigma_0 && b > a) {
      const double f = (lr.sigma_0 - a) / (b - a);
      lr.gdot_0 = std::exp(std::log(single[i].rate) + f * (std::log(single[i + 1].rate) - std::log(single[i].rate)));
      lr.ok = true;
      break;
    }
  }
  return lr;
}

FlowCurveResult flow_curve(const StackParams& sp, const SolverParams& solver, const RunParams& run,
                           const FlowCurveParams& sweep, const core::RandomStream& root,
                           const std::function<void()>& tick) {
  FlowCurveResult res;
  const auto w0 = std::chrono::steady_clock::now();
  res.points.resize(sweep.rates.size());
  if (sweep.continuation) {
    // one stack, the rates in the order given, each starting from the state the last one left
    LayerStack model(sp, sweep.rates.front(), root);
    auto integ = make_integrator(model, solver);
    for (std::size_t i = 0; i < sweep.rates.size(); ++i) {
      RunParams p = run;
      p.rate = sweep.rates[i];
      p.keep_profile = false;
      res.points[i] = continue_run(*integ, p);
      if (tick) tick();
    }
  } else {
    core::parallel_for(sweep.rates.size(), [&](std::size_t i) {
      RunParams p = run;
      p.rate = sweep.rates[i];
      p.keep_profile = false;
      res.points[i] = run_stack(sp, solver, p, root);  // same landscapes at every rate
      if (tick) tick();
    });
  }
  const auto w1 = std::chrono::steady_clock::now();
  res.wall_seconds = std::chrono::duration<double>(w1 - w0).count();
  const double lo = *std::min_element(sweep.rates.begin(), sweep.rates.end());
  const double hi = *std::max_element(sweep.rates.begin(), sweep.rates.end());
  const int landscapes =  // 0: every layer's, capped (256 landscapes pin the curve to ~0.1 %)
      sweep.single_landscapes > 0 ? std::min(sweep.single_landscapes, sp.layers) : std::min(sp.layers, 256);
  RunParams ref_run = run;
  ref_run.keep_profile = false;
  // A reference curve at `rates`: single interface (tier 1) or the coupled homogeneous stack.
  auto curve = [&](bool coupled, const std::vector<double>& rates) {
    return coupled ? coupled_interface_curve(sp, solver, ref_run, rates, sweep.reference_layers, root)
                   : single_interface_curve(sp, rates, sweep.single_strain, root, nullptr, nullptr, landscapes);
  };
  // The lever rule from a reference curve, refined around its minimum (the minimum of a
  // piecewise-smooth curve is a kink: a coarse grid misplaces it by a fraction of its spacing)
  // and around the crossing of sigma_0 on its rising branch.
  auto lever_from = [&](bool coupled, std::vector<SinglePoint>& c) {
    c = curve(coupled, core::log_range(lo / 3, hi * 3, sweep.single_rates));
    auto m = curve_minimum(c);
    const auto bracket = [&](double r) {  // neighbours of the point at rate r
      std::size_t k = 0;
      while (k + 1 < c.size() && c[k].rate < r) ++k;
      return std::pair{c[k > 0 ? k - 1 : 0].rate, c[std::min(k + 1, c.size() - 1)].rate};
    };
    if (m.reentrant && sweep.refine > 0) {
      std::size_t k = 0;
      for (std::size_t i = 1; i < c.size(); ++i)
        if (c[i].sigma_mean < c[k].sigma_mean) k = i;
      const auto [a, b] = bracket(c[k].rate);
      merge_points(c, curve(coupled, rates_inside(a, b, sweep.refine)));
      m = curve_minimum(c);
    }
    LeverRule lr = lever_rule(c, res.points, sp.layers, m.reentrant ? m.rate : 0.0, m.reentrant ? m.sigma : 0.0);
    if (lr.ok && lr.sigma_0 > lr.sigma_min && sweep.refine > 0) {
      const auto [a, b] = bracket(lr.gdot_0);
      merge_points(c, curve(coupled, rates_inside(a, b, sweep.refine)));
      lr = lever_rule(c, res.points, sp.layers, lr.gdot_min, lr.sigma_min);
    }
    return lr;
  };
  res.lever_single = lever_from(false, res.single);
  res.lever = res.lever_single;
  if (sweep.reference == LeverReference::coupled) res.lever = lever_from(true, res.coupled);
  res.single_wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - w1).count();
  return res;
}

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
  std::vector<Hit> hits;
  integ->on_cross = [&](const Crossing& c) {
    hits.push_back({c.t - ts, c.layer, model.sigma(c.t, integ->x().data())});
  };
  std::vector<double> xf = integ->x();
  std::vector<double> v(static_cast<std::size_t>(model.size()));
  const double dfr = p.wait / p.frames;
  int next_frame = 1;
  for (int k = 0; k < p.samples; ++k) {
    const double tk = ts + p.wait * double(k + 1) / double(p.samples);
    while (next_frame <= p.frames && ts + dfr * next_frame <= tk * (1 + 1e-15)) {
      const double tf = ts + dfr * next_frame;
      integ->advance_to(tf);
      res.profile.push_back(slip_rates(integ->x(), xf, dfr, model.size()));
      res.frame_t.push_back(tf - ts);
      xf = integ->x();
      ++next_frame;
    }
    integ->advance_to(tk);
    res.t.push_back(tk - ts);
    res.sigma.push_back(model.sigma(tk, integ->x().data()));
    model.velocity(tk, integ->x().data(), v.data());
    double vmax = 0.0;
    for (double vi : v) vmax = std::max(vmax, std::abs(vi));
    res.max_rate.push_back(vmax);
    res.margin.push_back(static_margin(model, tk));
    if (core::stop_requested()) throw core::Error("stack stop: interrupted");
  }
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

SolverParams solver_from_config(const core::Config& cfg) {
  SolverParams s;
  s.kind = parse_solver(cfg.get_string("stack.solver"));
  s.rtol = cfg.get_double("stack.rtol");
  s.atol = cfg.get_double("stack.atol");
  s.dt = cfg.get_double("stack.dt");
  s.validate();
  return s;
}

RunParams run_from_config(const core::Config& cfg) {
  RunParams r;
  r.rate = cfg.get_double("stack.rate");
  r.strain = cfg.get_double("stack.strain");
  r.transient_strain = cfg.get_double("stack.transient_strain");
  r.samples = int(std::clamp<std::int64_t>(cfg.get_int("stack.samples"), -1, 100000000));
  r.frames = int(std::clamp<std::int64_t>(cfg.get_int("stack.frames"), -1, 100000000));
  r.band_window = int(std::clamp<std::int64_t>(cfg.get_int("stack.band_window"), -1, 100000000));
  r.band_threshold = cfg.get_double("stack.band_threshold");
  r.blocks = int(std::clamp<std::int64_t>(cfg.get_int("stack.blocks"), -1, 100000000));
  r.validate();
  return r;
}

FlowCurveParams flowcurve_from_config(const core::Config& cfg) {
  FlowCurveParams f;
  f.rates = cfg.get_doubles("stack.rates");
  if (f.rates.empty()) {
    const double lo = cfg.get_double("stack.rate_min"), hi = cfg.get_double("stack.rate_max");
    const auto n = cfg.get_int("stack.rate_points");
    require(lo > 0 && std::isfinite(lo), "stack.rate_min", lo, "must be > 0");
    require(hi >= lo && std::isfinite(hi), "stack.rate_max", hi, "must be >= stack.rate_min");
    require(n >= 1 && n <= 10000, "stack.rate_points", double(n), "must be in [1, 1e4]");
    f.rates = core::log_range(lo, hi, n);
  }
  f.single_rates = int(std::clamp<std::int64_t>(cfg.get_int("stack.single_rates"), -1, 100000));
  f.single_strain = cfg.get_double("stack.single_strain");
  f.single_landscapes = int(std::clamp<std::int64_t>(cfg.get_int("stack.single_landscapes"), -1, 2000000));
  f.refine = int(std::clamp<std::int64_t>(cfg.get_int("stack.refine"), -1, 100000));
  f.reference = core::choice("stack.lever_reference", cfg.get_string("stack.lever_reference"), {"single", "coupled"}) == 0
                    ? LeverReference::single
                    : LeverReference::coupled;
  f.reference_layers = int(std::clamp<std::int64_t>(cfg.get_int("stack.reference_layers"), -1, 2000000));
  const auto sweep = cfg.get_string("stack.sweep");
  if (sweep != "independent" && sweep != "continuation")
    throw core::Error("stack.sweep = \"" + sweep + "\" is unknown: must be independent or continuation");
  f.continuation = sweep == "continuation";
  f.validate();
  return f;
}

StopParams stop_from_config(const core::Config& cfg) {
  StopParams s;
  s.rate = cfg.get_double("stack.stop_rate");
  s.drive_strain = cfg.get_double("stack.stop_strain");
  s.wait = cfg.get_double("stack.stop_wait");
  s.event_gap = cfg.get_double("stack.event_gap");
  s.rest_rate = cfg.get_double("stack.rest_rate");
  s.aftershock_drop = cfg.get_double("stack.aftershock_drop");
  s.samples = int(std::clamp<std::int64_t>(cfg.get_int("stack.samples"), 2, 100000000));
  s.frames = int(std::clamp<std::int64_t>(cfg.get_int("stack.frames"), 1, 100000));
  s.validate();
  return s;
}

}  // namespace layer_stack
