// SPDX-License-Identifier: MIT
// The small geometric vocabulary shared by every layer: points, matrices, boxes (Eigen types).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>

namespace frep {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
using Mat3 = Eigen::Matrix3d;
/// Homogeneous 4x4 matrix acting on column vectors [x y z 1]^T.
using Mat4 = Eigen::Matrix4d;

/// Axis-aligned box in millimetres. An unbounded side has an infinite coordinate; an empty box
/// has lo > hi on some axis.
struct Box3 {
  Vec3 lo{Vec3::Constant(std::numeric_limits<double>::infinity())};
  Vec3 hi{Vec3::Constant(-std::numeric_limits<double>::infinity())};

  static Box3 empty() { return {}; }
  static Box3 infinite() {
    const double inf = std::numeric_limits<double>::infinity();
    return {Vec3::Constant(-inf), Vec3::Constant(inf)};
  }
  static Box3 from_corners(const Vec3& a, const Vec3& b) { return {a.cwiseMin(b), a.cwiseMax(b)}; }

  bool is_empty() const { return (lo.array() > hi.array()).any(); }
  /// True when every side is finite.
  bool is_bounded() const { return !is_empty() && lo.allFinite() && hi.allFinite(); }
  Vec3 size() const { return hi - lo; }
  Vec3 center() const { return 0.5 * (lo + hi); }
  bool contains(const Vec3& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }

  Box3 united(const Box3& o) const { return {lo.cwiseMin(o.lo), hi.cwiseMax(o.hi)}; }
  Box3 intersected(const Box3& o) const { return {lo.cwiseMax(o.lo), hi.cwiseMin(o.hi)}; }
  /// Grows every side by `d` (shrinks for d < 0); an empty box stays empty.
  Box3 expanded(double d) const {
    if (is_empty()) return *this;
    return {lo.array() - d, hi.array() + d};
  }
};

/// The image of `box` under the affine map `m`, as the box of its eight transformed corners.
/// Infinite boxes map to infinite boxes on every axis the map mixes them into.
Box3 transform_box(const Mat4& m, const Box3& box);

}  // namespace frep
