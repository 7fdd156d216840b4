// SPDX-License-Identifier: MIT
// Primitive builders: stored parameters, the quadric matrix, and rejection of impossible input.
#include "frep/model/primitives.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "frep/model.hpp"
#include "util/field_checks.hpp"

namespace frep::model {
namespace {

using test::rejects_parameter;
using test::rejects_with_words;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Sphere, StoresRadius) {
  const Shape s = sphere(3);
  EXPECT_EQ(s.kind(), NodeKind::Sphere);
  EXPECT_EQ(s.param("r"), 3);
}

TEST(Sphere, RejectsNonPositiveRadius) {
  EXPECT_TRUE(rejects_parameter([] { sphere(-1); }, {"r"}, -1));
  EXPECT_TRUE(rejects_parameter([] { sphere(0); }, {"r"}, 0));
  EXPECT_TRUE(rejects_parameter([] { sphere(kNaN); }, {"r"}, kNaN));
}

TEST(Sphere, ErrorNamesOwnerAndWhere) {
  try {
    sphere(-2.5);
    FAIL() << "sphere(-2.5) did not throw";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.code(), ErrorCode::InvalidParameter);
    EXPECT_NE(what.find("sphere"), std::string::npos) << what;
    EXPECT_NE(what.find("r = -2.5"), std::string::npos) << what;
    EXPECT_NE(e.where().find("r"), std::string::npos) << e.where();
  }
}

TEST(Ellipsoid, StoresSemiAxesAndRejectsNonPositive) {
  const Shape s = ellipsoid(5, 3, 2);
  EXPECT_EQ(s.kind(), NodeKind::Ellipsoid);
  EXPECT_EQ(s.param("a"), 5);
  EXPECT_EQ(s.param("b"), 3);
  EXPECT_EQ(s.param("c"), 2);
  EXPECT_TRUE(rejects_parameter([] { ellipsoid(0, 3, 2); }, {"a"}, 0));
  EXPECT_TRUE(rejects_parameter([] { ellipsoid(5, -3, 2); }, {"b"}, -3));
  EXPECT_TRUE(rejects_parameter([] { ellipsoid(5, 3, -0.5); }, {"c"}, -0.5));
}

TEST(Box, StoresSizeAndRejectsZeroSize) {
  const Shape s = box(2, 4, 6);
  EXPECT_EQ(s.kind(), NodeKind::Box);
  ASSERT_EQ(s.params().size(), 3u);
  EXPECT_EQ(s.params()[0], 2);
  EXPECT_EQ(s.params()[1], 4);
  EXPECT_EQ(s.params()[2], 6);
  EXPECT_TRUE(equal(box(Vec3(2, 4, 6)), s));
  EXPECT_TRUE(equal(cube(3), box(3, 3, 3)));
  // "x = 0" also matches a message that says "sx = 0".
  EXPECT_TRUE(rejects_parameter([] { box(0, 1, 1); }, {"x"}, 0));
  EXPECT_TRUE(rejects_parameter([] { box(1, -2, 1); }, {"y"}, -2));
  EXPECT_TRUE(rejects_parameter([] { box(1, 1, 0); }, {"z"}, 0));
  EXPECT_TRUE(rejects_parameter([] { cube(-1); }, {"x", "y", "z", "size"}, -1));
}

TEST(Cylinder, StoresParametersAndRejectsBadOnes) {
  const Shape s = cylinder(2, 5);
  EXPECT_EQ(s.kind(), NodeKind::Cylinder);
  EXPECT_EQ(s.param("r"), 2);
  EXPECT_EQ(s.param("h"), 5);
  EXPECT_TRUE(rejects_parameter([] { cylinder(-2, 5); }, {"r"}, -2));
  EXPECT_TRUE(rejects_parameter([] { cylinder(2, 0); }, {"h"}, 0));
  EXPECT_TRUE(rejects_parameter([] { cylinder(2, -1); }, {"h"}, -1));
}

