// SPDX-License-Identifier: MIT
// Scalar semantics of every tape op: the reference the other evaluation modes follow, and the
// constant folder of the lowering. Private to the field layer.
#pragma once

#include <algorithm>
#include <cmath>

#include "frep/field/opcode.hpp"

namespace frep::field::detail {

inline double apply(Op op, double a, double b) {
  switch (op) {
    case Op::Neg:
      return -a;
    case Op::Abs:
      return std::abs(a);
    case Op::Sqrt:
      return std::sqrt(std::max(a, 0.0));
    case Op::Square:
      return a * a;
    case Op::Sin:
      return std::sin(a);
    case Op::Cos:
      return std::cos(a);
    case Op::Tan:
      return std::tan(a);
    case Op::Asin:
      return std::asin(std::clamp(a, -1.0, 1.0));
    case Op::Acos:
      return std::acos(std::clamp(a, -1.0, 1.0));
    case Op::Atan:
      return std::atan(a);
    case Op::Exp:
      return std::exp(a);
    case Op::Log:
      return std::log(a);
    case Op::Floor:
      return std::floor(a);
    case Op::Ceil:
      return std::ceil(a);
    case Op::Round:
      return std::round(a);
    case Op::Sign:
      return a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0);
    case Op::Add:
      return a + b;
    case Op::Sub:
      return a - b;
    case Op::Mul:
      return a * b;
    case Op::Div:
      return a / b;
    case Op::Pow:
      return std::pow(a, b);
    case Op::Min:
      return std::min(a, b);
    case Op::Max:
      return std::max(a, b);
    case Op::Atan2:
      return std::atan2(a, b);
    case Op::Mod:
      return a - b * std::floor(a / b);
    default:
      return 0;
  }
}

}  // namespace frep::field::detail
