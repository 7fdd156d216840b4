// SPDX-License-Identifier: MIT
// Transform nodes: their matrices, how nested ones compose, and what the builders reject.
#include "frep/model/transforms.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "frep/model.hpp"
#include "util/field_checks.hpp"

namespace frep::model {
namespace {

using test::rejects_parameter;
using test::rejects_with_words;
constexpr double kPi = std::numbers::pi;

Vec3 apply(const Mat4& m, const Vec3& p) {
  return (m * p.homogeneous()).head<3>();
}

::testing::AssertionResult mat_near(const Mat4& a, const Mat4& b, double tol = 1e-12) {
  if ((a - b).cwiseAbs().maxCoeff() <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\n" << a << "\nvs\n" << b;
}

TEST(TransformMatrix, Translate) {
  const Shape s = translate(sphere(1), 1, -2, 3);
  EXPECT_EQ(s.kind(), NodeKind::Translate);
  Mat4 expected = Mat4::Identity();
  expected.topRightCorner<3, 1>() = Vec3(1, -2, 3);
  EXPECT_TRUE(mat_near(transform_matrix(s), expected));
  EXPECT_TRUE(mat_near(transform_matrix(translate(sphere(1), Vec3(1, -2, 3))), expected));
  EXPECT_EQ(s.param("x"), 1);
  EXPECT_EQ(s.param("z"), 3);
}

TEST(TransformMatrix, RotateFollowsRightHandRuleInDegrees) {
  const Mat4 m = transform_matrix(rotate(sphere(1), Vec3(0, 0, 1), 90));
  EXPECT_LT((apply(m, Vec3(1, 0, 0)) - Vec3(0, 1, 0)).norm(), 1e-12);
  EXPECT_LT((apply(m, Vec3(0, 1, 0)) - Vec3(-1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((apply(m, Vec3(0, 0, 1)) - Vec3(0, 0, 1)).norm(), 1e-12);
  const Mat4 mx = transform_matrix(rotate(sphere(1), Vec3(1, 0, 0), 90));
  EXPECT_LT((apply(mx, Vec3(0, 1, 0)) - Vec3(0, 0, 1)).norm(), 1e-12);
  // Any axis (not normalised) and angle: Rodrigues' rotation, as Eigen computes it.
  test::Random rng;
  for (int i = 0; i < 20; ++i) {
    const Vec3 axis = rng.unit_vector() * rng.uniform(0.1, 5);
    const double deg = rng.uniform(-360, 360);
    Mat4 expected = Mat4::Identity();
    expected.topLeftCorner<3, 3>() =
        Eigen::AngleAxisd(deg * kPi / 180, axis.normalized()).toRotationMatrix();
    EXPECT_TRUE(mat_near(transform_matrix(rotate(sphere(1), axis, deg)), expected, 1e-12));
  }
}

TEST(TransformMatrix, ScaleShearAffine) {
  Mat4 s = Mat4::Identity();
  s.diagonal().head<3>() = Vec3(2, -1, 0.5);
  EXPECT_TRUE(mat_near(transform_matrix(scale(sphere(1), Vec3(2, -1, 0.5))), s));
  Mat4 u = Mat4::Identity();
  u.diagonal().head<3>() = Vec3::Constant(3);
  EXPECT_TRUE(mat_near(transform_matrix(scale(sphere(1), 3)), u));
  Mat4 sh = Mat4::Identity();
  sh.topLeftCorner<3, 3>() << 1, 0.1, 0.2, 0.3, 1, 0.4, 0.5, 0.6, 1;
  EXPECT_TRUE(mat_near(transform_matrix(shear(sphere(1), 0.1, 0.2, 0.3, 0.4, 0.5, 0.6)), sh));
  Mat4 a = Mat4::Identity();
  a.topLeftCorner<3, 3>() << 1, 2, 0, 0, 1, 0, 3, 0, 2;
  a.topRightCorner<3, 1>() << -1, 5, 7;
  EXPECT_TRUE(mat_near(transform_matrix(affine(sphere(1), a)), a));
}

TEST(TransformMatrix, NestedNodesMultiply) {
  const Shape inner = rotate(sphere(1), Vec3(1, 1, 0), 30);
  const Shape middle = scale(inner, Vec3(1, 2, 3));
  const Shape outer = translate(middle, 4, 5, 6);
  const Mat4 product = transform_matrix(outer) * transform_matrix(middle) * transform_matrix(inner);
  // A child point p goes to R p, then S R p, then T S R p.
  test::Random rng;
  for (int i = 0; i < 20; ++i) {
    const Vec3 p = rng.point(test::cube_region(3));
    Mat4 R = Mat4::Identity();
    R.topLeftCorner<3, 3>() =
        Eigen::AngleAxisd(kPi / 6, Vec3(1, 1, 0).normalized()).toRotationMatrix();
    const Vec3 rotated = R.topLeftCorner<3, 3>() * p;
    const Vec3 scaled = rotated.cwiseProduct(Vec3(1, 2, 3)) + Vec3(4, 5, 6);
    EXPECT_LT((apply(product, p) - scaled).norm(), 1e-12);
  }
  // Translate then rotate differs from rotate then translate.
  const Mat4 tr = transform_matrix(rotate(translate(sphere(1), 1, 0, 0), Vec3(0, 0, 1), 90)) *
                  transform_matrix(translate(sphere(1), 1, 0, 0));
  EXPECT_LT((apply(tr, Vec3::Zero()) - Vec3(0, 1, 0)).norm(), 1e-12);
}

TEST(IsTransform, ExactlyTheTransformKinds) {
  for (const NodeKindInfo& k : all_kinds()) {
    const int id = static_cast<int>(k.kind);
    EXPECT_EQ(is_transform(k.kind), id >= 50 && id <= 54) << k.name;
  }
}

TEST(Rotate, RejectsZeroAxis) {
  EXPECT_TRUE(rejects_with_words([] { rotate(sphere(1), Vec3::Zero(), 30); }, {"axis", "0"}));
}

TEST(Scale, RejectsZeroFactor) {
  EXPECT_TRUE(rejects_parameter([] { scale(sphere(1), Vec3(1, 0, 1)); }, {"y", "sy", "factor"}, 0));
  EXPECT_TRUE(rejects_parameter([] { scale(sphere(1), Vec3(0, 1, 1)); }, {"x", "sx", "factor"}, 0));
  EXPECT_TRUE(rejects_parameter([] { scale(sphere(1), 0.0); }, {"x", "sx", "factor"}, 0));
  EXPECT_NO_THROW(scale(sphere(1), Vec3(-1, 1, 1)));  // a mirror is fine
}

TEST(Shear, RejectsSingularResult) {
  // [[1, 1, 0], [1, 1, 0], [0, 0, 1]] has determinant 0.
  EXPECT_TRUE(rejects_with_words([] { shear(sphere(1), 1, 0, 1, 0, 0, 0); }, {"shear"}));
  EXPECT_NO_THROW(shear(sphere(1), 1, 0, 0, 0, 0, 0));
}

TEST(Affine, RejectsBadBottomRowAndSingularPart) {
  Mat4 bottom = Mat4::Identity();
  bottom(3, 0) = 0.5;
  EXPECT_THROW(affine(sphere(1), bottom), Error);
  Mat4 singular = Mat4::Identity();
  singular.row(2).head<3>() = Vec3(1, 1, 0);
  singular.row(1).head<3>() = Vec3(1, 1, 0);
  EXPECT_THROW(affine(sphere(1), singular), Error);
  try {
    affine(sphere(1), singular);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidParameter) << e.what();
  }
}

}  // namespace
}  // namespace frep::model
