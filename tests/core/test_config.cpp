// tests/core/test_config.cpp -- configuration: defaults as schema, files, --set, errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/config.hpp"
#include "core/error.hpp"

namespace {

const char* kDefaults = R"(
[pt]
k0 = 0.3          # spring
rates = [1e-3, 1e-2]
wells = 1000
solver = "exact"
verbose = false
[aging]
kind = "exp_saturation"
gmax = 4.0
)";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsAreValues) {
  auto c = core::Config::from_defaults(kDefaults);
  EXPECT_EQ(c.get_double("pt.k0"), 0.3);
  EXPECT_EQ(c.get_int("pt.wells"), 1000);
  EXPECT_EQ(c.get_string("pt.solver"), "exact");
  EXPECT_EQ(c.get_bool("pt.verbose"), false);
  EXPECT_EQ(c.get_doubles("pt.rates"), (std::vector<double>{1e-3, 1e-2}));
  EXPECT_EQ(c.keys().size(), 7u);
}

TEST(Config, SetOverridesWithTomlValues) {
  auto c = core::Config::from_defaults(kDefaults);
  c.set("pt.k0=0.5");
  c.set("pt.wells = 20");
  c.set("pt.rates=[1e-5, 1, 10]");
  c.set("aging.kind=log");        // bare word taken as a string
  c.set("pt.solver=\"cvode\"");  // quoted string
  c.set("pt.verbose=true");
  c.set("aging.gmax=3");  // integer where a float is expected
  EXPECT_EQ(c.get_double("pt.k0"), 0.5);
  EXPECT_EQ(c.get_int("pt.wells"), 20);
  EXPECT_EQ(c.get_doubles("pt.rates"), (std::vector<double>{1e-5, 1.0, 10.0}));
  EXPECT_EQ(c.get_string("aging.kind"), "log");
  EXPECT_EQ(c.get_string("pt.solver"), "cvode");
  EXPECT_TRUE(c.get_bool("pt.verbose"));
  EXPECT_EQ(c.get_double("aging.gmax"), 3.0);
}

TEST(Config, UnknownKeyNamesItAndTheNearest) {
  auto c = core::Config::from_defaults(kDefaults);
  auto msg = error_of([&] { c.set("pt.kO=1"); });
  EXPECT_NE(msg.find("unknown key 'pt.kO'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'pt.k0'"), std::string::npos) << msg;
  msg = error_of([&] { c.set("aging.gmx=2"); });
  EXPECT_NE(msg.find("'aging.gmax'"), std::string::npos) << msg;
  // A section is not a value.
  msg = error_of([&] { c.set("pt=3"); });
  EXPECT_NE(msg.find("unknown key 'pt'"), std::string::npos) << msg;
}

TEST(Config, WrongTypeNamesKeyAndType) {
  auto c = core::Config::from_defaults(kDefaults);
  auto msg = error_of([&] { c.set("pt.wells=2.5"); });
  EXPECT_NE(msg.find("pt.wells"), std::string::npos) << msg;
  EXPECT_NE(msg.find("an integer"), std::string::npos) << msg;
  msg = error_of([&] { c.set("pt.k0=\"soft\""); });
  EXPECT_NE(msg.find("pt.k0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("a number"), std::string::npos) << msg;
  msg = error_of([&] { c.set("pt.rates=[1, \"a\"]"); });
  EXPECT_NE(msg.find("pt.rates"), std::string::npos) << msg;
  msg = error_of([&] { c.set("pt.verbose=3"); });
  EXPECT_NE(msg.find("true or false"), std::string::npos) << msg;
  msg = error_of([&] { c.set("novalue"); });
  EXPECT_NE(msg.find("KEY=VALUE"), std::string::npos) << msg;
  // Nothing changed by the failed assignments.
  EXPECT_EQ(c.get_int("pt.wells"), 1000);
  EXPECT_EQ(c.get_double("pt.k0"), 0.3);
}

TEST(Config, FileMergeAndSetOrder) {
  auto dir = std::filesystem::temp_directory_path() / "agingshear_test_config";
  std::filesystem::create_directories(dir);
  auto file = dir / "run.toml";
  {
    std::ofstream f(file);
    f << "[pt]\nk0 = 0.7\nwells = 5\n";
  }
  auto c = core::Config::from_defaults(kDefaults);
  c.merge_file(file);
  EXPECT_EQ(c.get_double("pt.k0"), 0.7);
  c.set("pt.k0=0.9");  // --set wins over the file
  EXPECT_EQ(c.get_double("pt.k0"), 0.9);
  EXPECT_EQ(c.get_int("pt.wells"), 5);
  {
    std::ofstream f(file);
    f << "[pt]\nspring = 0.7\n";
  }
  auto msg = error_of([&] { c.merge_file(file); });
  EXPECT_NE(msg.find("pt.spring"), std::string::npos) << msg;
  EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
  {
    std::ofstream f(file);
    f << "[pt\nk0 = 1\n";
  }
  msg = error_of([&] { c.merge_file(file); });
  EXPECT_NE(msg.find(file.string() + ":1"), std::string::npos) << msg;
  msg = error_of([&] { c.merge_file(dir / "missing.toml"); });
  EXPECT_NE(msg.find("missing.toml: no such file"), std::string::npos) << msg;
  msg = error_of([&] { c.merge_file(dir); });
  EXPECT_NE(msg.find("is a folder"), std::string::npos) << msg;
  std::filesystem::remove_all(dir);
}

TEST(Config, ResolvedRoundTripsThroughToml) {
  auto c = core::Config::from_defaults(kDefaults);
  c.set("pt.k0=0.125");
  auto again = core::Config::from_defaults(kDefaults);
  again.merge_text(c.to_toml(), "resolved");
  EXPECT_EQ(again.get_double("pt.k0"), 0.125);
  auto j = c.to_json();
  EXPECT_EQ(j["pt"]["k0"].get<double>(), 0.125);
  EXPECT_EQ(j["aging"]["kind"].get<std::string>(), "exp_saturation");
}

TEST(Config, NearestKey) {
  std::vector<std::string> keys = {"md.n", "md.dt", "md.rate", "pt.rates"};
  EXPECT_EQ(core::nearest_key("md.rat", keys), "md.rate");
  EXPECT_EQ(core::nearest_key("pt.rate", keys), "pt.rates");
}

}  // namespace
