// core/src/growing_csv.cpp -- see core/growing_csv.hpp.
#include "core/growing_csv.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"

namespace core {

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream s(line);
  while (std::getline(s, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

GrowingCsv::GrowingCsv(std::filesystem::path path, std::vector<std::string> columns, std::string key)
    : path_(std::move(path)), columns_(std::move(columns)) {
  const auto it = std::find(columns_.begin(), columns_.end(), key);
  if (it == columns_.end()) throw Error("GrowingCsv: key column '" + key + "' is not among the columns");
  key_index_ = static_cast<std::size_t>(it - columns_.begin());
}

std::string GrowingCsv::header() const {
  std::string h;
  for (std::size_t k = 0; k < columns_.size(); ++k) h += (k ? "," : "") + columns_[k];
  return h;
}

std::size_t GrowingCsv::resume(const std::filesystem::path& earlier, double last_key) {
  std::ifstream in(earlier, std::ios::binary);
  if (!in) return 0;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t eol = text.find('\n');
  if (eol == std::string::npos) return 0;  // not even a whole header line
  const std::vector<std::string> old = split(text.substr(0, eol));
  if (old.size() > columns_.size() || !std::equal(old.begin(), old.end(), columns_.begin()) ||
      old.size() <= key_index_)
    throw Error(earlier.string() + ": its columns (" + text.substr(0, eol) +
                ") are not those of this run (" + header() + "); resume into another --out");
  std::string pad;
  for (std::size_t k = old.size(); k < columns_.size(); ++k) pad += ",nan";
  std::string kept = header() + "\n";
  std::size_t rows = 0;
  for (std::size_t pos = eol + 1; pos < text.size();) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a partial last line (a kill during an append)
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    const std::vector<std::string> f = split(line);
    if (f.size() != old.size()) break;  // damaged: keep what came before
    char* stop = nullptr;
    const double key = std::strtod(f[key_index_].c_str(), &stop);
    if (stop == f[key_index_].c_str() || !(key <= last_key)) break;  // rows are in key order
    kept += line + pad + "\n";
    ++rows;
  }
  write_file_atomic(path_, kept);
  started_ = true;
  pending_.clear();
  return rows;
}

void GrowingCsv::add(const std::vector<double>& values) {
  if (values.size() != columns_.size())
    throw Error("GrowingCsv: a row of " + std::to_string(values.size()) + " values for " +
                std::to_string(columns_.size()) + " columns");
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k) pending_ += ',';
    pending_ += format_double(values[k]);
  }
  pending_ += '\n';
  ++added_;
}

void GrowingCsv::flush() {
  if (!started_) {
    write_file_atomic(path_, header() + "\n" + pending_);
    started_ = true;
  } else if (!pending_.empty()) {
    std::ofstream f(path_, std::ios::binary | std::ios::app);
    f.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
    f.flush();
    if (!f) throw Error("cannot append to " + path_.string());
  }
  pending_.clear();
}

}  // namespace core
