// SPDX-License-Identifier: MIT
// LocalGradientEvaluator: F and ∇F at points that come in runs through space (a mesh's samples,
// a decimation's triangles), each on the tape specialised to the lattice cell it falls in.
#pragma once

#include <cstdint>
#include <memory>
#include <unordered_map>

#include "frep/field/gradient_eval.hpp"
#include "frep/field/interval_eval.hpp"
#include "frep/field/tape.hpp"

namespace frep::field {

/// A GradientEvaluator that specialises its tape to the cube of edge `cell` holding each point
/// (specialize.hpp) and keeps the result for the next points there. In a cell far from one body
/// of a union, that body's branch of the min is gone, and with it the cost of a costly body (the
/// distance to a tessellated surface, one closest-point search per point) wherever it is not the
/// nearest. Gives GradientEvaluator's values (specialize.hpp's exactness), and its gradients
/// but at kinks and to rounding (sqrt(x²) becomes |x|). One per thread.
class LocalGradientEvaluator {
 public:
  /// `cell` > 0 in mm; cell_for() suits a mesh's samples.
  LocalGradientEvaluator(std::shared_ptr<const Tape> tape, double cell);
  /// The cell for points within `box` (a mesh's box): 1/64 of its largest side, or 1 mm for an
  /// empty or flat one.
  static double cell_for(const Box3& box);
  ValueGradient eval(const Vec3& p);
  /// Instructions held by the cache of specialised tapes (each cell whose rewrite did not pay
  /// counts one); it starts again past about 2 M.
  std::size_t cached_instructions() const { return cached_; }

 private:
  const Tape& tape_for(const Vec3& p);
  std::shared_ptr<const Tape> tape_;
  double cell_;
  bool can_shrink_ = false;
  GradientEvaluator gradient_;
  IntervalEvaluator interval_;
  // Specialised tapes by cell; the full tape stands for a cell whose rewrite would not pay.
  std::unordered_map<std::uint64_t, std::unique_ptr<Tape>> cells_;
  std::size_t cached_ = 0;  // instructions in cells_
  std::uint64_t last_key_ = 0;
  const Tape* last_ = nullptr;
};

}  // namespace frep::field
