// SPDX-License-Identifier: MIT
// Box transforms for the shared geometry vocabulary.
#include "frep/geometry.hpp"

#include <cmath>

namespace frep {

Box3 transform_box(const Mat4& m, const Box3& box) {
  if (box.is_empty()) return box;
  const double inf = std::numeric_limits<double>::infinity();
  // Interval form of y = A x + t: each output axis sums the ranges of a_ij * x_j, which is
  // tight for finite boxes and handles infinite sides without producing NaN.
  Box3 out;
  for (int i = 0; i < 3; ++i) {
    double lo = m(i, 3), hi = m(i, 3);
    for (int j = 0; j < 3; ++j) {
      const double a = m(i, j);
      if (a == 0) continue;
      double p = a * box.lo[j], q = a * box.hi[j];
      if (std::isnan(p)) p = 0;
      if (std::isnan(q)) q = 0;
      lo += std::min(p, q);
      hi += std::max(p, q);
    }
    out.lo[i] = std::isnan(lo) ? -inf : lo;
    out.hi[i] = std::isnan(hi) ? inf : hi;
  }
  return out;
}

}  // namespace frep
