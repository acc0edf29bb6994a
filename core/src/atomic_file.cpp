// core/src/atomic_file.cpp -- write to a temporary file, rename when complete.
#include "core/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>

#include "core/error.hpp"

namespace core {

AtomicFile::AtomicFile(std::filesystem::path path, bool binary) : path_(std::move(path)) {
  tmp_ = path_;
  tmp_ += ".tmp." + std::to_string(::getpid());
  auto mode = std::ios::out | std::ios::trunc;
  if (binary) mode |= std::ios::binary;
  out_.open(tmp_, mode);
  if (!out_) throw Error("cannot write '" + tmp_.string() + "' (does the directory exist?)");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFile::commit() {
  if (committed_) return;
  out_.flush();
  if (!out_) throw Error("write error on '" + tmp_.string() + "' (disk full?)");
  out_.close();
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
    throw Error("cannot rename '" + tmp_.string() + "' to '" + path_.string() + "'");
  }
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

void ensure_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw Error("cannot create output directory '" + dir.string() + "': " + ec.message());
}

}  // namespace core
