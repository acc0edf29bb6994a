// md/src/slow_drive.cpp -- see md/slow_drive.hpp.
#include "md/slow_drive.hpp"

#include <cmath>

#include "core/validate.hpp"
#include "md/io.hpp"
#include "md/ratemap.hpp"

namespace md {

void SlowDriveSpec::validate(const std::string& sec) const {
  core::require(band_rate > 0.0, sec + ".band_rate", band_rate, "must be > 0");
  core::require(band_strain >= 0.0, sec + ".band_strain", band_strain, "must be >= 0");
  core::require(rate > 0.0, sec + ".rate", rate, "must be > 0 (a stopped drive is md stop)");
  core::require(strain > 0.0, sec + ".strain", strain, "must be > 0");
  core::require(window > 0.0, sec + ".window", window, "must be > 0");
  core::require(window <= strain, sec + ".window", window, "must be <= " + sec + ".strain (a window longer than the run)");
  core::require(bins >= 4, sec + ".bins", double(bins), "must be >= 4");
  core::require(band_threshold > 0.0, sec + ".band_threshold", band_threshold, "must be > 0");
}

void append_windows(Schedule& s, const std::string& label, double rate, double strain, double window) {
  const auto n = static_cast<long>(std::ceil(strain / window - 1e-9));
  for (long k = 0; k < n; ++k) s.push_back({label, rate, std::min(window, strain - double(k) * window), 0.0, false});
}

Schedule slow_drive_schedule(const SlowDriveSpec& spec) {
  Schedule s;
  append_windows(s, "band", spec.band_rate, spec.band_strain, spec.window);
  append_windows(s, "drive", spec.rate, spec.strain, spec.window);
  return s;
}

BandWindows::BandWindows(const Schedule& s, double dt, int bins, double threshold,
                         std::function<void(const BandWindow&)> done)
    : schedule_(s), ends_(segment_ends(s, dt)), threshold_(threshold), profile_(std::size_t(bins)),
      cumulative_(std::size_t(bins)), done_(std::move(done)) {}

void BandWindows::sample(const Engine& e, const Analysis&) {
  if (t0_ < 0.0) t0_ = e.time(), strain0_ = e.strain(), step0_ = e.step_count();
  // the sample at a window's first step closes the window before (taken there): not this one's
  if (e.step_count() == step0_ && profile_.samples() > 0) return;
  profile_.add(e.particles(), e.box().ly);
}

void BandWindows::segment_done(const Engine& e, std::size_t k) {
  if (schedule_[k].rate <= 0.0) {
    profile_.clear();
    t0_ = e.time(), strain0_ = e.strain(), step0_ = e.step_count();
    return;
  }
  BandWindow w;
  w.segment = k;
  w.label = schedule_[k].label;
  w.rate = schedule_[k].rate;
  w.step_start = k ? ends_[k - 1] : 0;
  w.step_end = e.step_count();
  w.t_start = t0_ < 0.0 ? e.time() : t0_;
  w.strain_start = t0_ < 0.0 ? e.strain() : strain0_;
  w.t_end = e.time(), w.strain_end = e.strain();
  w.samples = profile_.samples();
  const double ly = e.box().ly;
  double mean_d = 0.0;
  for (double r : e.particles().radius) mean_d += 2.0 * r / double(e.particles().size());
  w.local = local_rates(profile_.mean(), w.rate, ly);
  w.band = band_measures(w.local, w.rate, ly, threshold_, mean_d);
  if (k == 0 || schedule_[k - 1].label != schedule_[k].label || schedule_[k - 1].rate != schedule_[k].rate)
    cumulative_.clear();
  cumulative_.add(profile_);
  w.cumulative = band_measures(local_rates(cumulative_.mean(), w.rate, ly), w.rate, ly, threshold_, mean_d);
  Snapshot s;
  s.particles = e.particles();
  s.box = e.box();
  s.g_tot = e.analyze(true).g_tot;
  const BandAge age = band_age(s, band_core(w.local, w.rate, threshold_));
  w.g_inside = age.g_inside, w.g_outside = age.g_outside, w.g_ratio = age.ratio;
  done_(w);
  profile_.clear();
  t0_ = e.time(), strain0_ = e.strain(), step0_ = e.step_count();
}

}  // namespace md
