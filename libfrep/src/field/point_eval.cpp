// SPDX-License-Identifier: MIT
// Scalar evaluation of a tape.
#include "frep/field/point_eval.hpp"

#include "scalar_ops.hpp"

namespace frep::field {

PointEvaluator::PointEvaluator(std::shared_ptr<const Tape> tape)
    : tape_(std::move(tape)), regs_(tape_->size()) {}

double PointEvaluator::eval(const Vec3& p) {
  const auto& code = tape_->code;
  double* r = regs_.data();
  for (std::size_t i = 0; i < code.size(); ++i) {
    const Instruction& in = code[i];
    switch (in.op) {
      case Op::Const:
        r[i] = in.imm;
        break;
      case Op::X:
        r[i] = p.x();
        break;
      case Op::Y:
        r[i] = p.y();
        break;
      case Op::Z:
        r[i] = p.z();
        break;
      case Op::External:
        r[i] = tape_->externals[std::size_t(in.imm)]->value(Vec3(r[in.a], r[in.b], r[in.c]));
        break;
      default:
        r[i] = detail::apply(in.op, r[in.a], r[in.b]);
        break;
    }
  }
  return r[tape_->output];
}

}  // namespace frep::field
