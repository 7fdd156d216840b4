// SPDX-License-Identifier: MIT
// Conservative bounding boxes of model shapes.
#pragma once

#include "frep/geometry.hpp"
#include "frep/model/shape.hpp"

namespace frep::field {

/// A box that holds the solid of `shape` (F < 0 only inside it). Sides stay infinite where the
/// model gives no limit (a half-space, an implicit formula without user bounds). Blends expand
/// their operands' boxes by their reach, assuming Lipschitz-1 operands. The top of an explicit
/// shape is bounded by interval arithmetic over its domain.
Box3 bounds(const model::Shape& shape);

}  // namespace frep::field
