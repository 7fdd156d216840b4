// SPDX-License-Identifier: MIT
// Helpers the part families share (internal to frep_parts): materials by name, whole-number
// parameters and the checks of combinations the parameter ranges cannot express.
#pragma once

#include <cmath>
#include <string>

#include "frep/error.hpp"
#include "frep/parts/part.hpp"

namespace frep::parts::detail {

/// The built-in material `name`; a missing one is a bug of the catalogue, not of the input.
inline Material material(std::string_view name) {
  const Material* m = find_material(name);
  if (!m)
    throw Error(ErrorCode::Unsupported, std::string(name),
                "parts: built-in material '" + std::string(name) + "' is missing");
  return *m;
}

/// A parameter known to be whole (Parameter::integer, checked by complete()).
inline int whole(const Values& v, const std::string& name) {
  return int(std::lround(v.at(name)));
}

/// Throws InvalidParameter for a combination: "part <part>: <param> = <value> <why>; valid:
/// <range>", with where() = the parameter, like the range checks of complete().
[[noreturn]] inline void reject(const std::string& part, const std::string& param, double value,
                                const std::string& why, const std::string& valid) {
  throw Error(ErrorCode::InvalidParameter, param,
              "part " + part + ": " + param + " = " + format_number(value) + " " + why +
                  "; valid: " + valid);
}

/// `x` rounded down to 3 decimals, for an upper bound in a message (so the bound is valid).
inline std::string floor3(double x) {
  return format_number(std::floor(x * 1000 + 1e-9) / 1000);
}
/// `x` rounded up to 3 decimals, for a lower bound in a message.
inline std::string ceil3(double x) {
  return format_number(std::ceil(x * 1000 - 1e-9) / 1000);
}

}  // namespace frep::parts::detail
