// core/atomic_file.hpp -- files that appear under their final name only when complete.
//
// AtomicFile writes to "<path>.tmp.<pid>" and renames it onto <path> on commit(). If the
// writer is destroyed without commit() (an exception, an interrupted run), the temporary file
// is removed and <path> is left as it was: an interrupted run never leaves a half-written file
// under its final name.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace core {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path, bool binary = false);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  //! Flushes, closes and renames onto the final path. Throws core::Error on an I/O failure.
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

//! Writes `text` to `path` atomically.
void write_file_atomic(const std::filesystem::path& path, const std::string& text);

//! Creates the directory (and parents); throws core::Error naming it on failure.
void ensure_directory(const std::filesystem::path& dir);

}  // namespace core
