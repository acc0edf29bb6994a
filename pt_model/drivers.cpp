// pt_model/drivers.cpp -- flow-curve sweep, fits, quasi-static reference and traces.
#include "pt_model/drivers.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>

#include "core/block_stats.hpp"
#include "core/error.hpp"
#include "core/threads.hpp"
#include "core/validate.hpp"

namespace pt {

namespace {

struct SteadyObserver : Observer {
  SteadyState* st;
  std::int64_t transient, wells, blocks, seen = 0;
  void on_well(const WellRecord& r) override {
    ++st->wells_total;
    const std::int64_t i = seen++ - transient;
    if (i < 0 || i >= wells) return;
    const double dt = r.t_exit - r.t_entry;
    st->time += dt;
    st->int_sigma += r.int_sigma;
    st->int_sigma2 += r.int_sigma2;
    const auto b = std::size_t(i * blocks / wells);
    st->block_time[b] += dt;
    st->block_sigma[b] += r.int_sigma;
    st->exit_sum += r.sigma_exit;
    st->exit_max = st->wells == 0 ? r.sigma_exit : std::max(st->exit_max, r.sigma_exit);
    ++st->wells;
  }
};

}  // namespace

SteadyState steady_state(const ModelParams& model, const SolverParams& solver, double rate,
                         std::int64_t transient_wells, std::int64_t wells, std::int64_t blocks,
                         const core::RandomStream& landscape, std::shared_ptr<AgingPropagator> table) {
  const double c0 = core::thread_cpu_seconds();
  SteadyState st;
  blocks = std::min(blocks, wells);
  st.block_time.assign(std::size_t(blocks), 0.0);
  st.block_sigma.assign(std::size_t(blocks), 0.0);
  PtModel m(model, rate, landscape);
  auto s = make_solver(solver, model, std::move(table));
  SteadyObserver obs;
  obs.st = &st;
  obs.transient = transient_wells;
  obs.wells = wells;
  obs.blocks = blocks;
  RunLimits lim;
  lim.wells = transient_wells + wells;
  s->run(m, lim, obs);
  st.steps = s->stats().steps;
  st.cpu_seconds = core::thread_cpu_seconds() - c0;
  return st;
}

FlowCurvePoint pool(double rate, const std::vector<SteadyState>& seeds) {
  FlowCurvePoint p;
  p.rate = rate;
  double I1 = 0, I2 = 0, exit_sum = 0;
  for (const auto& s : seeds) {
    p.time += s.time;
    I1 += s.int_sigma;
    I2 += s.int_sigma2;
    p.wells += s.wells;
    p.steps += s.steps;
    p.cpu_seconds += s.cpu_seconds;
    exit_sum += s.exit_sum;
    p.sigma_exit_max = std::max(p.sigma_exit_max, s.exit_max);
  }
  p.sigma_mean = I1 / p.time;
  p.sigma_std = std::sqrt(std::max(0.0, I2 / p.time - p.sigma_mean * p.sigma_mean));
  p.dwell_mean = p.time / double(p.wells);
  p.sigma_exit_mean = exit_sum / double(p.wells);
  // sem from the time-weighted means of every seed's blocks (those that saw time)
  std::vector<double> means, weights;
  for (const auto& s : seeds)
    for (std::size_t b = 0; b < s.block_time.size(); ++b) {
      if (!(s.block_time[b] > 0)) continue;
      means.push_back(s.block_sigma[b] / s.block_time[b]);
      weights.push_back(s.block_time[b]);
    }
  p.sigma_sem = core::block_sem(means, weights, p.sigma_mean);
  return p;
}

FlowCurve flow_curve(const ModelParams& model, const SolverParams& solver, const FlowCurveParams& sweep,
                     const core::RandomStream& root, const std::function<void()>& tick,
                     std::shared_ptr<AgingPropagator> table) {
  model.validate();
  solver.validate();
  sweep.validate();
  if (solver.kind == SolverKind::exact && !table) table = make_propagator(model.aging, model.k0);
  const std::size_t nr = sweep.rates.size(), ns = std::size_t(sweep.seeds);
  std::vector<SteadyState> res(nr * ns);
  core::parallel_for(nr * ns, [&](std::size_t task) {
    const std::size_t r = task / ns, s = task % ns;
    res[task] = steady_state(model, solver, sweep.rates[r], sweep.transient_wells, sweep.wells, sweep.blocks,
                             root.split(s), table);
    if (tick) tick();
  });
  FlowCurve fc;
  fc.aging_kind = model.aging.frozen ? "frozen" : aging::kind_name(model.aging.law);
  for (std::size_t r = 0; r < nr; ++r) {
    std::vector<SteadyState> seeds(res.begin() + std::ptrdiff_t(r * ns), res.begin() + std::ptrdiff_t((r + 1) * ns));
    fc.points.push_back(pool(sweep.rates[r], seeds));
    for (const auto& s : seeds) {
      fc.cpu_seconds += s.cpu_seconds;
      fc.wells_total += s.wells_total;
    }
  }
  return fc;
}

LinearFit fit_linear(const FlowCurve& curve, double rate_max) {
  LinearFit f;
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (const auto& p : curve.points) {
    if (p.rate > rate_max) continue;
    n += 1;
    sx += p.rate;
    sy += p.sigma_mean;
    sxx += p.rate * p.rate;
    sxy += p.rate * p.sigma_mean;
    syy += p.sigma_mean * p.sigma_mean;
  }
  f.points = int(n);
  if (n < 2) return f;
  const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n, cxy = sxy - sx * sy / n;
  if (!(vx > 0)) return f;
  const double slope = cxy / vx;  // dsigma/dgdot = 1/C
  f.sigma_c = (sy - slope * sx) / n;
  f.C = 1.0 / slope;
  f.r2 = vy > 0 ? cxy * cxy / (vx * vy) : 1.0;
  f.ok = slope > 0;
  return f;
}

ReentrantMinimum find_minimum(const FlowCurve& curve) {
  ReentrantMinimum m;
  const auto& P = curve.points;
  if (P.size() < 3) return m;
  std::vector<std::size_t> order(P.size());
  for (std::size_t i = 0; i < P.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return P[a].rate < P[b].rate; });
  std::size_t k = 0;
  for (std::size_t i = 1; i < order.size(); ++i)
    if (P[order[i]].sigma_mean < P[order[k]].sigma_mean) k = i;
  const auto& lowest = P[order[0]];
  const auto& best = P[order[k]];
  m.sigma = best.sigma_mean;
  m.rate = best.rate;
  m.depth = lowest.sigma_mean - best.sigma_mean;
  const double noise = 2.0 * std::hypot(std::isfinite(lowest.sigma_sem) ? lowest.sigma_sem : 0.0,
                                        std::isfinite(best.sigma_sem) ? best.sigma_sem : 0.0);
  m.reentrant = k > 0 && k + 1 < order.size() && m.depth > noise;
  if (k > 0 && k + 1 < order.size()) {
    const double x0 = std::log10(P[order[k - 1]].rate), x1 = std::log10(best.rate), x2 = std::log10(P[order[k + 1]].rate);
    const double y0 = P[order[k - 1]].sigma_mean, y1 = best.sigma_mean, y2 = P[order[k + 1]].sigma_mean;
    const double d1 = (y1 - y0) / (x1 - x0), d2 = (y2 - y1) / (x2 - x1);
    const double a = (d2 - d1) / (x2 - x0);
    if (a > 0) {
      const double xm = 0.5 * (x0 + x1) - d1 / (2.0 * a);
      if (xm > x0 && xm < x2) {
        m.rate = std::pow(10.0, xm);
        m.sigma = y1 + d1 * (xm - x1) + a * (xm - x0) * (xm - x1);
        m.depth = lowest.sigma_mean - m.sigma;
      }
    }
  }
  return m;
}

