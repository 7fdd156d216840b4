// SPDX-License-Identifier: MIT
// Shapes from free formulas: implicit F(x, y, z) and explicit z = f(x, y).
#pragma once

#include "frep/geometry.hpp"
#include "frep/model/expr.hpp"
#include "frep/model/shape.hpp"

namespace frep::model {

/// The solid F(x, y, z) < 0. `bounds` is the region that holds it (infinite when unknown; the
/// mesher then needs a region). Rejects a formula in u or v and an empty bounds box.
Shape implicit(const Expr& F, const Box3& bounds = Box3::infinite());

/// The solid between z = base and the surface z = f(x, y) over [x0, x1] × [y0, y1]
/// (x0 < x1, y0 < y1); where f drops below base the solid is empty.
/// Field: max(z - f, base - z, x0 - x, x - x1, y0 - y, y - y1).
Shape explicit_shape(const Expr& f, double x0, double x1, double y0, double y1, double base);

}  // namespace frep::model
