// pt_model/params.hpp -- validated parameters of tier 1, the aging Prandtl-Tomlinson model.
//
//   dx/dt = -dV/dx + k0 (gdot t - x),        sigma = k0 (gdot t - x)
//   parabolic well k:  V = (x - c_k)^2 G(t - t0)                       (max force G Delta_k)
//   cosine cell k:     V = G(t - t0) U_k (1 - cos(2 pi (x - c_k)/Delta_k)),
//                      U_k = Delta_k^2 / (2 pi^2)  (same curvature 2G at the bottom; max force G Delta_k/pi)
// t0 is the time the mass entered well k; widths Delta_k uniform in [delta_min, delta_max].
//
// Plain structs, validated once by validate() (core::Error naming the key), trusted inside.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aging/aging.hpp"

namespace core {
class Config;
}

namespace pt {

enum class LandscapeKind { parabolic, cosine };
enum class SolverKind { exact, cvode, gsl, rk4, euler };

std::string to_string(LandscapeKind k);
std::string to_string(SolverKind k);
//! Parses "exact" | "cvode" | "gsl" | "rk4" | "euler"; `key` names the config key in errors.
SolverKind parse_solver(const std::string& name, const std::string& key = "pt.solver");
LandscapeKind parse_landscape(const std::string& name, const std::string& key = "pt.landscape");

//! The random landscape: well widths uniform in [delta_min, delta_max].
struct LandscapeParams {
  LandscapeKind kind = LandscapeKind::parabolic;
  double delta_min = 0.5;
  double delta_max = 1.5;
  void validate(const std::string& prefix = "pt.") const;
};

//! One PT element driven by a spring k0: landscape plus aging law.
struct ModelParams {
  double k0 = 0.3;
  LandscapeParams landscape;
  aging::Aging aging;  //!< kind "none" means G = 1
  void validate(const std::string& prefix = "pt.") const;
};

//! How the equation of motion is integrated.
struct SolverParams {
  SolverKind kind = SolverKind::exact;
  double rtol = 1e-10;               //!< relative tolerance (cvode, gsl)
  double atol = 1e-12;               //!< absolute tolerance (cvode, gsl)
  double dt = 0.01;                  //!< step of rk4 / euler
  std::string gsl_stepper = "rk8pd"; //!< rk8pd | rkf45 | rkck | rk4imp ...
  void validate(const std::string& prefix = "pt.") const;
};

//! Flow-curve sweep: one steady state per rate, averaged over `wells` wells after a
//! transient of `transient_wells`, on `seeds` independent landscapes.
struct FlowCurveParams {
  std::vector<double> rates;    //!< the drive rates gdot, each > 0
  std::int64_t wells = 2000;
  std::int64_t transient_wells = 200;
  std::int64_t seeds = 4;
  std::int64_t blocks = 16;     //!< blocks per seed for the standard error of the mean
  bool reference = true;        //!< also compute the curve without aging
  double fit_rate_max = 0.1;    //!< the linear fit gdot = C (sigma - sigma_c) uses rates <= this
  // Refinement of the rate grid around a reentrant minimum (pt::refine_minimum).
  bool refine_minimum = true;   //!< refine around the lowest point when the curve is reentrant
  std::int64_t refine_points = 2;      //!< rates added per round on each side of the lowest point
  double refine_rate_tol = 0.01;       //!< grid spacing at the minimum to reach (relative rate step)
  double refine_sigma_tol = 1e-3;      //!< stress change per round accepted as converged (relative)
  std::int64_t refine_max_rounds = 8;  //!< rounds at most
  void validate(const std::string& prefix = "pt.") const;
};

//! Stress traces sigma(t) at a few rates.
struct TraceParams {
  std::vector<double> rates = {1e-3, 1e-1};
  double strain = 20.0;            //!< drive displacement gdot * t shown per trace
  double transient_strain = 5.0;   //!< skipped before the trace starts
  std::int64_t samples = 4000;     //!< samples per trace, uniform in t
  void validate(const std::string& prefix = "pt.") const;
};

//! The documented default configuration of the pt tools ([pt] plus [aging], exp_saturation).
std::string default_toml();

ModelParams model_from_config(const core::Config& cfg);
SolverParams solver_from_config(const core::Config& cfg);
FlowCurveParams flowcurve_from_config(const core::Config& cfg);
TraceParams trace_from_config(const core::Config& cfg);

}  // namespace pt
