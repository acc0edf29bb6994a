// md/schedule.hpp -- a shear run as a sequence of segments, each with its imposed rate, its
// length (a strain or a time) and aging running or frozen.
//
// The protocols are schedules: `md shear` is one segment; `md ratestep` a warm-up and then the
// two rates alternated; `md stop` a drive and then a rest at rate 0 (the control: the same rest
// with aging frozen); `md heal` and `md stickslip` a preparation at one rate and the run at
// another. Steps count from the start of the schedule; segment k covers the steps
// [end_{k-1}, end_k). At a segment's first step the engine's rate is set (the Lees-Edwards
// velocity jump changes at once; the disks' velocities are left as they are, as when a plate's
// speed is changed) and aging is frozen or released. Each segment ends with a checkpoint, just
// after the observer's segment_done, so an interrupted schedule resumes at a segment boundary
// or at its last periodic checkpoint.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "md/protocols.hpp"

namespace md {

struct Segment {
  std::string label;          //!< what the segment is ("warmup", "high", "low", "drive", "rest", ...)
  double rate = 0.0;          //!< imposed strain rate (0: the drive stopped)
  double strain = 0.0;        //!< length as a strain (needs rate > 0), used when time <= 0
  double time = 0.0;          //!< length as a time, if > 0
  bool aging_frozen = false;  //!< contact clocks stopped during the segment
};

using Schedule = std::vector<Segment>;

//! Steps of one segment: llround(time / dt) if time > 0, else llround(strain / (rate dt)), as
//! md::target_steps. Throws core::Error if the segment has no length (strain with rate 0).
std::int64_t segment_steps(const Segment& s, double dt);
//! The step at which each segment ends (cumulative sums of segment_steps).
std::vector<std::int64_t> segment_ends(const Schedule& s, double dt);
//! Index of the segment that the step `step` (the next to run) belongs to; s.size() at the end.
std::size_t segment_at(const Schedule& s, double dt, std::int64_t step);

//! Runs the schedule from e.step_count() to its end with the output intervals of `io` (its
//! strain and time are ignored): each segment as one md::run_shear with the segment's rate and
//! aging (`aging` with frozen set as the segment says), observers called as there. A segment of
//! zero steps is skipped. Returns stopped on a stop request (after the checkpoint).
ShearEnd run_schedule(Engine& e, const Schedule& s, const ShearSpec& io, const aging::Aging& aging,
                      ShearObserver& obs);

}  // namespace md
