// md/src/schedule.cpp -- see md/schedule.hpp.
#include "md/schedule.hpp"

#include <cmath>

#include "core/error.hpp"

namespace md {

std::int64_t segment_steps(const Segment& s, double dt) {
  if (s.time > 0.0) return std::llround(s.time / dt);
  if (s.strain <= 0.0) return 0;
  if (s.rate <= 0.0)
    throw core::Error("md: segment \"" + s.label + "\" has a strain but rate 0 (give its length as a time)");
  return std::llround(s.strain / (s.rate * dt));
}

std::vector<std::int64_t> segment_ends(const Schedule& s, double dt) {
  std::vector<std::int64_t> ends;
  std::int64_t at = 0;
  for (const auto& seg : s) ends.push_back(at += segment_steps(seg, dt));
  return ends;
}

std::size_t segment_at(const Schedule& s, double dt, std::int64_t step) {
  const auto ends = segment_ends(s, dt);
  std::size_t k = 0;
  while (k < ends.size() && step >= ends[k]) ++k;
  return k;
}

namespace {
// Forwards to the caller's observer; at the segment's last step, segment_done comes just before
// the checkpoint there, so what it adds is written with that checkpoint.
struct SegmentObserver : ShearObserver {
  ShearObserver& obs;
  std::size_t k;
  std::int64_t end;
  SegmentObserver(ShearObserver& o, std::size_t seg, std::int64_t end_step) : obs(o), k(seg), end(end_step) {}
  void sample(const Engine& e, const Analysis& a) override { obs.sample(e, a); }
  void snapshot(const Engine& e) override { obs.snapshot(e); }
  void checkpoint(const Engine& e, const std::string& state) override {
    if (e.step_count() == end) obs.segment_done(e, k);
    obs.checkpoint(e, state);
  }
  void unstable(const std::string& last_good_state) override { obs.unstable(last_good_state); }
};
}  // namespace

ShearEnd run_schedule(Engine& e, const Schedule& s, const ShearSpec& io, const aging::Aging& aging,
                      ShearObserver& obs) {
  const double dt = e.params().dt;
  const auto ends = segment_ends(s, dt);
  for (std::size_t k = segment_at(s, dt, e.step_count()); k < s.size(); ++k) {
    if (ends[k] <= e.step_count()) continue;  // a segment of zero steps
    const Segment& seg = s[k];
    if (e.box().rate != seg.rate) e.set_rate(seg.rate);
    aging::Aging a = aging;
    a.frozen = aging.frozen || seg.aging_frozen;
    e.set_aging(a);
    ShearSpec spec = io;
    spec.strain = 0.0;
    spec.time = double(ends[k]) * dt;  // target_steps gives llround(time / dt) = ends[k]
    SegmentObserver seg_obs(obs, k, ends[k]);
    if (run_shear(e, spec, seg_obs) == ShearEnd::stopped) return ShearEnd::stopped;
  }
  return ShearEnd::done;
}

}  // namespace md
