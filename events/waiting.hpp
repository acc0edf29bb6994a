// events/waiting.hpp -- waiting times between events and log-binned histograms.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

namespace events {

//! The inter-event times dt_i = t_(i+1) - t_i of event times in time order.
std::vector<double> intervals(const std::vector<double>& times);

//! Waiting-time statistics: CV = std / mean (0 periodic, 1 Poisson, > 1 bursty).
struct WaitingStats {
  std::size_t n = 0;  //!< intervals
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();  //!< sample standard deviation (n - 1)
  double cv = std::numeric_limits<double>::quiet_NaN();
  //! Delta-method standard error of CV from the sample moments:
  //! Var(CV) = CV^2 [m2/(n m^2) + (m4 - m2^2)/(4 n m2^2) - m3/(n m m2)] (1/sqrt(n) for a Poisson process).
  double cv_err = std::numeric_limits<double>::quiet_NaN();
};

//! The CV of the intervals of event times in time order (>= 3 intervals, else NaN).
WaitingStats waiting_stats(const std::vector<double>& times);

//! One bin of a log-binned histogram.
struct LogBin {
  double lo = 0.0, hi = 0.0;
  double centre = 0.0;   //!< geometric centre sqrt(lo hi)
  std::size_t count = 0;
  double density = 0.0;  //!< count / (total * (hi - lo)): a probability density
  double rate = 0.0;     //!< count / (hi - lo): events per unit time (for event times)
};

//! A histogram of the positive values in `bins` log-spaced bins over [lo, hi] (lo, hi <= 0: the
//! values' range); values outside are not counted; total for the density = all positive values.
std::vector<LogBin> log_histogram(const std::vector<double>& values, std::size_t bins, double lo = 0.0,
                                  double hi = 0.0);

}  // namespace events
