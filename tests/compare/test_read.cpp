// tests/compare/test_read.cpp -- flow curves read from files and run folders; bad files refused with the
// file and the column named.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "compare/compare.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path p;
  TempDir() {
    p = fs::temp_directory_path() / ("compare_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                     "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(p);
    fs::create_directories(p);
  }
  ~TempDir() { fs::remove_all(p); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(p / name) << text;
    return p / name;
  }
};

// The message of the core::Error that f throws ("" if none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(CompareRead, AFileSortedByRate) {
  TempDir d;
  const auto f = d.write("c.csv", "rate,sigma_mean,sigma_std,sigma_sem,extra\n1,2,0.1,0.01,7\n0.1,3,0.2,0.02,7\n10,4,0.3,0.03,7\n");
  const auto c = compare::read_curve_file(f);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_DOUBLE_EQ(c.rate[0], 0.1);
  EXPECT_DOUBLE_EQ(c.sigma[0], 3.0);
  EXPECT_DOUBLE_EQ(c.sem[2], 0.03);
  EXPECT_TRUE(c.share.empty());
}

TEST(CompareRead, MissingColumnNamesFileAndColumn) {
  TempDir d;
  const auto f = d.write("t.csv", "t,sigma\n0,1\n1,2\n");
  const auto msg = error_of([&] { compare::read_curve_file(f); });
  EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("no column 'rate'"), std::string::npos) << msg;
  const auto g = d.write("u.csv", "rate,sigma_mean,sigma_std\n1,2,3\n2,3,4\n");
  EXPECT_NE(error_of([&] { compare::read_curve_file(g); }).find("no column 'sigma_sem'"), std::string::npos);
}

TEST(CompareRead, OneRateOnlyRefused) {
  TempDir d;
  const auto f = d.write("one.csv", "rate,sigma_mean,sigma_std,sigma_sem\n1,2,0.1,0.01\n");
  const auto msg = error_of([&] { compare::read_curve_file(f); });
  EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("1 rate only"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'rate'"), std::string::npos) << msg;
}

TEST(CompareRead, NanRefusedWithLineAndColumn) {
  TempDir d;
  const auto f = d.write("nan.csv", "rate,sigma_mean,sigma_std,sigma_sem\n1,2,0.1,0.01\n2,nan,0.1,0.01\n");
  const auto msg = error_of([&] { compare::read_curve_file(f); });
  EXPECT_NE(msg.find(f.string() + ":3: column 'sigma_mean' is not a finite number"), std::string::npos) << msg;
  const auto g = d.write("neg.csv", "rate,sigma_mean,sigma_std,sigma_sem\n1,2,0.1,0.01\n-2,1,0.1,0.01\n");
  EXPECT_NE(error_of([&] { compare::read_curve_file(g); }).find("column 'rate' must be > 0"), std::string::npos);
}

TEST(CompareRead, RunFolderTierAndBands) {
  TempDir d;
  d.write("run.json", R"({"tool": "md flowcurve", "parameters": {"aging": {"kind": "log"}}})");
  d.write("flowcurve.csv",
          "rate,sigma_mean,sigma_std,sigma_sem,band_share,band_width,band_rate\n"
          "0.01,0.1,0.01,0.001,0.5,25,0.02\n0.1,0.05,0.001,0.0005,1,50,0.1\n");
  d.write("flowcurve_noaging.csv", "rate,sigma_mean,sigma_std,sigma_sem\n0.01,0.02,0.001,0.0001\n0.1,0.05,0.001,0.0001\n");
  const auto cs = compare::load(d.p);
  ASSERT_EQ(cs.size(), 2u);
  EXPECT_EQ(cs[0].tier, compare::Tier::md);
  EXPECT_TRUE(cs[0].aging);
  EXPECT_FALSE(cs[1].aging);
  EXPECT_EQ(cs[1].label, "md noaging");
  EXPECT_DOUBLE_EQ(cs[0].system_size, 50.0);
  ASSERT_EQ(cs[0].share.size(), 2u);
  EXPECT_DOUBLE_EQ(cs[0].band_rate[0], 0.02);
}

TEST(CompareRead, StackShareFromSlidingLayers) {
  TempDir d;
  d.write("run.json", R"({"tool": "stack flowcurve", "parameters": {"stack": {"layers": 64}}})");
  d.write("flowcurve.csv",
          "rate,sigma_mean,sigma_std,sigma_sem,band_width,window_sliding,window_rate,drop_max\n"
          "0.1,1.7,0.1,0.01,8,6.4,1.0,0.01\n0.5,1.8,0.1,0.01,20,32,1.0,0.01\n");
  const auto cs = compare::load(d.p);
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_EQ(cs[0].tier, compare::Tier::stack);
  EXPECT_DOUBLE_EQ(cs[0].system_size, 64.0);
  EXPECT_DOUBLE_EQ(cs[0].share[0], 0.1);
  EXPECT_EQ(cs[0].drop_max.size(), 2u);
}

TEST(CompareRead, NotAFlowCurveTool) {
  TempDir d;
  d.write("run.json", R"({"tool": "pt trace"})");
  d.write("flowcurve.csv", "rate,sigma_mean,sigma_std,sigma_sem\n1,2,0.1,0.01\n2,3,0.1,0.01\n");
  EXPECT_NE(error_of([&] { compare::load(d.p); }).find("tool 'pt trace' writes no flow curve"), std::string::npos);
  EXPECT_NE(error_of([&] { compare::load(d.p / "none"); }).find("no such run folder or flow-curve file"), std::string::npos);
}

}  // namespace
