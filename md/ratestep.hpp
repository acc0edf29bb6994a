// md/ratestep.hpp -- rate steps (the paper's figure v1_v2): the strain rate switched between two
// values, cycle after cycle, and the stress of the cycles superposed and averaged.
//
// Schedule: a warm-up at rates[0] (the band forms and ages), then `cycles` times a half cycle at
// rates[1] and one at rates[0], each of `step_strain`. Each half cycle's stress is binned in the
// strain since its step (`bins` bins over [0, step_strain]; the sample taken at the step itself
// belongs to the old rate and is left out); per half cycle and for the mean over
// the cycles: the steady value sigma_ss (mean of the bins of its second half), the extremum in
// its first half (the peak after a step up, the trough after a step down), the excess
// |extremum - sigma_ss| (overshoot after a step up, undershoot after a step down) and the
// relaxation strain (strain since the step at which the curve, after the extremum, first comes
// within excess / e of sigma_ss). Velocity weakening: sigma_ss(slow) - sigma_ss(fast) > 0; the
// rate-and-state combination a - b = d sigma_ss / d ln gdot = (sigma_ss(fast) - sigma_ss(slow)) /
// ln(fast / slow).
#pragma once

#include <cstdint>
#include <vector>

#include "md/schedule.hpp"

namespace md {

struct RateStepSpec {
  std::vector<double> rates = {0.01, 0.001};  //!< rates[0]: warm-up and second half; rates[1]: first half
  int cycles = 7;
  double step_strain = 1.0;    //!< strain of each half cycle
  double warmup_strain = 2.0;  //!< strain at rates[0] before the first step
  int bins = 60;               //!< bins of strain since the step, per half cycle
  void validate() const;
};

//! warm-up, then cycles x (rates[1], rates[0]); labels "warmup", "up" or "down" (the step into it).
Schedule rate_step_schedule(const RateStepSpec& spec);

//! One half cycle (or the mean over the cycles of one rate), binned in strain since its step.
struct RateStepCurve {
  int cycle = -1;            //!< -1: the mean over the cycles
  double rate = 0.0, rate_before = 0.0;
  std::vector<double> strain;  //!< bin centres (strain since the step)
  std::vector<double> sigma;   //!< mean stress per bin (NaN: no sample)
  std::vector<double> sigma_std;  //!< the mean curve: std over the cycles per bin
  double sigma_ss = 0.0;      //!< mean of the bins of the second half
  double extremum = 0.0;      //!< peak (step up) or trough (step down) in the first half
  double extremum_strain = 0.0;
  double excess = 0.0;        //!< |extremum - sigma_ss|: the overshoot or undershoot
  double relax_strain = 0.0;  //!< strain since the step where |sigma - sigma_ss| <= excess / e after the extremum (NaN: not reached)
  bool up() const { return rate > rate_before; }
};

struct RateStepResult {
  std::vector<RateStepCurve> halves;  //!< every half cycle, in order
  RateStepCurve mean_slow, mean_fast; //!< the means over the cycles
  //! over the cycles: mean and standard error
  double ss_slow = 0, ss_slow_sem = 0, ss_fast = 0, ss_fast_sem = 0;
  double overshoot = 0, overshoot_sem = 0, undershoot = 0, undershoot_sem = 0;
  double weakening = 0, weakening_sem = 0;  //!< sigma_ss(slow) - sigma_ss(fast)
  double a_minus_b = 0, a_minus_b_sem = 0;  //!< (ss_fast - ss_slow) / ln(fast / slow)
};

//! From the samples (step, strain, sigma) of a rate-step run of `spec` at time step dt.
RateStepResult analyze_rate_steps(const std::vector<double>& step, const std::vector<double>& strain,
                                  const std::vector<double>& sigma, const RateStepSpec& spec, double dt);

}  // namespace md
