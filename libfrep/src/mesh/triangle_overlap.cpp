// SPDX-License-Identifier: MIT
// Separating-axis overlap test of two shrunk triangles.
#include "triangle_overlap.hpp"

#include <algorithm>

namespace frep::mesh::detail {
namespace {

TrianglePoints shrunk(const TrianglePoints& t, double s) {
  const Vec3 c = (t[0] + t[1] + t[2]) / 3;
  return {c + (1 - s) * (t[0] - c), c + (1 - s) * (t[1] - c), c + (1 - s) * (t[2] - c)};
}

// True when `axis` separates the triangles (their projections do not meet).
bool separates(const Vec3& axis, const TrianglePoints& a, const TrianglePoints& b) {
  const double a0 = axis.dot(a[0]), a1 = axis.dot(a[1]), a2 = axis.dot(a[2]);
  const double b0 = axis.dot(b[0]), b1 = axis.dot(b[1]), b2 = axis.dot(b[2]);
  const double amin = std::min({a0, a1, a2}), amax = std::max({a0, a1, a2});
  const double bmin = std::min({b0, b1, b2}), bmax = std::max({b0, b1, b2});
  return amax < bmin || bmax < amin;
}

}  // namespace

bool triangles_overlap(const TrianglePoints& a0, const TrianglePoints& b0, double shrink) {
  const TrianglePoints a = shrunk(a0, shrink), b = shrunk(b0, shrink);
  const Vec3 ea[3] = {a[1] - a[0], a[2] - a[1], a[0] - a[2]};
  const Vec3 eb[3] = {b[1] - b[0], b[2] - b[1], b[0] - b[2]};
  const Vec3 na = ea[0].cross(ea[1]), nb = eb[0].cross(eb[1]);
  const double scale = std::max({ea[0].squaredNorm(), ea[1].squaredNorm(), ea[2].squaredNorm(),
                                 eb[0].squaredNorm(), eb[1].squaredNorm(), eb[2].squaredNorm()});
  if (na.squaredNorm() <= 1e-24 * scale * scale || nb.squaredNorm() <= 1e-24 * scale * scale)
    return true;  // a degenerate triangle: refuse rather than guess
  // Axes shorter than this are numerically parallel edges: they cannot separate reliably.
  const double tiny = 1e-20 * scale * scale;
  auto try_axis = [&](const Vec3& axis) {
    return axis.squaredNorm() > tiny && separates(axis, a, b);
  };
  if (try_axis(na) || try_axis(nb)) return false;
  for (const Vec3& u : ea)
    for (const Vec3& v : eb)
      if (try_axis(u.cross(v))) return false;
  for (const Vec3& u : ea)
    if (try_axis(na.cross(u))) return false;
  for (const Vec3& v : eb)
    if (try_axis(nb.cross(v))) return false;
  return true;
}

}  // namespace frep::mesh::detail