TEST(Cone, StoresParametersAndRejectsBadOnes) {
  const Shape c = cone(3, 4);
  EXPECT_EQ(c.kind(), NodeKind::Cone);
  EXPECT_EQ(c.param("r1"), 3);
  EXPECT_EQ(c.param("r2"), 0);
  EXPECT_EQ(c.param("h"), 4);
  const Shape t = cone(3, 1, 4);
  EXPECT_EQ(t.param("r2"), 1);
  EXPECT_TRUE(rejects_parameter([] { cone(-1, 1, 1); }, {"r1"}, -1));
  EXPECT_TRUE(rejects_parameter([] { cone(1, -1, 1); }, {"r2"}, -1));
  EXPECT_TRUE(rejects_parameter([] { cone(0, 0, 1); }, {"r1", "r2"}, 0));
  EXPECT_TRUE(rejects_parameter([] { cone(1, 1, 0); }, {"h"}, 0));
  EXPECT_TRUE(rejects_parameter([] { cone(0, 4); }, {"r", "r1"}, 0));
  EXPECT_NO_THROW(cone(0, 2, 3));  // an inverted cone, apex at the base
}

TEST(TruncatedCone, IsConeNodeAndNeedsBothRadii) {
  const Shape t = truncated_cone(3, 1, 4);
  EXPECT_EQ(t.kind(), NodeKind::Cone);
  EXPECT_TRUE(equal(t, cone(3, 1, 4)));
  EXPECT_TRUE(rejects_parameter([] { truncated_cone(3, 0, 4); }, {"r2"}, 0));
  EXPECT_TRUE(rejects_parameter([] { truncated_cone(0, 1, 4); }, {"r1"}, 0));
  EXPECT_TRUE(rejects_parameter([] { truncated_cone(3, 1, -4); }, {"h"}, -4));
}

TEST(Torus, StoresRadiiAndRejectsSpindleTori) {
  const Shape s = torus(5, 1);
  EXPECT_EQ(s.kind(), NodeKind::Torus);
  EXPECT_EQ(s.param("R"), 5);
  EXPECT_EQ(s.param("r"), 1);
  EXPECT_TRUE(rejects_parameter([] { torus(2, 2); }, {"r"}, 2));
  EXPECT_TRUE(rejects_parameter([] { torus(2, 3); }, {"r"}, 3));
  EXPECT_TRUE(rejects_parameter([] { torus(5, 0); }, {"r"}, 0));
  EXPECT_TRUE(rejects_parameter([] { torus(5, -1); }, {"r"}, -1));
  EXPECT_TRUE(rejects_parameter([] { torus(-5, 1); }, {"R", "r"}, -5) ||
              rejects_parameter([] { torus(-5, 1); }, {"r"}, 1));
}

TEST(HalfSpace, StoresUnitNormalAndRejectsZeroNormal) {
  const Shape s = half_space({0, 0, 2}, 1);
  EXPECT_EQ(s.kind(), NodeKind::HalfSpace);
  const Vec3 n(s.param("nx"), s.param("ny"), s.param("nz"));
  EXPECT_NEAR(n.norm(), 1, 1e-15);
  EXPECT_NEAR(n.z(), 1, 1e-15);
  EXPECT_TRUE(rejects_with_words([] { half_space({0, 0, 0}, 1); }, {"n", "0"}));
}

TEST(Quadric, MatrixOfEquation2) {
  const QuadricCoefficients q{
      .A = 1, .B = 2, .C = 3, .D = 4, .E = 5, .F = 6, .G = 7, .H = 8, .J = 9, .K = 10};
  const Mat4 m = quadric_matrix(q);
  Mat4 expected;
  expected << 1, 4, 5, 7,  //
      4, 2, 6, 8,          //
      5, 6, 3, 9,          //
      7, 8, 9, 10;
  EXPECT_EQ(m, expected);
  EXPECT_EQ(m, m.transpose());
}

TEST(Quadric, StoresCoefficients) {
  const Shape s = quadric(QuadricCoefficients{.A = 1, .B = 1, .C = -1, .J = 0.5, .K = -1});
  EXPECT_EQ(s.kind(), NodeKind::Quadric);
  EXPECT_EQ(s.param("A"), 1);
  EXPECT_EQ(s.param("C"), -1);
  EXPECT_EQ(s.param("J"), 0.5);
  EXPECT_EQ(s.param("K"), -1);
  EXPECT_EQ(s.param("D"), 0);
  // The matrix form stores the same coefficients.
  const Shape m =
      quadric(quadric_matrix(QuadricCoefficients{.A = 1, .B = 1, .C = -1, .J = 0.5, .K = -1}));
  EXPECT_TRUE(equal(s, m));
}

