// SPDX-License-Identifier: MIT
// Field conformance: every node kind's documented field, and all evaluation modes agreeing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "frep/field.hpp"
#include "frep/model.hpp"
#include "util/field_checks.hpp"
#include "util/shapes.hpp"

namespace frep {
namespace {

using namespace model;
using test::Field;
using test::Random;
using test::str;
constexpr double kPi = std::numbers::pi;

double rho(const Vec3& p) {
  return std::hypot(p.x(), p.y());
}

// Reference signed distances, written from their textbook definitions.
double box_sdf(const Vec3& p, const Vec3& half) {
  const Vec3 q = p.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double cylinder_sdf(const Vec3& p, double r, double h) {
  const Vec2 d(rho(p) - r, std::abs(p.z() - 0.5 * h) - 0.5 * h);
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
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

// ---------------------------------------------------------------------------------------------
// Primitives: sign at known points and the documented field values.

TEST(Sphere, SignAtKnownPoints) {
  Field f(sphere(3));
  EXPECT_LT(f(0, 0, 0), 0);
  EXPECT_LT(f(2.9, 0, 0), 0);
  EXPECT_GT(f(3.1, 0, 0), 0);
  EXPECT_GT(f(0, 0, -10), 0);
  EXPECT_NEAR(f(0, 3, 0), 0, 1e-12);
  EXPECT_NEAR(f(Vec3(1, 1, 1).normalized() * 3), 0, 1e-12);
}

TEST(Sphere, FieldIsExactSignedDistance) {
  Field f(sphere(3));
  Random rng;
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = rng.point(test::cube_region(8));
    EXPECT_NEAR(f(p), p.norm() - 3, 1e-12) << str(p);
  }
  EXPECT_DOUBLE_EQ(f(0, 0, 5), 2);
  EXPECT_DOUBLE_EQ(f(0, 0, 0), -3);
}

TEST(Ellipsoid, SignAtKnownPoints) {
  Field f(ellipsoid(5, 3, 2));
  EXPECT_LT(f(0, 0, 0), 0);
  EXPECT_LT(f(4.9, 0, 0), 0);
  EXPECT_GT(f(5.1, 0, 0), 0);
  EXPECT_LT(f(0, 2.9, 0), 0);
  EXPECT_GT(f(0, 3.1, 0), 0);
  EXPECT_LT(f(0, 0, 1.9), 0);
  EXPECT_GT(f(0, 0, 2.1), 0);
  // On the surface: (x/5)^2 + (y/3)^2 + (z/2)^2 = 1.
  EXPECT_NEAR(f(5 * 0.6, 3 * 0.8, 0), 0, 1e-12);
  EXPECT_NEAR(f(0, 3 * 0.6, 2 * 0.8), 0, 1e-12);
  EXPECT_GT(f(4, 2.5, 1.5), 0);  // inside the bounding box, outside the ellipsoid
}

TEST(Ellipsoid, FieldMatchesDocumentedFormula) {
  Field f(ellipsoid(5, 3, 2));
  Random rng;
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = rng.point(test::cube_region(9));
    const double expected = (p.cwiseQuotient(Vec3(5, 3, 2)).norm() - 1) * 2;
    EXPECT_NEAR(f(p), expected, 1e-12 * (1 + std::abs(expected))) << str(p);
  }
}

TEST(Box, SignAtKnownPoints) {
  Field f(box(2, 4, 6));
  EXPECT_LT(f(0, 0, 0), 0);
  EXPECT_LT(f(0.9, 1.9, 2.9), 0);
  EXPECT_GT(f(1.1, 0, 0), 0);
  EXPECT_GT(f(0, 2.1, 0), 0);
  EXPECT_GT(f(0, 0, 3.1), 0);
  EXPECT_GT(f(-1.1, -2.1, -3.1), 0);
  EXPECT_NEAR(f(1, 0.5, -1), 0, 1e-12);
  EXPECT_NEAR(f(-0.2, 2, 2), 0, 1e-12);
}

TEST(Box, FieldIsExactSignedDistance) {
  Field f(box(2, 4, 6));
  EXPECT_DOUBLE_EQ(f(0, 0, 0), -1);
  EXPECT_DOUBLE_EQ(f(3, 0, 0), 2);
  EXPECT_DOUBLE_EQ(f(2, 3, 4), std::sqrt(3.0));
  Random rng;
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = rng.point(test::cube_region(6));
    EXPECT_NEAR(f(p), box_sdf(p, {1, 2, 3}), 1e-12) << str(p);
  }
}

TEST(Cube, IsBoxWithEqualSides) {
  Field f(cube(4));
  Random rng;
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = rng.point(test::cube_region(4));
    EXPECT_NEAR(f(p), box_sdf(p, {2, 2, 2}), 1e-12) << str(p);
  }
}

TEST(Cylinder, SignAtKnownPoints) {
  Field f(cylinder(2, 5));
  EXPECT_LT(f(0, 0, 2.5), 0);
  EXPECT_LT(f(1.9, 0, 0.1), 0);
  EXPECT_LT(f(0, 0, 4.9), 0);
  EXPECT_GT(f(0, 0, -0.1), 0);  // stands on z = 0 ...
  EXPECT_GT(f(0, 0, 5.1), 0);   // ... and rises to z = h
  EXPECT_GT(f(2.1, 0, 2.5), 0);
  EXPECT_NEAR(f(0, 2, 1), 0, 1e-12);
  EXPECT_NEAR(f(0.5, 0.5, 5), 0, 1e-12);
  EXPECT_NEAR(f(1, -1, 0), 0, 1e-12);
}

TEST(Cylinder, FieldIsExactSignedDistance) {
  Field f(cylinder(2, 5));
  EXPECT_DOUBLE_EQ(f(0, 0, 2.5), -2);
  EXPECT_DOUBLE_EQ(f(4, 0, 2.5), 2);
  EXPECT_DOUBLE_EQ(f(0, 0, 7), 2);
  EXPECT_NEAR(f(3, 0, 6), std::sqrt(2.0), 1e-12);
  Random rng;
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = rng.point({Vec3(-4, -4, -3), Vec3(4, 4, 8)});
    EXPECT_NEAR(f(p), cylinder_sdf(p, 2, 5), 1e-12) << str(p);
  }
}

