// SPDX-License-Identifier: MIT
// The paper's equations (Dupac 2012, eq. 1-6, 9, 10, 12, 13) reproduced with its parameter values.
#include <gtest/gtest.h>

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

double poly(const QuadricCoefficients& q, const Vec3& p) {
  const double x = p.x(), y = p.y(), z = p.z();
  return q.A * x * x + q.B * y * y + q.C * z * z + 2 * q.D * x * y + 2 * q.E * x * z +
         2 * q.F * y * z + 2 * q.G * x + 2 * q.H * y + 2 * q.J * z + q.K;
}

// The matrix of eq. 2, written out by hand.
Mat4 eq2_matrix(const QuadricCoefficients& q) {
  Mat4 m;
  m << q.A, q.D, q.E, q.G,  //
      q.D, q.B, q.F, q.H,   //
      q.E, q.F, q.C, q.J,   //
      q.G, q.H, q.J, q.K;
  return m;
}

// A point of a parametric shape's surface, evaluated from its formulas.
Vec3 surface_point(const ParametricSurface& s, double u, double v) {
  return {evaluate(s.r[0], u, v, 0), evaluate(s.r[1], u, v, 0), evaluate(s.r[2], u, v, 0)};
}

// Every point of the (u, v) grid strictly inside the domain lies on the compiled zero set.
void expect_surface_on_zero_set(const Shape& s, double tol, int n = 24) {
  const ParametricSurface surf = parametric_surface(s);
  Field f(s);
  const auto& d = surf.domain;
  for (int i = 1; i < n; ++i)
    for (int j = 1; j < n; ++j) {
      const double u = d.u0 + (d.u1 - d.u0) * i / n, v = d.v0 + (d.v1 - d.v0) * j / n;
      const Vec3 p = surface_point(surf, u, v);
      EXPECT_NEAR(f(p), 0, tol) << s.kind_name() << " u = " << u << " v = " << v << " " << str(p);
    }
}

// ---------------------------------------------------------------------------------------------
// Eq. 1-2: the general quadric.

TEST(PaperEq1And2, QuadricFromCoefficientsEqualsMatrixForm) {
  const std::vector<QuadricCoefficients> cases = {
      {.A = 1, .B = 1, .C = 1, .K = -16},                    // sphere r = 4
      {.A = 1 / 25.0, .B = 1 / 9.0, .C = 1 / 4.0, .K = -1},  // ellipsoid 5, 3, 2
      {.A = 1, .B = 1, .C = -1, .K = -1},                    // hyperboloid
      {.A = 2, .B = 3, .C = -1, .D = 0.5, .E = -1, .F = 0.25, .G = 1, .H = -2, .J = 3, .K = -4},
  };
  Random rng;
  for (const auto& q : cases) {
    const Mat4 m = eq2_matrix(q);
    EXPECT_TRUE(quadric_matrix(q).isApprox(m)) << quadric_matrix(q);
    Field from_coefficients(quadric(q)), from_matrix(quadric(m));
    for (int i = 0; i < 200; ++i) {
      const Vec3 p = rng.point(test::cube_region(6));
      const Eigen::Vector4d h(p.x(), p.y(), p.z(), 1);
      const double matrix_form = h.dot(m * h);
      EXPECT_NEAR(matrix_form, poly(q, p), 1e-10 * (1 + std::abs(matrix_form)));
      EXPECT_NEAR(from_coefficients(p), matrix_form, 1e-10 * (1 + std::abs(matrix_form))) << str(p);
      EXPECT_NEAR(from_matrix(p), matrix_form, 1e-10 * (1 + std::abs(matrix_form))) << str(p);
    }
  }
}

TEST(PaperEq1And2, SphereOfSection31) {
  // F = x² + y² + z² - r² (section 3.1), r = 4.
  Field f(quadric(QuadricCoefficients{.A = 1, .B = 1, .C = 1, .K = -16}));
  Random rng;
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = rng.point(test::cube_region(6));
    EXPECT_NEAR(f(p), p.squaredNorm() - 16, 1e-10) << str(p);
    EXPECT_EQ(f(p) < 0, p.norm() < 4) << str(p);
  }
  EXPECT_NEAR(f(0, 4, 0), 0, 1e-12);
}

