// md/src/team.hpp -- the thread team of a step's parallel region, and the balanced split.
#pragma once

#include <atomic>
#include <cstddef>
#include <vector>

#include "md/engine.hpp"
#include "md/src/internal.hpp"

namespace md {
namespace detail {


// Synchronisation inside the step's parallel region, without libgomp's barriers: those (and an
// `omp for`'s implicit one) end in a futex wake-up system call even when no thread sleeps, about
// 1.5 us on this VM, a few percent of a 2-thread step at N = 3000 each. Here a waiting thread
// spins on a shared cache line and sleeps in a futex (std::atomic::wait) only after a bounded
// spin (2^18 pauses, about 5 ms here, like libgomp's default spin; a shorter one, 0.3 ms, let
// the faster thread fall asleep at N = 30000 when one core ran slower, and lost 5-10 %); a
// release makes the system call only when a thread sleeps. Sleeping matters on shared cores: a
// thread waiting for a descheduled partner frees its core. The atomics order the memory: what
// a thread wrote before wait() or mark_done() is visible to the threads it releases.
//   wait(nt): a barrier of the whole team of nt threads.
//   mark_done(t, p) / wait_done_below(t, p): thread t has finished its pair pass of pass p / wait
//   until every thread below t has (the gather's dependence, see run_forces).
struct Team {
  // pauses a waiting thread spins before it sleeps in a futex (about 5 ms here, libgomp's
  // default spin; see above)
  static constexpr unsigned kSpinPauses = 1u << 18;
  struct alignas(64) Word {
    std::atomic<unsigned> v{0};
  };
  Word arrived, generation, sleepers, go;
  // per thread: the last force pass it finished (done) and began (passes); the last step of
  // run() it finished (fin)
  std::vector<Word> done, passes, fin;
  bool in_region_ = true;
  // in_region false: the team is the calling thread alone, with no parallel region of the
  // engine's own (run()'s one-thread path), possibly inside someone else's region (engines side
  // by side in core::parallel_for): its thread and size are then 0 and 1, not the enclosing
  // region's.
  explicit Team(int nthreads, bool in_region = true)
      : done(static_cast<std::size_t>(nthreads)), passes(static_cast<std::size_t>(nthreads)),
        fin(static_cast<std::size_t>(nthreads)), in_region_(in_region) {}
  //! This thread's number in the team, and the team's size (as OpenMP gave it).
  int thread() const { return in_region_ ? thread_id() : 0; }
  int size() const { return in_region_ ? team_size() : 1; }

  // Returns once w != old.
  void await(std::atomic<unsigned>& w, unsigned old) {
    for (unsigned spin = 0; spin < kSpinPauses; ++spin) {
      if (w.load(std::memory_order_acquire) != old) return;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
    // seq_cst on both sides: either the releaser sees this sleeper, or this wait sees its store
    sleepers.v.fetch_add(1);
    while (w.load() == old) w.wait(old);
    sleepers.v.fetch_sub(1);
  }
  void release(std::atomic<unsigned>& w, unsigned value) {
    w.store(value);
    if (sleepers.v.load() != 0) w.notify_all();
  }
  void wait(int nt) {
    if (nt == 1) return;
    const unsigned gen = generation.v.load(std::memory_order_acquire);
    if (arrived.v.fetch_add(1, std::memory_order_acq_rel) == static_cast<unsigned>(nt - 1)) {
      arrived.v.store(0, std::memory_order_relaxed);
      release(generation.v, gen + 1);
    } else {
      await(generation.v, gen);
    }
  }
  // The steps of run(): thread 0 starts step `it` for the team (start), every other thread
  // reports it done (finish). One signal each way, not a barrier: thread 0 is the only one
  // that waits for the others to finish, and they wait for it to start the next step.
  void start(unsigned it) { release(go.v, it); }
  void await_start(unsigned it) { await(go.v, it - 1); }
  void finish(int t, unsigned it) { release(fin[t].v, it); }
  void await_finish(int nt, unsigned it) {
    for (int u = 1; u < nt; ++u) await(fin[u].v, it - 1);
  }
  // A team may run several force passes (run()): pass p of thread t is its p-th begin_pass.
  unsigned begin_pass(int t) { return passes[t].v.fetch_add(1, std::memory_order_relaxed) + 1; }
  void mark_done(int t, unsigned pass) { release(done[t].v, pass); }
  void wait_done_below(int t, unsigned pass) {
    for (int u = 0; u < t; ++u) await(done[u].v, pass - 1);
  }
};



// The split of the blocks between the threads of run(), balanced from each thread's measured
// work: on this VM the two vCPUs often run this code at different speeds for minutes (one up to
// 1.4-1.5 times slower), and an even split then runs at the slower one's pace. Every kPasses
// passes each boundary between neighbouring threads moves by one block towards the busier
// thread's side if that lowers the larger of the two predicted times by more than 3 %. The
// split changes which thread computes a block, never what is computed or in which order.
struct Balance {
  static constexpr int kPasses = 16;      // force passes between rebalances (a step's noise averaged)
  static constexpr double kGain = 0.97;   // a boundary moves only if it cuts the larger time by > 3 %
  struct alignas(64) Slot {
    double busy = 0.0;  // seconds of work (waits excluded) since the last rebalance
  };
  std::vector<std::size_t> bounds;
  std::vector<Slot> busy;
  int passes = 0;
  // the split for nb blocks and nt threads (a new even one if those changed)
  void fit(std::size_t nb, int nt) {
    if (bounds.size() == static_cast<std::size_t>(nt) + 1 && bounds.back() == nb) return;
    bounds.resize(static_cast<std::size_t>(nt) + 1);
    for (int t = 0; t <= nt; ++t) bounds[t] = block_range(nb, t, nt).first;
    busy.assign(static_cast<std::size_t>(nt), Slot{});
    passes = 0;
  }
  void rebalance() {
    if (++passes < kPasses) return;
    for (std::size_t t = 0; t + 2 < bounds.size(); ++t) {
      const double n0 = static_cast<double>(bounds[t + 1] - bounds[t]);
      const double n1 = static_cast<double>(bounds[t + 2] - bounds[t + 1]);
      const double b0 = busy[t].busy, b1 = busy[t + 1].busy;
      if (n0 < 1 || n1 < 1 || b0 <= 0.0 || b1 <= 0.0) continue;
      const double now = std::max(b0, b1), c0 = b0 / n0, c1 = b1 / n1;
      if (b0 > b1 && n0 > 1 && std::max(c0 * (n0 - 1), c1 * (n1 + 1)) < kGain * now)
        --bounds[t + 1];
      else if (b1 > b0 && n1 > 1 && std::max(c0 * (n0 + 1), c1 * (n1 - 1)) < kGain * now)
        ++bounds[t + 1];
    }
    for (auto& b : busy) b.busy = 0.0;
    passes = 0;
  }
};


}  // namespace detail
}  // namespace md
