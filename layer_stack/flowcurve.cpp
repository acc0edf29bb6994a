// layer_stack/flowcurve.cpp -- the rate sweep, the reference curves and the lever rule.
#include "layer_stack/flowcurve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/threads.hpp"
#include "core/validate.hpp"
#include "pt_model/drivers.hpp"

namespace layer_stack {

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
  // The lever rule itself lives in compare/ (one implementation for every tier): the band-regime
  // points' plateau, then gdot_0 on the reference curve's rising branch.
  LeverRule lr;
  if (single.size() < 2) return lr;
  std::vector<double> rate, sigma;
  for (const auto& q : single) rate.push_back(q.rate), sigma.push_back(q.sigma_mean);
  const auto g = compare::gdot_0_on_rising_branch(rate, sigma, 0.0, min_rate, min_sigma);
  lr.gdot_min = g.gdot_min;
  lr.sigma_min = g.sigma_min;
  std::vector<compare::BandPoint> pts;
  for (const auto& r : stack) {
    compare::BandPoint b;
    b.rate = r.rate, b.sigma = r.sigma_mean, b.sem = r.sigma_sem, b.share = r.window_sliding / double(layers);
    b.stick_slip = !(r.drop_max < 0.1 * r.sigma_mean);
    pts.push_back(b);
  }
  const auto plateau = compare::plateau_stress(pts, 1.0 / double(layers), kBandMaxShare);
  lr.band_points = plateau.points;
  if (!plateau.ok) return lr;
  lr.sigma_0 = plateau.sigma_0.v;
  const auto g0 = compare::gdot_0_on_rising_branch(rate, sigma, lr.sigma_0, min_rate, min_sigma);
  lr.gdot_0 = g0.gdot_0;
  lr.ok = g0.ok;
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

}  // namespace layer_stack
