// events/size_stats.hpp -- the size distribution of a catalogue: CCDF, power-law exponent and
// Gutenberg-Richter b by maximum likelihood, the completeness threshold, a bootstrap interval,
// the b-positive estimator and the likelihood-ratio test against an exponential.
//
// Sizes S > 0 (events::Event::size); magnitudes m = log10 S. A power law of sizes,
// p(S) = (tau - 1) / S_min (S / S_min)^(-tau) for S >= S_min, is a Gutenberg-Richter law of
// these magnitudes, P(m >= M) = 10^(-b (M - m_c)) with m_c = log10 S_min and
//   b = tau - 1          (m = log10 S; for seismic moments, m_w = (2/3) log10 M0, b = 1.5 (tau - 1)).
// On unbinned magnitudes the Aki-Utsu b and the continuous power-law MLE are the same estimator
// (b = n / sum ln(S_i / S_min) = tau - 1); they differ only by the binning correction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace events {

//! One point of the complementary CDF: P(S >= x) = (n - i) / n at the i-th smallest size x.
struct CcdfPoint {
  double x = 0.0;
  double p = 0.0;
};

//! The empirical complementary CDF of the positive sizes, sorted ascending: P(S >= x_i) = (n - i) / n.
std::vector<CcdfPoint> ccdf(std::vector<double> sizes);

//! A continuous power law fitted on the tail S >= xmin.
struct PowerLawFit {
  double xmin = std::numeric_limits<double>::quiet_NaN();
  double tau = std::numeric_limits<double>::quiet_NaN();      //!< exponent of the density
  double tau_err = std::numeric_limits<double>::quiet_NaN();  //!< (tau - 1) / sqrt(n_tail)
  std::size_t n_tail = 0;                                     //!< events with S >= xmin
  double ks = std::numeric_limits<double>::quiet_NaN();       //!< KS distance of the tail to the fit
  bool ok() const { return n_tail >= 2 && tau == tau; }
};

//! The continuous power-law MLE on the tail of `sorted` (ascending) at xmin (Clauset et al. 2009,
//! eq. 3.1): tau = 1 + n / sum ln(S_i / xmin), tau_err = (tau - 1) / sqrt(n), with the tail's KS
//! distance D = max |F_n(S) - (1 - (S / xmin)^(1 - tau))|. tau is NaN if all tail sizes equal xmin.
PowerLawFit fit_power_law(const std::vector<double>& sorted, double xmin);

//! The completeness threshold by goodness of fit (Clauset et al. 2009): the xmin among the sizes
//! (at most max_candidates of them, evenly spaced in rank, each with a tail of >= min_tail) whose
//! fit has the smallest KS distance D. Not ok() if no candidate has min_tail events.
PowerLawFit fit_power_law_ks(const std::vector<double>& sorted, std::size_t min_tail,
                             std::size_t max_candidates = 128);

//! The completeness magnitude by maximum curvature (Wiemer and Wyss 2000): the centre of the most
//! populated bin of width dm of the magnitudes (bins [k dm - dm/2, k dm + dm/2)), plus `offset`.
double mc_max_curvature(const std::vector<double>& magnitudes, double dm, double offset = 0.0);

//! A Gutenberg-Richter b.
struct BValue {
  double b = std::numeric_limits<double>::quiet_NaN();
  double b_err = std::numeric_limits<double>::quiet_NaN();  //!< b / sqrt(n) (Aki 1965)
  std::size_t n = 0;                                        //!< magnitudes (or differences) used
  double mc = std::numeric_limits<double>::quiet_NaN();     //!< the threshold (magnitude or difference)
};

//! Aki-Utsu: b = log10(e) / (mean(m) - (mc - dm/2)) over the magnitudes m >= mc, dm the bin width
//! of binned magnitudes (0: unbinned); b_err = b / sqrt(n).
BValue b_aki_utsu(const std::vector<double>& magnitudes, double mc, double dm = 0.0);

