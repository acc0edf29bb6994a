// compare/compare.hpp -- flow curves of any tier read back, read off, mapped onto one another,
// and the lever rule (the one implementation: the layer stack calls it from here).
//
// A flow curve is what a tier writes: `flowcurve.csv` (and `flowcurve_noaging.csv`) with at least
// rate,sigma_mean,sigma_std,sigma_sem, and for the stack and the MD the band's width. This
// library reads those files (never a tier's internals), and calls tier 1's public find_minimum.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace compare {

//! The tier that wrote a curve, from run.json's `tool` ("pt flowcurve", "stack flowcurve",
//! "md flowcurve"); `file` when there is no run.json beside it.
enum class Tier { pt, stack, md, file };
std::string tier_name(Tier t);

//! One flow curve, sorted by rate. `share` is the measured band share delta / L per point (stack:
//! window_sliding / layers; md: band_share), empty when the curve has none; `system_size` is L in
//! the tier's length (layers, or mean disk diameters: band_width / band_share), 0 when unknown.
struct FlowCurve {
  std::string label;              //!< "pt", "md noaging", ...
  std::filesystem::path file;     //!< the CSV it was read from
  Tier tier = Tier::file;
  bool aging = true;              //!< false for flowcurve_noaging.csv or aging.kind = none
  std::vector<double> rate, sigma, std, sem;
  std::vector<double> share;      //!< band share per point (empty: not measured)
  std::vector<double> band_rate;  //!< the band's inner rate per point (empty: not measured)
  std::vector<double> drop_max;   //!< the largest stress drop per point (stack; empty: not measured)
  double system_size = 0.0;       //!< L in layers or disk diameters
  //! The PT element's parameters ("k0=0.3 delta=0.5..1.5 parabolic", from run.json's pt.* or stack.*):
  //! curves with the same element share their units (the stack is N PT interfaces); empty for the others.
  std::string element;
  std::size_t size() const { return rate.size(); }
};

//! Reads one flow-curve CSV: the four columns required (the error names the file and the column),
//! at least two rates, every value finite, rates > 0, std and sem >= 0; sorted by rate.
FlowCurve read_curve_file(const std::filesystem::path& csv, Tier tier = Tier::file, bool aging = true);

//! The curves of a run folder (flowcurve.csv, and flowcurve_noaging.csv when present; a PT run's
//! minimum.csv rates are merged into its aging curve) or of one CSV file; the tier from the
//! run.json beside them. Labels are the tier's name, " noaging" for the reference curve.
std::vector<FlowCurve> load(const std::filesystem::path& run_or_file);

//! A value with its error (one standard deviation).
struct Value {
  double v = 0.0, err = 0.0;
};

//! Herschel-Bulkley fit sigma = sigma_c + A gdot^n (GSL nonlinear least squares, weights 1/sem^2).
//! Errors: the standard deviation over `boots` refits of curves redrawn within their sem, times
//! sqrt(max(1, chi2/dof)) (so a model that misses the points beyond their sem has wider errors).
struct HerschelBulkley {
  bool ok = false;
  Value sigma_c, A, n;
  double chi2_dof = 0.0;
  int points = 0;
};
HerschelBulkley fit_herschel_bulkley(const FlowCurve& c, int boots, std::uint64_t seed);

//! The reentrant minimum (pt::find_minimum: the parabola vertex in log rate through the lowest
//! point and its neighbours; not reentrant when the lowest point is an end of the curve or the
//! depth sigma(lowest rate) - sigma_min is within 2 sem), its errors by the bootstrap; the span of
//! negative slope: the falling run of points that ends at the lowest point, [rate_lo, rate_hi].
struct Minimum {
  bool reentrant = false;
  Value rate, sigma, depth;
  double fall_lo = 0.0, fall_hi = 0.0;  //!< the span of negative slope (rates); 0 when none
};
Minimum find_minimum(const FlowCurve& c, int boots, std::uint64_t seed);

//! The fluctuation dsigma (the paper's sigma_std) at the lowest and highest rates, with the
//! Gaussian estimate err(dsigma) = sem / sqrt(2) (sem = dsigma / sqrt(n_eff)), and their ratio.
struct Fluctuation {
  Value low, high, ratio;
};
Fluctuation fluctuation(const FlowCurve& c);

//! sigma at `rate` on the curve: Steffen's monotone C1 interpolation in log rate (linear for two
//! points), clamped to the end values outside the curve's rates; `sem` receives the interpolated sem.
double sigma_at(const FlowCurve& c, double rate, double* sem = nullptr);

