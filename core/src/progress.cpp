// core/src/progress.cpp -- progress line on stderr.
#include "core/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace core {
namespace {
std::atomic<bool> g_quiet{false};

std::string human_seconds(double s) {
  char buf[32];
  if (!std::isfinite(s)) return "?";
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%.0fm%02.0fs", std::floor(s / 60), std::fmod(s, 60));
  else std::snprintf(buf, sizeof buf, "%.0fh%02.0fm", std::floor(s / 3600), std::fmod(s / 60, 60));
  return buf;
}
}  // namespace

void set_quiet(bool q) { g_quiet = q; }
bool quiet() { return g_quiet; }
void warn(const std::string& message) { std::cerr << "agingshear: warning: " << message << "\n"; }
void info(const std::string& message) {
  if (!g_quiet) std::cerr << message << "\n";
}

Progress::Progress(std::string label, double total, bool quiet_flag, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      active_(!quiet_flag && !g_quiet && ::isatty(2)),
      t0_(std::chrono::steady_clock::now()),
      last_(t0_) {}

Progress::~Progress() { finish(); }

void Progress::set(double done) {
  done_ = done;
  if (active_) draw(done, false);
}

void Progress::add(double amount) {
  double cur = done_.load();
  while (!done_.compare_exchange_weak(cur, cur + amount)) {
  }
  if (active_) draw(cur + amount, false);
}

void Progress::draw(double done, bool force) {
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || finished_) return;
  auto now = std::chrono::steady_clock::now();
  if (!force && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  double el = std::chrono::duration<double>(now - t0_).count();
  double rate = el > 0 ? done / el : 0.0;
  double eta = rate > 0 ? (total_ - done) / rate : NAN;
  double pct = total_ > 0 ? 100.0 * done / total_ : 0.0;
  std::fprintf(stderr, "\r\033[K%s  %3.0f%%  %.3g%s/s  ETA %s", label_.c_str(), pct, rate,
               unit_.empty() ? "" : (" " + unit_).c_str(), human_seconds(eta).c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  if (active_ && !finished_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
  finished_ = true;
}

}  // namespace core
