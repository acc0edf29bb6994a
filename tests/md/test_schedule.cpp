// tests/md/test_schedule.cpp -- schedules (md/schedule.hpp) and what the protocols built on them
// measure: segment bookkeeping, one segment equal to md::run_shear bit for bit, rates and
// frozen aging per segment, the counters restarted with the ages kept, the rate-step analysis
// on a constructed trace, the velocity profile, the band windows, the position frames.
#include <filesystem>

#include "md/frames.hpp"
#include "md/profile.hpp"
#include "md/ratestep.hpp"
#include "md/schedule.hpp"
#include "md/slow_drive.hpp"
#include "md/stop.hpp"
#include "support.hpp"

namespace {

struct Recorder : ShearObserver {
  std::vector<double> rows;
  std::vector<std::size_t> done;
  std::vector<double> rates;
  void sample(const Engine& e, const Analysis& a) override {
    rows.push_back(e.last().interaction.xy);
    rows.push_back(e.box().ly);
    rows.push_back(a.mean_g);
    rates.push_back(e.box().rate);
  }
  void segment_done(const Engine&, std::size_t k) override { done.push_back(k); }
};

Engine sheared(double rate) {
  const auto& pk = packing200();
  Params q;
  q.barostat = Barostat::normal;
  return start_shear(pk.p, pk.box, q, log_aging(), rate);
}

}  // namespace

TEST(Schedule, SegmentsCountTheirSteps) {
  const Schedule s = {{"a", 0.01, 0.1, 0.0, false}, {"b", 0.0, 0.0, 5.0, true}, {"c", 0.002, 0.0, 0.0, false},
                      {"d", 0.002, 0.01, 0.0, false}};
  const auto ends = segment_ends(s, 0.01);
  ASSERT_EQ(ends.size(), 4u);
  EXPECT_EQ(ends[0], 1000);  // 0.1 / (0.01 * 0.01)
  EXPECT_EQ(ends[1], 1500);  // 5 / 0.01
  EXPECT_EQ(ends[2], 1500);  // no length: skipped
  EXPECT_EQ(ends[3], 2000);
  EXPECT_EQ(segment_at(s, 0.01, 0), 0u);
  EXPECT_EQ(segment_at(s, 0.01, 999), 0u);
  EXPECT_EQ(segment_at(s, 0.01, 1000), 1u);
  EXPECT_EQ(segment_at(s, 0.01, 1500), 3u);
  EXPECT_EQ(segment_at(s, 0.01, 2000), 4u);
  EXPECT_THROW(segment_steps({"x", 0.0, 0.1, 0.0, false}, 0.01), core::Error);  // a strain at rate 0
}

TEST(Schedule, OneSegmentIsRunShearBitForBit) {
  ShearSpec io;
  io.strain = 0.04;  // 400 steps of strain 1e-4
  io.sample_every = 20;
  Engine a = sheared(0.01), b = sheared(0.01);
  Recorder ra, rb;
  ASSERT_EQ(run_shear(a, io, ra), ShearEnd::done);
  ASSERT_EQ(run_schedule(b, {{"shear", 0.01, 0.04, 0.0, false}}, io, log_aging(), rb), ShearEnd::done);
  EXPECT_EQ(a.step_count(), 400);
  EXPECT_EQ(b.step_count(), 400);
  expect_same_bits(ra.rows, rb.rows);
  EXPECT_EQ(rb.done, std::vector<std::size_t>{0});
}

TEST(Schedule, EachSegmentSetsItsRateAndAging) {
  ShearSpec io;
  io.sample_every = 50;
  Engine e = sheared(0.01);
  Recorder r;
  const Schedule s = {{"fast", 0.01, 0.02, 0.0, false}, {"rest", 0.0, 0.0, 3.0, true}, {"slow", 0.001, 0.002, 0.0, false}};
  ASSERT_EQ(run_schedule(e, s, io, log_aging(), r), ShearEnd::done);
  EXPECT_EQ(e.step_count(), 200 + 300 + 200);
  EXPECT_NEAR(e.strain(), 0.02 + 0.002, 1e-12);  // no strain while resting
  EXPECT_EQ(r.done, (std::vector<std::size_t>{0, 1, 2}));
  // samples at steps 0, 50, ..., 700: the rate of the segment they fall in
  ASSERT_EQ(r.rates.size(), 15u);
  EXPECT_EQ(r.rates[4], 0.01);   // step 200, the end of the first segment
  EXPECT_EQ(r.rates[5], 0.0);    // step 250
  EXPECT_EQ(r.rates[10], 0.0);   // step 500
  EXPECT_EQ(r.rates[11], 0.001); // step 550
  EXPECT_FALSE(e.aging().frozen);
  // while frozen the contacts' ages stood still: the rest's mean G at its end equals its start
  // but for contacts that opened or formed (few in a resting packing)
  const double g_start = r.rows[3 * 4 + 2], g_end = r.rows[3 * 10 + 2];
  EXPECT_NEAR(g_end, g_start, 0.05 * g_start);
}

