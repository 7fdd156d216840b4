// SPDX-License-Identifier: MIT
// BatchEvaluator: F over many points at once, the hot path of meshers and renderers. Runs the
// tape one instruction at a time over blocks of kBlock points (loops the compiler vectorises).
// Holds scratch memory: use one per thread.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "frep/field/tape.hpp"

namespace frep::field {

class BatchEvaluator {
 public:
  static constexpr std::size_t kBlock = 256;

  explicit BatchEvaluator(std::shared_ptr<const Tape> tape);
  /// out[i] = F(x[i], y[i], z[i]); all spans the same length (any length).
  void eval(std::span<const double> x, std::span<const double> y, std::span<const double> z,
            std::span<double> out);
  const Tape& tape() const { return *tape_; }

 private:
  void eval_block(const double* x, const double* y, const double* z, double* out, std::size_t n);
  std::shared_ptr<const Tape> tape_;
  std::vector<double> regs_;  // size() * kBlock
};

}  // namespace frep::field
