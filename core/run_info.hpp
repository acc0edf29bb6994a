// core/run_info.hpp -- run.json: what a run was, so it can be reproduced.
//
// Written beside a run's CSV files: the tool, the resolved parameters, the seed, the thread
// count, the agingshear version and git revision, start time, wall time, and any tool-specific
// results (fitted values, measured rates).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace core {

class Config;

//! The version of agingshear ("0.1.0").
std::string version();
//! The git revision the binary was configured from ("abc123def456", "-dirty" if modified).
std::string git_revision();
//! The source tree the binary was built from (to find plots/ and scenes/).
std::filesystem::path source_dir();

class RunInfo {
 public:
  RunInfo(std::string tool, const Config& config, std::uint64_t seed, int threads);
  //! Adds or replaces a result entry ("results": {...}).
  void result(const std::string& key, nlohmann::json value) { results_[key] = std::move(value); }
  //! Writes DIR/run.json atomically, with the wall time since construction.
  void write(const std::filesystem::path& dir) const;
  double elapsed_seconds() const;

 private:
  std::string tool_;
  nlohmann::json params_;
  std::uint64_t seed_;
  int threads_;
  std::string started_;
  std::chrono::steady_clock::time_point t0_;
  nlohmann::json results_ = nlohmann::json::object();
};

}  // namespace core
