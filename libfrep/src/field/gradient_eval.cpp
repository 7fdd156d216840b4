// SPDX-License-Identifier: MIT
// Forward-mode differentiation of a tape: each register carries (v, ∂x, ∂y, ∂z).
#include "frep/field/gradient_eval.hpp"

#include <cmath>

#include "scalar_ops.hpp"

namespace frep::field {

GradientEvaluator::GradientEvaluator(std::shared_ptr<const Tape> tape)
    : tape_(std::move(tape)), regs_(tape_->size()) {}

ValueGradient GradientEvaluator::eval(const Vec3& p) {
  return eval(*tape_, p);
}

ValueGradient GradientEvaluator::eval(const Tape& tape, const Vec3& p) {
  const auto& code = tape.code;
  if (regs_.size() < code.size()) regs_.resize(code.size());
  Dual* r = regs_.data();
  for (std::size_t i = 0; i < code.size(); ++i) {
    const Instruction& in = code[i];
    const Dual a = r[in.a], b = r[in.b];
    // d = f'(a) * da for unary ops; scale() applies it.
    auto scale = [&](double v, double k) { return Dual{v, k * a.dx, k * a.dy, k * a.dz}; };
    Dual& o = r[i];
    switch (in.op) {
      case Op::Const:
        o = {in.imm, 0, 0, 0};
        break;
      case Op::X:
        o = {p.x(), 1, 0, 0};
        break;
      case Op::Y:
        o = {p.y(), 0, 1, 0};
        break;
      case Op::Z:
        o = {p.z(), 0, 0, 1};
        break;
      case Op::Neg:
        o = scale(-a.v, -1);
        break;
      case Op::Abs:
        o = scale(std::abs(a.v), a.v < 0 ? -1 : 1);
        break;
      case Op::Sqrt: {
        const double s = std::sqrt(std::max(a.v, 0.0));
        o = scale(s, s > 0 ? 0.5 / s : 0);
        break;
      }
      case Op::Square:
        o = scale(a.v * a.v, 2 * a.v);
        break;
      case Op::Sin:
        o = scale(std::sin(a.v), std::cos(a.v));
        break;
      case Op::Cos:
        o = scale(std::cos(a.v), -std::sin(a.v));
        break;
      case Op::Tan: {
        const double t = std::tan(a.v);
        o = scale(t, 1 + t * t);
        break;
      }
      case Op::Asin: {
        const double v = std::clamp(a.v, -1.0, 1.0), d = std::sqrt(1 - v * v);
        o = scale(std::asin(v), d > 0 ? 1 / d : 0);
        break;
      }
      case Op::Acos: {
        const double v = std::clamp(a.v, -1.0, 1.0), d = std::sqrt(1 - v * v);
        o = scale(std::acos(v), d > 0 ? -1 / d : 0);
        break;
      }
      case Op::Atan:
        o = scale(std::atan(a.v), 1 / (1 + a.v * a.v));
        break;
      case Op::Exp: {
        const double e = std::exp(a.v);
        o = scale(e, e);
        break;
      }
      case Op::Log:
        o = scale(std::log(a.v), 1 / a.v);
        break;
      case Op::Floor:
      case Op::Ceil:
      case Op::Round:
      case Op::Sign:
        o = {detail::apply(in.op, a.v, 0), 0, 0, 0};
        break;
      case Op::Add:
        o = {a.v + b.v, a.dx + b.dx, a.dy + b.dy, a.dz + b.dz};
        break;
      case Op::Sub:
        o = {a.v - b.v, a.dx - b.dx, a.dy - b.dy, a.dz - b.dz};
        break;
      case Op::Mul:
        o = {a.v * b.v, a.dx * b.v + a.v * b.dx, a.dy * b.v + a.v * b.dy, a.dz * b.v + a.v * b.dz};
        break;
      case Op::Div: {
        const double q = a.v / b.v, ib = 1 / b.v;
        o = {q, (a.dx - q * b.dx) * ib, (a.dy - q * b.dy) * ib, (a.dz - q * b.dz) * ib};
        break;
      }
      case Op::Pow: {
        const double v = std::pow(a.v, b.v);
        // d(a^b) = b a^(b-1) da + a^b ln(a) db; the second term only where a > 0.
        const double ka = a.v != 0 ? b.v * std::pow(a.v, b.v - 1) : (b.v == 1 ? 1 : 0);
        const double kb = a.v > 0 ? v * std::log(a.v) : 0;
        o = {v, ka * a.dx + kb * b.dx, ka * a.dy + kb * b.dy, ka * a.dz + kb * b.dz};
        break;
      }
      case Op::Min:
        o = a.v <= b.v ? a : b;
        break;
      case Op::Max:
        o = a.v >= b.v ? a : b;
        break;
      case Op::Atan2: {
        // atan2(y = a, x = b): d = (x dy - y dx) / (x² + y²)
        const double d2 = a.v * a.v + b.v * b.v, k = d2 > 0 ? 1 / d2 : 0;
        o = {std::atan2(a.v, b.v), (b.v * a.dx - a.v * b.dx) * k, (b.v * a.dy - a.v * b.dy) * k,
             (b.v * a.dz - a.v * b.dz) * k};
        break;
      }
      case Op::Mod: {
        const double f = std::floor(a.v / b.v);
        o = {a.v - b.v * f, a.dx - f * b.dx, a.dy - f * b.dy, a.dz - f * b.dz};
        break;
      }
      case Op::External: {
        const ExternalField& f = *tape.externals[std::size_t(in.imm)];
        const Dual cc = r[in.c];
        const Vec3 q(a.v, b.v, cc.v);
        const auto [v, g] = f.value_and_gradient(q);  // chain rule through the coordinates
        o = {v, g.x() * a.dx + g.y() * b.dx + g.z() * cc.dx,
             g.x() * a.dy + g.y() * b.dy + g.z() * cc.dy,
             g.x() * a.dz + g.y() * b.dz + g.z() * cc.dz};
        break;
      }
    }
  }
  const Dual& out = r[tape.output];
  return {out.v, Vec3(out.dx, out.dy, out.dz)};
}

void GradientEvaluator::eval(std::span<const double> x, std::span<const double> y,
                             std::span<const double> z, std::span<double> value,
                             std::span<double> gx, std::span<double> gy, std::span<double> gz) {
  for (std::size_t i = 0; i < value.size(); ++i) {
    const ValueGradient vg = eval(Vec3(x[i], y[i], z[i]));
    value[i] = vg.value;
    gx[i] = vg.gradient.x();
    gy[i] = vg.gradient.y();
    gz[i] = vg.gradient.z();
  }
}

}  // namespace frep::field
