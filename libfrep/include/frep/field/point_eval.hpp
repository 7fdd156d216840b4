// SPDX-License-Identifier: MIT
// PointEvaluator: F at one point. Holds scratch memory: use one per thread.
#pragma once

#include <memory>
#include <vector>

#include "frep/field/tape.hpp"

namespace frep::field {

class PointEvaluator {
 public:
  explicit PointEvaluator(std::shared_ptr<const Tape> tape);
  double eval(const Vec3& p);
  double eval(double x, double y, double z) { return eval(Vec3(x, y, z)); }
  const Tape& tape() const { return *tape_; }

 private:
  std::shared_ptr<const Tape> tape_;
  std::vector<double> regs_;
};

}  // namespace frep::field
