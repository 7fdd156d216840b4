// SPDX-License-Identifier: MIT
// Op metadata.
#include "frep/field/opcode.hpp"

namespace frep::field {

int operand_count(Op op) {
  if (op <= Op::Z) return 0;
  if (op < Op::Add) return 1;
  if (op < Op::External) return 2;
  return 3;
}

std::string_view op_name(Op op) {
  static constexpr std::string_view names[] = {
      "const", "x",    "y",    "z",    "neg", "abs", "sqrt",  "square", "sin",   "cos",
      "tan",   "asin", "acos", "atan", "exp", "log", "floor", "ceil",   "round", "sign",
      "add",   "sub",  "mul",  "div",  "pow", "min", "max",   "atan2",  "mod",   "external"};
  return names[static_cast<int>(op)];
}

}  // namespace frep::field
