// md/frames.hpp -- positions only, frame after frame, in one compact binary file (frames.bin):
// what md stop needs to draw the displacement field of single aftershocks without a full
// snapshot every few steps (8 bytes a disk a frame, against about 100 for an XYZ snapshot).
//
// Layout (little-endian): "ASFRAME1", int32 n; then per frame: int64 step, float64 time, lx,
// ly, offset, strain, then float32 x[n], y[n] in id order (positions as the engine holds them,
// inside the box). Frames are kept in memory and appended at flush() (each checkpoint); a run
// resumed from a checkpoint at step s first cuts the file after its last frame with step <= s.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "md/engine.hpp"

namespace md {

class FrameFile {
 public:
  explicit FrameFile(std::filesystem::path path) : path_(std::move(path)) {}
  //! Keeps the frames of an earlier file (the same path or another's) up to step `last` and
  //! appends after them; returns the number kept (0 if there is no file).
  std::size_t resume(const std::filesystem::path& earlier, std::int64_t last);
  //! Adds the engine's positions as a frame (written at the next flush()).
  void add(const Engine& e);
  void flush();

 private:
  std::filesystem::path path_;
  std::string pending_;
  std::int32_t n_ = -1;
  bool started_ = false;
};

//! The bytes of one frame of n disks.
std::size_t frame_bytes(std::int32_t n);

}  // namespace md
