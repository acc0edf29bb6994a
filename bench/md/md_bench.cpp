// bench/md/md_bench.cpp -- standalone timing of the MD engine on the peer workload.
//
// usage: md_bench PACKING.xyz [steps=20000] [threads=1] [v0=0] [warm=1000] [rate=0.002] [tile=1] [stress=0]
// tile = K replicates the packing K x K times (N -> K^2 N) for the size scan; tile = KxM, K times
// in x and M times in y (N -> K M N). stress = 1 computes the stress on every step (as before
// the third pass); 0 skips it (fixed volume needs none). Environment: MD_BENCH_SPLIT=B fixes the
// two-thread split at block B (see md::set_thread_split); MD_BENCH_SKIN=S sets the list skin
// (default 0.5; it changes how often the list is rebuilt, not the forces).
// Shears the packing (repulsion + dissipation; aging attraction if v0 > 0, G = log(1+s/30)),
// dt = 0.01, skin 0.5, fixed volume (as the LAMMPS deck), and prints one CSV line:
//   n,threads,v0,steps,seconds,atom_steps_per_s,rebuilds,bytes_per_particle,cpu_seconds
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/threads.hpp"
#include "md/engine.hpp"
#include "md/tuning.hpp"
#include "md/io.hpp"
#include "md/protocols.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PACKING.xyz [steps] [threads] [v0] [warm] [rate]\n", argv[0]);
    return 2;
  }
  const long steps = argc > 2 ? std::atol(argv[2]) : 20000;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 1;
  double v0 = argc > 4 ? std::atof(argv[4]) : 0.0;
  // v0 < 0: attraction with a constant G = 1 (to time the aging law's evaluation apart)
  const bool constant_g = v0 < 0.0;
  v0 = std::abs(v0);
  const long warm = argc > 5 ? std::atol(argv[5]) : 1000;
  const double rate = argc > 6 ? std::atof(argv[6]) : 0.002;
  const std::string tiles = argc > 7 ? argv[7] : "1";
  const int tile = std::atoi(tiles.c_str());  // in x
  const int tile_y = tiles.find('x') != std::string::npos ? std::atoi(tiles.c_str() + tiles.find('x') + 1) : tile;
  const bool stress = argc > 8 && std::atoi(argv[8]) != 0;
  core::set_threads(threads);
  // MD_BENCH_SPLIT=B: on two threads, thread 1 starts at block B (of 256 disks) in every pass
  // instead of the measured balance (md::set_thread_split; the results are the same bits)
  if (const char* split = std::getenv("MD_BENCH_SPLIT")) md::set_thread_split(std::atol(split));
  if (tile < 1 || tile_y < 1) {
    std::fprintf(stderr, "md_bench: tile must be K or KxM with K, M >= 1, not '%s'\n", tiles.c_str());
    return 2;
  }
  md::Snapshot s = md::read_xyz(argv[1]);
  if (tile > 1 || tile_y > 1) {
    const md::Particles a = s.particles;
    const std::size_t n0 = a.size();
    md::Particles& p = s.particles;
    p.resize(n0 * tile * tile_y);
    for (int tx = 0; tx < tile; ++tx)
      for (int ty = 0; ty < tile_y; ++ty)
        for (std::size_t i = 0; i < n0; ++i) {
          const std::size_t k = (static_cast<std::size_t>(tx) * tile_y + ty) * n0 + i;
          p.x[k] = a.x[i] + tx * s.box.lx;
          p.y[k] = a.y[i] + ty * s.box.ly;
          p.vx[k] = a.vx[i], p.vy[k] = a.vy[i], p.radius[k] = a.radius[i];
        }
    s.box.lx *= tile;
    s.box.ly *= tile_y;
  }
  md::Params p;
  p.v0 = v0;
  p.barostat = md::Barostat::none;
  if (const char* sk = std::getenv("MD_BENCH_SKIN")) p.skin = std::atof(sk);  // the list skin (default 0.5)
  md::Engine e = md::start_shear(s.particles, s.box, p, constant_g ? aging::Aging{aging::Constant{1.0}, false} : aging::Aging{aging::Logarithmic{30.0, 0.0}, false}, rate);
  for (long k = 0; k < warm; ++k) e.step(stress);  // fixed volume: no stress needed
  const auto r0 = e.rebuilds();
  auto cpu = [] {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  };
  const double c0 = cpu();
  const auto t0 = std::chrono::steady_clock::now();
  if (stress)
    for (long k = 0; k < steps; ++k) e.step(true);
  else
    e.run(steps, false);  // one parallel region (left for list rebuilds)
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double csec = cpu() - c0;
  const double n = double(e.particles().size());
  std::printf("%.0f,%d,%g,%ld,%.4f,%.4e,%lld,%.1f,%.4f\n", n, threads, v0, steps, sec, n * steps / sec,
              static_cast<long long>(e.rebuilds() - r0), e.bytes_per_particle(), csec);
  return 0;
}