namespace {

// The minimum estimate on points sorted by rate (see RefinedMinimum).
struct MinimumEstimate {
  bool ok = false;  // the lowest point has a neighbour on each side
  std::size_t k = 0;
  double x = 0.0, sigma = 0.0, sigma_err = 0.0, dx = 0.0, h = 0.0, w = 0.0;
};

MinimumEstimate estimate_minimum(const std::vector<FlowCurvePoint>& P) {
  MinimumEstimate e;
  if (P.size() < 3) return e;
  std::size_t k = 0;
  for (std::size_t i = 1; i < P.size(); ++i)
    if (P[i].sigma_mean < P[k].sigma_mean) k = i;
  e.k = k;
  if (k == 0 || k + 1 >= P.size()) return e;
  e.ok = true;
  auto sem = [](const FlowCurvePoint& p) { return std::isfinite(p.sigma_sem) ? p.sigma_sem : 0.0; };
  const double x0 = std::log10(P[k - 1].rate), x1 = std::log10(P[k].rate), x2 = std::log10(P[k + 1].rate);
  const double y0 = P[k - 1].sigma_mean, y1 = P[k].sigma_mean, y2 = P[k + 1].sigma_mean;
  e.h = std::max(x1 - x0, x2 - x1);
  const double d1 = (y1 - y0) / (x1 - x0), d2 = (y2 - y1) / (x2 - x1);
  const double a = (d2 - d1) / (x2 - x0);  // sigma = y1 + d1 (x - x1) + a (x - x0)(x - x1)
  double xm = x1;
  if (a > 0) xm = 0.5 * (x0 + x1) - d1 / (2.0 * a);
  if (a > 0 && xm > x0 && xm < x2) {
    e.x = xm;
    e.sigma = y1 + d1 * (xm - x1) + a * (xm - x0) * (xm - x1);
    // Lagrange weights at the vertex
    const double L0 = (xm - x1) * (xm - x2) / ((x0 - x1) * (x0 - x2));
    const double L1 = (xm - x0) * (xm - x2) / ((x1 - x0) * (x1 - x2));
    const double L2 = (xm - x0) * (xm - x1) / ((x2 - x0) * (x2 - x1));
    e.sigma_err = std::sqrt(L0 * L0 * sem(P[k - 1]) * sem(P[k - 1]) + L1 * L1 * sem(P[k]) * sem(P[k]) +
                            L2 * L2 * sem(P[k + 1]) * sem(P[k + 1]));
    e.w = std::sqrt(e.sigma_err / a);
    e.dx = std::max(0.5 * e.h, e.w);
  } else {  // not convex: the noise dominates at this spacing; the minimum lies between the neighbours
    e.x = x1;
    e.sigma = y1;
    e.sigma_err = sem(P[k]);
    e.w = std::numeric_limits<double>::infinity();
    e.dx = e.h;
  }
  return e;
}

// Sorts by rate and keeps one point per rate (a rate given twice has the same landscapes and result).
void sort_by_rate(std::vector<FlowCurvePoint>& P) {
  std::sort(P.begin(), P.end(), [](const FlowCurvePoint& a, const FlowCurvePoint& b) { return a.rate < b.rate; });
  P.erase(std::unique(P.begin(), P.end(), [](const FlowCurvePoint& a, const FlowCurvePoint& b) { return a.rate == b.rate; }),
          P.end());
}

}  // namespace

