// SPDX-License-Identifier: MIT
// Reference fields for the conformance tests, written from their textbook definitions.
#pragma once

#include <algorithm>
#include <cmath>

#include "frep/geometry.hpp"

namespace frep::test {

inline double rho(const Vec3& p) {
  return std::hypot(p.x(), p.y());
}

// Reference signed distances, written from their textbook definitions.
inline double box_sdf(const Vec3& p, const Vec3& half) {
  const Vec3 q = p.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

inline double cylinder_sdf(const Vec3& p, double r, double h) {
  const Vec2 d(rho(p) - r, std::abs(p.z() - 0.5 * h) - 0.5 * h);
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

inline double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// The truncated cone r1 at z = 0, r2 at z = h, in its meridional half-plane (rho, z).
struct ConeRef {
  double r1, r2, h;
  bool inside(const Vec3& p) const {
    return p.z() >= 0 && p.z() <= h && rho(p) <= r1 + (r2 - r1) * p.z() / h;
  }
  // Signed distance to the slanted side line, positive away from the axis.
  double side(const Vec3& p) const {
    const double L = std::hypot(h, r1 - r2);
    return (h * (rho(p) - r1) + (r1 - r2) * p.z()) / L;
  }
  // Exact interior signed distance (max over the three faces of a convex solid).
  double interior_sdf(const Vec3& p) const { return std::max({-p.z(), p.z() - h, side(p)}); }
  // Exact exterior distance: to the bottom disc, the side and the top disc.
  double exterior_distance(const Vec3& p) const {
    const Vec2 q(rho(p), p.z());
    return std::min({segment_distance(q, {0, 0}, {r1, 0}), segment_distance(q, {r1, 0}, {r2, h}),
                     segment_distance(q, {r2, h}, {0, h})});
  }
};

}  // namespace frep::test
