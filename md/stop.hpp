// md/stop.hpp -- aftershocks (the paper's figure aftersh): drive until the deformation sits in
// a thin band, stop the drive (rate 0) and keep aging; the stress relaxes (the attraction of
// every contact grows as ln t) with abrupt drops on top, the aftershocks. The control: the same
// rest from the same state with aging frozen, which shows none.
//
// Schedule: the band (`band_strain` at `band_rate`), the drive (`drive_strain` at `drive_rate`),
// both in windows of `window` strain so that the band is measured as in md heal
// (md/slow_drive.hpp), then the rest (`rest_time` at rate 0; aging frozen in the control). A
// slow drive below gdot* (stick-slip) leaves the band stuck at the stop, so that the state can
// hold its stress without aging; a stop from steady sliding relaxes with or without aging. The paper takes alpha = 0.8 here (a wider aging zone, so that
// more contacts feel the aging and a small sample gives aftershocks).
#pragma once

#include <cstdint>

#include "md/schedule.hpp"

namespace md {

struct StopSpec {
  double band_rate = 0.005;    //!< a first drive that makes a band
  double band_strain = 0.0;    //!< its strain (0: none, the --from state as it is)
  double drive_rate = 5e-4;    //!< the drive before the stop
  double drive_strain = 1.0;
  double window = 0.05;
  double rest_time = 5000.0;
  std::int64_t frame_every = 500;  //!< steps between position frames during the rest (0: none)
  int bins = 50;
  double band_threshold = 0.5;
  void validate() const;
};

//! The band's windows ("band"), the drive's ("drive"), then "rest" at rate 0 (aging frozen if
//! `frozen`).
Schedule stop_schedule(const StopSpec& spec, bool frozen);

}  // namespace md