RefinedMinimum refine_minimum(const ModelParams& model, const SolverParams& solver, const FlowCurveParams& sweep,
                              const core::RandomStream& root, const FlowCurve& curve,
                              std::shared_ptr<AgingPropagator> table) {
  RefinedMinimum r;
  r.coarse = find_minimum(curve);
  r.reentrant = r.coarse.reentrant;
  r.rate = r.rate_lo = r.rate_hi = r.coarse.rate;
  r.sigma = r.coarse.sigma;
  r.depth = r.coarse.depth;
  if (!r.reentrant || !sweep.refine_minimum || curve.points.size() < 3) return r;
  if (solver.kind == SolverKind::exact && !table) table = make_propagator(model.aging, model.k0);
  std::vector<FlowCurvePoint> P = curve.points;
  sort_by_rate(P);
  const double sigma_lowest_rate = P.front().sigma_mean;
  const double htol = std::log10(1.0 + sweep.refine_rate_tol);
  MinimumEstimate prev = estimate_minimum(P);
  if (!prev.ok) return r;
  MinimumEstimate e = prev;
  r.refined = true;
  for (int round = 1; round <= sweep.refine_max_rounds; ++round) {
    // refine_points rates strictly inside each interval beside the lowest point
    FlowCurveParams more = sweep;
    more.rates.clear();
    const double xk = std::log10(P[e.k].rate);
    for (const double xn : {std::log10(P[e.k - 1].rate), std::log10(P[e.k + 1].rate)})
      for (std::int64_t j = 1; j <= sweep.refine_points; ++j)
        more.rates.push_back(std::pow(10.0, xn + (xk - xn) * double(j) / double(sweep.refine_points + 1)));
    const auto fc = flow_curve(model, solver, more, root, {}, table);
    for (const auto& q : fc.points) {
      P.push_back(q);
      r.added.push_back(q);
      r.added_round.push_back(round);
    }
    r.cpu_seconds += fc.cpu_seconds;
    r.wells_total += fc.wells_total;
    r.rounds = round;
    sort_by_rate(P);
    e = estimate_minimum(P);
    if (!e.ok) break;  // the lowest point is now an end of the grid (cannot happen inside a bracket)
    const bool resolved = e.h <= std::max(htol, e.w);
    const bool stable = std::abs(e.x - prev.x) <= std::max(e.dx, htol) &&
                        std::abs(e.sigma - prev.sigma) <= std::max(e.sigma_err, sweep.refine_sigma_tol * e.sigma);
    prev = e;
    if (resolved && stable) {
      r.converged = true;
      break;
    }
  }
  r.rate = std::pow(10.0, e.x);
  r.rate_lo = std::pow(10.0, e.x - e.dx);
  r.rate_hi = std::pow(10.0, e.x + e.dx);
  r.rate_err = 0.5 * (r.rate_hi - r.rate_lo);
  r.sigma = e.sigma;
  r.sigma_err = e.sigma_err;
  r.depth = sigma_lowest_rate - e.sigma;
  r.spacing = e.h;
  r.flat_width = e.w;
  return r;
}

