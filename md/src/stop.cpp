// md/src/stop.cpp -- see md/stop.hpp.
#include "md/stop.hpp"

#include "core/validate.hpp"
#include "md/slow_drive.hpp"

namespace md {

void StopSpec::validate() const {
  core::require(band_rate > 0.0, "stop.band_rate", band_rate, "must be > 0");
  core::require(band_strain >= 0.0, "stop.band_strain", band_strain, "must be >= 0");
  core::require(drive_rate > 0.0, "stop.drive_rate", drive_rate, "must be > 0");
  core::require(drive_strain > 0.0, "stop.drive_strain", drive_strain, "must be > 0 (the band is made by the drive)");
  core::require(window > 0.0 && window <= drive_strain, "stop.window", window, "must be in (0, stop.drive_strain]");
  core::require(rest_time > 0.0, "stop.rest_time", rest_time, "must be > 0");
  core::require(frame_every >= 0, "stop.frame_every", double(frame_every), "must be >= 0");
  core::require(bins >= 4, "stop.bins", double(bins), "must be >= 4");
  core::require(band_threshold > 0.0, "stop.band_threshold", band_threshold, "must be > 0");
}

Schedule stop_schedule(const StopSpec& spec, bool frozen) {
  Schedule s;
  append_windows(s, "band", spec.band_rate, spec.band_strain, spec.window);
  append_windows(s, "drive", spec.drive_rate, spec.drive_strain, spec.window);
  s.push_back({"rest", 0.0, 0.0, spec.rest_time, frozen});
  return s;
}

}  // namespace md
