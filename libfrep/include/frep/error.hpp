// SPDX-License-Identifier: MIT
// frep::Error, the one exception type of the library, and the helpers that build its messages.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace frep {

/// What kind of failure an Error reports. Bindings map InvalidParameter and Parse to ValueError.
enum class ErrorCode {
  InvalidParameter,  ///< a constructor or option was given a value outside its valid range
  Unsupported,       ///< the operation is valid but not available for this input
  Evaluation,        ///< a field produced NaN or could not be evaluated
  Io,                ///< a file could not be read or written
  Parse,             ///< a text input is malformed
  Cancelled,         ///< a long job was cancelled by its caller
};

/// The exception thrown by frep. `where` names the parameter (or file:line) at fault; what()
/// is a one-line message suitable for a command line, e.g.
/// "sphere: r = -1 is out of range; valid: r > 0".
class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, std::string where, const std::string& message)
      : std::runtime_error(message), code_(code), where_(std::move(where)) {}

  ErrorCode code() const { return code_; }
  const std::string& where() const { return where_; }

 private:
  ErrorCode code_;
  std::string where_;
};

/// Formats a number the way messages show it: shortest form that reads back the same value.
std::string format_number(double value);

/// Throws InvalidParameter: "<owner>: <param> = <value> is out of range; valid: <range>".
[[noreturn]] void throw_out_of_range(const std::string& owner, const std::string& param,
                                     double value, const std::string& valid_range);

/// Checks `ok`; if false throws via throw_out_of_range. Returns nothing on success.
inline void require(bool ok, const std::string& owner, const std::string& param, double value,
                    const std::string& valid_range) {
  if (!ok) throw_out_of_range(owner, param, value, valid_range);
}

}  // namespace frep
