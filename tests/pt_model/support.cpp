// tests/pt_model/support.cpp -- see support.hpp.
#include "support.hpp"

#include <gsl/gsl_integration.h>

namespace pt::test {

ModelParams paper(bool aging_on) {
  ModelParams m;
  m.aging.law = aging_on ? aging::Law(aging::ExpSaturation{4.0, 10.0}) : aging::Law(aging::Constant{1.0});
  return m;
}

double quad(const std::function<double(double)>& f, double a, double b) {
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(1000);
  struct Ctx { const std::function<double(double)>* f; } ctx{&f};
  gsl_function F{[](double x, void* p) { return (*static_cast<Ctx*>(p)->f)(x); }, &ctx};
  double r = 0, err = 0;
  gsl_integration_qag(&F, a, b, 1e-300, 1e-13, 1000, GSL_INTEG_GAUSS61, w, &r, &err);
  gsl_integration_workspace_free(w);
  return r;
}

Records run(const ModelParams& mp, SolverParams sp, double rate, std::int64_t wells, std::uint64_t seed,
            double sample_dt) {
  PtModel m(mp, rate, core::RandomStream(seed));
  auto s = make_solver(sp, mp);
  Records r;
  RunLimits lim;
  lim.wells = wells;
  lim.sample_dt = sample_dt;
  s->run(m, lim, r);
  return r;
}

double mean_sigma(const Records& r, std::size_t skip) {
  double t = 0, I = 0;
  for (std::size_t i = skip; i < r.wells.size(); ++i) {
    t += r.wells[i].t_exit - r.wells[i].t_entry;
    I += r.wells[i].int_sigma;
  }
  return I / t;
}

}  // namespace pt::test
