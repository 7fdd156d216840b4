// SPDX-License-Identifier: MIT
// Implicit primitives. Placement follows OpenSCAD: cylinders and cones stand on z = 0 and rise
// to z = h; spheres, ellipsoids, boxes and tori are centred on the origin (torus axis z).
// Every builder throws frep::Error(InvalidParameter) naming the parameter and its valid range.
#pragma once

#include "frep/geometry.hpp"
#include "frep/model/shape.hpp"

namespace frep::model {

/// Ball of radius r > 0 at the origin. Field: exact signed distance |p| - r.
Shape sphere(double r);

/// Ellipsoid with semi-axes a, b, c > 0 along x, y, z. Field: (|p/(a,b,c)| - 1) * min(a,b,c),
/// exact on the surface, Lipschitz <= 1 (a lower bound of the distance).
Shape ellipsoid(double a, double b, double c);

/// Box of size sx × sy × sz > 0 centred on the origin. Field: exact signed distance.
Shape box(double sx, double sy, double sz);
inline Shape box(const Vec3& size) {
  return box(size.x(), size.y(), size.z());
}
/// Cube of side `size` centred on the origin.
inline Shape cube(double size) {
  return box(size, size, size);
}

/// Cylinder of radius r > 0 from z = 0 to z = h > 0. Field: exact signed distance.
Shape cylinder(double r, double h);

/// Truncated cone, radius r1 at z = 0 and r2 at z = h (r1, r2 >= 0, not both 0, h > 0).
/// Field: max(slab, slanted side) — exact inside and on the faces, Lipschitz <= 1 outside.
Shape cone(double r1, double r2, double h);
/// Cone of base radius r > 0 and apex at z = h.
inline Shape cone(double r, double h) {
  return cone(r, 0.0, h);
}
/// Truncated cone with both radii > 0 (a frustum); same placement as cone().
Shape truncated_cone(double r1, double r2, double h);

/// Ring torus about the z axis: major radius R, tube radius r, 0 < r < R. Exact distance.
Shape torus(double R, double r);

/// Half-space {p : n·p <= d} with n normalised (n != 0). Exact signed distance.
Shape half_space(const Vec3& normal, double d);

/// Coefficients of the general quadric of paper eq. 1:
/// F = A x² + B y² + C z² + 2D xy + 2E xz + 2F yz + 2G x + 2H y + 2J z + K, F < 0 inside.
struct QuadricCoefficients {
  double A = 0, B = 0, C = 0, D = 0, E = 0, F = 0, G = 0, H = 0, J = 0, K = 0;
};

/// The general quadric of paper eq. 1-2. Rejected as degenerate: a non-finite coefficient, a
/// zero quadratic part (a plane: use half_space), a definite 4x4 matrix (empty or all space).
/// Field: the algebraic value itself (not a distance).
Shape quadric(const QuadricCoefficients& q);
/// The same from the symmetric 4x4 matrix of eq. 2; rejects a non-symmetric matrix.
Shape quadric(const Mat4& q);
/// The symmetric matrix of eq. 2 for coefficients `q`.
Mat4 quadric_matrix(const QuadricCoefficients& q);

}  // namespace frep::model
