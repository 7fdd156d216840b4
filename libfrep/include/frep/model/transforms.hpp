// SPDX-License-Identifier: MIT
// Affine transforms (paper section 4.2: translate, scale, shear, rotate). Each keeps its own
// node kind and parameters; transform_matrix() gives the 4x4 matrix of any of them.
// The field of a transformed shape is F(M⁻¹ p) scaled by the smallest singular value of M's
// linear part, so a Lipschitz-1 field stays Lipschitz-1 (and a distance stays a distance
// under rigid motions and uniform scales).
#pragma once

#include "frep/geometry.hpp"
#include "frep/model/shape.hpp"

namespace frep::model {

Shape translate(const Shape& s, const Vec3& offset);
inline Shape translate(const Shape& s, double x, double y, double z) {
  return translate(s, Vec3(x, y, z));
}
/// Rotation by `angle_deg` degrees about `axis` (through the origin, right-hand rule).
/// Rejects a zero axis.
Shape rotate(const Shape& s, const Vec3& axis, double angle_deg);
/// Per-axis scale; every factor must be non-zero (negative mirrors).
Shape scale(const Shape& s, const Vec3& factors);
inline Shape scale(const Shape& s, double factor) {
  return scale(s, Vec3::Constant(factor));
}
/// Shear with unit diagonal: x' = x + xy y + xz z, y' = yx x + y + yz z, z' = zx x + zy y + z.
/// Rejects a singular result.
Shape shear(const Shape& s, double xy, double xz, double yx, double yz, double zx, double zy);
/// General affine map; the bottom row must be (0 0 0 1) and the linear part invertible.
Shape affine(const Shape& s, const Mat4& m);

/// The matrix that maps the child's coordinates to the node's, for any transform kind.
/// Precondition: s is a Translate, Rotate, Scale, Shear or Affine node.
Mat4 transform_matrix(const Shape& s);

/// True for the transform kinds.
bool is_transform(NodeKind k);

}  // namespace frep::model
