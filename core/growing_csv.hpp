// core/growing_csv.hpp -- a CSV file that grows at checkpoints and continues on resume.
//
// Long runs (md shear and the protocols built on it) sample rows as they go and write them at
// each checkpoint: the first write creates the file atomically with the header and the rows so
// far; every later one appends only the rows added since (O(rows) in all, not a rewrite per
// checkpoint). A run resumed from a checkpoint continues the file of the run it resumes, row for
// row: resume() keeps the earlier file's complete rows up to the checkpoint (by a key column,
// the step) and drops what came after it (rows written after the checkpoint by a killed run, a
// partial last line), so the finished file is the same bytes as that of an uninterrupted run.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace core {

class GrowingCsv {
 public:
  //! `columns`: the header; `key`: the column (one of them) that orders the rows, e.g. "step".
  GrowingCsv(std::filesystem::path path, std::vector<std::string> columns, std::string key);

  //! Continues the earlier file `earlier` (the same path or another run's): its header line,
  //! then its complete rows whose key is <= last_key, are written atomically to path() at once
  //! and later rows are appended after them. An earlier header that is a leading part of this
  //! one (a file of an older version with fewer columns) is extended; its rows get "nan" in
  //! the new columns. Returns the number of rows kept; 0 (and nothing written) if `earlier`
  //! does not exist. Throws core::Error if its header is not this one's (or a leading part).
  std::size_t resume(const std::filesystem::path& earlier, double last_key);

  //! Adds one row of numbers (17 significant digits), written at the next flush().
  void add(const std::vector<double>& values);
  //! Writes the rows added since the last flush (creates the file at the first).
  void flush();

  const std::filesystem::path& path() const { return path_; }
  std::size_t rows_added() const { return added_; }
  std::string header() const;

 private:
  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::size_t key_index_ = 0;
  std::string pending_;
  std::size_t added_ = 0;
  bool started_ = false;
};

}  // namespace core
