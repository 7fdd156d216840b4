// SPDX-License-Identifier: MIT
// Default interval and gradient of an ExternalField, from its value and Lipschitz bound.
#include "frep/field/external.hpp"

namespace frep::field {

Interval ExternalField::interval(const Box3& box) const {
  const double inf = std::numeric_limits<double>::infinity();
  if (!box.is_bounded()) return {-inf, inf};
  const double v = value(box.center());
  const double r = lipschitz() * 0.5 * box.size().norm();
  return {v - r, v + r};
}

Vec3 ExternalField::gradient(const Vec3& p) const {
  const double h = 1e-6 * std::max(1.0, p.cwiseAbs().maxCoeff());
  Vec3 g;
  for (int i = 0; i < 3; ++i) {
    Vec3 a = p, b = p;
    a[i] += h;
    b[i] -= h;
    g[i] = (value(a) - value(b)) / (2 * h);
  }
  return g;
}

}  // namespace frep::field
