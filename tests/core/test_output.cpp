// tests/core/test_output.cpp -- CSV round trip, atomic writes, run.json.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/growing_csv.hpp"
#include "core/rng.hpp"
#include "core/run_info.hpp"

namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  auto d = fs::temp_directory_path() / ("agingshear_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Csv, RoundTripIsExact) {
  auto d = temp_dir("csv");
  core::RandomStream rng(7);
  std::vector<std::vector<double>> rows;
  {
    core::CsvWriter w(d / "t.csv", {"rate", "sigma_mean", "sigma_std"});
    for (int i = 0; i < 50; ++i) {
      std::vector<double> r = {rng.uniform() * 1e-7, rng.normal() * 1e5, rng.uniform()};
      rows.push_back(r);
      w.row(r);
    }
    w.row({0.1, -0.0, 1e-310});  // a denormal survives too
    rows.push_back({0.1, -0.0, 1e-310});
    w.commit();
  }
  auto t = core::read_csv(d / "t.csv");
  EXPECT_EQ(t.columns, (std::vector<std::string>{"rate", "sigma_mean", "sigma_std"}));
  ASSERT_EQ(t.rows.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(t.rows[i][j], rows[i][j]) << i << "," << j;
  EXPECT_EQ(t.values("sigma_std").size(), rows.size());
  EXPECT_THROW(t.column("nope"), core::Error);
  fs::remove_all(d);
}

TEST(Csv, NonFiniteValuesAreWrittenReadably) {
  EXPECT_EQ(core::format_double(NAN), "nan");
  EXPECT_EQ(core::format_double(INFINITY), "inf");
  EXPECT_EQ(core::format_double(0.5), "0.5");
}

TEST(Csv, WrongRowWidthIsAnError) {
  auto d = temp_dir("csvw");
  core::CsvWriter w(d / "t.csv", {"a", "b"});
  EXPECT_THROW(w.row({1.0}), core::Error);
  fs::remove_all(d);
}

TEST(AtomicFile, InterruptedWriteLeavesNoPartialFile) {
  auto d = temp_dir("atomic");
  auto path = d / "flowcurve.csv";
  // An earlier complete file stays untouched by an interrupted rewrite.
  core::write_file_atomic(path, "old,complete\n");
  try {
    core::CsvWriter w(path, {"rate", "sigma"});
    for (int i = 0; i < 1000; ++i) w.row({double(i), double(i)});
    throw std::runtime_error("interrupted");  // the run dies before commit()
  } catch (const std::runtime_error&) {
  }
  std::ifstream in(path);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(all, "old,complete\n");
  // No temporary file is left behind either.
  int files = 0;
  for (auto& e : fs::directory_iterator(d)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  // And a new file that was never committed does not appear at all.
  {
    core::CsvWriter w(d / "new.csv", {"a"});
    w.row({1.0});
  }
  EXPECT_FALSE(fs::exists(d / "new.csv"));
  fs::remove_all(d);
}

TEST(AtomicFile, UnwritableDirectoryIsAClearError) {
  try {
    core::write_file_atomic("/nonexistent-dir/x.csv", "x");
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv"), std::string::npos);
  }
}

TEST(RunInfo, WritesParametersVersionSeed) {
  auto d = temp_dir("runinfo");
  auto cfg = core::Config::from_defaults("[pt]\nk0 = 0.3\n");
  core::RunInfo info("pt flowcurve", cfg, 42, 2);
  info.result("sigma_c", 1.25);
  info.write(d);
  std::ifstream in(d / "run.json");
  auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["tool"], "pt flowcurve");
  EXPECT_EQ(j["seed"], 42);
  EXPECT_EQ(j["threads"], 2);
  EXPECT_EQ(j["parameters"]["pt"]["k0"], 0.3);
  EXPECT_EQ(j["results"]["sigma_c"], 1.25);
  EXPECT_EQ(j["version"], core::version());
  EXPECT_FALSE(j["git_revision"].get<std::string>().empty());
  EXPECT_GE(j["wall_seconds"].get<double>(), 0.0);
  fs::remove_all(d);
}

}  // namespace

// GrowingCsv: rows written at flushes, and a resume that keeps the rows up to the checkpoint.
TEST(GrowingCsv, ResumeKeepsRowsUpToTheKeyAndDropsATornLine) {
  const auto dir = std::filesystem::temp_directory_path() / "agingshear_test_growing";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto read = [](const std::filesystem::path& p) {
    std::ifstream f(p);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  {
    core::GrowingCsv g(dir / "a.csv", {"t", "step"}, "step");
    g.add({0.5, 10});
    g.flush();
    g.add({1.5, 20});
    g.add({2.5, 30});
    g.flush();
    EXPECT_EQ(read(dir / "a.csv"), "t,step\n0.5,10\n1.5,20\n2.5,30\n");
  }
  {  // a kill during an append leaves a partial line; the checkpoint was at step 20
    std::ofstream f(dir / "a.csv", std::ios::app);
    f << "3.5,4";
  }
  core::GrowingCsv g(dir / "a.csv", {"t", "step"}, "step");
  EXPECT_EQ(g.resume(dir / "a.csv", 20), 2u);
  EXPECT_EQ(read(dir / "a.csv"), "t,step\n0.5,10\n1.5,20\n");
  g.add({2.5, 30});
  g.flush();
  EXPECT_EQ(read(dir / "a.csv"), "t,step\n0.5,10\n1.5,20\n2.5,30\n");
  // into another file, from an older version with fewer columns: padded with nan
  core::GrowingCsv wide(dir / "b.csv", {"t", "step", "extra"}, "step");
  EXPECT_EQ(wide.resume(dir / "a.csv", 1e9), 3u);
  EXPECT_EQ(read(dir / "b.csv"), "t,step,extra\n0.5,10,nan\n1.5,20,nan\n2.5,30,nan\n");
  // a file of another kind is refused, a missing one is no rows
  core::GrowingCsv other(dir / "c.csv", {"x", "step"}, "step");
  EXPECT_THROW(other.resume(dir / "a.csv", 20), core::Error);
  EXPECT_EQ(other.resume(dir / "missing.csv", 20), 0u);
  EXPECT_FALSE(std::filesystem::exists(dir / "c.csv"));
  std::filesystem::remove_all(dir);
}
