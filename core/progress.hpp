// core/progress.hpp -- a progress line on stderr for long runs.
//
// Shows "label  37%  1234/s  ETA 12s" and redraws it at most every 0.2 s. Silent when stderr
// is not a terminal or when quiet is set (--quiet). Thread-safe: update() may be called from
// worker threads.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace core {

class Progress {
 public:
  Progress(std::string label, double total, bool quiet, std::string unit = "");
  ~Progress();
  //! Sets the amount done so far (absolute, in the units of total).
  void set(double done);
  //! Adds to the amount done.
  void add(double amount);
  //! Clears the line.
  void finish();
  bool active() const { return active_; }

 private:
  void draw(double done, bool force);
  std::string label_;
  std::string unit_;
  double total_;
  bool active_;
  std::atomic<double> done_{0.0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point t0_, last_;
  bool finished_ = false;
};

//! Global quiet switch set by the CLI's --quiet (also honoured by warnings of plot()).
void set_quiet(bool quiet);
bool quiet();
//! Prints "agingshear: warning: <message>" on stderr (always, even when quiet).
void warn(const std::string& message);
//! Prints an informational line on stderr unless quiet.
void info(const std::string& message);

}  // namespace core
