// SPDX-License-Identifier: MIT
// The operations of a compiled tape. Every evaluation mode implements each of them.
#pragma once

#include <cstdint>
#include <string_view>

namespace frep::field {

enum class Op : std::uint8_t {
  Const,  ///< imm
  X,      ///< the point's coordinates
  Y,
  Z,
  // unary: f(a)
  Neg,
  Abs,
  Sqrt,  ///< sqrt(max(a, 0)): rounding never makes a NaN
  Square,
  Sin,
  Cos,
  Tan,
  Asin,  ///< argument clamped to [-1, 1]
  Acos,  ///< argument clamped to [-1, 1]
  Atan,
  Exp,
  Log,
  Floor,
  Ceil,
  Round,
  Sign,
  // binary: f(a, b)
  Add,
  Sub,
  Mul,
  Div,
  Pow,
  Min,
  Max,
  Atan2,  ///< atan2(a = y, b = x)
  Mod,    ///< floored modulo a - b floor(a / b)
  // external: externals[imm] evaluated at the point (a, b, c)
  External,
};

/// Number of register operands of an op: 0, 1, 2, or 3 (External).
int operand_count(Op op);
/// Lower-case spelling, for dumps.
std::string_view op_name(Op op);

}  // namespace frep::field
