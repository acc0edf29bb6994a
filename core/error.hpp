// core/error.hpp -- the one error type of agingshear.
//
// Every user-facing failure (bad configuration, bad input file, an unstable integration) is a
// core::Error with a one-line message. The CLI prints "agingshear: <message>" and exits with
// code 2; nothing is written under a final file name by a run that failed.
#pragma once

#include <stdexcept>
#include <string>

namespace core {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

//! Exit code the CLI returns for a core::Error.
inline constexpr int kErrorExitCode = 2;

}  // namespace core
