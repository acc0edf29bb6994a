// tests/events/test_catalogue.cpp -- the stress-drop detector on synthetic traces with known drops.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "events/catalogue.hpp"
#include "support.hpp"

using namespace events_test;

namespace {

// |a - b| <= tol for sample numbers.
bool near(std::uint64_t a, std::uint64_t b, std::uint64_t tol) { return (a > b ? a - b : b - a) <= tol; }

}  // namespace

TEST(EventsCatalogue, SawtoothStickSlipWithNoise) {
  // 200 slips of 0.5 every 100 samples, loading 0.005 per sample, noise 0.01 (floor ~ 0.014,
  // threshold ~ 0.07): every slip found, none else. In noise the start and the end are within
  // gap + 1 samples (a noise decrease just before a slip, or just after, joins its run), most
  // within one sample.
  std::vector<KnownDrop> known;
  const double noise = 0.01;
  const auto tr = sawtooth(20000, 100, 0.005, 0.5, noise, 11, &known);
  const auto c = events::catalogue(tr, events::CatalogueSpec{});
  EXPECT_NEAR(c.floor.floor, std::sqrt(2.0) * noise, 0.1 * noise);
  EXPECT_NEAR(c.floor.baseline, 0.005, 0.1 * noise);
  ASSERT_EQ(c.events.size(), known.size());
  std::size_t exact = 0;
  for (std::size_t k = 0; k < known.size(); ++k) {
    const auto& e = c.events[k];
    EXPECT_EQ(e.index, k);
    EXPECT_TRUE(near(e.sample_start, known[k].at - 1, 3)) << k << ": " << e.sample_start;
    EXPECT_TRUE(near(e.sample_end, known[k].at, 3)) << k << ": " << e.sample_end;
    exact += near(e.sample_start, known[k].at - 1, 1) && near(e.sample_end, known[k].at, 1);
    EXPECT_NEAR(e.drop, known[k].drop, 6 * noise) << k;
    EXPECT_DOUBLE_EQ(e.drop, e.sigma_start - e.sigma_end);
    EXPECT_DOUBLE_EQ(e.duration, e.t_end - e.t_start);
    EXPECT_DOUBLE_EQ(e.size, e.drop);
    EXPECT_FALSE(e.truncated);
  }
  EXPECT_GE(double(exact), 0.9 * double(known.size()));
}

TEST(EventsCatalogue, LogDecayGivesNoEventsAndItsAbruptDropsAreFound) {
  // sigma = 3 - 0.5 ln(1 + t / 100): it falls by 2.6 in all, 0.005 per sample at the start
  // (half a noise sigma, a third of a floor), yet no part of it is an event; drops of 0.12 to
  // 0.8 on top are found at their samples with their sizes.
  const double noise = 0.01;
  const std::vector<KnownDrop> drops = {{1500, 0.12}, {4000, 0.3}, {9000, 0.8, 5}, {15000, 0.15, 2}};
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto smooth = events::catalogue(log_decay(20000, 3.0, 0.5, 100.0, noise, {}, seed), {});
    EXPECT_EQ(smooth.events.size(), 0u) << "seed " << seed;
    const auto c = events::catalogue(log_decay(20000, 3.0, 0.5, 100.0, noise, drops, seed), {});
    ASSERT_EQ(c.events.size(), drops.size()) << "seed " << seed;
    for (std::size_t k = 0; k < drops.size(); ++k) {
      const auto& e = c.events[k];
      EXPECT_TRUE(near(e.sample_start, drops[k].at - 1, 3)) << k << ": " << e.sample_start;
      EXPECT_TRUE(near(e.sample_end, drops[k].at + drops[k].over - 1, 3)) << k << ": " << e.sample_end;
      EXPECT_NEAR(e.drop, drops[k].drop, 6 * noise) << k;
    }
  }
}

TEST(EventsCatalogue, PureNoiseGivesAlmostNone) {
  // For white noise of sigma s the floor is sqrt(2) s, and a drop of k floors needs two samples
  // of one run to differ by k sqrt(2) s, i.e. k standard deviations of their difference: at most
  // about N Phi(-k) = 1e5 * 2.9e-7 = 0.03 events expected per trace at k = 5, so at most one.
  std::size_t total = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto c = events::catalogue(white(100000, 0.01, 100 + seed), {});
    EXPECT_LE(c.events.size(), 1u) << "seed " << seed;
    total += c.events.size();
  }
  EXPECT_LE(total, 1u);
  // A much lower threshold does find noise "events": the bound above is the threshold's doing.
  events::CatalogueSpec low;
  low.k = 2.5;
  EXPECT_GT(events::catalogue(white(100000, 0.01, 101), low).events.size(), 10u);
}

TEST(EventsCatalogue, StreamingEqualsBatch) {
  const auto tr = sawtooth(5000, 73, 0.004, 0.3, 0.01, 12);
  const auto c = events::catalogue(tr, {});
  events::EventDetector d(c.params);
  for (const auto& s : tr) d.add(s);
  d.finish();
  ASSERT_EQ(d.events().size(), c.events.size());
  EXPECT_EQ(d.samples(), tr.size());
  for (std::size_t k = 0; k < c.events.size(); ++k) {
    EXPECT_EQ(d.events()[k].sample_start, c.events[k].sample_start);
    EXPECT_EQ(d.events()[k].sample_end, c.events[k].sample_end);
    EXPECT_EQ(d.events()[k].drop, c.events[k].drop);
  }
}