TEST(Cone, SignAtKnownPoints) {
  // Base radius 3 at z = 0, apex at z = 4 (a 3-4-5 triangle in the meridional plane).
  Field f(cone(3, 4));
  EXPECT_LT(f(0, 0, 0.1), 0);
  EXPECT_LT(f(0, 0, 3.9), 0);
  EXPECT_LT(f(2.9, 0, 0.01), 0);
  EXPECT_GT(f(0, 0, 4.1), 0);
  EXPECT_GT(f(0, 0, -0.1), 0);
  EXPECT_GT(f(1.6, 0, 2), 0);  // radius at z = 2 is 1.5
  EXPECT_LT(f(1.4, 0, 2), 0);
  EXPECT_NEAR(f(0, 1.5, 2), 0, 1e-12);
  EXPECT_NEAR(f(1, 1, 0), 0, 1e-12);
}

TEST(Cone, FieldExactInsideAndLowerBoundOutside) {
  Field f(cone(3, 4));
  // On the axis the nearest face is the base at z = 1 and the slanted side at z = 2:
  EXPECT_NEAR(f(0, 0, 1), -1, 1e-12);    // base is 1 away, side 1.8
  EXPECT_NEAR(f(0, 0, 2), -1.2, 1e-12);  // side is (12 - 6) / 5 away, base 2
  EXPECT_GT(f(0, 0, 5), 0);
  EXPECT_LE(f(0, 0, 5), 1 + 1e-12);  // the apex is 1 away
  const ConeRef ref{3, 0, 4};
  Random rng;
  int inside = 0, outside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p = rng.point({Vec3(-5, -5, -2), Vec3(5, 5, 6)});
    const double v = f(p);
    if (ref.inside(p)) {
      ++inside;
      EXPECT_NEAR(v, ref.interior_sdf(p), 1e-12) << str(p);
    } else {
      ++outside;
      const double d = ref.exterior_distance(p);
      EXPECT_GT(v, 0) << str(p);
      EXPECT_LE(v, d + 1e-12) << str(p) << " true distance " << d;
    }
  }
  EXPECT_GT(inside, 50);
  EXPECT_GT(outside, 50);
}

TEST(TruncatedCone, SignAtKnownPoints) {
  Field f(truncated_cone(3, 1, 4));
  EXPECT_LT(f(0, 0, 2), 0);
  EXPECT_LT(f(0, 0, 3.9), 0);
  EXPECT_GT(f(0, 0, 4.1), 0);  // flat top at z = h
  EXPECT_LT(f(0.9, 0, 3.95), 0);
  EXPECT_GT(f(1.1, 0, 3.95), 0);
  EXPECT_NEAR(f(2, 0, 2), 0, 1e-12);  // radius at mid-height is 2
  EXPECT_NEAR(f(0, 0.5, 4), 0, 1e-12);
  EXPECT_NEAR(f(0, -2.5, 0), 0, 1e-12);
}

TEST(TruncatedCone, FieldExactInsideAndLowerBoundOutside) {
  for (const auto& ref : {ConeRef{3, 1, 4}, ConeRef{1, 3, 4}, ConeRef{2, 2.5, 1}}) {
    Field f(cone(ref.r1, ref.r2, ref.h));
    Random rng;
    for (int i = 0; i < 1000; ++i) {
      const Vec3 p = rng.point({Vec3(-5, -5, -2), Vec3(5, 5, 6)});
      const double v = f(p);
      if (ref.inside(p)) {
        EXPECT_NEAR(v, ref.interior_sdf(p), 1e-12) << str(p);
      } else {
        EXPECT_GT(v, 0) << str(p);
        EXPECT_LE(v, ref.exterior_distance(p) + 1e-12) << str(p);
      }
    }
  }
}

TEST(TruncatedCone, EqualsConeWithTwoRadii) {
  Field a(truncated_cone(3, 1, 4)), b(cone(3, 1, 4));
  Random rng;
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = rng.point({Vec3(-5, -5, -2), Vec3(5, 5, 6)});
    EXPECT_NEAR(a(p), b(p), 1e-12) << str(p);
  }
}

TEST(Torus, SignAtKnownPoints) {
  Field f(torus(5, 1));
  EXPECT_LT(f(5, 0, 0), 0);
  EXPECT_LT(f(0, -5, 0.9), 0);
  EXPECT_GT(f(0, 0, 0), 0);  // the hole
  EXPECT_GT(f(6.1, 0, 0), 0);
  EXPECT_GT(f(5, 0, 1.1), 0);
  EXPECT_NEAR(f(4, 0, 0), 0, 1e-12);
  EXPECT_NEAR(f(0, 6, 0), 0, 1e-12);
  EXPECT_NEAR(f(-5, 0, -1), 0, 1e-12);
}

TEST(Torus, FieldIsExactSignedDistance) {
  Field f(torus(5, 1));
  EXPECT_DOUBLE_EQ(f(5, 0, 0), -1);
  EXPECT_DOUBLE_EQ(f(0, 0, 0), 4);
  EXPECT_DOUBLE_EQ(f(5, 0, 3), 2);
  Random rng;
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = rng.point({Vec3(-8, -8, -3), Vec3(8, 8, 3)});
    EXPECT_NEAR(f(p), std::hypot(rho(p) - 5, p.z()) - 1, 1e-12) << str(p);
  }
}

TEST(HalfSpace, SignAtKnownPoints) {
  Field f(half_space({0, 0, 1}, 2));
  EXPECT_LT(f(0, 0, 0), 0);
  EXPECT_LT(f(100, -100, 1.9), 0);
  EXPECT_GT(f(0, 0, 2.1), 0);
  EXPECT_NEAR(f(7, 8, 2), 0, 1e-12);
  EXPECT_DOUBLE_EQ(f(7, 8, 5), 3);
}

TEST(HalfSpace, NormalIsNormalisedAndFieldIsDistance) {
  // A non-unit normal through the origin: the field is still the distance to the plane.
  Field f(half_space({0, 0, 2}, 0));
  EXPECT_DOUBLE_EQ(f(1, 1, 3), 3);
  EXPECT_DOUBLE_EQ(f(1, 1, -0.5), -0.5);
  const Vec3 n = Vec3(1, -2, 2) / 3.0;
  Field g(half_space(n, 1.5));
  Random rng;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = rng.point(test::cube_region(10));
    EXPECT_NEAR(g(p), n.dot(p) - 1.5, 1e-12) << str(p);
  }
}

