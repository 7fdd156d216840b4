// SPDX-License-Identifier: MIT
// Tape: a model lowered to a flat program in SSA form (one register per instruction), the
// representation every evaluator runs. Lowering folds constants and merges repeated
// subexpressions, so a shape shared in the DAG is evaluated once per distinct placement.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "frep/field/external.hpp"
#include "frep/field/opcode.hpp"
#include "frep/geometry.hpp"
#include "frep/model/shape.hpp"

namespace frep::field {

/// One step of a tape. Its result is the register with the instruction's own index.
struct Instruction {
  Op op = Op::Const;
  std::uint32_t a = 0, b = 0, c = 0;  ///< operand registers (unused ones are 0)
  double imm = 0;                     ///< Const: the value; External: index into externals
};

struct Tape {
  std::vector<Instruction> code;
  std::vector<std::shared_ptr<const ExternalField>> externals;
  std::uint32_t output = 0;  ///< register holding F
  /// Conservative box of the solid (F < 0 only inside it; infinite sides when unknown).
  Box3 bounds = Box3::infinite();

  std::size_t size() const { return code.size(); }
  /// A listing, one instruction per line, for debugging.
  std::string dump() const;
};

/// Options of the lowering. Every field has a sensible default.
struct CompileOptions {
  /// Samples per parameter direction when a general parametric surface is tessellated to
  /// build its distance field (the paper's shapes use their exact implicit forms instead).
  int parametric_samples = 192;
  /// Fold polar and linear arrays into one copy (by symmetry) when each copy fits in its own
  /// sector or slab; off evaluates every copy (a min over n).
  bool fold_arrays = true;
};

/// Lowers `shape` to a tape. Throws Error(Unsupported) for a shape with no solid field (an open
/// parametric surface without thickness).
std::shared_ptr<const Tape> compile(const model::Shape& shape, const CompileOptions& options = {});

/// Lowers a formula in (x, y, z) or, with `uv`, in (u, v) read from the X and Y inputs.
std::shared_ptr<const Tape> compile(const model::Expr& formula, bool uv = false);

}  // namespace frep::field
