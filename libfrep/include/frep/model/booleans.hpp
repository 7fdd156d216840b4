// SPDX-License-Identifier: MIT
// Boolean operations: sharp (min / max) and R-functions (smooth away from the seams' edges).
// With F < 0 inside: union = min, intersection = max, difference a - b = max(a, -b);
// R-union = F1 + F2 - sqrt(F1² + F2²), R-intersection = F1 + F2 + sqrt(F1² + F2²).
#pragma once

#include <vector>

#include "frep/model/shape.hpp"

namespace frep::model {

/// Union of one or more shapes (min). Rejects an empty list.
Shape unite(const std::vector<Shape>& shapes);
inline Shape unite(const Shape& a, const Shape& b) {
  return unite(std::vector<Shape>{a, b});
}
/// Intersection of one or more shapes (max). Rejects an empty list.
Shape intersect(const std::vector<Shape>& shapes);
inline Shape intersect(const Shape& a, const Shape& b) {
  return intersect(std::vector<Shape>{a, b});
}
/// `a` minus every later shape: max(a, -b1, -b2, ...). Needs two or more shapes.
Shape subtract(const std::vector<Shape>& shapes);
inline Shape subtract(const Shape& a, const Shape& b) {
  return subtract(std::vector<Shape>{a, b});
}

/// R-function (R0) union and intersection of one or more shapes, and difference of two or more,
/// applied left to right. The field is C1 except where both operands vanish, where the edge stays
/// sharp.
Shape r_unite(const std::vector<Shape>& shapes);
Shape r_intersect(const std::vector<Shape>& shapes);
Shape r_subtract(const std::vector<Shape>& shapes);

inline Shape operator|(const Shape& a, const Shape& b) {
  return unite(a, b);
}
inline Shape operator&(const Shape& a, const Shape& b) {
  return intersect(a, b);
}
inline Shape operator-(const Shape& a, const Shape& b) {
  return subtract(a, b);
}

}  // namespace frep::model
