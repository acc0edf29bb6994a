// tests/md/test_team.cpp -- the engine's thread team (signals, barrier) and the balanced split.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "md/src/team.hpp"

using md::detail::Balance;
using md::detail::Team;

// The barrier: after wait() every thread sees what the others wrote before it.
TEST(Team, BarrierOrdersMemory) {
  constexpr int kRounds = 2000;
  Team team(2);
  std::vector<int> a(kRounds, -1), b(kRounds, -1);
  int bad = 0;
  std::thread other([&] {
    for (int r = 0; r < kRounds; ++r) {
      b[r] = r;
      team.wait(2);
      if (a[r] != r) ++bad;
      team.wait(2);  // nobody writes round r + 1 before both have read round r
    }
  });
  int bad0 = 0;
  for (int r = 0; r < kRounds; ++r) {
    a[r] = r;
    team.wait(2);
    if (b[r] != r) ++bad0;
    team.wait(2);
  }
  other.join();
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(bad0, 0);
}

// The gather's dependence: thread 1 waits until thread 0 has finished the same pass; the steps'
// start and finish signals go one way each.
TEST(Team, PassesAndStepSignals) {
  constexpr unsigned kSteps = 500;
  Team team(2);
  std::vector<unsigned> written(kSteps + 1, 0), seen(kSteps + 1, 0), back(kSteps + 1, 0);
  std::thread worker([&] {
    for (unsigned it = 1; it <= kSteps; ++it) {
      team.await_start(it);
      const unsigned pass = team.begin_pass(1);
      team.wait_done_below(1, pass);  // thread 0's pair pass of this pass is done
      seen[it] = written[it];
      back[it] = it;
      team.finish(1, it);
    }
  });
  for (unsigned it = 1; it <= kSteps; ++it) {
    team.start(it);
    const unsigned pass = team.begin_pass(0);
    written[it] = 1000 + it;
    team.mark_done(0, pass);
    team.await_finish(2, it);
    ASSERT_EQ(back[it], it);  // thread 1's work of step it is visible after await_finish
  }
  worker.join();
  for (unsigned it = 1; it <= kSteps; ++it) EXPECT_EQ(seen[it], 1000 + it) << "step " << it;
}

namespace {
// Runs the balancer with threads whose blocks cost c0 and c1 seconds each until the split
// stops moving; returns the first block of thread 1.
std::size_t settle(double c0, double c1, std::size_t nb) {
  Balance bal;
  bal.fit(nb, 2);
  for (int round = 0; round < 200; ++round) {
    for (int pass = 0; pass < Balance::kPasses; ++pass) {
      bal.busy[0].busy += c0 * double(bal.bounds[1] - bal.bounds[0]);
      bal.busy[1].busy += c1 * double(bal.bounds[2] - bal.bounds[1]);
      bal.rebalance();
    }
  }
  return bal.bounds[1];
}
}  // namespace

// The split moves blocks from the slower thread until the predicted times balance; equal
// threads keep the even split; the ends never move and no thread is left without blocks.
TEST(Balance, MovesBlocksTowardsTheFasterThread) {
  EXPECT_EQ(settle(1.0, 1.0, 12), 6u);
  EXPECT_EQ(settle(2.0, 1.0, 12), 4u);   // thread 0 half as fast: a third of the blocks
  EXPECT_EQ(settle(1.0, 2.0, 12), 8u);
  EXPECT_EQ(settle(1.0, 1.02, 12), 6u);  // within the 3 % margin: no move
  EXPECT_EQ(settle(100.0, 1.0, 12), 1u);  // at least one block each
  Balance bal;
  bal.fit(12, 2);
  EXPECT_EQ(bal.bounds, (std::vector<std::size_t>{0, 6, 12}));
  bal.bounds[1] = 3;
  bal.fit(12, 2);  // same size: the split is kept
  EXPECT_EQ(bal.bounds[1], 3u);
  bal.fit(20, 2);  // another size: a new even split
  EXPECT_EQ(bal.bounds, (std::vector<std::size_t>{0, 10, 20}));
}
