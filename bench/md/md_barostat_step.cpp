// bench/md/md_barostat_step.cpp -- relaxation time of the normal-stress barostat.
// usage: md_barostat_step PACKING.xyz [tau=10] [M=4]
// Holds the packing at P = 0.2 (no shear), then steps the target to 0.22 and fits the
// relaxation of p_yy: prints t,p_yy,l_y and the time at which p_yy - 0.22 has decayed by 1/e.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/threads.hpp"
#include "md/engine.hpp"
#include "md/io.hpp"
#include "md/protocols.hpp"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  core::set_threads(1);
  const md::Snapshot s = md::read_xyz(argv[1]);
  md::Params p;
  p.v0 = 0.0;
  p.barostat = md::Barostat::normal;
  p.barostat_tau = argc > 2 ? std::atof(argv[2]) : 10.0;
  p.barostat_modulus = argc > 3 ? std::atof(argv[3]) : 4.0;
  md::Engine e = md::start_shear(s.particles, s.box, p, aging::Aging{aging::Constant{0.0}, false}, 0.0);
  for (int k = 0; k < 2000; ++k) e.step();
  p.pressure = 0.22;
  e.set_params(p);
  const double d0 = e.last().p_yy() - 0.22;
  double t_e = -1, ly0 = e.box().ly;
  for (int k = 0; k < 20000; ++k) {
    e.step();
    // smooth over 50 steps
    if (k % 50 == 0) {
      const double dev = e.last().p_yy() - 0.22;
      if (t_e < 0 && dev / d0 < std::exp(-1.0)) t_e = (k + 1) * p.dt;
      if (k % 500 == 0) std::printf("%g,%.5f,%.5f\n", (k + 1) * p.dt, e.last().p_yy(), e.box().ly);
    }
  }
  std::printf("tau_p=%g M=%g: 1/e time of p_yy after a 10%% step = %g; L_y %g -> %g; uniaxial modulus "
              "-L dP/dL = %g\n", p.barostat_tau, p.barostat_modulus, t_e, ly0, e.box().ly,
              0.02 / std::log(ly0 / e.box().ly));
}
