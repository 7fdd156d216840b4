// SPDX-License-Identifier: MIT
// IntervalEvaluator: sound bounds of F over an axis-aligned box (Boost.Interval, outward
// rounding). A box whose interval is all positive holds no solid; all negative, only solid.
// Holds scratch memory: use one per thread.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "frep/field/interval.hpp"
#include "frep/field/tape.hpp"

namespace frep::field {

class IntervalEvaluator {
 public:
  /// An evaluator without a tape of its own: use the eval() that takes one.
  IntervalEvaluator();
  explicit IntervalEvaluator(std::shared_ptr<const Tape> tape);
  ~IntervalEvaluator();
  IntervalEvaluator(IntervalEvaluator&&) noexcept;
  IntervalEvaluator& operator=(IntervalEvaluator&&) noexcept;

  /// Bounds of F over `box` (which must be non-empty; infinite sides are allowed), for the
  /// constructor's tape; throws Error(InvalidParameter) for an evaluator built without one.
  Interval eval(const Box3& box);
  /// Bounds over `box` of any tape (for example a specialised one); the scratch grows to fit.
  /// `tape` must stay alive until the next eval if specialize() or registers() are used.
  Interval eval(const Tape& tape, const Box3& box);

  /// The bounds of every register (one per instruction) computed by the last eval.
  std::span<const Interval> registers();
  /// Writes into `out` the last evaluated tape specialised to the last box (see
  /// specialize.hpp): a tape that gives the same values everywhere in that box. Returns false,
  /// leaving `out` untouched, when more than `max_ratio` of the instructions would stay.
  bool specialize(Tape& out, double max_ratio = 1.0);

  /// The tape given to the constructor (precondition: there is one).
  const Tape& tape() const { return *tape_; }

 private:
  struct Impl;
  std::shared_ptr<const Tape> tape_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace frep::field
