// SPDX-License-Identifier: MIT
// BatchEvaluator: F over many points at once, the hot path of meshers and renderers. A tape is
// first translated into a register program (registers reused once their value is dead, so the
// working set stays in L1; constants and coordinates read in place), then run one instruction
// at a time over blocks of kBlock points, in loops the compiler vectorises. Gives the same
// numbers as PointEvaluator. Holds scratch memory: use one per thread.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "frep/field/tape.hpp"

namespace frep::field {

class BatchEvaluator {
 public:
  static constexpr std::size_t kBlock = 256;

  /// An evaluator without a tape: call set_tape() (or the eval() that takes one) first.
  BatchEvaluator() = default;
  /// An evaluator that keeps `tape` alive and runs it.
  explicit BatchEvaluator(std::shared_ptr<const Tape> tape);

  /// Makes `tape` the one eval() runs, translating it once (cheap: one pass over the tape).
  /// The evaluator does not own it: it must stay alive and unchanged while it is used.
  void set_tape(const Tape& tape);

  /// out[i] = F(x[i], y[i], z[i]) for the current tape; all spans the same length (any
  /// length). `out` may be one of the inputs.
  void eval(std::span<const double> x, std::span<const double> y, std::span<const double> z,
            std::span<double> out);
  /// set_tape(tape), then eval().
  void eval(const Tape& tape, std::span<const double> x, std::span<const double> y,
            std::span<const double> z, std::span<double> out);

  /// The current tape (precondition: there is one).
  const Tape& tape() const { return *current_; }
  /// Registers of the translated program (at most the tape's size), for diagnostics.
  std::size_t registers() const { return register_count_; }

  /// One instruction of the translated program (public only for the translation's helpers).
  struct Step {
    Op op = Op::Const;
    std::uint8_t form = 0;              // which operands are constants: see batch_eval.cpp
    std::uint32_t out = 0;              // slot written
    std::uint32_t a = 0, b = 0, c = 0;  // slots read
    double imm = 0;                     // the constant operand, or the external's index
  };

 private:
  void run_block(const double* x, const double* y, const double* z, double* out, std::size_t n);

  std::shared_ptr<const Tape> owned_;
  const Tape* current_ = nullptr;
  std::vector<Step> program_;
  std::uint32_t result_slot_ = 0;
  bool result_constant_ = false;
  double result_value_ = 0;
  std::size_t register_count_ = 0;
  std::vector<double> regs_;                              // register_count_ * kBlock
  std::vector<const double*> slots_;                      // per block: inputs, then registers
  std::vector<std::uint32_t> last_use_, slot_of_, free_;  // translation scratch
  std::vector<std::uint8_t> const_needed_;
};

}  // namespace frep::field
