// events/ratestate.hpp -- the Dieterich-Ruina aging law with a spring, fitted to a rate-step stress
// trace by nonlinear least squares.
//
// In the tiers' shear variables (v the plastic strain rate, V(t) the imposed rate, sigma the
// shear stress, theta the state, a time):
//   sigma = sigma0 + a ln(v / v0) + b ln(v0 theta / D_c)   (rate-and-state friction)
//   d theta / dt = 1 - v theta / D_c                      (the aging law)
//   d sigma / dt = k (V(t) - v)                           (the spring: elastic loading, k a modulus)
// v0 is the first segment's rate, where the trace starts in steady state (theta = D_c / v0,
// sigma = sigma0). In steady state sigma_ss(v) = sigma0 + (a - b) ln(v / v0), so a - b is the slope
// d sigma / d ln(gdot) of the steady flow curve (velocity weakening when < 0).
// The fit: GSL multifit_nlinear (trust region, Levenberg-Marquardt, finite-difference Jacobian) in
// (ln a, b, ln D_c, ln k, sigma0); errors from the covariance s^2 (J^T J)^-1, s^2 = chi^2 / (n - 5),
// times (1 + rho) / (1 - rho) when the residuals are positively correlated (rho their lag-1
// autocorrelation: an AR(1) count of the independent samples), carried to a, D_c, k by the delta
// method.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace events {

//! One segment of the imposed rate: V = rate on [t_begin, t_end).
struct RateSegment {
  double t_begin = 0.0;
  double t_end = 0.0;
  double rate = 0.0;
};

//! The law's parameters.
struct RateStateParams {
  double a = 0.01;
  double b = 0.005;
  double dc = 0.1;     //!< D_c, in strain
  double k = 1.0;      //!< spring modulus, stress per strain
  double sigma0 = 0.0; //!< steady stress at v0
};

//! The fit and its errors.
struct RateStateFit {
  RateStateParams p;
  RateStateParams err;  //!< standard errors (NaN when the covariance is singular)
  double a_minus_b = std::numeric_limits<double>::quiet_NaN();
  double a_minus_b_err = std::numeric_limits<double>::quiet_NaN();  //!< with the a-b covariance
  double rms = std::numeric_limits<double>::quiet_NaN();            //!< of the residuals
  double rho = 0.0;            //!< lag-1 autocorrelation of the residuals
  double err_inflation = 1.0;  //!< the errors' factor sqrt((1 + rho) / (1 - rho)) (>= 1; 1 for white residuals)
  std::size_t n = 0;
  int iterations = 0;
  bool converged = false;
  std::string note;
};

//! sigma(t) of the law at the (ascending) times t >= segments[0].t_begin, from steady state at
//! v0 at segments[0].t_begin (GSL's msbdf with the analytic Jacobian, restarted at each rate change).
std::vector<double> rate_state_response(const std::vector<RateSegment>& segments, const RateStateParams& p, double v0,
                                        const std::vector<double>& t);

//! The least-squares fit of the law to (t, sigma) under the segments, from `guess`.
RateStateFit fit_rate_state(const std::vector<RateSegment>& segments, const std::vector<double>& t,
                            const std::vector<double>& sigma, const RateStateParams& guess, double v0);

}  // namespace events