TEST(Schedule, RestartCountersKeepsTheAges) {
  Engine e = sheared(0.01);
  e.run(300);
  const auto before = e.contacts();
  e.restart_counters();
  EXPECT_EQ(e.step_count(), 0);
  EXPECT_EQ(e.time(), 0.0);
  EXPECT_EQ(e.strain(), 0.0);
  const auto after = e.contacts();
  ASSERT_EQ(before.size(), after.size());
  for (std::size_t k = 0; k < before.size(); ++k) EXPECT_EQ(before[k].age, after[k].age);
  e.run(10);  // and it goes on
  EXPECT_EQ(e.step_count(), 10);
}

TEST(RateStep, ScheduleAndMeasuresOfAConstructedTrace) {
  RateStepSpec spec;
  spec.rates = {0.01, 0.001};
  spec.cycles = 3;
  spec.step_strain = 0.1;
  spec.warmup_strain = 0.05;
  spec.bins = 20;
  const Schedule s = rate_step_schedule(spec);
  ASSERT_EQ(s.size(), 7u);
  EXPECT_EQ(s[1].label, "down");
  EXPECT_EQ(s[2].label, "up");
  // a trace: after a step down an undershoot 0.03 below 1.0 decaying in strain 0.01; after a
  // step up an overshoot 0.02 above 0.9 decaying likewise (so sigma_ss(slow) = 1.0 > 0.9)
  const double dt = 0.01;
  const auto ends = segment_ends(s, dt);
  std::vector<double> step, strain, sigma;
  std::vector<double> g_at(ends.size(), 0.0);  // strain at each segment's end
  for (std::size_t k = 0; k < ends.size(); ++k)
    g_at[k] = (k ? g_at[k - 1] : 0.0) + double(ends[k] - (k ? ends[k - 1] : 0)) * s[k].rate * dt;
  for (std::int64_t k = 0, seg = 0; k <= ends.back(); k += 10) {
    while (seg + 1 < std::int64_t(ends.size()) && k > ends[seg]) ++seg;
    const std::int64_t begin = seg ? ends[seg - 1] : 0;
    const double x = double(k - begin) * s[seg].rate * dt;  // strain since the segment's step
    step.push_back(double(k));
    strain.push_back((seg ? g_at[seg - 1] : 0.0) + x);
    const double shape = x / 0.01 * std::exp(1.0 - x / 0.01);  // 0 at the step, peak 1 at 0.01
    if (seg == 0) sigma.push_back(0.9);
    else if (s[seg].label == "down") sigma.push_back(1.0 - 0.03 * shape);
    else sigma.push_back(0.9 + 0.02 * shape);
  }
  const RateStepResult r = analyze_rate_steps(step, strain, sigma, spec, dt);
  ASSERT_EQ(r.halves.size(), 6u);
  EXPECT_NEAR(r.ss_slow, 1.0, 1e-3);
  EXPECT_NEAR(r.ss_fast, 0.9, 1e-3);
  EXPECT_NEAR(r.weakening, 0.1, 2e-3);
  EXPECT_LT(r.a_minus_b, 0.0);  // velocity weakening
  EXPECT_NEAR(r.undershoot, 0.03, 0.003);
  EXPECT_NEAR(r.overshoot, 0.02, 0.002);
  EXPECT_NEAR(r.mean_slow.extremum_strain, 0.01, 0.006);
  EXPECT_GT(r.mean_fast.relax_strain, r.mean_fast.extremum_strain);
  EXPECT_LT(r.mean_fast.relax_strain, 0.06);
}