TEST(EventsCatalogue, MemoryGrowsWithEventsNotRows) {
  // A million rows, 1000 slips: the detector holds the 1000 events (and a few numbers).
  events::DetectorParams p;
  p.threshold = 0.1;
  p.step = 0.02;
  p.baseline = 0.001;
  events::EventDetector d(p);
  core::RandomStream rng(13);
  double clean = 0.0;
  for (std::size_t i = 0; i < 1000000; ++i) {
    clean += (i % 1000 == 999) ? -0.5 : 0.001;
    d.add({double(i), clean + 0.002 * rng.normal()});
  }
  d.finish();
  EXPECT_EQ(d.events().size(), 1000u);
  EXPECT_LE(d.events().capacity(), 2048u);
  EXPECT_EQ(d.samples(), 1000000u);
}

TEST(EventsCatalogue, UpwardNoiseInsideADropWithinTheGapAndAClearRiseEndsIt) {
  events::DetectorParams p;
  p.threshold = 0.45;
  p.step = 0.05;
  p.gap = 2;
  auto run = [&](double bump) {
    std::vector<events::Sample> s;
    double v = 2.0;
    for (int i = 0; i < 5; ++i) s.push_back({double(s.size()), v});
    for (int i = 0; i < 10; ++i) {  // a drop of 1.0 over 10 samples with one uptick in the middle
      v += (i == 5) ? bump : -0.1;
      s.push_back({double(s.size()), v});
    }
    for (int i = 0; i < 5; ++i) s.push_back({double(s.size()), v});
    return events::detect(s, p);
  };
  const auto small = run(0.03);  // a small uptick (< step): one event of the whole drop
  ASSERT_EQ(small.size(), 1u);
  EXPECT_EQ(small[0].sample_start, 4u);
  EXPECT_EQ(small[0].sample_end, 14u);
  EXPECT_NEAR(small[0].drop, 0.9 - 0.03, 1e-12);
  const auto big = run(0.2);  // a clear rise: two runs of 0.5 and 0.4 -> only the first reaches 0.45
  ASSERT_EQ(big.size(), 1u);
  EXPECT_EQ(big[0].sample_end, 9u);
  EXPECT_NEAR(big[0].drop, 0.5, 1e-12);
}

TEST(EventsCatalogue, CalmStretchLongerThanTheGapSplitsADrop) {
  events::DetectorParams p;
  p.threshold = 0.25;
  p.step = 0.05;
  p.gap = 1;
  std::vector<events::Sample> s;
  const double steps[] = {0, -0.3, 0, 0, -0.3, 0, 0};  // two drops with two calm samples between
  double v = 1.0;
  for (double d : steps) s.push_back({double(s.size()), v += d});
  EXPECT_EQ(events::detect(s, p).size(), 2u);
  p.gap = 2;
  const auto one = events::detect(s, p);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one[0].drop, 0.6, 1e-12);
}

TEST(EventsCatalogue, ActivityStepSizeAndTruncation) {
  events::DetectorParams p;
  p.threshold = 0.2;
  p.step = 0.02;
  p.system_size = 400;
  std::vector<events::Sample> s;
  const double sig[] = {1.0, 1.01, 1.02, 0.7, 0.6, 0.61, 0.62, 0.63, 0.64, 0.3};
  const double act[] = {0.0, 0.0, 0.1, 5.0, 2.0, 9.0, 0.0, 0.0, 0.0, 1.0};
  for (int i = 0; i < 10; ++i) s.push_back({0.5 * i, sig[i], act[i], 100 * i});
  const auto ev = events::detect(s, p);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].sample_start, 2u);
  EXPECT_EQ(ev[0].sample_end, 4u);
  EXPECT_EQ(ev[0].step_start, 200);
  EXPECT_EQ(ev[0].step_end, 400);
  EXPECT_DOUBLE_EQ(ev[0].t_start, 1.0);
  EXPECT_DOUBLE_EQ(ev[0].duration, 1.0);
  EXPECT_DOUBLE_EQ(ev[0].activity_peak, 5.0);  // the 9.0 comes after the lowest sample
  EXPECT_NEAR(ev[0].size, 400 * 0.42, 1e-9);
  EXPECT_FALSE(ev[0].truncated);
  EXPECT_TRUE(ev[1].truncated);  // still falling when the trace ends
  EXPECT_NEAR(ev[1].drop, 0.34, 1e-12);
  std::vector<events::Sample> noact = {{0, 1.0}, {1, 0.5}, {2, 0.5}, {3, 0.5}, {4, 0.5}};
  const auto e2 = events::detect(noact, p);
  ASSERT_EQ(e2.size(), 1u);
  EXPECT_TRUE(std::isnan(e2[0].activity_peak));
  EXPECT_EQ(e2[0].step_start, -1);
}

TEST(EventsCatalogue, ParametersAreValidatedNamingTheKey) {
  auto message = [](auto f) {
    try {
      f();
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  events::CatalogueSpec s;
  s.k = -1;
  EXPECT_NE(message([&] { s.validate(); }).find("events.k"), std::string::npos);
  s = {};
  s.step_k = 6;
  EXPECT_NE(message([&] { s.validate(); }).find("events.step_k"), std::string::npos);
  s = {};
  s.gap = -1;
  EXPECT_NE(message([&] { s.validate(); }).find("events.gap"), std::string::npos);
  s = {};
  s.system_size = 0;
  EXPECT_NE(message([&] { s.validate(); }).find("events.system_size"), std::string::npos);
  events::DetectorParams p;
  p.threshold = 0;
  EXPECT_THROW(events::EventDetector{p}, core::Error);
}