//! b-positive (van der Elst 2021): from the differences d_i = m_(i+1) - m_i of successive
//! magnitudes (in time order) with d_i >= delta: b+ = log10(e) / (mean(d) - (delta - dm/2));
//! delta = max(delta, dm) (> 0 for binned magnitudes, so that ties are dropped); b_err = b+ / sqrt(n+).
BValue b_positive(const std::vector<double>& magnitudes_in_time_order, double delta = 0.0, double dm = 0.0);

//! Vuong's likelihood-ratio test of two fitted laws on the same tail.
struct LikelihoodRatio {
  double r = std::numeric_limits<double>::quiet_NaN();      //!< R = sum (ln p_pl - ln p_exp); > 0 favours the power law
  double z = std::numeric_limits<double>::quiet_NaN();      //!< R / (sqrt(n) sigma), sigma the std of the pointwise differences
  double p = std::numeric_limits<double>::quiet_NaN();      //!< two-sided p = erfc(|z| / sqrt 2): is the sign significant
  double lambda = std::numeric_limits<double>::quiet_NaN(); //!< the exponential's rate, 1 / (mean(S) - xmin)
  std::size_t n = 0;
};

//! Power law (tau at xmin) against the shifted exponential p(S) = lambda exp(-lambda (S - xmin)),
//! lambda its MLE, on the tail S >= xmin of `sorted` (Vuong 1989; Clauset et al. 2009, eq. C.6).
LikelihoodRatio lr_power_law_vs_exponential(const std::vector<double>& sorted, double xmin, double tau);

//! What size_statistics does (the `[events]` keys in config.hpp). Validated by validate().
struct SizeStatsSpec {
  std::string xmin_method = "ks";  //!< "ks" (Clauset), "maxc" (maximum curvature), "fixed"
  double xmin = 0.0;               //!< the threshold for "fixed", > 0 there
  std::size_t min_tail = 10;       //!< smallest tail a threshold may leave, >= 2
  double mag_bin = 0.0;            //!< bin width of the magnitudes (0: unbinned; maxc uses 0.1 then), >= 0
  double maxc_offset = 0.0;        //!< added to the maximum-curvature m_c (0.2 is common in seismology)
  std::size_t bootstrap = 200;     //!< bootstrap resamples (0: none)
  double bpos_delta = 0.0;         //!< smallest magnitude difference b-positive takes, >= 0
  std::uint64_t seed = 1;          //!< of the bootstrap
  //! Throws core::Error naming the key (events.xmin_method, ...) unless every field is in range.
  void validate() const;
};

//! Everything about the sizes of one catalogue.
struct SizeStats {
  std::size_t n = 0;      //!< positive sizes
  PowerLawFit fit;        //!< at the chosen threshold
  BValue b;               //!< Aki-Utsu on m >= log10(fit.xmin) (= tau - 1 unbinned)
  double mc_maxc = std::numeric_limits<double>::quiet_NaN();  //!< maximum-curvature m_c, always computed (binned: the modal bin's centre; unbinned: the lower edge of the modal 0.1-bin)
  double tau_lo = std::numeric_limits<double>::quiet_NaN();   //!< bootstrap 2.5 % / 97.5 % of tau
  double tau_hi = std::numeric_limits<double>::quiet_NaN();
  double xmin_lo = std::numeric_limits<double>::quiet_NaN();  //!< bootstrap 2.5 % / 97.5 % of xmin
  double xmin_hi = std::numeric_limits<double>::quiet_NaN();
  std::size_t bootstrap_ok = 0;  //!< resamples that gave a fit
  BValue b_pos;
  LikelihoodRatio lr;
  std::string note;  //!< why a fit is missing, empty when all is there
};

//! The size statistics of a catalogue's sizes in time order (non-positive sizes are skipped):
//! threshold by spec.xmin_method, the power-law fit and Aki-Utsu b there, maximum curvature,
//! the bootstrap (each resample re-chooses its threshold by the same method), b-positive on all
//! magnitudes, and the LR test at the threshold.
SizeStats size_statistics(const std::vector<double>& sizes_in_time_order, const SizeStatsSpec& spec);

}  // namespace events
