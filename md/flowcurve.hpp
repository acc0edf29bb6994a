// md/flowcurve.hpp -- the MD flow curve (the paper's figure lf0): stress against strain rate,
// each point sheared from the same packing until its steady window is measured well enough.
//
// A point: md::start_shear of the packing at gdot, then chunks of `check_strain`; after each
// chunk (once `strain_min` is reached) the stress samples are cut by MSER (core/steady_state.hpp:
// the start-up overshoot of an unaged packing is the transient) and the point ends when the
// window spans at least `window_min` of strain and its standard error is below `sem_target`
// times its mean, or at `strain_max` / `time_max` (then "converged": false). The velocity
// profile (mean v_x in `profile_bins` rows of y / L_y, per chunk) over the window's chunks gives
// the local strain rate across the gap and the band measures. With the logarithmic G there is
// no strict steady state: the drift between the window's halves says how far from one it is.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "aging/aging.hpp"
#include "md/engine.hpp"

namespace md {

struct FlowCurveSpec {
  std::vector<double> rates;      //!< strain rates, in the order given
  double check_strain = 0.25;     //!< strain between two looks at the window
  double strain_min = 1.0;        //!< no look before this strain
  double window_min = 0.5;        //!< the window spans at least this strain
  double sem_target = 0.01;       //!< stop when sem < sem_target * |mean|
  double strain_max = 4.0;        //!< stop at this strain at the latest ...
  double time_max = 2.0e4;        //!< ... or this time (the lowest rates)
  std::int64_t sample_every = 50; //!< steps between stress samples
  int profile_bins = 50;          //!< rows of the velocity profile
  double band_threshold = 0.5;    //!< a row slides when its local rate exceeds this times gdot
  void validate() const;
};

//! The band measures of a velocity profile (local rates r_k between neighbouring rows).
struct BandMeasures {
  double share = 1.0;   //!< participation (sum r+)^2 / (n sum r+^2): 1 for uniform flow, w/L_y for a band of width w
  double sliding = 1.0; //!< share of rows whose rate exceeds band_threshold * gdot
  double width = 0.0;   //!< share * L_y in mean disk diameters
  double centre = 0.0;  //!< y / L_y of the band (circular mean weighted by r+^2)
  double rate = 0.0;    //!< inner rate sum r+^2 / sum r+ (gdot for uniform flow, gdot / share in a band)
};

//! Local strain rates between neighbouring rows of a mean x-velocity profile u_k (rows of
//! height L_y / n, row k centred at (k + 1/2) L_y / n). Across the periodic boundary, between
//! the top row and the image of the bottom one, the image moves faster by gdot L_y (the
//! Lees-Edwards jump): r_{n-1} = (u_0 + gdot L_y - u_{n-1}) / (L_y / n).
std::vector<double> local_rates(const std::vector<double>& u, double rate, double ly);
BandMeasures band_measures(const std::vector<double>& local, double rate, double ly, double threshold,
                           double mean_diameter);

struct FlowCurvePoint {
  double rate = 0.0, v0 = 0.0;
  double sigma_mean = 0.0, sigma_std = 0.0, sigma_sem = 0.0;
  double strain_skipped = 0.0, strain_used = 0.0;
  double drift = 0.0, drift_sem = 0.0;  //!< second half's mean stress minus the first's
  bool converged = false;               //!< the sem target met (not stopped by a cap)
  double sigma_xy_diss = 0.0, p_xx = 0.0, p_yy = 0.0, l_y = 0.0, mean_g = 0.0;  //!< window means
  BandMeasures band;
  std::vector<double> profile;          //!< mean v_x per row over the window
  std::vector<double> local;            //!< local rates between rows
  std::int64_t steps = 0;
  double wall_seconds = 0.0;
  bool stopped = false;                 //!< ended early by the stop request (not a result)
  //! The samples: t, strain, sigma_xy, sigma_xy_diss, p_xx, p_yy, l_y, mean_g.
  std::vector<std::vector<double>> trace;
};

//! One point from a packing (positions, radii; velocities replaced by the flow). `stop` is
//! polled between chunks: true ends the point early (returned with `stopped` set; the caller
//! drops it). The engine runs on at most `threads` threads (0: core::threads()).
FlowCurvePoint flow_curve_point(const Particles& packing, const LeesEdwardsBox& box, const Params& params,
                                const aging::Aging& aging, double rate, const FlowCurveSpec& spec,
                                int threads, const std::function<bool()>& stop);

}  // namespace md

#include <filesystem>

namespace md {

//! A sweep over spec.rates with aging (params.v0) and, if `reference`, without (V0 = 0).
struct FlowCurveSweep {
  std::vector<FlowCurvePoint> aging, reference;  //!< in the order of spec.rates
  int points_run = 0;     //!< computed now
  int points_loaded = 0;  //!< finished before (an interrupted sweep run again)
  bool stopped = false;   //!< a stop request ended it; the unfinished points are not kept
};

//! Runs the sweep's points side by side (one a core, each engine on one thread, the costliest
//! first), each into its folder under points_dir: trace.csv, profile.csv and, written last,
//! point.json. A point whose point.json is there with the same parameters is read back instead
//! of run again, so an interrupted sweep resumes without redoing finished points.
FlowCurveSweep flow_curve_sweep(const Particles& packing, const LeesEdwardsBox& box, const Params& params,
                                const aging::Aging& aging, const FlowCurveSpec& spec, bool reference,
                                const std::filesystem::path& points_dir,
                                const std::function<void(const FlowCurvePoint&)>& point_done,
                                const std::function<bool()>& stop);

}  // namespace md
