// tests/core/test_block_stats.cpp -- the block-mean standard error: against a hand computation,
// and bit for bit against the two copies the tiers had before it was written once in core
// (layer_stack's sample_statistics, pt_model's pool).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/block_stats.hpp"
#include "core/rng.hpp"

namespace {

// layer_stack::sample_statistics as it was (layer_stack/drivers.cpp before core::sample_stats).
void stack_copy(const std::vector<double>& v, int blocks, double& mean, double& std, double& sem) {
  mean = std = sem = 0.0;
  const std::size_t n = v.size();
  if (n == 0) return;
  double s = 0.0, s2 = 0.0;
  for (double x : v) s += x;
  mean = s / double(n);
  for (double x : v) s2 += (x - mean) * (x - mean);
  std = std::sqrt(s2 / double(n));
  const std::size_t b = std::min<std::size_t>(std::size_t(std::max(blocks, 2)), n);
  const std::size_t per = n / b;
  if (per == 0 || b < 2) return;
  std::vector<double> bm(b, 0.0);
  for (std::size_t k = 0; k < b; ++k) {
    for (std::size_t i = k * per; i < (k + 1) * per; ++i) bm[k] += v[i];
    bm[k] /= double(per);
  }
  double m = 0.0, q = 0.0;
  for (double x : bm) m += x;
  m /= double(b);
  for (double x : bm) q += (x - m) * (x - m);
  sem = std::sqrt(q / double(b - 1) / double(b));
}

// pt::pool's sem as it was (pt_model/drivers.cpp): blocks of every seed, time-weighted, about the
// pooled mean, blocks without time left out.
double pt_copy(const std::vector<std::vector<double>>& block_time, const std::vector<std::vector<double>>& block_sigma,
               double mean) {
  double w = 0, v = 0;
  std::size_t nb = 0;
  for (std::size_t s = 0; s < block_time.size(); ++s)
    for (std::size_t b = 0; b < block_time[s].size(); ++b) {
      if (!(block_time[s][b] > 0)) continue;
      const double mb = block_sigma[s][b] / block_time[s][b];
      w += block_time[s][b];
      v += block_time[s][b] * (mb - mean) * (mb - mean);
      ++nb;
    }
  return nb > 1 ? std::sqrt(v / w / double(nb - 1)) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

TEST(BlockStats, HandComputation) {
  // 1..8 in 4 blocks: block means 1.5, 3.5, 5.5, 7.5 about 4.5, deviations -3, -1, 1, 3:
  // sem = sqrt(20 / 3 / 4); std = sqrt(42 / 8)
  const std::vector<double> v = {1, 2, 3, 4, 5, 6, 7, 8};
  const auto s = core::sample_stats(v, 4);
  EXPECT_DOUBLE_EQ(s.mean, 4.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(42.0 / 8.0));
  EXPECT_DOUBLE_EQ(s.sem, std::sqrt(20.0 / 12.0));
  EXPECT_DOUBLE_EQ(core::block_sem({1.5, 3.5, 5.5, 7.5}), std::sqrt(20.0 / 12.0));
  // a ninth sample enters the mean and std but no block (4 blocks of 2)
  const auto t = core::sample_stats({1, 2, 3, 4, 5, 6, 7, 8, 100}, 4);
  EXPECT_DOUBLE_EQ(t.mean, 136.0 / 9.0);
  EXPECT_DOUBLE_EQ(t.sem, std::sqrt(20.0 / 12.0));
  // weighted: means 1 and 3 over times 1 and 3 about the run's mean 2.5:
  // (1 * 1.5^2 + 3 * 0.5^2) / 4 / 1 = 0.75
  EXPECT_DOUBLE_EQ(core::block_sem({1.0, 3.0}, {1.0, 3.0}, 2.5), std::sqrt(0.75));
  // equal weights about the blocks' mean: the unweighted form
  EXPECT_DOUBLE_EQ(core::block_sem({1.5, 3.5, 5.5, 7.5}, {2, 2, 2, 2}, 4.5), std::sqrt(20.0 / 12.0));
}

TEST(BlockStats, TooFewBlocks) {
  EXPECT_TRUE(std::isnan(core::block_sem({2.0})));
  EXPECT_TRUE(std::isnan(core::block_sem({2.0}, {1.0}, 2.0)));
  EXPECT_TRUE(std::isnan(core::block_sem({}, {}, 0.0)));
  const auto none = core::sample_stats({}, 16);
  EXPECT_EQ(none.mean, 0.0);
  EXPECT_EQ(none.sem, 0.0);
  const auto one = core::sample_stats({3.0}, 16);
  EXPECT_EQ(one.mean, 3.0);
  EXPECT_EQ(one.std, 0.0);
  EXPECT_EQ(one.sem, 0.0);
  // fewer samples than blocks: one sample a block
  const auto few = core::sample_stats({1.0, 2.0, 3.0}, 16);
  EXPECT_DOUBLE_EQ(few.sem, std::sqrt(2.0 / 2.0 / 3.0));
}

TEST(BlockStats, SameBitsAsTheTiersCopies) {
  core::RandomStream r(15);
  for (int trial = 0; trial < 200; ++trial) {
    // the stack: a correlated trace (random walk around a level), any length and block count
    const std::size_t n = 1 + std::size_t(r.uniform() * 5000);
    const int blocks = 2 + int(r.uniform() * 40);
    std::vector<double> v(n);
    double x = 1.5;
    for (auto& s : v) s = (x += 0.01 * r.normal()) + 0.1 * r.normal();
    double mean, std, sem;
    stack_copy(v, blocks, mean, std, sem);
    const auto got = core::sample_stats(v, blocks);
    EXPECT_EQ(got.mean, mean) << n << " samples, " << blocks << " blocks";
    EXPECT_EQ(got.std, std);
    EXPECT_EQ(got.sem, sem);
    // tier 1: seeds x blocks of dwell time and int sigma dt, some blocks without time
    const int seeds = 1 + int(r.uniform() * 4), nb = 1 + int(r.uniform() * 20);
    std::vector<std::vector<double>> bt(static_cast<std::size_t>(seeds)), bs(static_cast<std::size_t>(seeds));
    std::vector<double> means, weights;
    double T = 0.0, I = 0.0;
    for (int s = 0; s < seeds; ++s)
      for (int b = 0; b < nb; ++b) {
        const double t = r.uniform() < 0.1 ? 0.0 : r.uniform(1.0, 500.0);
        const double sig = t * r.uniform(1.0, 4.0);
        bt[std::size_t(s)].push_back(t);
        bs[std::size_t(s)].push_back(sig);
        T += t;
        I += sig;
        if (t > 0) {
          means.push_back(sig / t);
          weights.push_back(t);
        }
      }
    const double pooled = T > 0 ? I / T : 0.0;
    const double ref = pt_copy(bt, bs, pooled), sem_pt = core::block_sem(means, weights, pooled);
    if (std::isnan(ref))
      EXPECT_TRUE(std::isnan(sem_pt));
    else
      EXPECT_EQ(sem_pt, ref) << seeds << " seeds x " << nb << " blocks";
  }
}
