// pt_model/workprecision.hpp -- work-precision study and stability map of the tier-1 solvers.
//
// Work-precision: every solver over a sweep of its tolerance (cvode, gsl: rtol) or step
// (rk4, euler: dt) on the same landscape and rate; error = |sigma_mean - sigma_mean(exact)| /
// sigma_mean(exact) over the same wells, cost = CPU seconds of the run (one thread).
// Stability map: the largest fixed step dt at which rk4 / euler run `wells` wells without the
// runaway detector firing, found by bisection, against Gmax and k0; the linear theory
// for dx/dt = -lambda x with lambda_max = 2 Gmax + k0 is dt < 2/lambda_max (euler), 2.785/lambda_max (rk4).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "pt_model/params.hpp"

namespace pt {

struct WorkPrecisionParams {
  double rate = 0.01;
  std::int64_t transient_wells = 20;
  std::int64_t wells = 200;
  std::vector<double> rtols = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
  std::vector<double> dts = {0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001};
};

struct WorkPrecisionRow {
  std::string solver;
  double setting = 0.0;     //!< rtol (cvode, gsl) or dt (rk4, euler); 0 for exact
  double sigma_mean = 0.0;
  double rel_error = 0.0;   //!< against the exact solver
  double cpu_seconds = 0.0;
  std::int64_t wells = 0;
  double wells_per_second = 0.0;
  std::int64_t steps = 0;
  std::string status = "ok";  //!< "ok", or the error message of a run that failed (unstable)
};

std::vector<WorkPrecisionRow> work_precision(const ModelParams& model, const WorkPrecisionParams& p,
                                             const core::RandomStream& landscape);

struct StabilityRow {
  std::string solver;
  double gmax = 0.0, k0 = 0.0;
  double dt_measured = 0.0;  //!< largest dt that ran without runaway (bisection)
  double dt_theory = 0.0;    //!< bound of the linear test equation with lambda = 2 Gmax + k0
};

//! Largest stable fixed step of `kind` (rk4 or euler) for `model` at `rate`, by bisection to
//! relative width `rel`.
double largest_stable_step(SolverKind kind, const ModelParams& model, double rate, std::int64_t wells,
                           const core::RandomStream& landscape, double rel = 1e-3);

std::vector<StabilityRow> stability_map(const ModelParams& base, const std::vector<double>& gmax,
                                        const std::vector<double>& k0, double rate, std::int64_t wells,
                                        const core::RandomStream& landscape);

}  // namespace pt
