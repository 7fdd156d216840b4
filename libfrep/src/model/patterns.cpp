// SPDX-License-Identifier: MIT
// Builders of the pattern nodes.
#include "frep/model/patterns.hpp"

#include <cmath>

#include "frep/error.hpp"

namespace frep::model {

Shape polar_array(const Shape& s, int n, double angle_deg) {
  require(n >= 1 && n <= 100000, "polar_array", "n", n, "1 <= n <= 100000");
  require(std::isfinite(angle_deg) && angle_deg > 0 && angle_deg <= 360, "polar_array", "angle",
          angle_deg, "0 < angle <= 360 degrees");
  return make_shape(NodeKind::PolarArray, {double(n), angle_deg}, {s});
}

Shape linear_array(const Shape& s, int n, const Vec3& step) {
  require(n >= 1 && n <= 100000, "linear_array", "n", n, "1 <= n <= 100000");
  require(step.allFinite() && (n == 1 || step.norm() > 0), "linear_array", "step", step.norm(),
          "a finite, non-zero step (length shown)");
  return make_shape(NodeKind::LinearArray, {double(n), step.x(), step.y(), step.z()}, {s});
}

double polar_step_deg(const Shape& s) {
  const int n = int(s.param("n"));
  const double angle = s.param("angle");
  if (angle >= 360) return 360.0 / n;
  return n > 1 ? angle / (n - 1) : 0.0;
}

}  // namespace frep::model