TEST(Quadric, FieldIsAlgebraicValue) {
  const QuadricCoefficients q{
      .A = 1, .B = 2, .C = -1, .D = 0.5, .E = -0.25, .F = 0.75, .G = 1, .H = -2, .J = 0.5, .K = -3};
  Field f(quadric(q));
  Random rng;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = rng.point(test::cube_region(5));
    const double x = p.x(), y = p.y(), z = p.z();
    const double expected = q.A * x * x + q.B * y * y + q.C * z * z + 2 * q.D * x * y +
                            2 * q.E * x * z + 2 * q.F * y * z + 2 * q.G * x + 2 * q.H * y +
                            2 * q.J * z + q.K;
    EXPECT_NEAR(f(p), expected, 1e-11 * (1 + std::abs(expected))) << str(p);
  }
}

TEST(Quadric, SignAtKnownPoints) {
  // The circular cylinder x^2 + y^2 - 4 (singular, not definite: a valid quadric).
  Field f(quadric(QuadricCoefficients{.A = 1, .B = 1, .K = -4}));
  EXPECT_LT(f(0, 0, 100), 0);
  EXPECT_LT(f(1.9, 0, -7), 0);
  EXPECT_GT(f(2.1, 0, 0), 0);
  EXPECT_NEAR(f(0, 2, 3), 0, 1e-12);
  // The hyperboloid of one sheet x^2 + y^2 - z^2 - 1: the solid is the waisted tube about z.
  Field h(quadric(QuadricCoefficients{.A = 1, .B = 1, .C = -1, .K = -1}));
  EXPECT_LT(h(0, 0, 0), 0);
  EXPECT_LT(h(0, 0, 5), 0);
  EXPECT_LT(h(0.9, 0, 0), 0);
  EXPECT_GT(h(1.1, 0, 0), 0);
  EXPECT_GT(h(2, 0, 1), 0);
  EXPECT_LT(h(2, 0, 2), 0);
  EXPECT_NEAR(h(std::sqrt(2.0), 0, 1), 0, 1e-12);
}

TEST(Implicit, FieldEqualsFormula) {
  using namespace model::vars;
  const std::vector<Expr> formulas = {
      x * x + y * y + z * z - 9,
      sqrt(x * x + y * y) - 2 + 0.3 * sin(3 * z),
      exp(0.1 * x) + log(y * y + 1) - atan2(y, x) * z - 2,
      pow(abs(x), 2.5) + mod(y, 3) - floor(z) - 1,
      max(abs(x) - 1, min(y, z)) / (1 + square(z)),
  };
  Random rng;
  for (const Expr& e : formulas) {
    Field f(implicit(e));
    for (int i = 0; i < 200; ++i) {
      const Vec3 p = rng.point(test::cube_region(4));
      const double expected = evaluate(e, p.x(), p.y(), p.z());
      EXPECT_NEAR(f(p), expected, 1e-12 * (1 + std::abs(expected)))
          << to_string(e) << " at " << str(p);
    }
  }
}

TEST(Implicit, SignAtKnownPoints) {
  using namespace model::vars;
  Field f(implicit(sqrt(x * x + y * y + z * z) - 2));
  EXPECT_LT(f(0, 0, 0), 0);
  EXPECT_GT(f(0, 0, 3), 0);
  EXPECT_NEAR(f(0, 2, 0), 0, 1e-12);
}

TEST(Implicit, UsesBoundParameterValues) {
  using namespace model::vars;
  const Expr e = sqrt(x * x + y * y + z * z) - param("r", 2);
  Field f(implicit(bind_params(e, {{"r", 5}})));
  EXPECT_LT(f(0, 0, 4), 0);
  EXPECT_NEAR(f(0, 0, 5), 0, 1e-12);
}

TEST(Explicit, SignAtKnownPoints) {
  using namespace model::vars;
  // z = 2 + x^2 / 4 over [-2, 2] x [-1, 3], base 0.5.
  Field f(explicit_shape(2 + x * x / 4, -2, 2, -1, 3, 0.5));
  EXPECT_LT(f(0, 0, 1), 0);
  EXPECT_LT(f(1.9, 2.9, 2.9), 0);  // below 2 + 0.9025
  EXPECT_GT(f(1.9, 2.9, 3.0), 0);  // above it
  EXPECT_GT(f(0, 0, 0.4), 0);      // below the base
  EXPECT_GT(f(2.1, 0, 1), 0);      // beyond the domain in x
  EXPECT_GT(f(0, -1.1, 1), 0);     // beyond the domain in y
  EXPECT_NEAR(f(0, 0, 2), 0, 1e-12);
  EXPECT_NEAR(f(1, 1, 2.25), 0, 1e-12);
}

TEST(Explicit, FieldMatchesDocumentedFormula) {
  using namespace model::vars;
  const Expr fxy = 2 + 0.5 * sin(x) * cos(y);
  Field f(explicit_shape(fxy, -3, 3, -2, 2, 0));
  Random rng;
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = rng.point({Vec3(-5, -4, -2), Vec3(5, 4, 4)});
    const double expected = std::max({p.z() - evaluate(fxy, p.x(), p.y(), 0), 0 - p.z(), -3 - p.x(),
                                      p.x() - 3, -2 - p.y(), p.y() - 2});
    EXPECT_NEAR(f(p), expected, 1e-12) << str(p);
  }
}

TEST(Explicit, EmptyWhereSurfaceDropsBelowBase) {
  using namespace model::vars;
  Field f(explicit_shape(x, -2, 2, -2, 2, 0));  // z = x is below the base for x < 0
  Random rng;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = rng.point({Vec3(-2, -2, -3), Vec3(0, 2, 3)});
    EXPECT_GE(f(p), 0) << str(p);
  }
  EXPECT_LT(f(1, 0, 0.5), 0);
}

// The paper's parametric kinds, through their exact implicit forms: the sign of the solid.
struct SolidRef {
  std::string name;
  Shape shape;
  Box3 region;
  // Signed "depth" of p in the reference solid: < 0 inside, > 0 outside, small near the surface.
  std::function<double(const Vec3&)> ref;
};

