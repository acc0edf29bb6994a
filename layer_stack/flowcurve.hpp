// layer_stack/flowcurve.hpp -- a rate sweep of the stack with the lever-rule prediction.
//
// Lever rule: a band of width delta slides at gdot_0 and the rest is stuck, so
//   delta / N = gdot / gdot_0;
// gdot_0 is read off a reference flow curve (stack.lever_reference): the single-interface
// (tier-1) curve, or the coupled stack's homogeneous curve (LeverReference). It is the rate on the
// curve's rising branch (above its minimum) where its stress equals the stack's plateau stress
// sigma_0 (the mean stack stress over the rates in the band regime); when sigma_0 lies below the
// curve's minimum (the band slides more easily than the reference), gdot_0 is the rate of the
// minimum: the slowest rate at which the reference slides steadily. The reference curve gets
// extra rates around its minimum and around the crossing of sigma_0 (FlowCurveParams::refine).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "compare/compare.hpp"
#include "core/rng.hpp"
#include "layer_stack/run.hpp"
#include "layer_stack/solvers.hpp"
#include "layer_stack/stack.hpp"

namespace layer_stack {

//! The flow curve that gives the lever rule's gdot_0 (stack.lever_reference).
//!   single   the single-interface (tier-1, N = 1) curve, averaged over the stack's landscapes;
//!   coupled  the homogeneous state of the coupled stack: stack.reference_layers interfaces with
//!            the stack's coupling, each on its own spring at gdot (DriveKind::parallel), so every
//!            interface slides with its neighbours at the imposed rate and no band can form.
enum class LeverReference { single, coupled };

struct FlowCurveParams {
  std::vector<double> rates;
  int single_rates = 24;
  double single_strain = 100.0;
  //! landscapes of the stack (layers 0..L-1) averaged in the single-interface curve; 0: all N,
  //! at most 256
  int single_landscapes = 0;
  //! extra rates of the reference curve around its minimum and around the crossing of sigma_0
  int refine = 16;
  LeverReference reference = LeverReference::single;
  int reference_layers = 32;  //!< coupled reference: interfaces of the parallel-driven stack
  //! false: every rate from the same fresh start, in parallel; true: one stack swept through the
  //! rates in the order given, each from the state of the last (a rate ramp; serial)
  bool continuation = false;
  void validate(const std::string& prefix = "stack.") const;
};

struct SinglePoint {
  double rate = 0.0, sigma_mean = 0.0, sigma_std = 0.0, sigma_sem = 0.0;
};

struct LeverRule {
  bool ok = false;
  double sigma_0 = 0.0;      //!< plateau stress of the band regime
  double gdot_0 = 0.0;       //!< rate of the reference curve's rising branch at sigma_0
  double gdot_min = 0.0;     //!< rate of the reference curve's minimum
  double sigma_min = 0.0;
  int band_points = 0;       //!< stack rates used for sigma_0
};

struct FlowCurveResult {
  std::vector<RunResult> points;     //!< per stack rate (no per-frame profiles)
  std::vector<SinglePoint> single;   //!< single-interface flow curve (tier 1, N = 1), by rate
  std::vector<SinglePoint> coupled;  //!< the coupled reference curve (empty unless asked for), by rate
  LeverRule lever;                   //!< from the chosen reference curve
  LeverRule lever_single;            //!< from the single-interface curve (the same as lever for single)
  double wall_seconds = 0.0;         //!< of the stack sweep alone
  double single_wall_seconds = 0.0;
};

//! The single-interface flow curve through tier 1's driver (pt::flow_curve, exact solver) with
//! the stack's interface parameters, pooled over the landscapes root.split(0..landscapes-1) (the
//! stack's layers 0..landscapes-1), `strain` wells each. `min_rate`/`min_sigma` (optional)
//! receive tier 1's estimate of the curve's minimum (pt::find_minimum; 0 if not reentrant).
std::vector<SinglePoint> single_interface_curve(const StackParams& stack, const std::vector<double>& rates,
                                                double strain, const core::RandomStream& root,
                                                double* min_rate = nullptr, double* min_sigma = nullptr,
                                                int landscapes = 1);
//! The coupled reference curve: run_stack of the stack with DriveKind::parallel and
//! min(N, layers) interfaces at each rate (the run parameters of the sweep), without the weak
//! zone (the homogeneous state).
std::vector<SinglePoint> coupled_interface_curve(const StackParams& stack, const SolverParams& solver,
                                                 const RunParams& run, const std::vector<double>& rates,
                                                 int layers, const core::RandomStream& root);
//! gdot_0 from the single curve and the stack points (see the header); min_rate / min_sigma:
//! the single curve's minimum if known (else the lowest point is used). A stack point counts as
//! band regime when its sliding layers (window_sliding) are at least one and at most
//! kBandMaxShare of the stack, in one band or several, and its largest stress drop is below a
//! tenth of its mean stress (no stick-slip). Nearly uniform sliding (a few layers stuck) is left
//! out: its sliding layers run faster than the band's, on the rising branch above the plateau.
inline constexpr double kBandMaxShare = compare::kBandMaxShare;
LeverRule lever_rule(const std::vector<SinglePoint>& single, const std::vector<RunResult>& stack, int layers,
                     double min_rate = 0.0, double min_sigma = 0.0);

FlowCurveResult flow_curve(const StackParams& stack, const SolverParams& solver, const RunParams& run,
                           const FlowCurveParams& sweep, const core::RandomStream& root,
                           const std::function<void()>& tick = {});

}  // namespace layer_stack
