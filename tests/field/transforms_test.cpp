// SPDX-License-Identifier: MIT
// Fields of transformed shapes: F(M⁻¹ p) × σ_min(M), composition as matrix products, isometries.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <numbers>
#include <vector>

#include "frep/field.hpp"
#include "frep/model.hpp"
#include "util/field_checks.hpp"

namespace frep {
namespace {

using namespace model;
using test::Field;
using test::Random;
using test::str;
constexpr double kPi = std::numbers::pi;

Vec3 apply(const Mat4& m, const Vec3& p) {
  return m.topLeftCorner<3, 3>() * p + m.topRightCorner<3, 1>();
}

double smallest_singular_value(const Mat4& m) {
  return Eigen::JacobiSVD<Mat3>(m.topLeftCorner<3, 3>()).singularValues().minCoeff();
}

// An asymmetric child, so a wrong rotation sense or order would show.
Shape asymmetric() {
  return unite(translate(box(2, 4, 6), 1, 0.5, -0.25), translate(sphere(1), 0, 3, 2));
}

// Checks F_node(M p) = σ_min(M) F_child(p) at random child-space points.
void expect_transformed(const Shape& node, const Shape& child, const Mat4& m, const char* what) {
  Field fn(node), fc(child);
  const double sigma = smallest_singular_value(m);
  Random rng;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = rng.point(test::cube_region(6));
    const double expected = sigma * fc(p);
    EXPECT_NEAR(fn(apply(m, p)), expected, 1e-9 * (1 + std::abs(expected)))
        << what << " at child point " << str(p);
  }
}

TEST(Translate, FieldIsShifted) {
  const Shape c = asymmetric();
  Mat4 m = Mat4::Identity();
  m.topRightCorner<3, 1>() = Vec3(1, -2, 3.5);
  expect_transformed(translate(c, 1, -2, 3.5), c, m, "translate");
  expect_transformed(translate(c, Vec3(1, -2, 3.5)), c, m, "translate(Vec3)");
  Field f(translate(sphere(1), 5, 0, 0));
  EXPECT_LT(f(5, 0, 0), 0);
  EXPECT_GT(f(0, 0, 0), 0);
  EXPECT_NEAR(f(6, 0, 0), 0, 1e-12);
}

TEST(Rotate, FieldIsRotatedByRightHandRule) {
  // A small sphere at +x, rotated 90° about +z, moves to +y.
  Field f(rotate(translate(sphere(0.5), 3, 0, 0), Vec3(0, 0, 1), 90));
  EXPECT_LT(f(0, 3, 0), 0);
  EXPECT_GT(f(3, 0, 0), 0);
  EXPECT_GT(f(0, -3, 0), 0);
  // About +x by 90°: +y goes to +z.
  Field g(rotate(translate(sphere(0.5), 0, 3, 0), Vec3(2, 0, 0), 90));
  EXPECT_LT(g(0, 0, 3), 0);
  EXPECT_GT(g(0, 0, -3), 0);
}

TEST(Rotate, KeepsDistances) {
  const Shape c = asymmetric();
  Random rng;
  for (int k = 0; k < 5; ++k) {
    const Vec3 axis = rng.unit_vector() * rng.uniform(0.5, 3);
    const double deg = rng.uniform(-180, 180);
    Mat4 m = Mat4::Identity();
    m.topLeftCorner<3, 3>() =
        Eigen::AngleAxisd(deg * kPi / 180, axis.normalized()).toRotationMatrix();
    expect_transformed(rotate(c, axis, deg), c, m, "rotate");
  }
}

TEST(Rotate, RotatedSphereIsSameField) {
  Field a(sphere(2)), b(rotate(sphere(2), Vec3(1, 2, 3), 77));
  Random rng;
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = rng.point(test::cube_region(5));
    EXPECT_NEAR(a(p), b(p), 1e-12) << str(p);
  }
}

TEST(Scale, UniformScaleMultipliesSphereDistance) {
  for (double s : {0.25, 2.0, 3.5}) {
    Field f(scale(sphere(2), s));
    Random rng;
    for (int i = 0; i < 200; ++i) {
      const Vec3 p = rng.point(test::cube_region(10));
      // The sphere of radius 2 s, still a signed distance.
      EXPECT_NEAR(f(p), p.norm() - 2 * s, 1e-9) << "s = " << s << " at " << str(p);
    }
  }
}

TEST(Scale, NonUniformAndMirror) {
  const Shape c = asymmetric();
  for (const Vec3& factors : {Vec3(2, 1, 0.5), Vec3(-1, 1, 1), Vec3(1.5, -0.75, 3)}) {
    Mat4 m = Mat4::Identity();
    m.topLeftCorner<3, 3>() = factors.asDiagonal();
    expect_transformed(scale(c, factors), c, m, "scale");
  }
  // Stretching a unit sphere by (2, 1, 1) makes an ellipsoid with x semi-axis 2.
  Field e(scale(sphere(1), Vec3(2, 1, 1)));
  EXPECT_LT(e(1.9, 0, 0), 0);
  EXPECT_GT(e(2.1, 0, 0), 0);
  EXPECT_GT(e(0, 1.1, 0), 0);
  // A mirror sends +x to -x.
  Field mirror(scale(translate(sphere(0.5), 3, 0, 0), Vec3(-1, 1, 1)));
  EXPECT_LT(mirror(-3, 0, 0), 0);
  EXPECT_GT(mirror(3, 0, 0), 0);
}