std::vector<SolidRef> parametric_refs() {
  std::vector<SolidRef> c;
  c.push_back({"parametric_ellipsoid", parametric_ellipsoid(5, 3, 2), test::cube_region(7),
               [](const Vec3& p) { return p.cwiseQuotient(Vec3(5, 3, 2)).norm() - 1; }});
  c.push_back({"parametric_sphere", parametric_sphere(4), test::cube_region(6),
               [](const Vec3& p) { return p.norm() - 4; }});
  // Eq. 5: elliptic tube 5 x 3, capped at z = 0 and z = 2 pi r3.
  c.push_back(
      {"parametric_cylinder",
       parametric_cylinder(5, 3, 1.5),
       {Vec3(-7, -5, -2), Vec3(7, 5, 12)},
       [](const Vec3& p) {
         return std::max({Vec2(p.x() / 5, p.y() / 3).norm() - 1, -p.z(), p.z() - 2 * kPi * 1.5});
       }});
  // Eq. 6: radius 2 - 2u/3 at z = 3u, u in [0, 3] (apex at z = 9).
  c.push_back({"parametric_cone",
               parametric_cone(2, 2, 3, 3, 3),
               {Vec3(-3, -3, -2), Vec3(3, 3, 11)},
               [](const Vec3& p) {
                 const double u = p.z() / 3;
                 return std::max({rho(p) - (2 - 2 * u / 3), -p.z(), p.z() - 9});
               }});
  // Eq. 6 truncated: r3 = 7, u_max = 2 (top radius 2/3 at z = 14).
  c.push_back({"parametric_truncated_cone",
               parametric_cone(2, 2, 7, 3, 2),
               {Vec3(-3, -3, -2), Vec3(3, 3, 16)},
               [](const Vec3& p) {
                 const double u = p.z() / 7;
                 return std::max({rho(p) - (2 - 2 * u / 3), -p.z(), p.z() - 14});
               }});
  c.push_back({"parametric_torus",
               parametric_torus(5, 1),
               {Vec3(-7, -7, -3), Vec3(7, 7, 3)},
               [](const Vec3& p) { return std::hypot(rho(p) - 5, p.z()) - 1; }});
  ParametricDomain d{.u0 = 0,
                     .u1 = 2 * kPi,
                     .v0 = 0,
                     .v1 = kPi,
                     .periodic_u = true,
                     .pole_v0 = true,
                     .pole_v1 = true};
  using namespace model::vars;
  c.push_back({"parametric_general_closed",
               parametric(2 * cos(u) * sin(v), 2 * sin(u) * sin(v), 1.5 * cos(v), d),
               test::cube_region(3),
               [](const Vec3& p) { return p.cwiseQuotient(Vec3(2, 2, 1.5)).norm() - 1; }});
  return c;
}

TEST(ParametricKinds, SignOfImplicitFormMatchesSolid) {
  for (const auto& c : parametric_refs()) {
    SCOPED_TRACE(c.name);
    Field f(c.shape);
    Random rng;
    int inside = 0, outside = 0;
    for (int i = 0; i < 1500; ++i) {
      const Vec3 p = rng.point(c.region);
      const double r = c.ref(p);
      if (std::abs(r) < 0.03) continue;  // too close to the surface to judge
      const double v = f(p);
      if (r < 0) {
        ++inside;
        EXPECT_LT(v, 0) << str(p);
      } else {
        ++outside;
        EXPECT_GT(v, 0) << str(p);
      }
    }
    EXPECT_GT(inside, 30);
    EXPECT_GT(outside, 30);
  }
}

TEST(ParametricKinds, SignAtKnownPoints) {
  Field e(parametric_ellipsoid(5, 3, 2));
  EXPECT_LT(e(0, 0, 0), 0);
  EXPECT_GT(e(0, 0, 2.2), 0);
  EXPECT_GT(e(5.2, 0, 0), 0);
  Field t(parametric_torus(5, 1));
  EXPECT_LT(t(5, 0, 0), 0);
  EXPECT_GT(t(0, 0, 0), 0);
  Field cyl(parametric_cylinder(5, 5, 1));
  EXPECT_LT(cyl(0, 0, kPi), 0);
  EXPECT_GT(cyl(0, 0, 2 * kPi + 0.2), 0);
  EXPECT_GT(cyl(0, 0, -0.2), 0);
  EXPECT_GT(cyl(5.2, 0, kPi), 0);
  Field cone(parametric_cone(2, 2, 3, 3, 3));
  EXPECT_LT(cone(0, 0, 8.8), 0);
  EXPECT_GT(cone(0, 0, 9.2), 0);
}

TEST(ParametricSeashell, SurfaceIsInsideItsShell) {
  const Shape s = parametric_seashell(3, 0.3);
  const ParametricSurface surf = parametric_surface(s);
  Field f(s);
  Random rng;
  for (int i = 0; i < 200; ++i) {
    const double u = rng.uniform(1.0, 6 * kPi - 0.5), v = rng.uniform(0, 2 * kPi);
    const Vec3 p(evaluate(surf.r[0], u, v, 0), evaluate(surf.r[1], u, v, 0),
                 evaluate(surf.r[2], u, v, 0));
    EXPECT_LT(f(p), 0) << "u = " << u << ", v = " << v << " at " << str(p);
  }
  EXPECT_GT(f(0, 0, 20), 0);
  EXPECT_GT(f(30, 0, 0), 0);
}

TEST(Compile, RejectsOpenParametricWithoutThickness) {
  try {
    field::compile(parametric_seashell(3));
    ADD_FAILURE() << "an open seashell without thickness compiled";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Unsupported) << e.what();
  }
  using namespace model::vars;
  const ParametricDomain open{.u0 = 0, .u1 = 1, .v0 = 0, .v1 = 1};
  EXPECT_THROW(field::compile(parametric(u, v, u * v, open)), Error);
}

// ---------------------------------------------------------------------------------------------
// Modifiers and booleans: the documented formulas over their operands' fields.

TEST(Offset, FieldIsFieldMinusDistance) {
  Field grown(offset(sphere(3), 1)), shrunk(offset(box(2, 4, 6), -0.5));
  Random rng;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = rng.point(test::cube_region(6));
    EXPECT_NEAR(grown(p), p.norm() - 4, 1e-12) << str(p);
    EXPECT_NEAR(shrunk(p), box_sdf(p, {1, 2, 3}) + 0.5, 1e-12) << str(p);
  }
  EXPECT_LT(grown(0, 0, 3.5), 0);
  EXPECT_GT(shrunk(0.7, 0, 0), 0);
}

TEST(Shell, KeepsWallOfThicknessInside) {
  Field f(shell(sphere(3), 0.5));
  EXPECT_GT(f(0, 0, 0), 0);  // hollow
  EXPECT_LT(f(0, 0, 2.75), 0);
  EXPECT_GT(f(0, 0, 2.4), 0);
  EXPECT_GT(f(0, 0, 3.1), 0);
  EXPECT_NEAR(f(0, 3, 0), 0, 1e-12);
  EXPECT_NEAR(f(2.5, 0, 0), 0, 1e-12);
  Random rng;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = rng.point(test::cube_region(5));
    const double F = p.norm() - 3;
    EXPECT_NEAR(f(p), std::max(F, -(F + 0.5)), 1e-12) << str(p);
  }
}

