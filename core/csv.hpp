// core/csv.hpp -- CSV output (and input, for tools that read what others wrote).
//
// A header row of lower-case names, then one row per record; numbers are written with 17
// significant digits so that a file read back gives the same doubles. The file is written
// atomically (see atomic_file.hpp): it appears under its name only after commit().
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"

namespace core {

class CsvWriter {
 public:
  CsvWriter(const std::filesystem::path& path, std::vector<std::string> columns);
  //! Appends one row; its size must equal the number of columns.
  void row(const std::vector<double>& values);
  //! Appends a row given as already formatted fields (strings are written as they are).
  void row_text(const std::vector<std::string>& fields);
  //! Makes the file appear under its final name.
  void commit() { file_.commit(); }
  std::size_t rows() const { return rows_; }

 private:
  AtomicFile file_;
  std::size_t ncols_;
  std::size_t rows_ = 0;
};

//! A CSV file read back: the header and the numeric rows (non-numeric fields become NaN).
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  //! Index of a column; throws core::Error naming the file's columns if absent.
  std::size_t column(const std::string& name) const;
  //! One column as a vector.
  std::vector<double> values(const std::string& name) const;
};

CsvTable read_csv(const std::filesystem::path& path);

//! Formats a double with 17 significant digits ("nan"/"inf" for non-finite values).
std::string format_double(double v);

}  // namespace core