TEST(Quadric, RejectsDegenerateQuadrics) {
  // All zeros: no quadratic part (a plane or nothing).
  EXPECT_TRUE(rejects_with_words([] { quadric(QuadricCoefficients{}); }, {"quadric"}));
  // A plane: zero quadratic part.
  EXPECT_TRUE(
      rejects_with_words([] { quadric(QuadricCoefficients{.G = 1, .K = -1}); }, {"quadric"}));
  // Positive definite: x² + y² + z² + 1 > 0 everywhere, an empty solid.
  EXPECT_TRUE(rejects_with_words(
      [] { quadric(QuadricCoefficients{.A = 1, .B = 1, .C = 1, .K = 1}); }, {"quadric"}));
  // Negative definite: -(x² + y² + z² + 1) < 0 everywhere, all of space.
  EXPECT_TRUE(rejects_with_words(
      [] { quadric(QuadricCoefficients{.A = -1, .B = -1, .C = -1, .K = -1}); }, {"quadric"}));
  // Definite with cross terms: the shifted sphere (x - 1)² + y² + z² + 0.5.
  EXPECT_TRUE(rejects_with_words(
      [] { quadric(QuadricCoefficients{.A = 1, .B = 1, .C = 1, .G = -1, .K = 1.5}); },
      {"quadric"}));
  // Non-finite coefficients.
  EXPECT_TRUE(rejects_parameter(
      [] { quadric(QuadricCoefficients{.A = kInf, .B = 1, .C = 1, .K = -1}); }, {"A"}, kInf));
  EXPECT_TRUE(rejects_parameter(
      [] { quadric(QuadricCoefficients{.A = 1, .B = 1, .C = 1, .K = kNaN}); }, {"K"}, kNaN));
}

TEST(Quadric, AcceptsIndefiniteAndSingularOnes) {
  EXPECT_NO_THROW(quadric(QuadricCoefficients{.A = 1, .B = 1, .C = 1, .K = -1}));  // sphere
  EXPECT_NO_THROW(quadric(QuadricCoefficients{.A = 1, .B = 1, .K = -1}));          // cylinder
  EXPECT_NO_THROW(quadric(QuadricCoefficients{.A = 1, .B = 1, .C = -1}));          // cone
  EXPECT_NO_THROW(quadric(QuadricCoefficients{.A = 1, .B = 1, .J = -0.5}));        // paraboloid
  EXPECT_NO_THROW(quadric(QuadricCoefficients{.A = 1, .B = 1, .C = -1, .K = 1}));  // two sheets
}