struct Operands {
  Shape a = sphere(3);
  Shape b = translate(box(3, 3, 3), 2.5, 0, 0);
  Shape c = translate(cylinder(1, 4), 0, 0, 2);
};

TEST(Booleans, SharpOperationsAreMinAndMax) {
  Operands o;
  Field fa(o.a), fb(o.b), fc(o.c);
  Field u(unite(o.a, o.b)), i(intersect(o.a, o.b)), d(subtract(o.a, o.b));
  Field u3(unite({o.a, o.b, o.c})), i3(intersect({o.a, o.b, o.c})), d3(subtract({o.a, o.b, o.c}));
  Field op_u(o.a | o.b), op_i(o.a & o.b), op_d(o.a - o.b);
  Random rng;
  for (int k = 0; k < 400; ++k) {
    const Vec3 p = rng.point(test::cube_region(6));
    const double A = fa(p), B = fb(p), C = fc(p);
    EXPECT_NEAR(u(p), std::min(A, B), 1e-12) << str(p);
    EXPECT_NEAR(i(p), std::max(A, B), 1e-12) << str(p);
    EXPECT_NEAR(d(p), std::max(A, -B), 1e-12) << str(p);
    EXPECT_NEAR(u3(p), std::min({A, B, C}), 1e-12) << str(p);
    EXPECT_NEAR(i3(p), std::max({A, B, C}), 1e-12) << str(p);
    EXPECT_NEAR(d3(p), std::max({A, -B, -C}), 1e-12) << str(p);
    EXPECT_NEAR(op_u(p), u(p), 1e-12);
    EXPECT_NEAR(op_i(p), i(p), 1e-12);
    EXPECT_NEAR(op_d(p), d(p), 1e-12);
  }
}

TEST(Booleans, SingleOperandUnionIsTheOperand) {
  Field a(sphere(3)), u(unite(std::vector<Shape>{sphere(3)}));
  Random rng;
  for (int k = 0; k < 50; ++k) {
    const Vec3 p = rng.point(test::cube_region(5));
    EXPECT_NEAR(u(p), a(p), 1e-12);
  }
}

double r_or(double a, double b) {
  return a + b - std::sqrt(a * a + b * b);
}
double r_and(double a, double b) {
  return a + b + std::sqrt(a * a + b * b);
}

TEST(RFunctions, MatchDocumentedFormulas) {
  Operands o;
  Field fa(o.a), fb(o.b), fc(o.c);
  Field u(r_unite({o.a, o.b})), i(r_intersect({o.a, o.b})), d(r_subtract({o.a, o.b}));
  Field u3(r_unite({o.a, o.b, o.c})), i3(r_intersect({o.a, o.b, o.c})),
      d3(r_subtract({o.a, o.b, o.c}));
  Random rng;
  for (int k = 0; k < 400; ++k) {
    const Vec3 p = rng.point(test::cube_region(6));
    const double A = fa(p), B = fb(p), C = fc(p);
    EXPECT_NEAR(u(p), r_or(A, B), 1e-11) << str(p);
    EXPECT_NEAR(i(p), r_and(A, B), 1e-11) << str(p);
    EXPECT_NEAR(d(p), r_and(A, -B), 1e-11) << str(p);
    EXPECT_NEAR(u3(p), r_or(r_or(A, B), C), 1e-11) << str(p);
    EXPECT_NEAR(i3(p), r_and(r_and(A, B), C), 1e-11) << str(p);
    EXPECT_NEAR(d3(p), r_and(r_and(A, -B), -C), 1e-11) << str(p);
  }
}

