// SPDX-License-Identifier: MIT
// Region-specialised tapes: from the interval bounds of every register over a box, a smaller
// tape that gives the full tape's values everywhere in that box.
//
// The rewrites, each justified by the bounds alone:
// - an instruction whose bounds are one number becomes that constant (a Round or Floor of an
//   angle when the box lies in one sector of a folded polar array, so the copy's rotation
//   becomes constant and its atan2, sin and cos die);
// - Min / Max whose operands' bounds do not overlap becomes the operand that wins everywhere;
// - Abs of an operand of one sign becomes the operand or its negation;
// then every instruction whose operands are all constants is folded (with the same scalar
// semantics the evaluators use), identities exact in floating point are applied (x * 1, x - 0,
// 0 + x where x is never -0, sqrt(x²) = |x|, |x| where x is never negative), identical
// instructions are merged again and dead ones dropped.
//
// Exactness: at every point of the box the specialised tape returns the same number as the full
// tape, bit for bit, with three documented exceptions. (1) Where a Min / Max ties, an Abs
// operand is zero at the edge of its bounds, or a Round of bounds [-0.4, 0.4] is taken as the
// constant 0, a zero can come out with the other sign (-0 for +0: equal as numbers; only atan2
// on its cut and division by zero tell them apart). (2) Where the full tape produces a NaN that
// its interval bounds do not show (log of a negative number inside [-inf, log hi]), a discarded
// operand's NaN no longer reaches the result. (3) sqrt(x²) = |x| holds in binary floating point
// except where x² underflows or overflows (|x| < 1e-154 or > 1e154), far outside the values of
// fields in millimetres.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "frep/field/interval.hpp"
#include "frep/field/tape.hpp"
#include "frep/geometry.hpp"

namespace frep::field {

/// Rewrites tapes from register bounds. Holds scratch memory reused between calls: use one per
/// thread.
class Specializer {
 public:
  /// Writes into `out` the tape `tape` specialised to the box over which `regs` bounds its
  /// registers (regs[i] bounds register i, as IntervalEvaluator computes them; one per
  /// instruction). `out` keeps its capacity, so a caller can reuse one tape per depth.
  /// Returns false, leaving `out` untouched, when more than `max_ratio` * tape.size()
  /// instructions would stay live (the rewrite would not pay for itself); max_ratio >= 1
  /// always rewrites.
  bool specialize(const Tape& tape, std::span<const Interval> regs, Tape& out,
                  double max_ratio = 1.0);

 private:
  void drop_dead(Tape& t);
  std::vector<std::uint32_t> map_;   // full-tape register -> replacement register
  std::vector<std::uint8_t> fate_;   // per instruction: how the bounds rewrite it
  std::vector<std::uint8_t> live_;   // per instruction: reaches the output
  std::vector<std::uint64_t> keys_;  // hash table of emitted instructions, for merging
  std::vector<std::uint32_t> slots_;
};

/// Convenience: `tape` specialised to `box` (one interval pass and one rewrite).
std::shared_ptr<const Tape> specialize(const Tape& tape, const Box3& box);

}  // namespace frep::field
