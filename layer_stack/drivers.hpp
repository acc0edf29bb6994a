// layer_stack/drivers.hpp -- the stack's protocols: a run at one rate, a flow-curve sweep with
// the lever-rule prediction, and the stop-driving (aftershock) protocol.
//
// Observables after a transient, at imposed rate gdot (per layer):
//   sigma_mean, sigma_std = sqrt(<sigma^2> - <sigma>^2), sigma_sem (block means)   from samples
//   slip-rate profile r_i = (x_i(t2) - x_i(t1)) / (t2 - t1)  per frame and over the whole run
//   band (band.hpp) per window of frames and for the whole run.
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

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "layer_stack/band.hpp"
#include "layer_stack/solvers.hpp"
#include "layer_stack/stack.hpp"

namespace core {
class Config;
}

namespace layer_stack {

struct RunParams {
  double rate = 0.01;
  double strain = 40.0;            //!< gdot t averaged after the transient
  double transient_strain = 10.0;
  int samples = 4000;
  int frames = 200;
  int band_window = 10;
  double band_threshold = 0.5;
  int blocks = 16;
  bool keep_profile = true;        //!< store the per-frame profiles (run) or not (sweeps)
  void validate(const std::string& prefix = "stack.") const;
};

struct RunResult {
  double rate = 0.0;
  std::vector<double> t, sigma;                //!< stress samples
  std::vector<double> frame_t;                 //!< frame ends
  std::vector<std::vector<double>> profile;    //!< per frame: slip rate of each layer
  std::vector<Band> frame_bands;               //!< per frame: band of the last band_window frames
  std::vector<double> mean_profile;            //!< slip rate of each layer over the whole window
  Band band;                                   //!< band of mean_profile
  //! Averages over the frames of the band of each window (band_window frames): the band as
  //! it is at each moment, even when it moves (width, rate, sliding, clusters as in Band).
  double window_width = 0.0, window_rate = 0.0, window_sliding = 0.0, window_clusters = 0.0;
  double sigma_mean = 0.0, sigma_std = 0.0, sigma_sem = 0.0;
  double drop_max = 0.0;                       //!< largest stress drop (monotone descent of the samples)
  std::int64_t crossings = 0;                  //!< crossings after the transient
  std::int64_t crossings_total = 0;
  SolverStats stats;
  double cpu_seconds = 0.0;
};

//! Drives the stack at p.rate and measures (see the header).
RunResult run_stack(const StackParams& stack, const SolverParams& solver, const RunParams& p,
                    const core::RandomStream& root);

//! Goes on from the integrator's current state: sets the drive rate to p.rate (if it differs),
//! skips p.transient_strain, then measures over p.strain.
RunResult continue_run(Integrator& integ, const RunParams& p);

//! Mean, std and block-mean sem of samples.
void sample_statistics(const std::vector<double>& v, int blocks, double& mean, double& std, double& sem);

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
inline constexpr double kBandMaxShare = 0.9;
LeverRule lever_rule(const std::vector<SinglePoint>& single, const std::vector<RunResult>& stack, int layers,
                     double min_rate = 0.0, double min_sigma = 0.0);

FlowCurveResult flow_curve(const StackParams& stack, const SolverParams& solver, const RunParams& run,
                           const FlowCurveParams& sweep, const core::RandomStream& root,
                           const std::function<void()>& tick = {});

struct StopParams {
  double rate = 0.01;
  double drive_strain = 30.0;
  double wait = 2000.0;
  double event_gap = 5.0;
  double rest_rate = 1e-4;     //!< the stack is at rest when every slip rate is below this
  double aftershock_drop = 0.005;  //!< smallest abrupt stress drop counted as an aftershock
  int samples = 2000;
  int frames = 200;
  void validate(const std::string& prefix = "stack.") const;
};

//! One slip event after the stop: crossings closer than event_gap in time (events_*.csv), or one
//! aftershock: an abrupt drop of the held stress (aftershocks_*.csv; crossings counts those in it).
struct SlipEvent {
  double t_start = 0.0, t_end = 0.0;   //!< times since the stop
  int crossings = 0, layers = 0, first_layer = 0;
  double sigma_start = 0.0, sigma_end = 0.0;
  double drop = 0.0;                   //!< sigma_start - (lowest sampled sigma during the event, or sigma_end)
  double rate_before = 0.0;            //!< largest slip rate sampled in the event_gap before it
  double margin_before = 0.0;          //!< smallest static margin sampled in the event_gap before it
  double rate_max = 0.0;               //!< aftershocks: the largest slip rate sampled during the drop
  bool aftershock = false;             //!< crossings: inside an aftershock's drop
};

struct StopResult {
  bool frozen = false;
  double t_stop = 0.0;
  std::vector<double> t, sigma;               //!< samples over the wait (t since the stop)
  std::vector<double> frame_t;
  std::vector<std::vector<double>> profile;   //!< slip rates per frame over the wait
  std::vector<double> max_rate;               //!< largest |dx_i/dt| at each sample
  std::vector<double> margin;                 //!< static_margin at each sample
  SlipEvent relaxation;                       //!< the slips that run out the drive's motion (crossings, last time)
  double t_rest = -1.0;                       //!< first sample at rest (rates < rest_rate, margin > 1); -1: never
  std::vector<SlipEvent> events;              //!< aftershocks: abrupt stress drops after t_rest
  std::vector<SlipEvent> all_events;          //!< every group of crossings after the stop
  Band band_at_stop;                          //!< band of the last fifth of the drive
};

//! Static stability of the stack at t with its current wells and depths: the equilibrium stress
//! sigma_eq = (k0/N)(U - sum c_i) / (1 + (k0/N) sum 1/(2 G_i)) and min_i G_i Delta_i / |sigma_eq|.
//! Above 1 every layer holds sigma_eq inside its well; aging changes G and can bring it below 1.
double static_margin(const LayerStack& model, double t);

//! Drives at p.rate to strain p.drive_strain, stops the drive (gdot = 0, U held) and waits
//! p.wait with aging on (freeze = false) or with every clock stopped at the stop (freeze = true).
StopResult stop_protocol(const StackParams& stack, const SolverParams& solver, const StopParams& p,
                         double band_threshold, bool freeze, const core::RandomStream& root);

SolverParams solver_from_config(const core::Config& cfg);
RunParams run_from_config(const core::Config& cfg);
FlowCurveParams flowcurve_from_config(const core::Config& cfg);
StopParams stop_from_config(const core::Config& cfg);

}  // namespace layer_stack
