// pt_model/workprecision.cpp -- work-precision study and stability map.
#include "pt_model/workprecision.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/threads.hpp"
#include "pt_model/drivers.hpp"

namespace pt {
namespace {

WorkPrecisionRow measure(const ModelParams& model, SolverParams sp, double setting, const WorkPrecisionParams& p,
                         const core::RandomStream& landscape, double reference,
                         std::shared_ptr<AgingPropagator> table = nullptr) {
  WorkPrecisionRow row;
  row.solver = to_string(sp.kind);
  row.setting = setting;
  try {
    const auto st = steady_state(model, sp, p.rate, p.transient_wells, p.wells, 2, landscape, table);
    row.sigma_mean = st.int_sigma / st.time;
    row.cpu_seconds = st.cpu_seconds;
    row.wells = st.wells_total;
    row.steps = st.steps;
    row.wells_per_second = double(st.wells_total) / std::max(st.cpu_seconds, 1e-9);
    row.rel_error = reference > 0 ? std::abs(row.sigma_mean - reference) / reference : 0.0;
  } catch (const core::Error& e) {
    row.status = e.what();
    row.rel_error = std::numeric_limits<double>::quiet_NaN();
  }
  return row;
}

}  // namespace

std::vector<WorkPrecisionRow> work_precision(const ModelParams& model, const WorkPrecisionParams& p,
                                             const core::RandomStream& landscape) {
  std::vector<WorkPrecisionRow> rows;
  SolverParams ex;
  ex.kind = SolverKind::exact;
  // the propagator table is a one-time cost per (aging, k0), shared by every rate: built first
  auto table = make_propagator(model.aging, model.k0);
  auto ref = measure(model, ex, 0.0, p, landscape, 0.0, table);
  if (ref.status != "ok") throw core::Error("pt workprecision: the exact reference failed: " + ref.status);
  const double reference = ref.sigma_mean;
  rows.push_back(ref);
  for (auto kind : {SolverKind::cvode, SolverKind::gsl})
    for (double rtol : p.rtols) {
      SolverParams sp;
      sp.kind = kind;
      sp.rtol = rtol;
      sp.atol = rtol * 1e-2;
      rows.push_back(measure(model, sp, rtol, p, landscape, reference));
    }
  for (auto kind : {SolverKind::rk4, SolverKind::euler})
    for (double dt : p.dts) {
      SolverParams sp;
      sp.kind = kind;
      sp.dt = dt;
      rows.push_back(measure(model, sp, dt, p, landscape, reference));
    }
  return rows;
}

double largest_stable_step(SolverKind kind, const ModelParams& model, double rate, std::int64_t wells,
                           const core::RandomStream& landscape, double rel) {
  auto stable = [&](double dt) {
    SolverParams sp;
    sp.kind = kind;
    sp.dt = dt;
    try {
      steady_state(model, sp, rate, 0, wells, 2, landscape);
      return true;
    } catch (const core::Error&) {
      return false;
    }
  };
  const double lam = 2.0 * aging::value(model.aging.law, 1e9) + model.k0;
  double lo = 0.25 * stable_step(kind, lam), hi = 4.0 * stable_step(kind, lam);
  if (!stable(lo)) return lo;  // reported as is; the map shows it
  if (stable(hi)) return hi;
  while (hi - lo > rel * lo) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return lo;
}

std::vector<StabilityRow> stability_map(const ModelParams& base, const std::vector<double>& gmax,
                                        const std::vector<double>& k0, double rate, std::int64_t wells,
                                        const core::RandomStream& landscape) {
  std::vector<StabilityRow> rows;
  for (auto kind : {SolverKind::euler, SolverKind::rk4})
    for (double g : gmax)
      for (double k : k0) rows.push_back(StabilityRow{to_string(kind), g, k, 0.0, 0.0});
  core::parallel_for(rows.size(), [&](std::size_t i) {
    auto& r = rows[i];
    ModelParams m = base;
    m.k0 = r.k0;
    m.aging.law = aging::ExpSaturation{r.gmax, 10.0};
    if (auto* e = std::get_if<aging::ExpSaturation>(&base.aging.law)) m.aging.law = aging::ExpSaturation{r.gmax, e->tau};
    const auto kind = parse_solver(r.solver);
    r.dt_theory = stable_step(kind, 2.0 * r.gmax + r.k0);
    r.dt_measured = largest_stable_step(kind, m, rate, wells, landscape);
  });
  return rows;
}

}  // namespace pt