TEST(Quadric, RejectsNonSymmetricMatrix) {
  Mat4 m = quadric_matrix(QuadricCoefficients{.A = 1, .B = 1, .C = 1, .K = -1});
  m(0, 1) = 0.5;  // m(1, 0) stays 0
  EXPECT_THROW(quadric(m), Error);
  try {
    quadric(m);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidParameter) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// The paper's parametric kinds.

TEST(ParametricEllipsoid, StoresRadiiAndRejectsBadOnes) {
  const Shape s = parametric_ellipsoid(5, 3, 2);
  EXPECT_EQ(s.kind(), NodeKind::ParametricEllipsoid);
  EXPECT_EQ(s.param("r1"), 5);
  EXPECT_EQ(s.param("r2"), 3);
  EXPECT_EQ(s.param("r3"), 2);
  EXPECT_TRUE(parametric_surface(s).domain.closed());
  const Shape sp = parametric_sphere(4);
  EXPECT_EQ(sp.kind(), NodeKind::ParametricEllipsoid);
  EXPECT_EQ(sp.param("r1"), 4);
  EXPECT_EQ(sp.param("r3"), 4);
  EXPECT_TRUE(rejects_parameter([] { parametric_ellipsoid(-5, 3, 2); }, {"r1"}, -5));
  EXPECT_TRUE(rejects_parameter([] { parametric_ellipsoid(5, 0, 2); }, {"r2"}, 0));
  EXPECT_TRUE(rejects_parameter([] { parametric_ellipsoid(5, 3, -2); }, {"r3"}, -2));
  EXPECT_TRUE(rejects_parameter([] { parametric_sphere(0); }, {"r", "r1"}, 0));
}

TEST(ParametricCylinder, StoresRadiiAndRejectsBadOnes) {
  const Shape s = parametric_cylinder(5, 5, 1);
  EXPECT_EQ(s.kind(), NodeKind::ParametricCylinder);
  EXPECT_EQ(s.param("r3"), 1);
  EXPECT_TRUE(rejects_parameter([] { parametric_cylinder(0, 5, 1); }, {"r1"}, 0));
  EXPECT_TRUE(rejects_parameter([] { parametric_cylinder(5, -5, 1); }, {"r2"}, -5));
  EXPECT_TRUE(rejects_parameter([] { parametric_cylinder(5, 5, 0); }, {"r3"}, 0));
}

TEST(ParametricCone, StoresParametersAndRejectsBadOnes) {
  const Shape s = parametric_cone(2, 2, 3, 3, 3);
  EXPECT_EQ(s.kind(), NodeKind::ParametricCone);
  EXPECT_EQ(s.param("k"), 3);
  EXPECT_EQ(parametric_surface(s).domain.u1, 3);
  EXPECT_EQ(parametric_surface(parametric_cone(2, 2, 7, 3, 2)).domain.u1, 2);
  EXPECT_TRUE(rejects_parameter([] { parametric_cone(0, 2, 3, 3, 3); }, {"r1"}, 0));
  EXPECT_TRUE(rejects_parameter([] { parametric_cone(2, -2, 3, 3, 3); }, {"r2"}, -2));
  EXPECT_TRUE(rejects_parameter([] { parametric_cone(2, 2, 0, 3, 3); }, {"r3"}, 0));
  EXPECT_TRUE(rejects_parameter([] { parametric_cone(2, 2, 3, 0, 3); }, {"k"}, 0));
  EXPECT_TRUE(rejects_parameter([] { parametric_cone(2, 2, 3, 3, 0); }, {"u_max"}, 0));
  // Beyond the apex, u_max > k r1 / r2 = 3, the radius would turn negative.
  EXPECT_TRUE(rejects_parameter([] { parametric_cone(2, 2, 3, 3, 3.5); }, {"u_max"}, 3.5));
}

TEST(ParametricTorus, StoresRadiiAndRejectsBadOnes) {
  const Shape s = parametric_torus(10, 2);
  EXPECT_EQ(s.kind(), NodeKind::ParametricTorus);
  EXPECT_EQ(s.param("R"), 10);
  EXPECT_EQ(s.param("r"), 2);
  EXPECT_TRUE(parametric_surface(s).domain.closed());
  EXPECT_TRUE(rejects_parameter([] { parametric_torus(2, 2); }, {"r"}, 2));
  EXPECT_TRUE(rejects_parameter([] { parametric_torus(5, 0); }, {"r"}, 0));
}

TEST(ParametricSeashell, StoresParametersAndRejectsBadOnes) {
  const Shape s = parametric_seashell(3, 0.5);
  EXPECT_EQ(s.kind(), NodeKind::ParametricSeashell);
  EXPECT_EQ(s.param("k"), 3);
  EXPECT_EQ(s.param("thickness"), 0.5);
  EXPECT_NEAR(parametric_surface(s).domain.u1, 6 * std::numbers::pi, 1e-12);
  EXPECT_NO_THROW(parametric_seashell(3));  // a valid model; only compiling it needs a wall
  EXPECT_TRUE(rejects_parameter([] { parametric_seashell(0); }, {"k"}, 0));
  EXPECT_TRUE(rejects_parameter([] { parametric_seashell(-1, 0.5); }, {"k"}, -1));
  EXPECT_TRUE(rejects_parameter([] { parametric_seashell(3, -0.5); }, {"thickness"}, -0.5));
}

}  // namespace
}  // namespace frep::model
