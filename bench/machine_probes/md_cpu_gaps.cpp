// bench/machine_probes/md_cpu_gaps.cpp -- how often, and for how long, each CPU stops running this process.
//
// usage: md_cpu_gaps [seconds=3] [CPU...=0 1]
// One thread per CPU (pinned), all at once, reads the clock in a loop for the given time and
// counts the gaps between successive reads longer than 2 us, 10 us, 100 us and 1 ms (interrupts,
// the host preempting a vCPU), and the share of the time they took. Prints one CSV line per CPU:
//   cpu,seconds,gaps_2us,gaps_10us,gaps_100us,gaps_1ms,lost_percent,mean_gap_us
// A one-thread run loses that share; a two-thread step of tens of microseconds waits for a gap
// on either CPU (bench/results/NOTES.md, ninth pass).
#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace {

struct Gaps {
  int cpu = 0;
  bool pinned = false;
  long g2 = 0, g10 = 0, g100 = 0, g1000 = 0;
  double lost = 0.0;  // seconds in gaps > 2 us
};

void probe(Gaps& g, double seconds) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(g.cpu, &set);
  g.pinned = pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
  if (!g.pinned) return;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto prev = t0;
  for (;;) {
    const auto t = Clock::now();
    const double d = std::chrono::duration<double>(t - prev).count();
    prev = t;
    if (d > 2e-6) ++g.g2, g.lost += d;
    if (d > 10e-6) ++g.g10;
    if (d > 100e-6) ++g.g100;
    if (d > 1e-3) ++g.g1000;
    if (std::chrono::duration<double>(t - t0).count() > seconds) break;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  if (!(seconds > 0.0)) {
    std::fprintf(stderr, "md_cpu_gaps: seconds must be > 0\n");
    return 2;
  }
  std::vector<Gaps> g;
  for (int a = 2; a < argc; ++a) g.push_back(Gaps{std::atoi(argv[a])});
  if (g.empty()) g = {Gaps{0}, Gaps{1}};
  std::vector<std::thread> team;
  for (std::size_t k = 1; k < g.size(); ++k) team.emplace_back(probe, std::ref(g[k]), seconds);
  probe(g[0], seconds);
  for (auto& t : team) t.join();
  int rc = 0;
  std::printf("cpu,seconds,gaps_2us,gaps_10us,gaps_100us,gaps_1ms,lost_percent,mean_gap_us\n");
  for (const Gaps& x : g) {
    if (!x.pinned) {
      std::fprintf(stderr, "md_cpu_gaps: cannot pin to CPU %d\n", x.cpu);
      rc = 1;
      continue;
    }
    std::printf("%d,%g,%ld,%ld,%ld,%ld,%.2f,%.1f\n", x.cpu, seconds, x.g2, x.g10, x.g100, x.g1000,
                100.0 * x.lost / seconds, x.g2 ? 1e6 * x.lost / static_cast<double>(x.g2) : 0.0);
  }
  return rc;
}