TEST(RFunctions, SameSignAsSharpOperations) {
  Operands o;
  Field u(r_unite({o.a, o.b})), su(unite(o.a, o.b));
  Field i(r_intersect({o.a, o.b})), si(intersect(o.a, o.b));
  Field d(r_subtract({o.a, o.b})), sd(subtract(o.a, o.b));
  Random rng;
  for (int k = 0; k < 1000; ++k) {
    const Vec3 p = rng.point(test::cube_region(6));
    if (std::abs(su(p)) > 1e-6) {
      EXPECT_EQ(test::sign_of(u(p)), test::sign_of(su(p))) << str(p);
    }
    if (std::abs(si(p)) > 1e-6) {
      EXPECT_EQ(test::sign_of(i(p)), test::sign_of(si(p))) << str(p);
    }
    if (std::abs(sd(p)) > 1e-6) {
      EXPECT_EQ(test::sign_of(d(p)), test::sign_of(sd(p))) << str(p);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Patterns and sweeps.

TEST(PolarArray, PointOnEachCopyIsInside) {
  const Shape s = polar_array(translate(sphere(1), 4, 0, 0), 6);
  for (bool fold : {true, false}) {
    SCOPED_TRACE(fold ? "fold" : "no fold");
    Field f(s, {.fold_arrays = fold});
    for (int k = 0; k < 6; ++k) {
      const double a = k * kPi / 3;
      const Vec3 centre(4 * std::cos(a), 4 * std::sin(a), 0);
      EXPECT_NEAR(f(centre), -1, 1e-9) << "copy " << k;
      EXPECT_LT(f(centre + Vec3(0, 0, 0.9)), 0) << "copy " << k;
      const double between = a + kPi / 6;
      EXPECT_GT(f(4 * std::cos(between), 4 * std::sin(between), 0), 0) << "after copy " << k;
    }
    EXPECT_GT(f(0, 0, 0), 0);
  }
}

TEST(PolarArray, PartialAngleSpreadsCopiesToLastAngle) {
  const Shape s = polar_array(translate(sphere(1), 4, 0, 0), 4, 90);
  EXPECT_NEAR(polar_step_deg(s), 30, 1e-12);
  for (bool fold : {true, false}) {
    SCOPED_TRACE(fold ? "fold" : "no fold");
    Field f(s, {.fold_arrays = fold});
    for (double deg : {0.0, 30.0, 60.0, 90.0}) {
      const double a = deg * kPi / 180;
      EXPECT_LT(f(4 * std::cos(a), 4 * std::sin(a), 0), 0) << deg << " deg";
    }
    for (double deg : {15.0, 120.0, 180.0, 270.0, -30.0}) {
      const double a = deg * kPi / 180;
      EXPECT_GT(f(4 * std::cos(a), 4 * std::sin(a), 0), 0) << deg << " deg";
    }
  }
}

TEST(PolarArray, FullCircleStep) {
  EXPECT_NEAR(polar_step_deg(polar_array(sphere(1), 8)), 45, 1e-12);
  EXPECT_NEAR(polar_step_deg(polar_array(sphere(1), 5, 360)), 72, 1e-12);
}

TEST(PolarArray, EqualsUnionOfRotatedCopies) {
  struct Case {
    Shape child;
    int n;
    double angle;
  };
  const std::vector<Case> cases = {
      {translate(sphere(1), 4, 0, 0), 6, 360},
      {translate(sphere(2), 3, 0, 0), 8, 360},         // overlapping copies: no sector holds one
      {translate(box(1, 2, 1), 0.5, 0.2, 0), 5, 360},  // straddles the axis
      {translate(rotate(cylinder(0.5, 2), Vec3(1, 0, 0), 90), 3, 0.5, 0), 4, 120},
  };
  Random rng;
  for (const auto& c : cases) {
    std::vector<Shape> copies;
    const double step = c.angle == 360 ? 360.0 / c.n : c.angle / (c.n - 1);
    for (int k = 0; k < c.n; ++k) copies.push_back(rotate(c.child, Vec3(0, 0, 1), k * step));
    Field ref(unite(copies));
    Field unfolded(polar_array(c.child, c.n, c.angle), {.fold_arrays = false});
    Field folded(polar_array(c.child, c.n, c.angle), {.fold_arrays = true});
    for (int i = 0; i < 1500; ++i) {
      const Vec3 p = rng.point(test::cube_region(6));
      const double r = ref(p);
      EXPECT_NEAR(unfolded(p), r, 1e-9) << str(p);
      if (std::abs(r) > 1e-6) {
        EXPECT_EQ(test::sign_of(folded(p)), test::sign_of(r)) << str(p);
      }
    }
  }
}

TEST(LinearArray, PointOnEachCopyIsInside) {
  const Shape s = linear_array(sphere(1), 4, Vec3(3, 0, 0));
  for (bool fold : {true, false}) {
    SCOPED_TRACE(fold ? "fold" : "no fold");
    Field f(s, {.fold_arrays = fold});
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(f(3 * k, 0, 0), -1, 1e-9) << "copy " << k;
      EXPECT_GT(f(3 * k + 1.5, 0, 0), 0) << "after copy " << k;
    }
    EXPECT_GT(f(-3, 0, 0), 0);
    EXPECT_GT(f(12, 0, 0), 0);  // only four copies
  }
}

TEST(LinearArray, FoldOnAndOffGiveSameSign) {
  const std::vector<Shape> arrays = {
      linear_array(sphere(1), 4, Vec3(3, 0, 0)),
      linear_array(sphere(2), 3, Vec3(3, 0, 0)),  // overlapping copies
      linear_array(rotate(box(1, 2, 0.5), Vec3(0, 0, 1), 20), 5, Vec3(0.5, 2.5, 1)),
  };
  Random rng;
  for (const auto& s : arrays) {
    Field on(s, {.fold_arrays = true}), off(s, {.fold_arrays = false});
    for (int i = 0; i < 1500; ++i) {
      const Vec3 p = rng.point({Vec3(-3, -3, -3), Vec3(12, 13, 7)});
      const double r = off(p);
      if (std::abs(r) > 1e-6) {
        EXPECT_EQ(test::sign_of(on(p)), test::sign_of(r)) << str(p);
      }
    }
  }
}

TEST(LinearArray, EqualsUnionOfTranslatedCopiesWithoutFolding) {
  const Shape child = rotate(box(1, 2, 0.5), Vec3(0, 0, 1), 20);
  const Vec3 step(0.5, 2.5, 1);
  std::vector<Shape> copies;
  for (int k = 0; k < 5; ++k) copies.push_back(translate(child, k * step));
  Field ref(unite(copies)), off(linear_array(child, 5, step), {.fold_arrays = false});
  Random rng;
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = rng.point({Vec3(-3, -3, -3), Vec3(5, 13, 7)});
    EXPECT_NEAR(off(p), ref(p), 1e-9) << str(p);
  }
}

class HelicalSweepTest : public ::testing::Test {
 protected:
  static constexpr double kRadius = 3, kTube = 0.5, kPitch = 2, kTurns = 3;
  Shape sweep = helical_sweep(translate(sphere(kTube), kRadius, 0, 0), kPitch, kTurns);
  static Vec3 helix(double theta, double radius = kRadius, double dz = 0) {
    return {radius * std::cos(theta), radius * std::sin(theta), kPitch * theta / (2 * kPi) + dz};
  }
};

TEST_F(HelicalSweepTest, CentreLineIsInside) {
  Field f(sweep);
  for (double th = 0.05; th < 2 * kPi * kTurns - 0.05; th += 0.1) {
    EXPECT_LT(f(helix(th)), 0) << "theta " << th;
    EXPECT_LT(f(helix(th, kRadius + 0.4)), 0) << "theta " << th;
    EXPECT_LT(f(helix(th, kRadius - 0.4)), 0) << "theta " << th;
    EXPECT_LT(f(helix(th, kRadius, 0.4)), 0) << "theta " << th;
    EXPECT_LT(f(helix(th, kRadius, -0.4)), 0) << "theta " << th;
    EXPECT_GT(f(helix(th, kRadius + 0.6)), 0) << "theta " << th;
    EXPECT_GT(f(helix(th, kRadius - 0.6)), 0) << "theta " << th;
  }
}

TEST_F(HelicalSweepTest, BetweenWindingsIsOutside) {
  Field f(sweep);
  for (double th = 0.05; th < 2 * kPi * kTurns - 0.05; th += 0.1) {
    EXPECT_GT(f(helix(th, kRadius, 0.5 * kPitch)), 0) << "theta " << th;
    EXPECT_GT(f(helix(th, kRadius, -0.5 * kPitch)), 0) << "theta " << th;
  }
  EXPECT_GT(f(0, 0, 3), 0);  // the axis
}

TEST_F(HelicalSweepTest, IsRightHanded) {
  Field f(sweep);
  // A quarter turn later the profile has climbed a quarter pitch, counter-clockwise from +x.
  EXPECT_LT(f(0, kRadius, 0.25 * kPitch), 0);
  EXPECT_GT(f(0, kRadius, 0.75 * kPitch), 0);
  EXPECT_LT(f(0, -kRadius, 0.75 * kPitch), 0);
}

TEST_F(HelicalSweepTest, EndsAreFlat) {
  Field f(sweep);
  // Just beyond the first and last angles, well within the tube radius of the end profiles.
  EXPECT_GT(f(helix(-0.1)), 0);
  EXPECT_LT(f(helix(0.1)), 0);
  EXPECT_GT(f(helix(2 * kPi * kTurns + 0.1)), 0);
  EXPECT_LT(f(helix(2 * kPi * kTurns - 0.1)), 0);
}

TEST_F(HelicalSweepTest, WindingsAlongVerticalLineEqualTurns) {
  Field f(sweep);
  for (double deg : {90.0, 180.0, 270.0, 45.0}) {
    const double a = deg * kPi / 180;
    int entries = 0;
    bool was_inside = false;
    for (double z = -2; z <= 2 * kPitch * kTurns + 2; z += 0.005) {
      const bool in = f(kRadius * std::cos(a), kRadius * std::sin(a), z) < 0;
      if (in && !was_inside) ++entries;
      was_inside = in;
    }
    EXPECT_EQ(entries, static_cast<int>(kTurns)) << "at " << deg << " deg";
  }
}

TEST(HelicalSweep, RejectsProfileOnAxisOrTallerThanPitch) {
  // sweep.hpp: the profile must lie in x > 0 and be less tall than the pitch; whether the
  // builder or the lowering notices, the shape must not reach an evaluator.
  const auto build_and_compile = [](const Shape& profile, double pitch) {
    field::compile(helical_sweep(profile, pitch, 3));
  };
  EXPECT_THROW(build_and_compile(sphere(1), 3), Error);                         // crosses the axis
  EXPECT_THROW(build_and_compile(translate(box(1, 1, 3), 3, 0, 0), 2), Error);  // 3 mm tall
  EXPECT_NO_THROW(build_and_compile(translate(box(1, 1, 1.5), 3, 0, 0), 2));
}

// ---------------------------------------------------------------------------------------------
// The evaluation modes agree.

TEST(Evaluators, BatchMatchesPointForAnyLength) {
  Random rng;
  for (const auto& c : test::full_catalogue()) {
    SCOPED_TRACE(c.name);
    Field f(c.shape);
    for (std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{255}, std::size_t{256},
                          std::size_t{257}, std::size_t{1000}}) {
      std::vector<double> x(n), y(n), z(n), out(n, std::nan(""));
      for (std::size_t i = 0; i < n; ++i) {
        const Vec3 p = rng.point(c.region);
        x[i] = p.x();
        y[i] = p.y();
        z[i] = p.z();
      }
      f.batch.eval(x, y, z, out);
      int bad = 0;
      for (std::size_t i = 0; i < n && bad < 5; ++i) {
        const double v = f(x[i], y[i], z[i]);
        if (!test::close_rel(out[i], v, 1e-12)) {
          ++bad;
          ADD_FAILURE() << "n = " << n << ", i = " << i << ": batch " << out[i] << " vs point " << v
                        << " at " << str(Vec3(x[i], y[i], z[i]));
        }
      }
    }
  }
}

