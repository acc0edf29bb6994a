// md/src/internal.hpp -- what the engine's source files share (not a public header).
//
// The block size of the deterministic reductions, the list's open-contact marker, the thread
// count of a loop, the thread's place in a team and the even split of blocks between threads,
// the process-wide tuning knobs (md/tuning.hpp sets them) and the number format of messages.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/threads.hpp"
#include "md/engine.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace md {
namespace detail {

// Fixed block size of the deterministic reductions: each block is summed in index order and
// blocks are summed in block order, whatever the thread count.
inline constexpr std::size_t kBlock = 256;
// longest neighbour row (the force pass buffers whole rows)
inline constexpr std::int32_t kMaxRow = 512;
// formed_ value of a list entry that is not in contact
inline constexpr double kOpen = std::numeric_limits<double>::infinity();

// Threads for a loop over n particles: small systems run on one thread (a fork/join per loop
// costs more than it saves, badly so when the cores are shared). Results do not depend on it.
inline constexpr std::size_t kParallelMin = 2048;
// The pair pass scatters the pair forces into their partners' sums from this size on (see
// force_range and set_scatter_threshold). Measured on one core of the 2-vCPU EPYC VM, scatter
// against the gather from per-entry forces: 0.945 at N = 3000, 0.95 at 6000 (where the whole
// state still sits in cache), 1.12 at 9000, 1.24 at 12000, 1.13 at 27000-30000. The bits are
// the same either way.
inline constexpr std::size_t kDefaultScatterMin = 8192;
inline std::atomic<std::size_t> g_scatter_min{kDefaultScatterMin};
inline std::atomic<std::ptrdiff_t> g_split{-1};  // set_thread_split: < 0 adaptive

// max_threads: the engine's own limit (Engine::set_max_threads; 0: core::threads()).
inline int nthreads_for(std::size_t n, int max_threads = 0) {
#ifdef _OPENMP
  const int t = max_threads > 0 ? max_threads : std::max(1, core::threads());
  return n < kParallelMin ? 1 : t;
#else
  (void)n;
  (void)max_threads;
  return 1;  // built without OpenMP: every loop on the calling thread
#endif
}

inline std::string num(double v) { return core::format_short(v); }

// The even split: the contiguous blocks [b0, b1) of thread t of nt. Every per-particle loop of a
// pass uses one split (ForcePass::bounds), so each thread keeps its particles (and their list
// entries) in its own cache.
inline std::pair<std::size_t, std::size_t> block_range(std::size_t nb, int t, int nt) {
  return {nb * t / nt, nb * (t + 1) / nt};
}
inline int thread_id() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
inline int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}
inline double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace detail
using namespace detail;  // (md/src only)
}  // namespace md
