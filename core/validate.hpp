// core/validate.hpp -- the checks every tier's parameter validation is made of.
//
// require() throws core::Error "KEY = VALUE is out of range: WHAT", naming the configuration key,
// so that every tier words its range errors the same way.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace core {

//! A number as it appears in messages (%.6g).
std::string format_number(double v);

//! Throws core::Error("<key> = <v> is out of range: <what>") unless ok.
void require(bool ok, std::string_view key, double v, std::string_view what);

//! Returns the index of `value` in `allowed`, or throws core::Error
//! ("<key> = "<value>" is unknown: must be a, b or c").
std::size_t choice(std::string_view key, const std::string& value,
                   std::initializer_list<std::string_view> allowed);

//! n values log-spaced from lo to hi inclusive: lo (hi/lo)^(i/(n-1)); {lo} for n = 1.
std::vector<double> log_range(double lo, double hi, std::int64_t n);

//! CPU time of the calling thread in seconds (for per-task cost figures).
double thread_cpu_seconds();

}  // namespace core