TEST(Evaluators, BatchOfEmptySpanIsNoOp) {
  Field f(sphere(1));
  std::vector<double> none;
  f.batch.eval(none, none, none, none);
  SUCCEED();
}

TEST(Evaluators, GradientValueMatchesPoint) {
  Random rng;
  for (const auto& c : test::full_catalogue()) {
    SCOPED_TRACE(c.name);
    Field f(c.shape);
    for (int i = 0; i < 200; ++i) {
      const Vec3 p = rng.point(c.region);
      const double v = f(p);
      const double g = f.gradient.eval(p).value;
      EXPECT_TRUE(test::close_rel(g, v, 1e-12))
          << str(p) << ": gradient eval " << g << " vs point " << v;
    }
  }
}

TEST(Evaluators, GradientBatchMatchesSingle) {
  Random rng;
  for (const auto& c : test::full_catalogue()) {
    SCOPED_TRACE(c.name);
    Field f(c.shape);
    for (std::size_t n : {std::size_t{1}, std::size_t{255}, std::size_t{257}, std::size_t{1000}}) {
      std::vector<double> x(n), y(n), z(n), v(n), gx(n), gy(n), gz(n);
      for (std::size_t i = 0; i < n; ++i) {
        const Vec3 p = rng.point(c.region);
        x[i] = p.x();
        y[i] = p.y();
        z[i] = p.z();
      }
      f.gradient.eval(x, y, z, v, gx, gy, gz);
      int bad = 0;
      for (std::size_t i = 0; i < n && bad < 5; ++i) {
        const Vec3 p(x[i], y[i], z[i]);
        const auto one = f.gradient.eval(p);
        const Vec3 g(gx[i], gy[i], gz[i]);
        if (!test::close_rel(v[i], one.value, 1e-12) ||
            (g - one.gradient).norm() > 1e-12 * (1 + one.gradient.norm())) {
          ++bad;
          ADD_FAILURE() << "n = " << n << ", i = " << i << " at " << str(p) << ": batch " << v[i]
                        << " " << str(g) << " vs single " << one.value << " " << str(one.gradient);
        }
      }
    }
  }
}

