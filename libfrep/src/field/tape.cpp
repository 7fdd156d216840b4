// SPDX-License-Identifier: MIT
// Tape listing.
#include "frep/field/tape.hpp"

#include <sstream>

#include "frep/error.hpp"

namespace frep::field {

std::string Tape::dump() const {
  std::ostringstream os;
  for (std::size_t i = 0; i < code.size(); ++i) {
    const Instruction& in = code[i];
    os << '%' << i << " = " << op_name(in.op);
    const int n = operand_count(in.op);
    if (in.op == Op::Const) os << ' ' << format_number(in.imm);
    if (n >= 1) os << " %" << in.a;
    if (n >= 2) os << " %" << in.b;
    if (n >= 3) os << " %" << in.c << " ext" << in.imm;
    os << (i == output ? "   <- output\n" : "\n");
  }
  return os.str();
}

}  // namespace frep::field