//! The affine map of curve A onto curve B: sigma_B = a sigma_A + b, gdot_B = c gdot_A. Fitted by GSL
//! nonlinear least squares on (a, b, log10 c), residual per point of B inside A's mapped rates
//! r_i = (sigma_B,i - a sigma_A(gdot_B,i / c) - b) / sqrt(sem_B,i^2 + a_w^2 sem_A^2) (a_w: 0, then the
//! fitted |a|, held fixed within each fit so that a cannot grow to hide a misfit), started from a
//! scan of log10 c with (a, b) by weighted linear least squares (among the c that bring the most
//! points of B inside A's mapped rates, the least chi2/dof; that set of points is then kept).
//! Errors from the covariance, scaled by sqrt(max(1, chi2/dof)).
struct MapParams {
  double scan_decades = 4.0;  //!< log10 c scanned in [-scan_decades, +scan_decades] around 0
  int scan_points = 161;
  int min_points = 3;         //!< points of B inside A's mapped rates at least (all pairs together)
  void validate(const std::string& prefix) const;
};
struct MapPoint {
  std::size_t pair = 0;       //!< which (A, B) pair
  double rate = 0.0, sigma = 0.0, mapped = 0.0, residual = 0.0;  //!< B's point, a sigma_A + b there, r_i
};
struct AffineMap {
  bool ok = false;
  Value a, b, log10_c;
  double c = 1.0, chi2_dof = 0.0;
  std::array<double, 9> cov{};  //!< covariance of (a, b, log10 c), row-major, scaled as the errors
  int points = 0;
  std::vector<MapPoint> residuals;
  std::string why;            //!< when !ok
};
//! Fits one map to the pairs (A_k, B_k) together (the same a, b, c for every pair).
AffineMap fit_map(const std::vector<std::pair<const FlowCurve*, const FlowCurve*>>& pairs, const MapParams& p);
//! A stress s of A (error e, independent of the map) in B's units, a s + b, with the map's covariance.
Value map_stress(const AffineMap& m, Value s);
//! A rate of A in B's units, c gdot, its error with the map's.
Value map_rate(const AffineMap& m, Value gdot);
//! The identity map (a = 1, b = 0, c = 1, no errors): curves that share their units.
AffineMap identity_map();
//! A curve in B's units through the map: rate c gdot, sigma a sigma + b, std and sem times |a|.
FlowCurve apply_map(const FlowCurve& c, const AffineMap& m);

//! The lever rule. A point of a banded curve is in the band regime when share_min <= share <=
//! share_max and it does not stick-slip; sigma_0 is the mean stress of those points (its error: the
//! spread of their stresses over sqrt(count), or their sem when that is larger).
struct BandPoint {
  double rate = 0.0, sigma = 0.0, sem = 0.0, share = 0.0, band_rate = 0.0;
  bool stick_slip = false;
};
struct Plateau {
  bool ok = false;
  Value sigma_0;
  int points = 0;
};
inline constexpr double kBandMaxShare = 0.9;  //!< nearly uniform sliding is not a band
Plateau plateau_stress(const std::vector<BandPoint>& pts, double share_min, double share_max = kBandMaxShare);

//! gdot_0 from a homogeneous (reference) curve and a plateau stress sigma_0: the first rate above
//! the minimum where the curve reaches sigma_0 (log-linear between its points); the minimum's rate
//! when sigma_0 lies at or below the minimum (the slowest steady sliding). `min_rate`/`min_sigma`:
//! the minimum if known (else the lowest point). ok = false when the curve never reaches sigma_0.
struct Gdot0 {
  bool ok = false;
  double gdot_0 = 0.0, gdot_min = 0.0, sigma_min = 0.0;
};
Gdot0 gdot_0_on_rising_branch(const std::vector<double>& rate, const std::vector<double>& sigma, double sigma_0,
                              double min_rate = 0.0, double min_sigma = 0.0);

//! The lever rule delta / L = min(1, gdot / gdot_0), and gdot* = gdot_0 delta* / L.
inline double lever_share(double gdot, double gdot_0) { return gdot >= gdot_0 ? 1.0 : gdot / gdot_0; }

//! The lever rule measured on a banded curve: the band-regime points (share in [1/L, 0.9], dsigma <
//! stick_slip_ratio sigma), the plateau sigma_0, gdot_0 measured as the median band rate of those
//! points (gdot / share where the file has no band rate), the thinnest band delta*/L (the
//! smallest share of any point below 0.9) and gdot* = gdot_0 delta* / L.
struct MeasuredLever {
  bool ok = false;
  Plateau plateau;
  Value gdot_0;
  double thinnest_share = 0.0, gdot_star = 0.0;
  std::vector<BandPoint> points;  //!< every point of the curve, with its classification
};
MeasuredLever measured_lever(const FlowCurve& c, double stick_slip_ratio);

//! Fitting the mean field to a curve: the PT parameters whose aging flow curve (tier 1's public
//! pt::flow_curve, exact solver, common random numbers) mapped onto `target` by fit_map has the least
//! chi2/dof, by GSL's Nelder-Mead simplex (gsl_multimin_fminimizer_nmsimplex2) in
//! x = (ln k0, ln(gmax - 1), ln tau, logit w), the law exp_saturation, the wells uniform in
//! [1 - w, 1 + w]: their mean width is not fitted, since scaling it by l scales sigma by l and the
//! rates by l, which the map absorbs (a, c). Each parameter's error: from the curvature of chi2 at
//! the best point (central differences in x), scaled by sqrt(max(1, chi2/dof)): local, and small
//! where the objective is rough (the curves' noise) or the fit has few degrees of freedom.
struct PtFitParams {
  double k0 = 0.3, gmax = 4.0, tau = 10.0, spread = 0.5;  //!< the start (the paper's PT)
  double rate_min = 1e-4, rate_max = 30.0;                 //!< the PT curve's rates, log-spaced
  int rate_points = 25;
  int wells = 600, seeds = 2;                              //!< per rate (after 100 transient wells)
  int max_evals = 100;                                     //!< flow curves at most
  void validate(const std::string& prefix) const;
};
struct PtFitEval {
  double k0 = 0, gmax = 0, tau = 0, spread = 0, chi2_dof = 0;
};
struct PtFit {
  bool ok = false;
  Value k0, gmax, tau, spread;  //!< the best fit and its errors
  AffineMap map;                //!< of the best curve onto the target
  FlowCurve curve;              //!< the best PT curve (its own units)
  double chi2_dof_start = 0.0;
  double chi2_dof = 0.0, dof = 0.0;  //!< at the best: dof = points - 3 (map) - 4 (PT)
  std::vector<PtFitEval> evals;
  double seconds = 0.0;
};
PtFit fit_pt(const FlowCurve& target, const PtFitParams& p, const MapParams& mp, std::uint64_t seed);

}  // namespace compare
