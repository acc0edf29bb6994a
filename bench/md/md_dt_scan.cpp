// bench/md/md_dt_scan.cpp -- largest stable time step against the stiffness estimate.
//
// usage: md_dt_scan PACKING.xyz [G=3] [time=50]
// Shears the packing at gdot = 0.01 with the aging attraction at a constant G (V0 = 0.01) for
// alpha = 0.99 and 0.8, and with repulsion only, over a ladder of dt; a run counts as unstable
// when the engine's instability detection fires ("caught") or the largest kinetic energy per disk exceeds
// 1.5 times that of the dt = 0.002 run (energy pumped in by the integrator). Prints: case,alpha,g,dt,status,kinetic,estimate.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/threads.hpp"
#include "md/engine.hpp"
#include "md/io.hpp"
#include "md/protocols.hpp"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const double g = argc > 2 ? std::atof(argv[2]) : 3.0;
  const double tmax = argc > 3 ? std::atof(argv[3]) : 50.0;
  core::set_threads(1);
  const md::Snapshot s = md::read_xyz(argv[1]);
  double rmin = 1e9;
  for (double r : s.particles.radius) rmin = std::min(rmin, r);
  struct Case {
    const char* name;
    double alpha, v0;
  } cases[] = {{"aging_alpha_0.99", 0.99, 0.01}, {"aging_alpha_0.8", 0.8, 0.01}, {"repulsion_only", 0.99, 0.0}};
  std::printf("case,alpha,g,dt,status,kinetic_per_disk,estimate_dt\n");
  for (const auto& c : cases) {
    md::Params p;
    p.alpha = c.alpha;
    p.v0 = c.v0;
    p.barostat = md::Barostat::normal;
    const double est = md::stable_dt_estimate(p, c.v0 > 0 ? g : 0.0, 2.0 * rmin);
    double ke_ref = 0.0;
    for (double dt : {0.002, 0.005, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.08, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5,
                      0.6, 0.7, 0.8, 1.0, 1.2}) {
      p.dt = dt;
      p.max_step_move = 0.5;
      md::Engine e = md::start_shear(s.particles, s.box, p, aging::Aging{aging::Constant{g}, false}, 0.01);
      std::string status = "stable";
      double ke = 0.0;
      try {
        const long n = std::lround(tmax / dt);
        for (long k = 0; k < n; ++k) {
          e.step();
          ke = std::max(ke, e.last().kinetic_energy / double(e.particles().size()));
        }
        if (dt == 0.002) ke_ref = ke;
        if (ke > 1.5 * ke_ref) status = "heated";
      } catch (const md::InstabilityError&) {
        status = "caught";
      }
      std::printf("%s,%g,%g,%g,%s,%.4g,%.4g\n", c.name, c.alpha, c.v0 > 0 ? g : 0.0, dt, status.c_str(), ke, est);
      std::fflush(stdout);
      if (status != "stable") break;
    }
  }
  return 0;
}
