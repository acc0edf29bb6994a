// core/src/csv.cpp -- CSV writer and reader.
#include "core/csv.hpp"

#include <cstdio>

#include "core/format.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace core {

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, res.ptr);
}

CsvWriter::CsvWriter(const std::filesystem::path& path, std::vector<std::string> columns)
    : file_(path), ncols_(columns.size()) {
  auto& os = file_.stream();
  for (std::size_t i = 0; i < columns.size(); ++i) os << (i ? "," : "") << columns[i];
  os << '\n';
}

void CsvWriter::row(const std::vector<double>& values) {
  if (values.size() != ncols_)
    throw Error("internal: CSV row of " + std::to_string(values.size()) + " values for " +
                std::to_string(ncols_) + " columns in '" + file_.path().string() + "'");
  auto& os = file_.stream();
  for (std::size_t i = 0; i < values.size(); ++i) os << (i ? "," : "") << format_double(values[i]);
  os << '\n';
  ++rows_;
}

void CsvWriter::row_text(const std::vector<std::string>& fields) {
  if (fields.size() != ncols_)
    throw Error("internal: CSV row of " + std::to_string(fields.size()) + " fields for " +
                std::to_string(ncols_) + " columns in '" + file_.path().string() + "'");
  auto& os = file_.stream();
  for (std::size_t i = 0; i < fields.size(); ++i) os << (i ? "," : "") << fields[i];
  os << '\n';
  ++rows_;
}

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  std::string all;
  for (const auto& c : columns) all += (all.empty() ? "" : ",") + c;
  throw Error("CSV has no column '" + name + "' (columns: " + all + ")");
}

std::vector<double> CsvTable::values(const std::string& name) const {
  std::size_t c = column(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(c < r.size() ? r[c] : NAN);
  return out;
}

CsvTable read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read CSV file '" + path.string() + "'");
  CsvTable t;
  std::string line;
  if (!std::getline(in, line)) throw Error("CSV file '" + path.string() + "' is empty");
  {
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) t.columns.push_back(f);
  }
  std::size_t lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::vector<double> r;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) {
      char* end = nullptr;
      double v = std::strtod(f.c_str(), &end);
      r.push_back(end && end != f.c_str() && *end == '\0' ? v : NAN);
    }
    if (r.size() != t.columns.size())
      throw Error(path.string() + ":" + std::to_string(lineno) + ": " + std::to_string(r.size()) +
                  " fields, header has " + std::to_string(t.columns.size()));
    t.rows.push_back(std::move(r));
  }
  return t;
}

std::string format_short(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

}  // namespace core
