// SPDX-License-Identifier: MIT
// Block evaluation of a tape: each instruction runs over kBlock lanes in a tight loop.
#include "frep/field/batch_eval.hpp"

#include "scalar_ops.hpp"

namespace frep::field {

BatchEvaluator::BatchEvaluator(std::shared_ptr<const Tape> tape)
    : tape_(std::move(tape)), regs_(tape_->size() * kBlock) {}

void BatchEvaluator::eval(std::span<const double> x, std::span<const double> y,
                          std::span<const double> z, std::span<double> out) {
  const std::size_t n = out.size();
  for (std::size_t i = 0; i < n; i += kBlock) {
    const std::size_t m = std::min(kBlock, n - i);
    eval_block(x.data() + i, y.data() + i, z.data() + i, out.data() + i, m);
  }
}

namespace {

// The lane loops: written so the compiler vectorises the arithmetic ones.
template <class F>
inline void unary(double* __restrict o, const double* __restrict a, std::size_t n, F f) {
  for (std::size_t j = 0; j < n; ++j) o[j] = f(a[j]);
}
template <class F>
inline void binary(double* __restrict o, const double* __restrict a, const double* __restrict b,
                   std::size_t n, F f) {
  for (std::size_t j = 0; j < n; ++j) o[j] = f(a[j], b[j]);
}

}  // namespace

void BatchEvaluator::eval_block(const double* x, const double* y, const double* z, double* out,
                                std::size_t n) {
  const auto& code = tape_->code;
  double* regs = regs_.data();
  for (std::size_t i = 0; i < code.size(); ++i) {
    const Instruction& in = code[i];
    double* o = regs + i * kBlock;
    const double* a = regs + std::size_t(in.a) * kBlock;
    const double* b = regs + std::size_t(in.b) * kBlock;
    switch (in.op) {
      case Op::Const:
        for (std::size_t j = 0; j < n; ++j) o[j] = in.imm;
        break;
      case Op::X:
        std::copy(x, x + n, o);
        break;
      case Op::Y:
        std::copy(y, y + n, o);
        break;
      case Op::Z:
        std::copy(z, z + n, o);
        break;
      case Op::Neg:
        unary(o, a, n, [](double v) { return -v; });
        break;
      case Op::Abs:
        unary(o, a, n, [](double v) { return std::abs(v); });
        break;
      case Op::Sqrt:
        unary(o, a, n, [](double v) { return std::sqrt(v > 0 ? v : 0.0); });
        break;
      case Op::Square:
        unary(o, a, n, [](double v) { return v * v; });
        break;
      case Op::Add:
        binary(o, a, b, n, [](double u, double v) { return u + v; });
        break;
      case Op::Sub:
        binary(o, a, b, n, [](double u, double v) { return u - v; });
        break;
      case Op::Mul:
        binary(o, a, b, n, [](double u, double v) { return u * v; });
        break;
      case Op::Div:
        binary(o, a, b, n, [](double u, double v) { return u / v; });
        break;
      case Op::Min:
        binary(o, a, b, n, [](double u, double v) { return u < v ? u : v; });
        break;
      case Op::Max:
        binary(o, a, b, n, [](double u, double v) { return u > v ? u : v; });
        break;
      case Op::External: {
        const ExternalField& f = *tape_->externals[std::size_t(in.imm)];
        const double* c = regs + std::size_t(in.c) * kBlock;
        for (std::size_t j = 0; j < n; ++j) o[j] = f.value(Vec3(a[j], b[j], c[j]));
        break;
      }
      default: {
        const Op op = in.op;
        for (std::size_t j = 0; j < n; ++j) o[j] = detail::apply(op, a[j], b[j]);
      }
    }
  }
  std::copy(regs + std::size_t(tape_->output) * kBlock,
            regs + std::size_t(tape_->output) * kBlock + n, out);
}

}  // namespace frep::field