TEST(RateStep, BadSpecsNameTheirKey) {
  RateStepSpec s;
  s.rates = {0.01};
  EXPECT_THROW(s.validate(), core::Error);
  s.rates = {0.01, 0.0};
  try {
    s.validate();
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("ratestep.rates"), std::string::npos);
  }
}

TEST(VelocityProfile, MeansPerRow) {
  Particles p;
  p.resize(4);
  p.y = {0.5, 1.5, 1.6, 3.9};
  p.vx = {1.0, 2.0, 4.0, -1.0};
  VelocityProfile v(4);
  v.add(p, 4.0);
  v.add(p, 4.0);
  const auto u = v.mean();
  EXPECT_EQ(u, (std::vector<double>{1.0, 3.0, 0.0, -1.0}));
  EXPECT_EQ(v.samples(), 2u);
}

TEST(BandWindows, UniformShearOfAnAffineFlowHasShareOne) {
  // a packing moved affinely (no forces: V0 = 0 and a pair-free dilute box would do; here the
  // windows see the imposed profile of a freshly sheared packing over a short window)
  SlowDriveSpec spec;
  spec.band_strain = 0.0;
  spec.rate = 0.01;
  spec.strain = 0.02;
  spec.window = 0.01;  // 100 steps
  const Schedule s = slow_drive_schedule(spec);
  ASSERT_EQ(s.size(), 2u);
  Engine e = sheared(0.01);
  std::vector<BandWindow> got;
  BandWindows w(s, e.params().dt, 10, 0.5, [&](const BandWindow& b) { got.push_back(b); });
  ShearSpec io;
  io.sample_every = 10;
  ASSERT_EQ(run_schedule(e, s, io, log_aging(), w), ShearEnd::done);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].step_start, 0);
  EXPECT_EQ(got[0].step_end, 100);
  EXPECT_EQ(got[1].step_start, 100);
  EXPECT_EQ(got[1].samples, 10u);
  // just after the start the flow is the affine profile added to the velocities: uniform
  EXPECT_GT(got[0].band.share, 0.9);
  EXPECT_NEAR(got[0].band.rate, 0.01, 0.003);
}

TEST(StopSpec, RestAtRateZeroAfterTheDrive) {
  StopSpec spec;
  spec.drive_strain = 0.05;
  spec.window = 0.02;
  const Schedule s = stop_schedule(spec, true);
  ASSERT_EQ(s.size(), 4u);  // 0.02, 0.02, 0.01, rest
  EXPECT_NEAR(s[2].strain, 0.01, 1e-12);
  EXPECT_EQ(s[3].rate, 0.0);
  EXPECT_TRUE(s[3].aging_frozen);
  EXPECT_FALSE(s[0].aging_frozen);
  spec.window = 1.0;
  EXPECT_THROW(spec.validate(), core::Error);  // a window longer than the drive
}

TEST(FrameFile, FramesInIdOrderAndResumeCutsAfterTheStep) {
  const auto dir = std::filesystem::temp_directory_path() / "agingshear_frames_test";
  std::filesystem::create_directories(dir);
  Engine e = sheared(0.01);
  FrameFile f(dir / "frames.bin");
  for (int k = 0; k < 3; ++k) {
    e.run(100);
    f.add(e);
    f.flush();
  }
  const auto n = std::int32_t(e.particles().size());
  EXPECT_EQ(std::filesystem::file_size(dir / "frames.bin"), 12 + 3 * frame_bytes(n));
  FrameFile g(dir / "again.bin");
  EXPECT_EQ(g.resume(dir / "frames.bin", 200), 2u);  // frames at steps 100 and 200
  EXPECT_EQ(std::filesystem::file_size(dir / "again.bin"), 12 + 2 * frame_bytes(n));
  g.add(e);
  g.flush();
  EXPECT_EQ(std::filesystem::file_size(dir / "again.bin"), 12 + 3 * frame_bytes(n));
  // the positions of the last frame, by id
  std::ifstream in(dir / "again.bin", std::ios::binary);
  in.seekg(std::streamoff(12 + 2 * frame_bytes(n) + 48));
  std::vector<float> x(static_cast<std::size_t>(n));
  in.read(reinterpret_cast<char*>(x.data()), std::streamsize(4 * n));
  const auto& p = e.particles();
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(x[std::size_t(p.id[i])], float(p.x[i]));
  std::filesystem::remove_all(dir);
}