TEST(Shear, FieldMatchesMatrix) {
  const Shape c = asymmetric();
  Mat4 m = Mat4::Identity();
  m.topLeftCorner<3, 3>() << 1, 0.3, -0.2, 0.1, 1, 0.4, 0, -0.5, 1;
  expect_transformed(shear(c, 0.3, -0.2, 0.1, 0.4, 0, -0.5), c, m, "shear");
}

TEST(Affine, FieldMatchesMatrix) {
  const Shape c = asymmetric();
  Mat4 m = Mat4::Identity();
  m.topLeftCorner<3, 3>() << 1, 0.2, 0, -0.1, 1.5, 0.3, 0, 0, 0.8;
  m.topRightCorner<3, 1>() << 1, 2, -1;
  expect_transformed(affine(c, m), c, m, "affine");
}

TEST(Transforms, ComposeAsMatrixProducts) {
  const Shape c = asymmetric();
  const Shape inner = rotate(c, Vec3(0, 1, 1), 35);
  const Shape outer = translate(scale(inner, Vec3(1, 2, 1)), 3, -1, 2);
  const Mat4 total =
      transform_matrix(outer) * transform_matrix(outer.child(0)) * transform_matrix(inner);
  expect_transformed(outer, c, total, "translate(scale(rotate))");
  Field composed(outer), flat(affine(c, total));
  Random rng;
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = rng.point(test::cube_region(8));
    EXPECT_NEAR(composed(p), flat(p), 1e-9) << str(p);
  }
}

TEST(Transforms, TranslateThenRotateIsNotRotateThenTranslate) {
  const Shape c = translate(sphere(0.5), 0, 0, 0);
  const Vec3 t(3, 0, 0);
  // Translate first, then rotate 90° about z: the ball ends at (0, 3, 0).
  Field tr(rotate(translate(c, t), Vec3(0, 0, 1), 90));
  // Rotate first (no effect on a centred ball), then translate: it ends at (3, 0, 0).
  Field rt(translate(rotate(c, Vec3(0, 0, 1), 90), t));
  EXPECT_LT(tr(0, 3, 0), 0);
  EXPECT_GT(tr(3, 0, 0), 0);
  EXPECT_LT(rt(3, 0, 0), 0);
  EXPECT_GT(rt(0, 3, 0), 0);
  // In general: node(T) of child(R) maps p to T(R p); and R(T p) for the other order.
  const Shape a = asymmetric();
  Mat4 T = Mat4::Identity(), R = Mat4::Identity();
  T.topRightCorner<3, 1>() = Vec3(1, 2, 3);
  R.topLeftCorner<3, 3>() = Eigen::AngleAxisd(kPi / 3, Vec3(1, 0, 0)).toRotationMatrix();
  expect_transformed(translate(rotate(a, Vec3(1, 0, 0), 60), 1, 2, 3), a, T * R, "T R");
  expect_transformed(rotate(translate(a, 1, 2, 3), Vec3(1, 0, 0), 60), a, R * T, "R T");
}

TEST(Transforms, GradientsAreTransformed) {
  const Shape c = asymmetric();
  Mat4 m = Mat4::Identity();
  m.topLeftCorner<3, 3>() << 1, 0.3, -0.2, 0.1, 1, 0.4, 0, -0.5, 1;
  m.topRightCorner<3, 1>() << 0.5, 0, -1;
  Field fn(affine(c, m)), fc(c);
  const Mat3 A = m.topLeftCorner<3, 3>();
  const double sigma = smallest_singular_value(m);
  Random rng;
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = rng.point(test::cube_region(6));
    Vec3 fd;
    if (!test::smooth_fd_gradient(fc.fn(), p, fd)) continue;
    ++checked;
    // ∇(σ F(A⁻¹ q)) = σ A⁻ᵀ ∇F.
    const Vec3 expected = sigma * A.inverse().transpose() * fc.gradient.eval(p).gradient;
    EXPECT_LT((fn.gradient.eval(apply(m, p)).gradient - expected).norm(), 1e-9) << str(p);
  }
  EXPECT_GT(checked, 100);
}

TEST(Transforms, RigidMotionsKeepSignedDistance) {
  Field f(rotate(translate(box(2, 4, 6), 1, 2, 3), Vec3(1, -1, 2), 50));
  Random rng;
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = rng.point(test::cube_region(8));
    Vec3 fd;
    if (!test::smooth_fd_gradient(f.fn(), p, fd)) continue;
    ++checked;
    EXPECT_NEAR(fd.norm(), 1, 1e-6) << str(p);
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace frep