double quasistatic_sigma(const LandscapeParams& lp, double k0, const core::RandomStream& stream, std::int64_t first,
                         std::int64_t last) {
  Landscape land(lp, stream);
  double X = 0.0, time = 0.0, I = 0.0;
  const double f = 2.0 * k0 / (2.0 + k0);
  std::int64_t j = 0;
  while (j < last) {
    const Well w = land.well(j);
    const double c = w.centre();
    const double x_out = w.right + w.width() / k0;  // drive position at which sigma reaches Delta_j
    if (x_out > X) {  // a stick phase in well j over X in [X, x_out]
      if (j >= first) {
        const double u0 = X - c, u1 = x_out - c;
        time += x_out - X;
        I += 0.5 * f * (u1 * u1 - u0 * u0);
      }
      X = x_out;
    }
    ++j;  // slip into the next well; it holds the mass iff k0 (X - right) < Delta
    if (j % 64 == 0) land.forget_before(j - 8);
  }
  return I / time;
}

namespace {
struct TraceObserver : Observer {
  std::vector<Sample>* out;
  void on_sample(const Sample& s) override { out->push_back(s); }
};
}  // namespace

std::vector<Sample> trace(const ModelParams& model, const SolverParams& solver, double rate, const TraceParams& p,
                          const core::RandomStream& landscape) {
  PtModel m(model, rate, landscape);
  auto s = make_solver(solver, model);
  std::vector<Sample> out;
  TraceObserver obs;
  obs.out = &out;
  RunLimits lim;
  lim.sample_start = p.transient_strain / rate;
  lim.t_end = (p.transient_strain + p.strain) / rate;
  lim.sample_dt = p.strain / rate / double(p.samples - 1);
  s->run(m, lim, obs);
  return out;
}

}  // namespace pt
