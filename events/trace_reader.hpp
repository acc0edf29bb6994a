// events/trace_reader.hpp -- a stress trace streamed from a CSV file, row by row.
//
// The tiers' traces: `pt trace` writes trace.csv and trace_<k>_(no)aging.csv with t,x,sigma,g,
// well; `stack run` trace.csv with t,strain,sigma; `stack stop` stop_trace_aging.csv and
// stop_trace_frozen.csv with t,sigma,max_rate,margin; `md shear` trace.csv with t,strain,sigma_xy,
// ...,kinetic,...,step. Columns are found by name in the header row. Nothing but the current
// chunk of the file is held: memory does not grow with the number of rows.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "events/catalogue.hpp"

namespace events {

//! The columns to read; "auto" picks by name (see resolve_columns), "none" switches one off.
struct TraceColumns {
  std::string time = "t";           //!< the time column
  std::string sigma = "auto";       //!< auto: sigma, else sigma_xy
  std::string activity = "auto";    //!< auto: kinetic (md), else max_rate (stack stop), else none
  std::string step = "auto";        //!< auto: step if present, else none
};

//! The trace file that RUN_OR_TRACE names: a file is itself; in a folder, `file` if not "auto",
//! else trace.csv (pt trace, stack run, md shear), else stop_trace_aging.csv (stack stop).
//! Throws core::Error if there is none.
std::filesystem::path trace_path(const std::filesystem::path& in, const std::string& file = "auto");

//! Reads a CSV file's header and then its rows' selected numeric fields, in chunks.
class CsvStream {
 public:
  //! Opens the file and reads the header; throws core::Error if it cannot.
  explicit CsvStream(const std::filesystem::path& path);
  ~CsvStream();
  CsvStream(const CsvStream&) = delete;
  CsvStream& operator=(const CsvStream&) = delete;
  const std::vector<std::string>& columns() const { return columns_; }
  //! The index of a column, or npos.
  std::size_t find(const std::string& name) const;
  //! The columns next() returns, in this order (indices into columns()).
  void select(std::vector<std::size_t> cols);
  //! Reads the next data row's selected fields into `values`; false at the end of the file.
  //! Throws core::Error naming the file and line on a short row or a field that is no number.
  bool next(std::vector<double>& values);
  //! The line number (1-based, the header is line 1) of the row last read.
  std::uint64_t line() const { return line_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  bool read_line(std::string_view& line);

  std::filesystem::path path_;
  std::FILE* f_ = nullptr;
  std::vector<char> buf_;
  std::size_t pos_ = 0, end_ = 0;
  bool eof_ = false;
  std::string carry_;
  std::vector<std::string> columns_;
  std::vector<std::size_t> sel_;
  std::vector<int> slot_;  // per column: its place in values, or -1
  std::size_t last_needed_ = 0;
  std::uint64_t line_ = 0;
};

//! The columns of a trace file resolved by name (npos: not read).
struct ResolvedColumns {
  std::string time, sigma, activity, step;  //!< names ("" when not read)
  std::size_t i_time = 0, i_sigma = 0, i_activity = 0, i_step = 0;
};

//! Resolves the wanted columns in a header; throws core::Error naming the missing column and
//! the file's columns.
ResolvedColumns resolve_columns(const std::vector<std::string>& header, const TraceColumns& want,
                                const std::string& file);

//! A trace file as a stream of Samples: t and sigma finite, t never decreasing (else an error
//! naming the line).
class TraceStream {
 public:
  TraceStream(const std::filesystem::path& path, const TraceColumns& want);
  //! The next sample; false at the end of the file.
  bool next(Sample& s);
  const ResolvedColumns& columns() const { return cols_; }
  std::uint64_t rows() const { return rows_; }

 private:
  CsvStream csv_;
  ResolvedColumns cols_;
  std::vector<double> v_;
  bool has_activity_ = false, has_step_ = false;
  double last_t_ = 0.0;
  std::uint64_t rows_ = 0;
};

}  // namespace events
