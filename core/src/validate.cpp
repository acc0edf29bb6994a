// core/src/validate.cpp -- shared validation helpers.
#include "core/validate.hpp"

#include <time.h>

#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace core {

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void require(bool ok, std::string_view key, double v, std::string_view what) {
  if (!ok)
    throw Error(std::string(key) + " = " + format_number(v) + " is out of range: " + std::string(what));
}

std::size_t choice(std::string_view key, const std::string& value,
                   std::initializer_list<std::string_view> allowed) {
  std::size_t i = 0;
  std::string list;
  for (auto a : allowed) {
    if (value == a) return i;
    list += (i == 0 ? "" : (i + 1 == allowed.size() ? " or " : ", ")) + std::string(a);
    ++i;
  }
  throw Error(std::string(key) + " = \"" + value + "\" is unknown: must be " + list);
}

std::vector<double> log_range(double lo, double hi, std::int64_t n) {
  if (n <= 1) return {lo};
  std::vector<double> r;
  r.reserve(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) r.push_back(lo * std::pow(hi / lo, double(i) / double(n - 1)));
  return r;
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace core
