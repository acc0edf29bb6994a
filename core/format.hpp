// core/format.hpp -- numbers in messages and labels.
//
// One formatter for what people read (console lines, error messages, plot labels): a few
// significant digits, no trailing zeros ("0.01", "2.43", "1.2e-05"). Files use format_double
// (core/csv.hpp: 17 digits, read back exactly).
#pragma once

#include <string>

namespace core {

//! v with `digits` significant digits, %g style.
std::string format_short(double v, int digits = 4);

}  // namespace core
