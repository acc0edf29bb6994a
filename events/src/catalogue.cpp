// events/src/catalogue.cpp -- the streaming stress-drop detector.
#include "events/catalogue.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "core/validate.hpp"

namespace events {

void DetectorParams::validate() const {
  core::require(std::isfinite(threshold) && threshold > 0, "threshold", threshold, "must be > 0");
  core::require(std::isfinite(step) && step >= 0, "step", step, "must be >= 0");
  core::require(std::isfinite(baseline), "baseline", baseline, "must be finite");
  core::require(gap >= 0, "gap", gap, "must be >= 0");
  core::require(std::isfinite(system_size) && system_size > 0, "system_size", system_size, "must be > 0");
}

void CatalogueSpec::validate() const {
  core::require(std::isfinite(k) && k > 0, "events.k", k, "must be > 0");
  core::require(std::isfinite(step_k) && step_k >= 0 && step_k <= k, "events.step_k", step_k,
                "must be in [0, events.k]");
  core::require(std::isfinite(min_drop) && min_drop >= 0, "events.min_drop", min_drop, "must be >= 0");
  core::require(gap >= 0 && gap <= 1000000, "events.gap", gap, "must be in [0, 1e6]");
  core::require(std::isfinite(system_size) && system_size > 0, "events.system_size", system_size, "must be > 0");
}

DetectorParams detector_params(const CatalogueSpec& spec, const NoiseFloor& floor) {
  spec.validate();
  DetectorParams p;
  p.threshold = std::max(spec.k * floor.floor, spec.min_drop);
  p.step = spec.step_k * floor.floor;
  p.baseline = floor.baseline;
  p.gap = spec.gap;
  p.system_size = spec.system_size;
  if (!(p.threshold > 0))
    throw core::Error("the measured noise floor is 0 (a noiseless or constant trace) and events.min_drop = 0: "
                      "set events.min_drop > 0");
  p.validate();
  return p;
}

EventDetector::EventDetector(const DetectorParams& params) : p_(params) { p_.validate(); }

void EventDetector::add(const Sample& s) {
  const std::uint64_t i = n_++;
  if (i == 0) {
    last_ = s;
    return;
  }
  const double e = (s.sigma - last_.sigma) - p_.baseline;
  if (!in_run_) {
    if (e < -p_.step) {  // a clear decrease: a run starts at the previous sample
      in_run_ = true;
      calm_ = 0;
      start_ = last_;
      start_n_ = i - 1;
      low_ = s;
      low_n_ = i;
      act_peak_ = -std::numeric_limits<double>::infinity();
      if (!std::isnan(last_.activity)) act_peak_ = last_.activity;
      if (!std::isnan(s.activity)) act_peak_ = std::max(act_peak_, s.activity);
      act_pending_ = -std::numeric_limits<double>::infinity();
      has_pending_ = false;
    }
  } else if (e > p_.step) {  // a clear rise ends the run; this sample is not part of it
    close(false);
  } else if (s.sigma >= start_.sigma && e >= -p_.step && start_.sigma - low_.sigma < p_.threshold) {
    // Back above where it began: nothing dropped yet, the run starts again from here.
    start_ = s;
    start_n_ = i;
    low_ = s;
    low_n_ = i;
    calm_ = 0;
    has_pending_ = false;
    act_peak_ = std::isnan(s.activity) ? -std::numeric_limits<double>::infinity() : s.activity;
    act_pending_ = -std::numeric_limits<double>::infinity();
  } else {
    // Calm samples are held apart until a clear decrease confirms them as part of the run.
    if (!std::isnan(s.activity)) act_pending_ = std::max(act_pending_, s.activity);
    if (!has_pending_ || s.sigma < pending_.sigma) {
      pending_ = s;
      pending_n_ = i;
      has_pending_ = true;
    }
    if (e < -p_.step) {
      calm_ = 0;
      if (pending_.sigma < low_.sigma) {
        low_ = pending_;
        low_n_ = pending_n_;
      }
      act_peak_ = std::max(act_peak_, act_pending_);
      act_pending_ = -std::numeric_limits<double>::infinity();
      has_pending_ = false;
    } else if (++calm_ > p_.gap) {
      close(false);
    }
  }
  last_ = s;
}

void EventDetector::finish() {
  if (in_run_) close(true);
}

void EventDetector::close(bool truncated) {
  in_run_ = false;
  const double drop = start_.sigma - low_.sigma;
  if (!(drop >= p_.threshold)) return;
  Event ev;
  ev.index = events_.size();
  ev.t_start = start_.t;
  ev.t_end = low_.t;
  ev.duration = low_.t - start_.t;
  ev.sigma_start = start_.sigma;
  ev.sigma_end = low_.sigma;
  ev.drop = drop;
  ev.size = drop * p_.system_size;
  ev.sample_start = start_n_;
  ev.sample_end = low_n_;
  ev.step_start = start_.step;
  ev.step_end = low_.step;
  if (std::isfinite(act_peak_)) ev.activity_peak = act_peak_;
  ev.truncated = truncated;
  events_.push_back(ev);
}

std::vector<Event> detect(const std::vector<Sample>& trace, const DetectorParams& params) {
  EventDetector d(params);
  for (const auto& s : trace) d.add(s);
  d.finish();
  return d.events();
}

Catalogue catalogue(const std::vector<Sample>& trace, const CatalogueSpec& spec) {
  NoiseFloorMeter m;
  for (const auto& s : trace) m.add(s.sigma);
  Catalogue c;
  c.floor = m.result();
  c.params = detector_params(spec, c.floor);
  c.events = detect(trace, c.params);
  return c;
}

}  // namespace events
