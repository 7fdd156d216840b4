// SPDX-License-Identifier: MIT
// Tape specialisation: decide each instruction's fate from its bounds, mark what still reaches
// the output (backwards), then emit the survivors with constants folded and duplicates merged.
#include "frep/field/specialize.hpp"

#include <bit>
#include <cmath>
#include <string>

#include "frep/error.hpp"
#include "frep/field/interval_eval.hpp"
#include "scalar_ops.hpp"

namespace frep::field {
namespace {

enum Fate : std::uint8_t {
  kKeep,      // emitted with its operands remapped (and folded if they are all constants)
  kConstant,  // its bounds are one number: that constant
  kTakeA,     // Min / Max / Abs whose result is operand a everywhere in the box
  kTakeB,     // Min / Max whose result is operand b
  kNegA,      // Abs of a non-positive operand
};

// operand_count(), inline for the loops (the ops are ordered by arity).
constexpr int arity(Op op) {
  return op <= Op::Z ? 0 : op < Op::Add ? 1 : op < Op::External ? 2 : 3;
}

bool is_point(const Interval& v) {
  return v.lo == v.hi && std::isfinite(v.lo);
}

Fate decide(const Instruction& in, const Interval& self, std::span<const Interval> regs) {
  if (in.op == Op::Const) return kKeep;
  if (is_point(self)) return kConstant;
  switch (in.op) {
    // min(a, b) is a where a <= b and b where b <= a (at a tie both are the same number).
    case Op::Min:
      if (regs[in.a].hi <= regs[in.b].lo) return kTakeA;
      if (regs[in.b].hi <= regs[in.a].lo) return kTakeB;
      return kKeep;
    case Op::Max:
      if (regs[in.a].hi <= regs[in.b].lo) return kTakeB;
      if (regs[in.b].hi <= regs[in.a].lo) return kTakeA;
      return kKeep;
    case Op::Abs:
      if (regs[in.a].lo >= 0) return kTakeA;
      if (regs[in.a].hi <= 0) return kNegA;
      return kKeep;
    default:
      return kKeep;
  }
}

std::uint64_t hash_instruction(const Instruction& in) {
  std::uint64_t h = std::uint64_t(in.op) * 0x9E3779B97F4A7C15ULL;
  h ^= (std::uint64_t(in.a) << 1) + 0x632BE59BD9B4E019ULL + (h << 6) + (h >> 2);
  h ^= (std::uint64_t(in.b) << 21) + 0x8CB92BA72F3D8DD7ULL + (h << 6) + (h >> 2);
  h ^= (std::uint64_t(in.c) << 41) + (h << 6) + (h >> 2);
  h ^= std::bit_cast<std::uint64_t>(in.imm) + (h << 6) + (h >> 2);
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ULL;
  return h ^ (h >> 32);
}

bool same(const Instruction& p, const Instruction& q) {
  return p.op == q.op && p.a == q.a && p.b == q.b && p.c == q.c &&
         std::bit_cast<std::uint64_t>(p.imm) == std::bit_cast<std::uint64_t>(q.imm);
}

// Appends instructions to a tape with constant folding, exact identities and merging.
class Emitter {
 public:
  Emitter(Tape& out, std::vector<std::uint32_t>& slots, std::size_t capacity)
      : out_(out), slots_(slots) {
    std::size_t size = 16;
    while (size < 2 * capacity) size *= 2;
    slots_.assign(size, 0);
    mask_ = size - 1;
  }

  std::uint32_t constant(double v) {
    if (v == 0) v = 0;  // one register for +0 and -0, as the lowering does
    return insert({Op::Const, 0, 0, 0, v});
  }

  std::uint32_t op(Instruction in) {
    const int n = arity(in.op);
    if (n == 0) return in.op == Op::Const ? constant(in.imm) : insert(in);
    if (n <= 2) {
      const bool ca = is_const(in.a), cb = n < 2 || is_const(in.b);
      if (ca && cb) return constant(detail::apply(in.op, value(in.a), n == 2 ? value(in.b) : 0));
      if (in.op == Op::Add || in.op == Op::Mul || in.op == Op::Min || in.op == Op::Max) {
        if (in.a > in.b) std::swap(in.a, in.b);
      }
      // Identities that are exact in floating point (x * 1 = x for every x, NaN included).
      switch (in.op) {
        case Op::Add:  // 0 + x = x unless x is -0
          if (is(in.a, 0) && never_negative_zero(in.b)) return in.b;
          if (is(in.b, 0) && never_negative_zero(in.a)) return in.a;
          break;
        case Op::Sub:
          if (is(in.b, 0)) return in.a;
          break;
        case Op::Sqrt:  // sqrt(x²) = |x| in binary floating point, unless x² under/overflows
          if (out_.code[in.a].op == Op::Square) return op({Op::Abs, out_.code[in.a].a, 0, 0, 0});
          break;
        case Op::Abs:
          if (never_negative(in.a)) return in.a;
          break;
        case Op::Mul:
          if (is(in.a, 1)) return in.b;
          if (is(in.b, 1)) return in.a;
          break;
        case Op::Div:
          if (is(in.b, 1)) return in.a;
          break;
        case Op::Min:
        case Op::Max:
          if (in.a == in.b) return in.a;
          break;
        case Op::Neg:
          if (out_.code[in.a].op == Op::Neg) return out_.code[in.a].a;
          break;
        default:
          break;
      }
    }
    return insert(in);
  }

