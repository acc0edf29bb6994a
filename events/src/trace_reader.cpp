// events/src/trace_reader.cpp -- streaming a CSV trace by column names.
#include "events/trace_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace events {
namespace {

constexpr std::size_t kChunk = std::size_t(1) << 20;
constexpr std::size_t npos = std::size_t(-1);

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

// Parses a number field (surrounding spaces allowed); false if it is none.
bool parse_number(std::string_view f, double& v) {
  while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
  while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) f.remove_suffix(1);
  if (!f.empty() && f.front() == '+') f.remove_prefix(1);
  if (f.empty()) return false;
  const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
  return r.ec == std::errc() && r.ptr == f.data() + f.size();
}

}  // namespace

fs::path trace_path(const fs::path& in, const std::string& file) {
  std::error_code ec;
  if (!fs::exists(in, ec)) throw core::Error("--in " + in.string() + ": no such file or folder");
  if (!fs::is_directory(in, ec)) return in;
  if (file != "auto") {
    const fs::path p = in / file;
    if (!fs::is_regular_file(p, ec))
      throw core::Error("--in " + in.string() + ": no " + file + " there (events.trace_file)");
    return p;
  }
  for (const char* name : {"trace.csv", "stop_trace_aging.csv"})
    if (fs::is_regular_file(in / name, ec)) return in / name;
  throw core::Error("--in " + in.string() +
                    ": no trace.csv or stop_trace_aging.csv there (name one with events.trace_file)");
}

CsvStream::CsvStream(const fs::path& path) : path_(path), buf_(kChunk) {
  f_ = std::fopen(path.string().c_str(), "rb");
  if (!f_) throw core::Error(path.string() + ": cannot open the file");
  std::string_view header;
  if (!read_line(header)) throw core::Error(path.string() + ": empty file (no header row)");
  std::size_t b = 0;
  while (true) {
    const std::size_t c = header.find(',', b);
    std::string_view name = header.substr(b, c == std::string_view::npos ? header.size() - b : c - b);
    while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.remove_suffix(1);
    while (!name.empty() && name.front() == ' ') name.remove_prefix(1);
    columns_.emplace_back(name);
    if (c == std::string_view::npos) break;
    b = c + 1;
  }
}

CsvStream::~CsvStream() {
  if (f_) std::fclose(f_);
}

std::size_t CsvStream::find(const std::string& name) const {
  const auto it = std::find(columns_.begin(), columns_.end(), name);
  return it == columns_.end() ? npos : std::size_t(it - columns_.begin());
}

void CsvStream::select(std::vector<std::size_t> cols) {
  sel_ = std::move(cols);
  slot_.assign(columns_.size(), -1);
  last_needed_ = 0;
  for (std::size_t k = 0; k < sel_.size(); ++k) {
    slot_.at(sel_[k]) = int(k);
    last_needed_ = std::max(last_needed_, sel_[k]);
  }
}

bool CsvStream::read_line(std::string_view& line) {
  carry_.clear();  // the previous line's view is no longer needed
  while (true) {
    const char* b = buf_.data() + pos_;
    const char* nl = static_cast<const char*>(std::memchr(b, '\n', end_ - pos_));
    if (nl) {
      const std::size_t len = std::size_t(nl - b);
      pos_ += len + 1;
      ++line_;
      if (carry_.empty()) {
        line = std::string_view(b, len);
      } else {
        carry_.append(b, len);
        line = carry_;
      }
      return true;
    }
    carry_.append(b, end_ - pos_);  // a line across chunks, or the last one without a newline
    pos_ = end_ = 0;
    if (eof_) {
      if (carry_.empty()) return false;
      ++line_;
      line = carry_;
      return true;
    }
    end_ = std::fread(buf_.data(), 1, buf_.size(), f_);
    if (end_ < buf_.size()) eof_ = true;
  }
}

