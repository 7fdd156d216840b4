// SPDX-License-Identifier: MIT
// IntervalEvaluator: sound bounds of F over an axis-aligned box (Boost.Interval, outward
// rounding). A box whose interval is all positive holds no solid; all negative, only solid.
// Holds scratch memory: use one per thread.
#pragma once

#include <memory>
#include <vector>

#include "frep/field/interval.hpp"
#include "frep/field/tape.hpp"

namespace frep::field {

class IntervalEvaluator {
 public:
  explicit IntervalEvaluator(std::shared_ptr<const Tape> tape);
  ~IntervalEvaluator();
  IntervalEvaluator(IntervalEvaluator&&) noexcept;
  IntervalEvaluator& operator=(IntervalEvaluator&&) noexcept;

  /// Bounds of F over `box` (which must be non-empty; infinite sides are allowed).
  Interval eval(const Box3& box);
  const Tape& tape() const { return *tape_; }

 private:
  struct Impl;
  std::shared_ptr<const Tape> tape_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace frep::field
