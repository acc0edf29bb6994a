// bench/machine_probes/md_two_engines.cpp -- two independent one-thread engines in one process.
//
// usage: md_two_engines PACKING.xyz [steps=20000] [reps=4]
// Each repetition shears the packing on one thread pinned to CPU 0, then on CPU 1 (each alone),
// then both at once in one process, each engine on its own thread and CPU (repulsion and
// dissipation, the md_bench workload, 1000 warm-up steps). Prints the four rates per repetition
// (M atom-steps/s). If the pair runs as fast as alone, sharing the process, its allocator and
// the two cores costs nothing, and what a two-thread run of one system loses comes from splitting
// that system between the threads (bench/results/NOTES.md, ninth pass).
#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "core/threads.hpp"
#include "md/engine.hpp"
#include "md/io.hpp"
#include "md/protocols.hpp"

namespace {

bool pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

// atom-steps per second of one engine on `cpu`, or 0 if it cannot be pinned there
double shear(const md::Snapshot& s, int cpu, long steps) {
  if (!pin(cpu)) return 0.0;
  md::Params p;
  p.v0 = 0.0;
  p.barostat = md::Barostat::none;
  md::Engine e = md::start_shear(s.particles, s.box, p, aging::Aging{aging::Logarithmic{30.0, 0.0}, false}, 0.002);
  for (int k = 0; k < 1000; ++k) e.step(false);
  const auto t0 = std::chrono::steady_clock::now();
  e.run(steps, false);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return static_cast<double>(e.particles().size()) * static_cast<double>(steps) / sec;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PACKING.xyz [steps=20000] [reps=4]\n", argv[0]);
    return 2;
  }
  const long steps = argc > 2 ? std::atol(argv[2]) : 20000;
  const int reps = argc > 3 ? std::atoi(argv[3]) : 4;
  if (steps < 1 || reps < 1) {
    std::fprintf(stderr, "md_two_engines: steps and reps must be >= 1\n");
    return 2;
  }
  core::set_threads(1);  // each engine on its caller's thread
  const md::Snapshot s = md::read_xyz(argv[1]);
  for (int rep = 0; rep < reps; ++rep) {
    const double a0 = shear(s, 0, steps), a1 = shear(s, 1, steps);
    double b1 = 0.0;
    std::thread other([&] { b1 = shear(s, 1, steps); });
    const double b0 = shear(s, 0, steps);
    other.join();
    if (a0 == 0.0 || a1 == 0.0 || b0 == 0.0 || b1 == 0.0) {
      std::fprintf(stderr, "md_two_engines: cannot pin to CPU 0 and CPU 1\n");
      return 1;
    }
    std::printf("alone: CPU 0 %.1f M, CPU 1 %.1f M; together in one process: CPU 0 %.1f M, CPU 1 %.1f M\n",
                a0 / 1e6, a1 / 1e6, b0 / 1e6, b1 / 1e6);
  }
  return 0;
}
