// bench/machine_probes/md_pingpong.cpp -- the round trip of one cache line between two CPUs.
//
// usage: md_pingpong [CPU_A=0] [CPU_B=1] [trips=200000]
// Two threads, pinned to CPU_A and CPU_B, hand a counter back and forth through two atomics on
// separate cache lines (each side spins until it sees the other's value, then answers). Prints
// the mean round trip in nanoseconds: "round_trip_ns,<value>". One round trip is two transfers
// of a line between the cores, so half of it is what a thread pays, at the least, to read a line
// the other core has just written. On a VM this depends on where the host runs the two vCPUs at
// that moment (bench/machine_probes/placement_scan.sh records it beside the engine's two-thread speed-up).
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace {

struct alignas(64) Line {
  std::atomic<unsigned> v{0};
};

bool pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace

int main(int argc, char** argv) {
  const int cpu_a = argc > 1 ? std::atoi(argv[1]) : 0;
  const int cpu_b = argc > 2 ? std::atoi(argv[2]) : 1;
  const long trips = argc > 3 ? std::atol(argv[3]) : 200000;
  if (trips < 1) {
    std::fprintf(stderr, "md_pingpong: trips must be >= 1\n");
    return 2;
  }
  if (!pin(cpu_a)) {
    std::fprintf(stderr, "md_pingpong: cannot pin to CPU %d\n", cpu_a);
    return 1;
  }
  static Line ping, pong;
  std::atomic<int> pinned_b{-1};  // 1 pinned, 0 failed (then the other side ends at once)
  std::thread other([&] {
    pinned_b.store(pin(cpu_b) ? 1 : 0, std::memory_order_release);
    if (pinned_b.load() == 0) return;
    for (unsigned i = 1; i <= static_cast<unsigned>(trips); ++i) {
      while (ping.v.load(std::memory_order_acquire) != i) relax();
      pong.v.store(i, std::memory_order_release);
    }
  });
  while (pinned_b.load(std::memory_order_acquire) < 0) relax();
  if (pinned_b.load() == 0) {
    other.join();
    std::fprintf(stderr, "md_pingpong: cannot pin to CPU %d\n", cpu_b);
    return 1;
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (unsigned i = 1; i <= static_cast<unsigned>(trips); ++i) {
    ping.v.store(i, std::memory_order_release);
    while (pong.v.load(std::memory_order_acquire) != i) relax();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  other.join();
  std::printf("round_trip_ns,%.1f\n", s / static_cast<double>(trips) * 1e9);
  return 0;
}
