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
  std::string s(buf, res.ptr);
  // to_chars writes "1e-04"; messages read better as "1e-4".
  if (auto e = s.find('e'); e != std::string::npos) {
    std::size_t d = e + 1;
    if (d < s.size() && (s[d] == '-' || s[d] == '+')) ++d;
    while (d + 1 < s.size() && s[d] == '0') s.erase(d, 1);
    if (s[e + 1] == '+') s.erase(e + 1, 1);
  }
  return s;
}

void throw_out_of_range(const std::string& owner, const std::string& param, double value,
                        const std::string& valid_range) {
  throw Error(ErrorCode::InvalidParameter, param,
              owner + ": " + param + " = " + format_number(value) +
                  " is out of range; valid: " + valid_range);
}

}  // namespace frep