 private:
  bool is_const(std::uint32_t r) const { return out_.code[r].op == Op::Const; }
  double value(std::uint32_t r) const { return out_.code[r].imm; }
  bool is(std::uint32_t r, double v) const { return is_const(r) && value(r) == v; }
  // Results that are never -0 (constants are stored with +0), and never negative at all.
  bool never_negative_zero(std::uint32_t r) const {
    switch (out_.code[r].op) {
      case Op::Const:
      case Op::Square:
      case Op::Abs:
      case Op::Exp:
      case Op::Sign:
        return true;
      default:
        return false;
    }
  }
  bool never_negative(std::uint32_t r) const {
    const Op op = out_.code[r].op;
    return op == Op::Square || op == Op::Abs || op == Op::Exp || (op == Op::Const && value(r) >= 0);
  }

  std::uint32_t insert(const Instruction& in) {
    for (std::size_t s = hash_instruction(in) & mask_;; s = (s + 1) & mask_) {
      const std::uint32_t held = slots_[s];
      if (held == 0) {
        const auto r = std::uint32_t(out_.code.size());
        out_.code.push_back(in);
        slots_[s] = r + 1;
        return r;
      }
      if (same(out_.code[held - 1], in)) return held - 1;
    }
  }

  Tape& out_;
  std::vector<std::uint32_t>& slots_;  // register + 1, 0 = empty
  std::size_t mask_ = 0;
};

}  // namespace

bool Specializer::specialize(const Tape& tape, std::span<const Interval> regs, Tape& out,
                             double max_ratio) {
  const auto& code = tape.code;
  const std::size_t n = code.size();
  if (regs.size() < n) {
    throw_out_of_range("Specializer::specialize", "register bounds", double(regs.size()),
                       ">= the tape's " + std::to_string(n) + " instructions");
  }
  fate_.resize(n);
  live_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) fate_[i] = decide(code[i], regs[i], regs);

  // Backwards: an instruction is live when a live one reads it through its fate.
  live_[tape.output] = 1;
  std::size_t kept = 0;
  for (std::size_t i = n; i-- > 0;) {
    if (!live_[i]) continue;
    const Instruction& in = code[i];
    switch (fate_[i]) {
      case kConstant:
        ++kept;
        break;
      case kTakeA:
        live_[in.a] = 1;
        break;
      case kTakeB:
        live_[in.b] = 1;
        break;
      case kNegA:
        live_[in.a] = 1;
        ++kept;
        break;
      default: {
        const int k = arity(in.op);
        if (k >= 1) live_[in.a] = 1;
        if (k >= 2) live_[in.b] = 1;
        if (k >= 3) live_[in.c] = 1;
        ++kept;
      }
    }
  }
  if (max_ratio < 1 && double(kept) > max_ratio * double(n)) return false;

  out.code.clear();
  out.code.reserve(kept);
  out.externals = tape.externals;
  out.bounds = tape.bounds;
  map_.resize(n);
  Emitter emit(out, slots_, kept);
  for (std::size_t i = 0; i < n; ++i) {
    if (!live_[i]) continue;
    const Instruction& in = code[i];
    switch (fate_[i]) {
      case kConstant:
        map_[i] = emit.constant(regs[i].lo);
        break;
      case kTakeA:
        map_[i] = map_[in.a];
        break;
      case kTakeB:
        map_[i] = map_[in.b];
        break;
      case kNegA:
        map_[i] = emit.op({Op::Neg, map_[in.a], 0, 0, 0});
        break;
      default: {
        Instruction r = in;
        const int k = arity(in.op);
        r.a = k >= 1 ? map_[in.a] : 0;
        r.b = k >= 2 ? map_[in.b] : 0;
        r.c = k >= 3 ? map_[in.c] : 0;
        map_[i] = emit.op(r);
      }
    }
  }
  out.output = map_[tape.output];
  drop_dead(out);
  return true;
}

void Specializer::drop_dead(Tape& t) {
  // Folding leaves constants (and instructions feeding only folded ones) unread.
  const std::size_t m = t.code.size();
  live_.assign(m, 0);
  live_[t.output] = 1;
  std::size_t dead = 0;
  for (std::size_t i = m; i-- > 0;) {
    if (!live_[i]) {
      ++dead;
      continue;
    }
    const Instruction& in = t.code[i];
    const int k = arity(in.op);
    if (k >= 1) live_[in.a] = 1;
    if (k >= 2) live_[in.b] = 1;
    if (k >= 3) live_[in.c] = 1;
  }
  if (dead == 0) return;
  map_.resize(m);
  std::size_t next = 0;
  for (std::size_t i = 0; i < m; ++i) {
    if (!live_[i]) continue;
    Instruction in = t.code[i];
    const int k = arity(in.op);
    if (k >= 1) in.a = map_[in.a];
    if (k >= 2) in.b = map_[in.b];
    if (k >= 3) in.c = map_[in.c];
    map_[i] = std::uint32_t(next);
    t.code[next++] = in;
  }
  t.code.resize(next);
  t.output = map_[t.output];
}

std::shared_ptr<const Tape> specialize(const Tape& tape, const Box3& box) {
  IntervalEvaluator ie;
  ie.eval(tape, box);
  auto out = std::make_shared<Tape>();
  ie.specialize(*out);
  return out;
}

}  // namespace frep::field
