// SPDX-License-Identifier: MIT
// Message helpers of frep::Error.
#include "frep/error.hpp"

#include <charconv>
#include <cmath>

namespace frep {

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

void throw_out_of_range(const std::string& owner, const std::string& param, double value,
                        const std::string& valid_range) {
  throw Error(ErrorCode::InvalidParameter, param,
              owner + ": " + param + " = " + format_number(value) +
                  " is out of range; valid: " + valid_range);
}

}  // namespace frep
