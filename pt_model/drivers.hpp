// pt_model/drivers.hpp -- flow curves, fits, traces and the quasi-static reference of tier 1.
//
// Steady state at rate gdot: after `transient_wells` wells, time averages over `wells` wells
//   sigma_mean = sum int sigma dt / sum dt,   sigma_std = sqrt(<sigma^2> - <sigma>^2)  (the paper's dsigma)
// on each of `seeds` landscapes (seed i: root.split(i), the same landscape for every rate);
// sigma_sem from block means (blocks of wells, time-weighted: core::block_sem), so correlated
// samples do not shrink it. Tasks (rate, seed) run through core::parallel_for; each task's numbers depend
// only on its own stream, so 1 and 2 threads give identical results.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "pt_model/params.hpp"
#include "pt_model/solver.hpp"

namespace pt {

//! One rate of a flow curve.
struct FlowCurvePoint {
  double rate = 0.0;
  double sigma_mean = 0.0, sigma_std = 0.0, sigma_sem = 0.0;
  double dwell_mean = 0.0;       //!< mean time per well left
  double sigma_exit_mean = 0.0;  //!< mean stress at well exit (escape stress)
  double sigma_exit_max = 0.0;
  std::int64_t wells = 0;        //!< wells left during the averaging (all seeds)
  double time = 0.0;             //!< averaging time (all seeds)
  std::int64_t steps = 0;        //!< solver steps (all seeds, transient included)
  double cpu_seconds = 0.0;      //!< CPU time of the tasks (all seeds)
};

struct FlowCurve {
  std::vector<FlowCurvePoint> points;
  std::string aging_kind;
  double cpu_seconds = 0.0;      //!< sum over tasks
  std::int64_t wells_total = 0;  //!< every well left, transients included
};

//! gdot = C (sigma - sigma_c), least squares of sigma on gdot over the points with rate <= rate_max.
struct LinearFit {
  bool ok = false;
  double sigma_c = 0.0, C = 0.0, r2 = 0.0;
  int points = 0;
};

//! The minimum of a reentrant flow curve (sigma rises again as gdot falls below it).
struct ReentrantMinimum {
  bool reentrant = false;
  double rate = 0.0;    //!< location (parabola through the 3 points around the lowest sigma, in log rate)
  double sigma = 0.0;   //!< sigma at the minimum
  double depth = 0.0;   //!< sigma(lowest rate) - sigma_min
};

//! The reentrant minimum on a rate grid refined around it (refine_minimum). Estimate: the vertex
//! of the parabola in x = log10(rate) through the lowest point of the grid and its two
//! neighbours (the lowest point itself if those three are not convex).
//!   sigma_err = sqrt(sum_i L_i(x_m)^2 sem_i^2)  (L_i the parabola's weights at the vertex; the
//!               vertex position does not enter to first order, dsigma/dx = 0 there)
//!   dx        = max(h / 2, w),  h the larger grid spacing beside the lowest point (resolution),
//!               w = sqrt(sigma_err / a) the half width over which the parabola a (x - x_m)^2
//!               stays within sigma_err of its minimum (noise: the curve is flat there)
//!   rate_lo/hi = 10^(x_m -+ dx), rate_err = (rate_hi - rate_lo) / 2.
//! A round adds refine_points rates log-spaced on each side of the lowest point (between it and
//! each neighbour). Converged when h <= max(log10(1 + refine_rate_tol), w) and, since the
//! previous round, |dx_m| <= max(dx, log10(1 + refine_rate_tol)) and
//! |dsigma_m| <= max(sigma_err, refine_sigma_tol sigma_m).
struct RefinedMinimum {
  ReentrantMinimum coarse;   //!< find_minimum on the given rates alone
  bool reentrant = false;    //!< as coarse.reentrant
  bool refined = false;      //!< rounds were run
  bool converged = false;    //!< the stopping rule was met within refine_max_rounds
  int rounds = 0;
  double rate = 0.0, rate_lo = 0.0, rate_hi = 0.0, rate_err = 0.0;
  double sigma = 0.0, sigma_err = 0.0;
  double depth = 0.0;        //!< sigma(lowest rate) - sigma
  double spacing = 0.0;      //!< h, log10 rate
  double flat_width = 0.0;   //!< w, log10 rate (inf when the three points are not convex)
  std::vector<FlowCurvePoint> added;  //!< the rates added, in the order computed
  std::vector<int> added_round;       //!< round of each added rate (1, 2, ...)
  double cpu_seconds = 0.0;
  std::int64_t wells_total = 0;
};

//! Accumulated dwell integrals of one (rate, landscape) task.
struct SteadyState {
  double time = 0.0, int_sigma = 0.0, int_sigma2 = 0.0;
  std::vector<double> block_time, block_sigma;  //!< per block: time and int sigma dt
  double exit_sum = 0.0, exit_max = 0.0;
  std::int64_t wells = 0, steps = 0, wells_total = 0;
  double cpu_seconds = 0.0;
};

//! Runs one landscape at one rate: transient, then `wells` wells averaged in `blocks` blocks.
SteadyState steady_state(const ModelParams& model, const SolverParams& solver, double rate,
                         std::int64_t transient_wells, std::int64_t wells, std::int64_t blocks,
                         const core::RandomStream& landscape, std::shared_ptr<AgingPropagator> table = nullptr);

//! Pools the seeds of one rate into a flow-curve point.
FlowCurvePoint pool(double rate, const std::vector<SteadyState>& seeds);

//! The whole sweep over rates x seeds, in parallel; `tick` (optional) is called once per task.
//! `table`: the exact solver's propagator (built here when null).
FlowCurve flow_curve(const ModelParams& model, const SolverParams& solver, const FlowCurveParams& sweep,
                     const core::RandomStream& root, const std::function<void()>& tick = {},
                     std::shared_ptr<AgingPropagator> table = nullptr);

LinearFit fit_linear(const FlowCurve& curve, double rate_max);
ReentrantMinimum find_minimum(const FlowCurve& curve);

//! Locates the minimum of `curve` (the sweep's result) on a rate grid refined around it, with the
//! same model, solver, seeds and landscapes (see RefinedMinimum). Runs rounds only when the curve
//! is reentrant and sweep.refine_minimum is set; otherwise returns the coarse estimate.
RefinedMinimum refine_minimum(const ModelParams& model, const SolverParams& solver, const FlowCurveParams& sweep,
                              const core::RandomStream& root, const FlowCurve& curve,
                              std::shared_ptr<AgingPropagator> table = nullptr);

//! Quasi-static (gdot -> 0) mean stress without aging, straight from the well sequence: in
//! well j the mass follows x* = (2 c_j + k0 X)/(2 + k0), sigma = 2 k0 (X - c_j)/(2 + k0), until
//! sigma = Delta_j; it then slips to the first well j' with k0 (X - right_j') < Delta_j'.
//! Averaged over X (= time) for the wells with index in [first, last).
double quasistatic_sigma(const LandscapeParams& landscape, double k0, const core::RandomStream& stream,
                         std::int64_t first, std::int64_t last);

//! Observer that averages the wells with index in [first, last) (for the quasi-static check).
struct WindowAverage : Observer {
  std::int64_t first = 0, last = 0;
  double time = 0.0, int_sigma = 0.0;
  void on_well(const WellRecord& r) override {
    if (r.well >= first && r.well < last) {
      time += r.t_exit - r.t_entry;
      int_sigma += r.int_sigma;
    }
  }
};

//! sigma(t) at one rate: samples `samples` points over a drive displacement `strain` after
//! `transient_strain`.
std::vector<Sample> trace(const ModelParams& model, const SolverParams& solver, double rate, const TraceParams& p,
                          const core::RandomStream& landscape);

}  // namespace pt
