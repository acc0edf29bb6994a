// core/src/run_info.cpp -- run.json writer.
#include "core/run_info.hpp"

#include <ctime>

#include "core/atomic_file.hpp"
#include "core/config.hpp"

namespace core {

std::string version() { return AGINGSHEAR_VERSION; }
std::string git_revision() { return AGINGSHEAR_GIT_REV; }
std::filesystem::path source_dir() { return AGINGSHEAR_SOURCE_DIR; }

namespace {
std::string utc_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}
}  // namespace

RunInfo::RunInfo(std::string tool, const Config& config, std::uint64_t seed, int threads)
    : tool_(std::move(tool)),
      params_(config.to_json()),
      seed_(seed),
      threads_(threads),
      started_(utc_now()),
      t0_(std::chrono::steady_clock::now()) {}

double RunInfo::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void RunInfo::write(const std::filesystem::path& dir) const {
  nlohmann::json j;
  j["tool"] = tool_;
  j["version"] = version();
  j["git_revision"] = git_revision();
  j["seed"] = seed_;
  j["threads"] = threads_;
  j["started_utc"] = started_;
  j["wall_seconds"] = elapsed_seconds();
  j["parameters"] = params_;
  j["results"] = results_;
  write_file_atomic(dir / "run.json", j.dump(2) + "\n");
}

}  // namespace core
