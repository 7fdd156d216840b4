// SPDX-License-Identifier: MIT
// GradientEvaluator: F and ∇F (forward-mode differentiation over the tape). Where F has a kink
// (min, max, abs) the gradient of the active branch is returned. One per thread.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "frep/field/tape.hpp"

namespace frep::field {

struct ValueGradient {
  double value = 0;
  Vec3 gradient = Vec3::Zero();
};

class GradientEvaluator {
 public:
  explicit GradientEvaluator(std::shared_ptr<const Tape> tape);
  ValueGradient eval(const Vec3& p);
  /// The same with `tape` instead of the evaluator's own: a specialisation of it (see
  /// IntervalEvaluator::specialize), which gives the same values in its box, faster.
  ValueGradient eval(const Tape& tape, const Vec3& p);
  /// Batch form: value[i], gx[i], gy[i], gz[i] at (x[i], y[i], z[i]); all spans one length.
  void eval(std::span<const double> x, std::span<const double> y, std::span<const double> z,
            std::span<double> value, std::span<double> gx, std::span<double> gy,
            std::span<double> gz);
  const Tape& tape() const { return *tape_; }

 private:
  struct Dual {
    double v, dx, dy, dz;
  };
  std::shared_ptr<const Tape> tape_;
  std::vector<Dual> regs_;
};

}  // namespace frep::field
