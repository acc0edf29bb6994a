// md/slow_drive.hpp -- a band made at one rate, then driven at a slower one, with the band
// measured window by window: the paper's foto3 (stick-slip in a thin band at gdot = 5e-4) and
// foto3_tanh (a band that heals at gdot = 5e-5), the commands `md stickslip` and `md heal`.
//
// Schedule: `band_strain` at `band_rate` (the band forms and ages; 0: the --from state is the
// banded one), then `strain` at `rate`; both cut into windows of `window` strain, each a
// segment (so each window ends with a checkpoint and an interrupted run resumes at a window's
// edge). Per window (md::BandWindows): the velocity profile of the window's samples across the
// gap (md::VelocityProfile, `bins` rows), its local rates and md::band_measures (band_share: 1
// for uniform flow, the band's share of L_y otherwise: the localisation index), and, from the
// state at the window's end, the mean G_tot of the disks in the band's core against the rest
// (md::band_core, md::band_age).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "md/flowcurve.hpp"
#include "md/profile.hpp"
#include "md/schedule.hpp"

namespace md {

struct SlowDriveSpec {
  double band_rate = 0.005;   //!< the rate that makes the band
  double band_strain = 1.5;   //!< its strain (0: start from the state as it is)
  double rate = 5e-5;         //!< the slow drive
  double strain = 0.3;        //!< its strain
  double window = 0.02;       //!< strain of each window (the paper's foto2 window)
  int bins = 50;              //!< rows of the profile
  double band_threshold = 0.5;
  //! Throws core::Error naming `section`.key of the first invalid value.
  void validate(const std::string& section) const;
};

//! The band's windows (label "band"), then the slow drive's (label "drive").
Schedule slow_drive_schedule(const SlowDriveSpec& spec);
//! Appends `strain` at `rate` to s as segments of `window` strain (the last one shorter).
void append_windows(Schedule& s, const std::string& label, double rate, double strain, double window);

struct BandWindow {
  std::size_t segment = 0;
  std::string label;
  double rate = 0.0;
  std::int64_t step_start = 0, step_end = 0;
  double t_start = 0.0, t_end = 0.0, strain_start = 0.0, strain_end = 0.0;
  std::size_t samples = 0;      //!< profile samples in the window (fewer after a resume inside it)
  BandMeasures band;
  //! The same over every window since the first of this label's run of windows (the band
  //! stage, the drive): the displacement profile accumulated so far, which the tracer lines show
  //! (a window's own profile cannot tell elastic loading, uniform while the band is stuck, from
  //! uniform flow; the accumulated one shows where the slips went).
  BandMeasures cumulative;
  double g_inside = 0.0, g_outside = 0.0, g_ratio = 0.0;  //!< mean G_tot in the band's core / outside
  std::vector<double> local;    //!< local rates between rows
};

//! Accumulates the profile at each sample; at each segment's end hands the window to `done`
//! (segments at rate 0, a stopped drive, give no window).
class BandWindows : public ShearObserver {
 public:
  BandWindows(const Schedule& s, double dt, int bins, double threshold, std::function<void(const BandWindow&)> done);
  void sample(const Engine& e, const Analysis& a) override;
  void segment_done(const Engine& e, std::size_t k) override;

 private:
  const Schedule& schedule_;
  std::vector<std::int64_t> ends_;
  double threshold_;
  VelocityProfile profile_, cumulative_;
  double t0_ = -1.0, strain0_ = 0.0;
  std::int64_t step0_ = 0;
  std::function<void(const BandWindow&)> done_;
};

}  // namespace md
