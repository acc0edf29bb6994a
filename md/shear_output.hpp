// md/shear_output.hpp -- the files of a shear run, written by an observer of md::run_shear.
//
// trace.csv grows with the run (core::GrowingCsv): created at the first checkpoint, appended at
// every later one; a resumed run first continues the trace of the run it resumes (its rows up
// to the checkpoint's step). At a checkpoint the trace is written before the checkpoint itself,
// so a kill between the two leaves rows past the checkpoint (dropped on resume), never a
// checkpoint past the trace. Also: snap_<step>.xyz at the snapshot interval, last.xyz and
// checkpoint.bin at each checkpoint, and a caller's hook there (run.json), and the progress line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/growing_csv.hpp"
#include "core/progress.hpp"
#include "md/protocols.hpp"

namespace md {

//! The columns of trace.csv (extended at the end only: tools read them by name).
const std::vector<std::string>& trace_columns();

class ShearOutput : public ShearObserver {
 public:
  //! out: the run's folder; meta: the resolved configuration stored in each checkpoint; last:
  //! the target step (for the progress line); on_checkpoint: called after each checkpoint;
  //! label: the progress line's name.
  ShearOutput(std::filesystem::path out, std::string meta, bool quiet, std::int64_t last,
              std::function<void()> on_checkpoint, const std::string& label = "md shear");

  //! Continues the trace of the run being resumed (its rows up to the checkpoint at `step`);
  //! returns the number of rows kept.
  std::size_t resume_trace(const std::filesystem::path& earlier, std::int64_t step);
  void sample(const Engine& e, const Analysis& a) override;
  void snapshot(const Engine& e) override;
  void checkpoint(const Engine& e, const std::string& state) override;
  void unstable(const std::string& last_good_state) override;
  //! Ends the progress line.
  void finish() { progress_.finish(); }

 private:
  std::filesystem::path out_;
  std::string meta_;
  core::Progress progress_;
  core::GrowingCsv trace_;
  std::function<void()> on_checkpoint_;
};

}  // namespace md
