// events/omori.hpp -- aftershock rates: the Omori-Utsu law fitted by maximum likelihood.
//
// The rate after a main shock (or a stop) at t_main is n(t) = K / (c + t)^p, t = time since
// t_main. The event times t_i in the window [T1, T2] (since t_main) are a Poisson process of that
// rate, whose log likelihood is (Ogata 1983)
//   ln L = N ln K - p sum ln(c + t_i) - K I(c, p),   I = int_T1^T2 (c + t)^(-p) dt.
// K is profiled out (K = N / I); GSL's Nelder-Mead simplex maximises over (ln c, p); the errors
// are the square roots of the diagonal of the inverse observed information (the Hessian of
// -ln L in (K, c, p), by central differences) at the optimum.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace events {

//! The time origin and the fit window, in the trace's absolute times: t_main <= t_begin < t_end.
struct OmoriWindow {
  double t_main = 0.0;   //!< the main shock / stop: t = 0 of the law
  double t_begin = 0.0;  //!< first time fitted (T1 = t_begin - t_main)
  double t_end = 1.0;    //!< last time fitted (T2 = t_end - t_main)
  //! Throws core::Error naming events.omori_* unless t_main <= t_begin < t_end, all finite.
  void validate() const;
};

//! The fitted Omori-Utsu law.
struct OmoriFit {
  double K = std::numeric_limits<double>::quiet_NaN();
  double c = std::numeric_limits<double>::quiet_NaN();
  double p = std::numeric_limits<double>::quiet_NaN();
  double K_err = std::numeric_limits<double>::quiet_NaN();
  double c_err = std::numeric_limits<double>::quiet_NaN();
  double p_err = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;          //!< events in the window
  double log_likelihood = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;
  bool converged = false;
  std::string note;           //!< why the fit or its errors are missing (empty when all is there)
  //! n(t) = K / (c + t)^p at t since the main shock.
  double rate(double t) const;
};

//! The integral I(c, p) = int_T1^T2 (c + t)^(-p) dt, in a form stable at p = 1:
//! (c + T1)^(1-p) expm1((1-p) ln((c+T2)/(c+T1))) / (1-p).
double omori_integral(double c, double p, double T1, double T2);

//! The Omori-Utsu log likelihood ln L(K, c, p) of the times (since t_main) in [T1, T2].
double omori_log_likelihood(const std::vector<double>& t_since, double T1, double T2, double K, double c, double p);

//! Maximum-likelihood Omori-Utsu fit to the event times (absolute, any order) inside the window.
//! Fewer than 5 events in the window: no fit (note says so).
OmoriFit fit_omori(const std::vector<double>& event_times, const OmoriWindow& w);

}  // namespace events
