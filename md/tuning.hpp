// md/tuning.hpp -- process-wide performance knobs of the MD engine, for tests and benchmarks.
//
// Neither changes a result (the same bits for any value); they change only how the work of a
// force pass is arranged. Not part of the engine's interface (md/engine.hpp): a tool has no
// reason to set them. Tests set them through the scoped guards, which restore the previous
// value even when an assertion ends the test early.
#pragma once

#include <cstddef>

namespace md {

//! From this many particles on, the force pass adds each pair force to its partner's sum while
//! the pair's batch is in cache (a gain once the state outgrows the cache: 1.11-1.24 times on
//! one core at N = 9000-30000 here), below it the partners' sums are gathered from per-entry
//! forces afterwards (faster while everything is in cache). Default 8192; 0 always scatters.
void set_scatter_threshold(std::size_t n);
std::size_t scatter_threshold();

//! On two threads, thread 1 starts at block first_of_thread1 (of 256 particles, at most the
//! number of blocks) in every pass; 0 or the number of blocks leaves one thread nothing to do
//! but the signals. Negative (the default): Engine::run balances the split from the threads'
//! measured work.
void set_thread_split(std::ptrdiff_t first_of_thread1);
std::ptrdiff_t thread_split();

//! Sets the scatter threshold for its lifetime.
class ScopedScatterThreshold {
 public:
  explicit ScopedScatterThreshold(std::size_t n) : keep_(scatter_threshold()) { set_scatter_threshold(n); }
  ~ScopedScatterThreshold() { set_scatter_threshold(keep_); }
  ScopedScatterThreshold(const ScopedScatterThreshold&) = delete;
  ScopedScatterThreshold& operator=(const ScopedScatterThreshold&) = delete;

 private:
  std::size_t keep_;
};

//! Sets the two-thread split for its lifetime.
class ScopedThreadSplit {
 public:
  explicit ScopedThreadSplit(std::ptrdiff_t first) : keep_(thread_split()) { set_thread_split(first); }
  ~ScopedThreadSplit() { set_thread_split(keep_); }
  ScopedThreadSplit(const ScopedThreadSplit&) = delete;
  ScopedThreadSplit& operator=(const ScopedThreadSplit&) = delete;

 private:
  std::ptrdiff_t keep_;
};

}  // namespace md