TEST(PaperEq1And2, EllipsoidOfSection31) {
  // F = x²/a² + y²/b² + z²/c² - 1 (section 3.1), with the ellipsoid of eq. 4: a, b, c = 5, 3, 2.
  const double a = 5, b = 3, c = 2;
  Field f(
      quadric(QuadricCoefficients{.A = 1 / (a * a), .B = 1 / (b * b), .C = 1 / (c * c), .K = -1}));
  Random rng;
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = rng.point(test::cube_region(7));
    const double expected =
        p.x() * p.x() / (a * a) + p.y() * p.y() / (b * b) + p.z() * p.z() / (c * c) - 1;
    EXPECT_NEAR(f(p), expected, 1e-12 * (1 + std::abs(expected))) << str(p);
  }
  EXPECT_NEAR(f(5, 0, 0), 0, 1e-12);
  EXPECT_NEAR(f(0, 3, 0), 0, 1e-12);
  EXPECT_NEAR(f(0, 0, 2), 0, 1e-12);
}

TEST(PaperEq1And2, ConeOfSection31) {
  // A double cone of half-angle θ about z: (x² + y²) cos²θ - z² sin²θ (the paper's sign typo
  // fixed: with + the quadric would be definite).
  const double th = 30 * kPi / 180, c2 = std::cos(th) * std::cos(th),
               s2 = std::sin(th) * std::sin(th);
  Field f(quadric(QuadricCoefficients{.A = c2, .B = c2, .C = -s2}));
  EXPECT_LT(f(0, 0, 5), 0);
  EXPECT_LT(f(0, 0, -5), 0);
  EXPECT_GT(f(5, 0, 0), 0);
  EXPECT_NEAR(f(std::tan(th) * 3, 0, 3), 0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Eq. 3-6: the paper's parametric shapes, their formulas and their implicit forms.

TEST(PaperEq4, EllipsoidFormulasAtKnownParameters) {
  const ParametricSurface s = parametric_surface(parametric_ellipsoid(5, 3, 2));
  Random rng;
  for (int i = 0; i < 50; ++i) {
    const double u = rng.uniform(0, 2 * kPi), v = rng.uniform(0, kPi);
    const Vec3 expected(5 * std::cos(u) * std::sin(v), 3 * std::sin(u) * std::sin(v),
                        2 * std::cos(v));
    EXPECT_LT((surface_point(s, u, v) - expected).norm(), 1e-12) << u << ", " << v;
  }
  EXPECT_LT((surface_point(s, 0, kPi / 2) - Vec3(5, 0, 0)).norm(), 1e-12);
  EXPECT_LT((surface_point(s, kPi / 2, kPi / 2) - Vec3(0, 3, 0)).norm(), 1e-12);
  EXPECT_LT((surface_point(s, 1.0, 0) - Vec3(0, 0, 2)).norm(), 1e-12);
  EXPECT_NEAR(s.domain.u0, 0, 1e-15);
  EXPECT_NEAR(s.domain.u1, 2 * kPi, 1e-12);
  EXPECT_NEAR(s.domain.v0, 0, 1e-15);
  EXPECT_NEAR(s.domain.v1, kPi, 1e-12);
  EXPECT_TRUE(s.domain.periodic_u);
  EXPECT_TRUE(s.domain.pole_v0 && s.domain.pole_v1);
  EXPECT_TRUE(s.domain.closed());
}

TEST(PaperEq4, EllipsoidSurfaceLiesOnZeroSet) {
  expect_surface_on_zero_set(parametric_ellipsoid(5, 3, 2), 1e-9);
}

TEST(PaperEq4, SphereSurfaceLiesOnZeroSet) {
  const Shape s = parametric_sphere(4);
  expect_surface_on_zero_set(s, 1e-9);
  const ParametricSurface surf = parametric_surface(s);
  EXPECT_LT((surface_point(surf, 0.3, 1.1) -
             4 * Vec3(std::cos(0.3) * std::sin(1.1), std::sin(0.3) * std::sin(1.1), std::cos(1.1)))
                .norm(),
            1e-12);
  Field f(s);
  EXPECT_LT(f(0, 0, 3.9), 0);
  EXPECT_GT(f(0, 0, 4.1), 0);
}

TEST(PaperEq5, CylinderFormulasAtKnownParameters) {
  const ParametricSurface s = parametric_surface(parametric_cylinder(5, 5, 1));
  for (double u : {0.0, 0.5, 2.0, 4.0})
    for (double v : {0.0, 1.0, 3.0, 2 * kPi}) {
      const Vec3 expected(5 * std::cos(u), 5 * std::sin(u), v);
      EXPECT_LT((surface_point(s, u, v) - expected).norm(), 1e-12) << u << ", " << v;
    }
  EXPECT_TRUE(s.domain.periodic_u);
  EXPECT_NEAR(s.domain.v1 - s.domain.v0, 2 * kPi, 1e-12);
}

TEST(PaperEq5, CylinderSurfaceLiesOnZeroSetAndSolidIsCapped) {
  const Shape s = parametric_cylinder(5, 5, 1);
  expect_surface_on_zero_set(s, 1e-9);
  Field f(s);
  EXPECT_LT(f(0, 0, kPi), 0);
  EXPECT_LT(f(4.9, 0, 0.1), 0);
  EXPECT_GT(f(5.1, 0, kPi), 0);
  EXPECT_GT(f(0, 0, -0.1), 0);
  EXPECT_GT(f(0, 0, 2 * kPi + 0.1), 0);  // height 2π r3
  EXPECT_NEAR(f(0, 0, 0), 0, 1e-9);      // the caps are part of the solid's surface
  EXPECT_NEAR(f(1, 2, 2 * kPi), 0, 1e-9);
}

TEST(PaperEq6, ConeFormulasAtKnownParameters) {
  // r1 = r2 = 2, r3 = 3, k = 3: radius 2 - 2u/3 at height 3u.
  const ParametricSurface s = parametric_surface(parametric_cone(2, 2, 3, 3, 3));
  for (double u : {0.0, 1.0, 1.5, 3.0})
    for (double v : {0.0, 1.0, 4.0}) {
      const double r = 2 - 2 * u / 3;
      const Vec3 expected(r * std::cos(v), r * std::sin(v), 3 * u);
      EXPECT_LT((surface_point(s, u, v) - expected).norm(), 1e-12) << u << ", " << v;
    }
  EXPECT_TRUE(s.domain.periodic_v);
  EXPECT_NEAR(s.domain.u1, 3, 1e-12);
  EXPECT_TRUE(s.domain.pole_u1);  // the apex
}

TEST(PaperEq6, ConeSurfaceLiesOnZeroSet) {
  const Shape s = parametric_cone(2, 2, 3, 3, 3);
  expect_surface_on_zero_set(s, 1e-9);
  Field f(s);
  EXPECT_LT(f(0, 0, 8.9), 0);
  EXPECT_GT(f(0, 0, 9.1), 0);  // apex at z = r3 k r1 / r2 = 9
  EXPECT_GT(f(0, 0, -0.1), 0);
  EXPECT_NEAR(f(0, 0, 9), 0, 1e-9);
}

TEST(PaperEq6, TruncatedConeSurfaceLiesOnZeroSet) {
  // r3 = 7 and u_max = 2 < k: top radius 2 - 4/3 = 2/3 at z = 14.
  const Shape s = parametric_cone(2, 2, 7, 3, 2);
  expect_surface_on_zero_set(s, 1e-9);
  const ParametricSurface surf = parametric_surface(s);
  EXPECT_LT((surface_point(surf, 2, 0) - Vec3(2.0 / 3, 0, 14)).norm(), 1e-12);
  EXPECT_FALSE(surf.domain.pole_u1);
  Field f(s);
  EXPECT_LT(f(0, 0, 13.9), 0);
  EXPECT_GT(f(0, 0, 14.1), 0);  // a flat top, not an apex
  EXPECT_LT(f(0.6, 0, 13.9), 0);
  EXPECT_GT(f(0.75, 0, 13.9), 0);
  EXPECT_NEAR(f(0.3, 0, 14), 0, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Eq. 9: the torus of the ball bearing's races.

TEST(PaperEq9, TorusFormulasAndZeroSet) {
  const double R = 10, r = 2;
  const Shape s = parametric_torus(R, r);
  const ParametricSurface surf = parametric_surface(s);
  Random rng;
  for (int i = 0; i < 50; ++i) {
    const double u = rng.uniform(0, 2 * kPi), v = rng.uniform(0, 2 * kPi);
    const Vec3 expected((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                        r * std::sin(v));
    EXPECT_LT((surface_point(surf, u, v) - expected).norm(), 1e-12);
  }
  EXPECT_TRUE(surf.domain.periodic_u && surf.domain.periodic_v);
  EXPECT_TRUE(surf.domain.closed());
  expect_surface_on_zero_set(s, 1e-9);
  // Same solid as the implicit torus.
  Field f(s), g(torus(R, r));
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = rng.point({Vec3(-13, -13, -3), Vec3(13, 13, 3)});
    if (std::abs(g(p)) > 1e-6) {
      EXPECT_EQ(f(p) < 0, g(p) < 0) << str(p);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Eq. 10: the corkscrew's seashell.

TEST(PaperEq10, SeashellFormulasAtHandComputedPoints) {
  const double k = 3;
  const ParametricSurface s = parametric_surface(parametric_seashell(k, 0.2));
  const double e = std::exp(1.0);
  // u = 0 is the pole at the origin.
  EXPECT_LT(surface_point(s, 0, 0).norm(), 1e-12);
  EXPECT_LT(surface_point(s, 0, 2.0).norm(), 1e-12);
  // u = 2kπ, v = 0: e^(u/2kπ) = e, cos u = 1, sin u = 0, cos²0 = 1, sin 0 = 0.
  EXPECT_LT((surface_point(s, 2 * k * kPi, 0) - Vec3(2 * (1 - e), 0, 1 - e * e)).norm(), 1e-9);
  // u = kπ = 3π (cos u = -1), v = π: cos²(π/2) = 0, sin π = 0: (0, 0, 1 - e).
  EXPECT_LT((surface_point(s, k * kPi, kPi) - Vec3(0, 0, 1 - e)).norm(), 1e-9);
  // u = π/2, v = π/2: e^(1/12), cos²(π/4) = 1/2, cos u = 0, sin u = 1, sin v = 1.
  const double a = std::exp(1.0 / 12);
  EXPECT_LT((surface_point(s, kPi / 2, kPi / 2) - Vec3(0, a - 1, a - a * a)).norm(), 1e-12);
  // u = 2π (cos 1, sin 0), v = 0: e^(1/3): x = 2(1 - e^(1/3)), z = 1 - e^(2/3).
  const double b = std::exp(1.0 / 3);
  EXPECT_LT((surface_point(s, 2 * kPi, 0) - Vec3(2 * (1 - b), 0, 1 - b * b)).norm(), 1e-12);
  // u = π (cos -1), v = 3π/2 (cos²(3π/4) = 1/2, sin v = -1): e^(1/6).
  const double c = std::exp(1.0 / 6);
  EXPECT_LT((surface_point(s, kPi, 1.5 * kPi) - Vec3(-(1 - c), 0, 1 - c * c + 1 - c)).norm(),
            1e-12);
  EXPECT_NEAR(s.domain.u1, 2 * k * kPi, 1e-12);
  EXPECT_TRUE(s.domain.pole_u0);
  EXPECT_TRUE(s.domain.periodic_v);
  EXPECT_FALSE(s.domain.closed());
  EXPECT_NEAR(s.domain.thickness, 0.2, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Eq. 12-13: the super-elliptic blend and the corkscrew's handle.

TEST(PaperEq12, SuperEllipticUnionMatchesFormula) {
  const Shape a = sphere(5), b = implicit(model::sqrt(model::vars::x * model::vars::x +
                                                      model::vars::y * model::vars::y) -
                                          2);
  const double d1 = 1, d2 = 1.5, t = 3;
  Field fa(a), fb(b), h(super_elliptic_union(a, b, d1, d2, t));
  Random rng;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p = rng.point(test::cube_region(8));
    const double F1 = fa(p), F2 = fb(p);
    const double expected =
        1 - std::pow(std::max(1 - F1 / d1, 0.0), t) - std::pow(std::max(1 - F2 / d2, 0.0), t);
    EXPECT_NEAR(h(p), expected, 1e-9 * (1 + std::abs(expected))) << str(p);
  }
}

TEST(PaperEq12, InsideOfSharpUnionIsInsideAndFarAwayIsSharp) {
  const Shape a = sphere(5), b = translate(cylinder(2, 12), 0, 0, -6);
  const double d1 = 1, d2 = 1, t = 3;
  Field fa(a), fb(b), h(super_elliptic_union(a, b, d1, d2, t));
  Random rng;
  int inside = 0, far = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p = rng.point(test::cube_region(8));
    const double F1 = fa(p), F2 = fb(p), H = h(p);
    if (std::min(F1, F2) < 0) {
      ++inside;
      EXPECT_LT(H, 0) << "inside the sharp union at " << str(p);
    }
    // Beyond one operand's reach the blend is the other operand's solid exactly.
    if (F2 >= d2 && std::abs(F1) > 1e-9) {
      ++far;
      EXPECT_EQ(H < 0, F1 < 0) << str(p);
    }
    if (F1 >= d1 && std::abs(F2) > 1e-9) {
      EXPECT_EQ(H < 0, F2 < 0) << str(p);
    }
    if (F1 >= d1 && F2 >= d2) {
      EXPECT_GT(H, 0) << str(p);
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(far, 100);
}

TEST(PaperEq13, HandleEqualsScaledSuperEllipticUnion) {
  using namespace model::vars;
  // H = 4 - [4 - sqrt(x²+y²)]+³ - [7 - sqrt(x²+y²+z²)]+³ equals 4 × the blend of
  // G = sqrt(x²+y²) - (4 - c) and S = |p| - (7 - c) with d1 = d2 = c, t = 3, c = 4^(1/3).
  const double c = std::cbrt(4.0);
  const Shape cyl = implicit(sqrt(x * x + y * y) - (4 - c));
  const std::vector<Shape> spheres = {sphere(7 - c),
                                      implicit(sqrt(x * x + y * y + z * z) - (7 - c))};
  Random rng;
  for (const Shape& sph : spheres) {
    Field h(super_elliptic_union(cyl, sph, c, c, 3));
    int inside = 0, outside = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vec3 p = rng.point(test::cube_region(10));
      const double rho = std::hypot(p.x(), p.y()), r = p.norm();
      const double paper =
          4 - std::pow(std::max(4 - rho, 0.0), 3) - std::pow(std::max(7 - r, 0.0), 3);
      const double ours = 4 * h(p);
      EXPECT_TRUE(test::close_rel(ours, paper, 1e-9))
          << str(p) << ": 4 H = " << ours << ", paper " << paper;
      if (std::abs(paper) > 1e-9) {
        EXPECT_EQ(test::sign_of(ours), test::sign_of(paper)) << str(p);
        (paper < 0 ? inside : outside)++;
      }
    }
    EXPECT_GT(inside, 100);
    EXPECT_GT(outside, 100);
  }
}

}  // namespace
}  // namespace frep