TEST(Evaluators, IntervalOfPointBoxContainsPointValue) {
  Random rng;
  for (const auto& c : test::full_catalogue()) {
    SCOPED_TRACE(c.name);
    Field f(c.shape);
    for (int i = 0; i < 100; ++i) {
      const Vec3 p = rng.point(c.region);
      const double v = f(p);
      const auto iv = f.interval.eval(Box3{p, p});
      EXPECT_LE(iv.lo, v + 1e-9 * (1 + std::abs(v))) << str(p);
      EXPECT_GE(iv.hi, v - 1e-9 * (1 + std::abs(v))) << str(p);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Valid shapes never evaluate to NaN, near or far.

constexpr std::size_t kSpecialPoints = 9;  // the origin, six axis points, two diagonal ones

std::vector<Vec3> far_and_special_points(Random& rng, const Box3& region) {
  std::vector<Vec3> pts = {Vec3::Zero()};
  for (int axis = 0; axis < 3; ++axis)
    for (double s : {1e6, -1e6}) {
      Vec3 p = Vec3::Zero();
      p[axis] = s;
      pts.push_back(p);
    }
  pts.push_back(Vec3::Constant(1e6));
  pts.push_back(Vec3::Constant(-1e6));
  for (int i = 0; i < 20; ++i) pts.push_back(1e6 * rng.unit_vector());
  for (int i = 0; i < 200; ++i) pts.push_back(rng.point(region));
  return pts;
}

TEST(Evaluators, NoNaNAtRandomOriginAndFarPoints) {
  Random rng;
  for (const auto& c : test::full_catalogue()) {
    SCOPED_TRACE(c.name);
    Field f(c.shape);
    const auto pts = far_and_special_points(rng, c.region);
    std::vector<double> x, y, z, out(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const Vec3& p = pts[k];
      EXPECT_FALSE(std::isnan(f(p))) << "point eval at " << str(p);
      const auto vg = f.gradient.eval(p);
      EXPECT_FALSE(std::isnan(vg.value)) << "gradient eval value at " << str(p);
      // The first points lie on the axes, where |p| or hypot(x, y) has no derivative; an
      // overflowing formula (exp of 1e6) has none either.
      if (k >= kSpecialPoints && std::isfinite(vg.value)) {
        EXPECT_FALSE(vg.gradient.hasNaN()) << "gradient at " << str(p);
      }
      const auto iv = f.interval.eval(Box3{p, p}.expanded(0.5));
      EXPECT_FALSE(std::isnan(iv.lo) || std::isnan(iv.hi)) << "interval around " << str(p);
      x.push_back(p.x());
      y.push_back(p.y());
      z.push_back(p.z());
    }
    f.batch.eval(x, y, z, out);
    for (std::size_t i = 0; i < out.size(); ++i)
      EXPECT_FALSE(std::isnan(out[i])) << "batch eval at " << str(pts[i]);
  }
}

// ---------------------------------------------------------------------------------------------
// Tapes.

TEST(Compile, FormulaInXYZ) {
  using namespace model::vars;
  const Expr e = x * x - 2 * y + sin(z);
  field::PointEvaluator f(field::compile(e));
  Random rng;
  for (int i = 0; i < 100; ++i) {
    const Vec3 p = rng.point(test::cube_region(3));
    EXPECT_NEAR(f.eval(p), evaluate(e, p.x(), p.y(), p.z()), 1e-12) << str(p);
  }
}

TEST(Compile, FormulaInUVReadsXAndY) {
  using namespace model::vars;
  field::PointEvaluator f(field::compile(10 * u + v, true));
  EXPECT_DOUBLE_EQ(f.eval(2, 3, 99), 23);
  EXPECT_DOUBLE_EQ(f.eval(-1, 0.5, 0), -9.5);
}

// Instructions that do work (not the x, y, z inputs).
std::size_t work(const field::Tape& t) {
  return static_cast<std::size_t>(std::count_if(t.code.begin(), t.code.end(), [](const auto& i) {
    return i.op != field::Op::X && i.op != field::Op::Y && i.op != field::Op::Z;
  }));
}

TEST(Tape, FoldsConstants) {
  using namespace model::vars;
  const auto t = field::compile(x + Expr(2) * Expr(3));
  EXPECT_LE(work(*t), 2u) << t->dump();  // const 6, add
  field::PointEvaluator f(t);
  EXPECT_DOUBLE_EQ(f.eval(1, 0, 0), 7);
  const auto c = field::compile(Expr(2) * Expr(3) + sqrt(Expr(16)));
  EXPECT_EQ(work(*c), 1u) << c->dump();
  EXPECT_EQ(c->code[c->output].op, field::Op::Const) << c->dump();
  EXPECT_DOUBLE_EQ(field::PointEvaluator(c).eval(5, 5, 5), 10);
}

TEST(Tape, MergesRepeatedSubexpressions) {
  const Shape s = rotate(translate(torus(5, 1), 1, 2, 3), Vec3(1, 1, 1), 30);
  const std::size_t one = work(*field::compile(s));
  EXPECT_LE(work(*field::compile(unite(s, s))), one + 1);
  const Shape twin = rotate(translate(torus(5, 1), 1, 2, 3), Vec3(1, 1, 1), 30);
  EXPECT_LE(work(*field::compile(unite(s, twin))), one + 1);
  // Distinct placements are distinct work.
  EXPECT_GT(work(*field::compile(unite(s, translate(s, 1, 0, 0)))), one + 1);
}

TEST(Tape, DumpListsEveryInstruction) {
  const auto t = field::compile(sphere(3));
  const std::string d = t->dump();
  EXPECT_FALSE(d.empty());
  EXPECT_NE(d.find(std::string(field::op_name(field::Op::Sqrt))), std::string::npos) << d;
  EXPECT_GE(static_cast<std::size_t>(std::count(d.begin(), d.end(), '\n')) + 1, t->size()) << d;
  EXPECT_LT(t->output, t->size());
}

TEST(Opcode, OperandCounts) {
  using field::Op;
  EXPECT_EQ(field::operand_count(Op::Const), 0);
  EXPECT_EQ(field::operand_count(Op::X), 0);
  EXPECT_EQ(field::operand_count(Op::Z), 0);
  EXPECT_EQ(field::operand_count(Op::Neg), 1);
  EXPECT_EQ(field::operand_count(Op::Sign), 1);
  EXPECT_EQ(field::operand_count(Op::Add), 2);
  EXPECT_EQ(field::operand_count(Op::Mod), 2);
  EXPECT_EQ(field::operand_count(Op::External), 3);
  EXPECT_EQ(field::op_name(Op::Sqrt), "sqrt");
  EXPECT_EQ(field::op_name(Op::Atan2), "atan2");
}

TEST(Tape, OperandsReferToEarlierRegisters) {
  for (const auto& c : test::full_catalogue()) {
    const auto t = field::compile(c.shape);
    for (std::size_t i = 0; i < t->size(); ++i) {
      const auto& ins = t->code[i];
      const int n = field::operand_count(ins.op);
      if (n >= 1) {
        EXPECT_LT(ins.a, i) << c.name << " instruction " << i;
      }
      if (n >= 2) {
        EXPECT_LT(ins.b, i) << c.name << " instruction " << i;
      }
      if (n >= 3) {
        EXPECT_LT(ins.c, i) << c.name << " instruction " << i;
      }
      if (ins.op == field::Op::External) {
        EXPECT_LT(static_cast<std::size_t>(ins.imm), t->externals.size()) << c.name;
      }
    }
  }
}

}  // namespace
}  // namespace frep
