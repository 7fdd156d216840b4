// SPDX-License-Identifier: MIT
// Builders of the implicit primitives, with parameter validation.
#include "frep/model/primitives.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "frep/error.hpp"

namespace frep::model {
namespace {

void require_positive(const char* owner, const char* param, double v) {
  require(std::isfinite(v) && v > 0, owner, param, v, std::string(param) + " > 0");
}

}  // namespace

Shape sphere(double r) {
  require_positive("sphere", "r", r);
  return make_shape(NodeKind::Sphere, {r});
}

Shape ellipsoid(double a, double b, double c) {
  require_positive("ellipsoid", "a", a);
  require_positive("ellipsoid", "b", b);
  require_positive("ellipsoid", "c", c);
  return make_shape(NodeKind::Ellipsoid, {a, b, c});
}

Shape box(double sx, double sy, double sz) {
  require_positive("box", "x", sx);
  require_positive("box", "y", sy);
  require_positive("box", "z", sz);
  return make_shape(NodeKind::Box, {sx, sy, sz});
}

Shape cylinder(double r, double h) {
  require_positive("cylinder", "r", r);
  require_positive("cylinder", "h", h);
  return make_shape(NodeKind::Cylinder, {r, h});
}

Shape cone(double r1, double r2, double h) {
  require(std::isfinite(r1) && r1 >= 0, "cone", "r1", r1, "r1 >= 0");
  require(std::isfinite(r2) && r2 >= 0, "cone", "r2", r2, "r2 >= 0");
  require(r1 > 0 || r2 > 0, "cone", "r1", r1, "r1 > 0 or r2 > 0 (not both zero)");
  require_positive("cone", "h", h);
  return make_shape(NodeKind::Cone, {r1, r2, h});
}

Shape truncated_cone(double r1, double r2, double h) {
  require_positive("truncated_cone", "r1", r1);
  require_positive("truncated_cone", "r2", r2);
  return cone(r1, r2, h);
}

Shape torus(double R, double r) {
  require_positive("torus", "R", R);
  require(std::isfinite(r) && r > 0 && r < R, "torus", "r", r,
          "0 < r < R = " + format_number(R) + " (a ring torus)");
  return make_shape(NodeKind::Torus, {R, r});
}

Shape half_space(const Vec3& normal, double d) {
  const double len = normal.norm();
  require(std::isfinite(len) && len > 0, "half_space", "normal", len,
          "a non-zero normal (its length is shown)");
  require(std::isfinite(d), "half_space", "d", d, "a finite offset");
  const Vec3 n = normal / len;
  return make_shape(NodeKind::HalfSpace, {n.x(), n.y(), n.z(), d / len});
}

Mat4 quadric_matrix(const QuadricCoefficients& q) {
  Mat4 m;
  m << q.A, q.D, q.E, q.G,  //
      q.D, q.B, q.F, q.H,   //
      q.E, q.F, q.C, q.J,   //
      q.G, q.H, q.J, q.K;
  return m;
}

Shape quadric(const QuadricCoefficients& q) {
  const double c[] = {q.A, q.B, q.C, q.D, q.E, q.F, q.G, q.H, q.J, q.K};
  const char* names[] = {"A", "B", "C", "D", "E", "F", "G", "H", "J", "K"};
  for (int i = 0; i < 10; ++i) require(std::isfinite(c[i]), "quadric", names[i], c[i], "finite");
  if (q.A == 0 && q.B == 0 && q.C == 0 && q.D == 0 && q.E == 0 && q.F == 0)
    throw Error(ErrorCode::InvalidParameter, "A",
                "quadric: degenerate, the quadratic part A..F is zero (a plane: use half_space)");
  const Eigen::SelfAdjointEigenSolver<Mat4> es(quadric_matrix(q));
  const auto ev = es.eigenvalues();
  const double scale = ev.cwiseAbs().maxCoeff();
  // A semi-definite matrix keeps one sign for every [x y z 1]: no surface to speak of.
  if (ev.minCoeff() >= -1e-12 * scale)
    throw Error(ErrorCode::InvalidParameter, "K",
                "quadric: degenerate, the matrix is positive semi-definite (smallest eigenvalue " +
                    format_number(ev.minCoeff()) +
                    ") so F >= 0 everywhere (no interior); valid: a matrix with a negative "
                    "eigenvalue");
  if (ev.maxCoeff() <= 1e-12 * scale)
    throw Error(ErrorCode::InvalidParameter, "K",
                "quadric: degenerate, the matrix is negative semi-definite (largest eigenvalue " +
                    format_number(ev.maxCoeff()) +
                    ") so F <= 0 everywhere (all space); valid: a matrix with a positive "
                    "eigenvalue");
  return make_shape(NodeKind::Quadric, {q.A, q.B, q.C, q.D, q.E, q.F, q.G, q.H, q.J, q.K});
}

Shape quadric(const Mat4& m) {
  const double asym = (m - m.transpose()).cwiseAbs().maxCoeff();
  if (!(asym <= 1e-12 * std::max(1.0, m.cwiseAbs().maxCoeff())))
    throw Error(ErrorCode::InvalidParameter, "matrix",
                "quadric: matrix is not symmetric (largest |m - m^T| = " + format_number(asym) +
                    "); valid: a symmetric 4x4 matrix");
  return quadric(QuadricCoefficients{m(0, 0), m(1, 1), m(2, 2), m(0, 1), m(0, 2), m(1, 2), m(0, 3),
                                     m(1, 3), m(2, 3), m(3, 3)});
}

}  // namespace frep::model
