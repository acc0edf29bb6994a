// tests/core/test_rng.cpp -- random streams: reproducible, splittable, sane moments; threads.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "core/signals.hpp"
#include "core/threads.hpp"

namespace {

TEST(RandomStream, SameSeedSameNumbers) {
  core::RandomStream a(123), b(123), c(124);
  for (int i = 0; i < 100; ++i) {
    auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    EXPECT_NE(x, c.next_u64());
  }
}

TEST(RandomStream, SplitIsIndependentOfParentUse) {
  core::RandomStream root(9);
  auto s1 = root.split(3);
  root.uniform();  // drawing from the parent does not change its children
  auto s2 = root.split(3);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(s1.next_u64(), s2.next_u64());
  std::set<std::uint64_t> firsts;
  for (std::uint64_t k = 0; k < 1000; ++k) firsts.insert(root.split(k).next_u64());
  EXPECT_EQ(firsts.size(), 1000u);
}

TEST(RandomStream, UniformAndNormalMoments) {
  core::RandomStream r(5);
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    double u = r.uniform(0.5, 1.5);
    ASSERT_GE(u, 0.5);
    ASSERT_LT(u, 1.5);
    su += u;
    su2 += u * u;
    double g = r.normal();
    sn += g;
    sn2 += g * g;
  }
  EXPECT_NEAR(su / n, 1.0, 0.005);
  EXPECT_NEAR(su2 / n - (su / n) * (su / n), 1.0 / 12.0, 0.002);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.01);
}

TEST(Threads, ParallelForIsDeterministicAndPropagatesErrors) {
  std::vector<double> one(64), two(64);
  auto work = [](std::vector<double>& out) {
    return [&out](std::size_t i) {
      core::RandomStream s = core::RandomStream(1).split(i);
      double acc = 0;
      for (int k = 0; k < 1000; ++k) acc += s.uniform();
      out[i] = acc;
    };
  };
  core::set_threads(1);
  core::parallel_for(one.size(), work(one));
  core::set_threads(2);
  core::parallel_for(two.size(), work(two));
  EXPECT_EQ(one, two);
  try {
    core::parallel_for(10, [](std::size_t i) {
      if (i == 3 || i == 7) throw core::Error("task " + std::to_string(i));
    });
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_STREQ(e.what(), "task 3");  // the lowest failing index, whatever the schedule
  }
}

TEST(Signals, StopFlag) {
  core::request_stop(false);
  EXPECT_FALSE(core::stop_requested());
  core::request_stop(true);
  EXPECT_TRUE(core::stop_requested());
  core::request_stop(false);
}

}  // namespace
