// tests/events/test_trace_reader.cpp -- traces streamed from CSV by column names, the tiers' file
// names in a run folder, and the errors of bad files.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "events/trace_reader.hpp"

namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  auto d = fs::temp_directory_path() / ("agingshear_events_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::string error_of(const fs::path& p, const events::TraceColumns& c = {}) {
  try {
    events::TraceStream ts(p, c);
    events::Sample s;
    while (ts.next(s)) {
    }
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(EventsTraceReader, MdTraceByNamesWithActivityAndStep) {
  const auto d = temp_dir("md");
  write(d / "trace.csv",
        "t,strain,sigma_xy,kinetic,step\r\n0,0,0.5,1e-3,0\r\n1,0.01,0.25,2e-3,100\r\n\r\n2,0.02,0.125,4e-3,200");
  EXPECT_EQ(events::trace_path(d), d / "trace.csv");
  events::TraceStream ts(events::trace_path(d), {});
  EXPECT_EQ(ts.columns().sigma, "sigma_xy");
  EXPECT_EQ(ts.columns().activity, "kinetic");
  EXPECT_EQ(ts.columns().step, "step");
  events::Sample s;
  std::vector<events::Sample> got;
  while (ts.next(s)) got.push_back(s);
  ASSERT_EQ(got.size(), 3u);  // the blank line skipped, the last line without a newline read
  EXPECT_EQ(got[2].t, 2.0);
  EXPECT_EQ(got[2].sigma, 0.125);
  EXPECT_EQ(got[2].activity, 4e-3);
  EXPECT_EQ(got[2].step, 200);
  EXPECT_EQ(ts.rows(), 3u);
}

TEST(EventsTraceReader, PtAndStackFilesAndTheStopTraceFallback) {
  const auto d = temp_dir("stack");
  write(d / "stop_trace_aging.csv", "t,sigma,max_rate,margin\n0,1,0.5,0.1\n1,0.9,0.7,0.1\n");
  EXPECT_EQ(events::trace_path(d), d / "stop_trace_aging.csv");
  events::TraceStream ts(d / "stop_trace_aging.csv", {});
  EXPECT_EQ(ts.columns().sigma, "sigma");
  EXPECT_EQ(ts.columns().activity, "max_rate");
  EXPECT_EQ(ts.columns().step, "");
  write(d / "trace_0_aging.csv", "t,x,sigma,g,well\n0,0,1,1,0\n");
  EXPECT_EQ(events::trace_path(d, "trace_0_aging.csv"), d / "trace_0_aging.csv");
  events::TraceColumns none;
  none.activity = "none";
  events::TraceStream pt(d / "trace_0_aging.csv", none);
  EXPECT_EQ(pt.columns().activity, "");
  EXPECT_THROW(events::trace_path(d / "nothing"), core::Error);
  EXPECT_THROW(events::trace_path(d, "nope.csv"), core::Error);
  const auto empty = temp_dir("emptydir");
  EXPECT_THROW(events::trace_path(empty), core::Error);
}

TEST(EventsTraceReader, ChunksOfALargeFileGiveEveryRowExactly) {
  const auto d = temp_dir("big");
  const std::size_t n = 60000;  // ~2.5 MB: lines cross the 1 MiB chunks
  {
    core::CsvWriter w(d / "trace.csv", {"t", "strain", "sigma"});
    for (std::size_t i = 0; i < n; ++i) w.row({0.1 * double(i), 1e-3 * double(i), 1.0 / (1.0 + double(i))});
    w.commit();
  }
  events::TraceStream ts(d / "trace.csv", {});
  events::Sample s;
  std::size_t i = 0;
  bool exact = true;
  while (ts.next(s)) {
    exact = exact && s.t == 0.1 * double(i) && s.sigma == 1.0 / (1.0 + double(i));
    ++i;
  }
  EXPECT_EQ(i, n);
  EXPECT_TRUE(exact);
}

TEST(EventsTraceReader, BadFilesNameTheProblem) {
  const auto d = temp_dir("bad");
  write(d / "a.csv", "t,strain,stress\n0,0,1\n");
  EXPECT_NE(error_of(d / "a.csv").find("no column 'sigma' or 'sigma_xy'"), std::string::npos);
  events::TraceColumns c;
  c.sigma = "sxy";
  write(d / "b.csv", "t,sigma\n0,1\n");
  EXPECT_NE(error_of(d / "b.csv", c).find("no column 'sxy' (events.sigma_column)"), std::string::npos);
  write(d / "c.csv", "t,sigma\n0,1\n1,abc\n");
  EXPECT_NE(error_of(d / "c.csv").find("c.csv:3: column sigma: 'abc' is not a number"), std::string::npos);
  write(d / "d.csv", "t,sigma\n0,1\n1\n");
  EXPECT_NE(error_of(d / "d.csv").find("d.csv:3: a short row"), std::string::npos);
  write(d / "e.csv", "t,sigma\n1,1\n0,1\n");
  EXPECT_NE(error_of(d / "e.csv").find("decreases"), std::string::npos);
  write(d / "f.csv", "");
  EXPECT_NE(error_of(d / "f.csv").find("empty file"), std::string::npos);
  write(d / "g.csv", "t,sigma\n0,nan\n");
  EXPECT_NE(error_of(d / "g.csv").find("not finite"), std::string::npos);
}