bool CsvStream::next(std::vector<double>& values) {
  std::string_view line;
  do {
    if (!read_line(line)) return false;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  } while (line.empty());
  values.resize(sel_.size());
  std::size_t col = 0, b = 0;
  while (true) {
    const std::size_t c = line.find(',', b);
    const std::size_t e = c == std::string_view::npos ? line.size() : c;
    if (col < slot_.size() && slot_[col] >= 0) {
      if (!parse_number(line.substr(b, e - b), values[std::size_t(slot_[col])]))
        throw core::Error(path_.string() + ":" + std::to_string(line_) + ": column " + columns_[col] + ": '" +
                          std::string(line.substr(b, e - b)) + "' is not a number");
    }
    if (col == last_needed_ || c == std::string_view::npos) break;
    ++col;
    b = c + 1;
  }
  if (col < last_needed_)
    throw core::Error(path_.string() + ":" + std::to_string(line_) + ": a short row (" + std::to_string(col + 1) +
                      " fields, the header has " + std::to_string(columns_.size()) + ")");
  return true;
}

ResolvedColumns resolve_columns(const std::vector<std::string>& header, const TraceColumns& want,
                                const std::string& file) {
  auto find = [&](const std::string& n) {
    const auto it = std::find(header.begin(), header.end(), n);
    return it == header.end() ? npos : std::size_t(it - header.begin());
  };
  const std::string have = " (its columns: " + join(header) + ")";
  ResolvedColumns r;
  auto required = [&](const std::string& name, const std::string& key, std::string& out_name, std::size_t& out) {
    out = find(name);
    if (out == npos) throw core::Error(file + ": no column '" + name + "' (events." + key + ")" + have);
    out_name = name;
  };
  required(want.time, "time_column", r.time, r.i_time);
  if (want.sigma == "auto") {
    const std::size_t a = find("sigma"), b = find("sigma_xy");
    if (a == npos && b == npos) throw core::Error(file + ": no column 'sigma' or 'sigma_xy' (events.sigma_column)" + have);
    r.sigma = a != npos ? "sigma" : "sigma_xy";
    r.i_sigma = a != npos ? a : b;
  } else {
    required(want.sigma, "sigma_column", r.sigma, r.i_sigma);
  }
  auto optional = [&](const std::string& w, std::initializer_list<const char*> autos, const std::string& key,
                      std::string& out_name, std::size_t& out) {
    out = npos;
    if (w == "none") return;
    if (w == "auto") {
      for (const char* n : autos)
        if (find(n) != npos) {
          out = find(n);
          out_name = n;
          return;
        }
      return;
    }
    required(w, key, out_name, out);
  };
  optional(want.activity, {"kinetic", "max_rate"}, "activity_column", r.activity, r.i_activity);
  optional(want.step, {"step"}, "step_column", r.step, r.i_step);
  return r;
}

TraceStream::TraceStream(const fs::path& path, const TraceColumns& want)
    : csv_(path), cols_(resolve_columns(csv_.columns(), want, path.string())) {
  std::vector<std::size_t> sel = {cols_.i_time, cols_.i_sigma};
  has_activity_ = cols_.i_activity != npos;
  has_step_ = cols_.i_step != npos;
  if (has_activity_) sel.push_back(cols_.i_activity);
  if (has_step_) sel.push_back(cols_.i_step);
  csv_.select(sel);
}

bool TraceStream::next(Sample& s) {
  if (!csv_.next(v_)) return false;
  s.t = v_[0];
  s.sigma = v_[1];
  if (!std::isfinite(s.t) || !std::isfinite(s.sigma))
    throw core::Error(csv_.path().string() + ":" + std::to_string(csv_.line()) + ": t or " + cols_.sigma +
                      " is not finite");
  if (rows_ > 0 && s.t < last_t_)
    throw core::Error(csv_.path().string() + ":" + std::to_string(csv_.line()) + ": " + cols_.time +
                      " decreases (the rows must be in time order)");
  std::size_t k = 2;
  s.activity = has_activity_ ? v_[k++] : std::nan("");
  s.step = has_step_ && std::isfinite(v_[k]) ? std::int64_t(std::llround(v_[k])) : -1;
  last_t_ = s.t;
  ++rows_;
  return true;
}

}  // namespace events
