// core/block_stats.hpp -- the standard error of a mean from block averages.
//
// Successive samples of a run (a stress trace, the dwells of one landscape) are correlated, so
// the error of their mean does not fall as 1/sqrt(n). Cut the run into B contiguous blocks, long
// against the correlation time: their means m_b are nearly independent, and
//   sem = sqrt( sum_b w_b (m_b - m)^2 / (W (B - 1)) ),   W = sum_b w_b,
// with w_b the weight of block b (the time it spans; 1 for blocks of equal length) and m the mean
// of the run. Both tiers' flow curves report it as sigma_sem.
#pragma once

#include <vector>

namespace core {

//! sem of B block means `means` with weights `weights` (same length) about the run's mean `mean`
//! (see the header): sqrt(sum_b w_b (m_b - mean)^2 / W / (B - 1)). NaN for B < 2.
double block_sem(const std::vector<double>& means, const std::vector<double>& weights, double mean);

//! sem of B equally weighted block means about their own mean m (the header with w_b = 1):
//! sqrt(sum_b (m_b - m)^2 / (B - 1) / B). NaN for B < 2.
double block_sem(const std::vector<double>& means);

//! Mean, standard deviation and block-mean standard error of equally spaced samples.
struct SampleStats {
  double mean = 0.0;
  double std = 0.0;  //!< sqrt(<(x - mean)^2>), over all n samples (the paper's fluctuation)
  double sem = 0.0;  //!< block_sem of B = min(max(blocks, 2), n) blocks of n / B samples
};

//! SampleStats of `samples` in `blocks` contiguous blocks of n / B samples each (the last
//! n mod B samples enter the mean and std only). All zero for no samples; sem 0 for one.
SampleStats sample_stats(const std::vector<double>& samples, int blocks);

}  // namespace core
