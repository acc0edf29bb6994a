// events/catalogue.hpp -- the catalogue of stress drops of a trace, detected as it streams by.
//
// An event is a run of clearly decreasing stress whose total drop reaches a threshold. With the
// increments d_i = sigma_i - sigma_{i-1}, the baseline b (the typical increment) and the step
// tolerance h (both from the measured noise floor, see noise_floor.hpp):
//   - an increment is a clear decrease if d_i - b < -h, a clear rise if d_i - b > h, else calm;
//   - a run starts at the sample before a clear decrease, and goes on through clear decreases
//     and up to `gap` calm increments in a row (the small upward noise it allows); a clear rise,
//     or gap + 1 calm increments in a row, ends it at its last clear decrease (calm samples
//     after that one are not part of it); a calm sample at or above the run's start, while the
//     run has not yet dropped by the threshold, moves the start there (the start is the last high sample);
//   - the run's end is its lowest sample; its drop is sigma_start - sigma_end, and it is an
//     event when drop >= threshold (both in stress units). The activity peak is taken over the
//     run, from its start to its last clear decrease.
// A smooth decay whose decrease per sample stays below h (less the noise) never makes a clear
// decrease on its own, so it gives no events; an abrupt drop on top of it does.
//
// Memory: the detector keeps the current run (a few numbers) and the events, nothing per row.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "events/noise_floor.hpp"

namespace events {

//! One row of a trace: time, stress, and optionally an activity (a kinetic energy, the largest
//! slip rate: NaN when none) and the simulation's step number (-1 when none).
struct Sample {
  double t = 0.0;
  double sigma = 0.0;
  double activity = std::numeric_limits<double>::quiet_NaN();
  std::int64_t step = -1;
};

//! One stress drop.
struct Event {
  std::size_t index = 0;          //!< 0, 1, ... in the order of the trace
  double t_start = 0.0;           //!< time of the last sample before the drop
  double t_end = 0.0;             //!< time of the drop's lowest sample
  double duration = 0.0;          //!< t_end - t_start
  double sigma_start = 0.0;       //!< stress at t_start
  double sigma_end = 0.0;         //!< stress at t_end
  double drop = 0.0;              //!< sigma_start - sigma_end (> 0)
  double size = 0.0;              //!< drop * system_size (a moment-like size)
  std::uint64_t sample_start = 0; //!< sample number (0-based, in the order fed) of the start
  std::uint64_t sample_end = 0;   //!< sample number of the end
  std::int64_t step_start = -1;   //!< the samples' step numbers (-1 when the trace has none)
  std::int64_t step_end = -1;
  double activity_peak = std::numeric_limits<double>::quiet_NaN();  //!< largest activity over the run (NaN: none)
  bool truncated = false;         //!< still dropping when the trace ended
};

//! The detector's thresholds in stress units (see the file comment). Validated by validate().
struct DetectorParams {
  double threshold = 1.0;    //!< smallest drop that is an event, > 0
  double step = 0.0;         //!< h: how far an increment must be from the baseline to count, >= 0
  double baseline = 0.0;     //!< b: the typical increment, finite
  int gap = 2;               //!< calm increments in a row allowed inside a run, >= 0
  double system_size = 1.0;  //!< size = drop * system_size, > 0
  //! Throws core::Error naming the field unless every field is in range.
  void validate() const;
};

//! What to detect, in units of the measured floor: the `[events]` keys (config.hpp).
struct CatalogueSpec {
  double k = 5.0;            //!< threshold = max(k floor, min_drop), > 0
  double step_k = 2.0;       //!< h = step_k floor, in [0, k]
  double min_drop = 0.0;     //!< an absolute smallest drop, >= 0
  int gap = 2;               //!< as DetectorParams::gap, >= 0
  double system_size = 1.0;  //!< as DetectorParams::system_size, > 0
  //! Throws core::Error naming the key (events.k, ...) unless every field is in range.
  void validate() const;
};

//! The thresholds of a spec over a measured floor: threshold = max(k floor, min_drop),
//! step = step_k floor, baseline = the floor's baseline. Throws core::Error if the threshold is
//! 0 (a noiseless trace with min_drop = 0).
DetectorParams detector_params(const CatalogueSpec& spec, const NoiseFloor& floor);

//! Streams samples one by one and collects the stress drops (fixed thresholds).
class EventDetector {
 public:
  explicit EventDetector(const DetectorParams& params);  //!< validates params
  //! Takes the next sample.
  void add(const Sample& s);
  //! Ends the trace: a run still open becomes an event (truncated) if its drop is enough.
  void finish();
  //! The events found so far.
  const std::vector<Event>& events() const { return events_; }
  //! Samples taken so far.
  std::uint64_t samples() const { return n_; }
  const DetectorParams& params() const { return p_; }

 private:
  void close(bool truncated);

  DetectorParams p_;
  std::vector<Event> events_;
  std::uint64_t n_ = 0;
  Sample last_;
  bool in_run_ = false;
  int calm_ = 0;
  Sample start_, low_, pending_;  // pending: the lowest calm sample since the last clear decrease
  std::uint64_t start_n_ = 0, low_n_ = 0, pending_n_ = 0;
  bool has_pending_ = false;
  double act_peak_ = -std::numeric_limits<double>::infinity();     // up to the last clear decrease
  double act_pending_ = -std::numeric_limits<double>::infinity();  // since it
};

//! The events of a trace held in memory with fixed thresholds (the same as streaming it).
std::vector<Event> detect(const std::vector<Sample>& trace, const DetectorParams& params);

//! A trace's floor, the thresholds derived from it and its events.
struct Catalogue {
  NoiseFloor floor;
  DetectorParams params;
  std::vector<Event> events;
};

//! Two passes over a trace in memory: measure its noise floor, then detect with the spec's
//! thresholds over that floor.
Catalogue catalogue(const std::vector<Sample>& trace, const CatalogueSpec& spec);

}  // namespace events
