// SPDX-License-Identifier: MIT
// Interval: a closed range [lo, hi] of field values. The evaluators compute it with
// Boost.Interval (outward rounding); this plain struct keeps Boost out of public headers.
#pragma once

namespace frep::field {

struct Interval {
  double lo = 0;
  double hi = 0;

  bool contains(double v) const { return lo <= v && v <= hi; }
  /// The box this came from is proven outside the solid (F > 0 everywhere).
  bool all_outside() const { return lo > 0; }
  /// The box is proven inside the solid (F < 0 everywhere).
  bool all_inside() const { return hi < 0; }
};

}  // namespace frep::field
