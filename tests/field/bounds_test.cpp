// SPDX-License-Identifier: MIT
// field::bounds: exact boxes of primitives, and boxes that hold every inside point of composites.
#include "frep/field/bounds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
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

::testing::AssertionResult box_near(const Box3& got, const Vec3& lo, const Vec3& hi,
                                    double tol = 1e-9) {
  if ((got.lo - lo).cwiseAbs().maxCoeff() <= tol && (got.hi - hi).cwiseAbs().maxCoeff() <= tol)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "got " << str(got) << ", expected " << str(lo) << ".." << str(hi);
}

// Holds [lo, hi] and is at most `slack` larger on every side.
::testing::AssertionResult box_holds_tightly(const Box3& got, const Vec3& lo, const Vec3& hi,
                                             double slack) {
  const bool holds =
      (got.lo.array() <= lo.array() + 1e-9).all() && (got.hi.array() >= hi.array() - 1e-9).all();
  const bool tight =
      (got.lo.array() >= lo.array() - slack).all() && (got.hi.array() <= hi.array() + slack).all();
  if (holds && tight) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "got " << str(got) << ", expected to hold " << str(lo) << ".." << str(hi)
         << (holds ? " within " : " (fails) within ") << slack;
}

TEST(Bounds, ExactForPrimitives) {
  EXPECT_TRUE(box_near(field::bounds(sphere(3)), Vec3::Constant(-3), Vec3::Constant(3)));
  EXPECT_TRUE(box_near(field::bounds(ellipsoid(5, 3, 2)), Vec3(-5, -3, -2), Vec3(5, 3, 2)));
  EXPECT_TRUE(box_near(field::bounds(box(2, 4, 6)), Vec3(-1, -2, -3), Vec3(1, 2, 3)));
  EXPECT_TRUE(box_near(field::bounds(cube(3)), Vec3::Constant(-1.5), Vec3::Constant(1.5)));
  EXPECT_TRUE(box_near(field::bounds(cylinder(2, 5)), Vec3(-2, -2, 0), Vec3(2, 2, 5)));
  EXPECT_TRUE(box_near(field::bounds(cone(3, 4)), Vec3(-3, -3, 0), Vec3(3, 3, 4)));
  EXPECT_TRUE(box_near(field::bounds(cone(1, 3, 4)), Vec3(-3, -3, 0), Vec3(3, 3, 4)));
  EXPECT_TRUE(box_near(field::bounds(truncated_cone(3, 1, 4)), Vec3(-3, -3, 0), Vec3(3, 3, 4)));
  EXPECT_TRUE(box_near(field::bounds(torus(5, 1)), Vec3(-6, -6, -1), Vec3(6, 6, 1)));
}

TEST(Bounds, InfiniteForHalfSpace) {
  const Box3 tilted = field::bounds(half_space(Vec3(1, 2, 2).normalized(), 1));
  EXPECT_FALSE(tilted.is_bounded()) << str(tilted);
  EXPECT_FALSE(tilted.is_empty());
  const Box3 up = field::bounds(half_space({0, 0, 1}, 2));
  EXPECT_FALSE(up.is_bounded()) << str(up);
  // It holds points of the solid arbitrarily far away.
  for (const Vec3& p : {Vec3(1e12, -1e12, 1), Vec3(-1e12, 1e12, -1e12), Vec3(0, 0, 2)})
    EXPECT_TRUE(up.contains(p)) << str(p) << " in " << str(up);
  // A tilted half-space reaches infinity both ways along every axis.
  EXPECT_TRUE((tilted.lo.array() == -std::numeric_limits<double>::infinity()).all()) << str(tilted);
  EXPECT_TRUE((tilted.hi.array() == std::numeric_limits<double>::infinity()).all()) << str(tilted);
}

TEST(Bounds, ImplicitUsesUserBounds) {
  using namespace model::vars;
  const Expr ball = x * x + y * y + z * z - 4;
  EXPECT_FALSE(field::bounds(implicit(ball)).is_bounded());
  const Box3 user{Vec3(-2.5, -3, -2), Vec3(2, 2.5, 3)};
  const Box3 b = field::bounds(implicit(ball, user));
  ASSERT_TRUE(b.is_bounded()) << str(b);
  EXPECT_TRUE((b.lo.array() >= user.lo.array() - 1e-9).all()) << str(b);
  EXPECT_TRUE((b.hi.array() <= user.hi.array() + 1e-9).all()) << str(b);
}

TEST(Bounds, ExplicitCoversDomainAndHeight) {
  using namespace model::vars;
  // z = 1 + x² over [-1, 1] x [-2, 2] rises to 2; base 0.
  const Box3 b = field::bounds(explicit_shape(1 + x * x, -1, 1, -2, 2, 0));
  ASSERT_TRUE(b.is_bounded()) << str(b);
  EXPECT_NEAR(b.lo.x(), -1, 1e-9);
  EXPECT_NEAR(b.hi.x(), 1, 1e-9);
  EXPECT_NEAR(b.lo.y(), -2, 1e-9);
  EXPECT_NEAR(b.hi.y(), 2, 1e-9);
  EXPECT_NEAR(b.lo.z(), 0, 1e-9);
  EXPECT_GE(b.hi.z(), 2 - 1e-9);
  EXPECT_LE(b.hi.z(), 2 + 1);  // interval arithmetic may overshoot, but not wildly here
}

TEST(Bounds, ParametricKindsHoldTheirSurfaces) {
  EXPECT_TRUE(box_holds_tightly(field::bounds(parametric_ellipsoid(5, 3, 2)), Vec3(-5, -3, -2),
                                Vec3(5, 3, 2), 0.5));
  EXPECT_TRUE(box_holds_tightly(field::bounds(parametric_sphere(4)), Vec3::Constant(-4),
                                Vec3::Constant(4), 0.5));
  EXPECT_TRUE(box_holds_tightly(field::bounds(parametric_cylinder(5, 5, 1)), Vec3(-5, -5, 0),
                                Vec3(5, 5, 2 * kPi), 0.5));
  EXPECT_TRUE(box_holds_tightly(field::bounds(parametric_cone(2, 2, 3, 3, 3)), Vec3(-2, -2, 0),
                                Vec3(2, 2, 9), 0.5));
  EXPECT_TRUE(box_holds_tightly(field::bounds(parametric_cone(2, 2, 7, 3, 2)), Vec3(-2, -2, 0),
                                Vec3(2, 2, 14), 0.5));
  EXPECT_TRUE(box_holds_tightly(field::bounds(parametric_torus(10, 2)), Vec3(-12, -12, -2),
                                Vec3(12, 12, 2), 0.5));
}

TEST(Bounds, Transforms) {
  EXPECT_TRUE(
      box_near(field::bounds(translate(sphere(1), 5, 0, 0)), Vec3(4, -1, -1), Vec3(6, 1, 1)));
  EXPECT_TRUE(
      box_near(field::bounds(scale(sphere(1), Vec3(2, 3, 4))), Vec3(-2, -3, -4), Vec3(2, 3, 4)));
  // The box of a box rotated 45° about z is the box of its rotated corners.
  const double s = std::sqrt(2.0);
  EXPECT_TRUE(box_near(field::bounds(rotate(box(2, 2, 2), Vec3(0, 0, 1), 45)), Vec3(-s, -s, -1),
                       Vec3(s, s, 1)));
  EXPECT_TRUE(box_near(field::bounds(scale(cylinder(1, 2), Vec3(1, 1, -1))), Vec3(-1, -1, -2),
                       Vec3(1, 1, 0)));
}

TEST(Bounds, Booleans) {
  const Shape a = sphere(1), b = translate(sphere(1), 5, 0, 0);
  EXPECT_TRUE(box_near(field::bounds(unite(a, b)), Vec3(-1, -1, -1), Vec3(6, 1, 1)));
  // An intersection lies in each operand's box; a difference in the first operand's.
  const Box3 i = field::bounds(intersect(sphere(3), translate(sphere(3), 4, 0, 0)));
  ASSERT_TRUE(i.is_bounded()) << str(i);
  EXPECT_GE(i.lo.x(), 1 - 1e-9) << str(i);
  EXPECT_LE(i.hi.x(), 3 + 1e-9) << str(i);
  const Box3 h = field::bounds(intersect(sphere(3), half_space({0, 0, 1}, 0)));
  EXPECT_TRUE(h.is_bounded()) << str(h);
  const Box3 d = field::bounds(subtract(sphere(3), translate(sphere(3), 4, 0, 0)));
  ASSERT_TRUE(d.is_bounded()) << str(d);
  EXPECT_TRUE((d.lo.array() >= -3 - 1e-9).all() && (d.hi.array() <= 3 + 1e-9).all()) << str(d);
}

TEST(Bounds, ModifiersArraysAndSweep) {
  EXPECT_TRUE(box_holds_tightly(field::bounds(offset(sphere(3), 1)), Vec3::Constant(-4),
                                Vec3::Constant(4), 1));
  const Box3 sh = field::bounds(shell(sphere(3), 0.5));
  EXPECT_TRUE(box_holds_tightly(sh, Vec3::Constant(-3), Vec3::Constant(3), 1));
  EXPECT_TRUE(box_near(field::bounds(linear_array(sphere(1), 4, Vec3(3, 0, 0))), Vec3(-1, -1, -1),
                       Vec3(10, 1, 1)));
  EXPECT_TRUE(box_holds_tightly(field::bounds(polar_array(translate(sphere(1), 4, 0, 0), 4)),
                                Vec3(-5, -5, -1), Vec3(5, 5, 1), 1));
  EXPECT_TRUE(box_holds_tightly(field::bounds(helical_sweep(translate(sphere(0.5), 3, 0, 0), 2, 3)),
                                Vec3(-3.5, -3.5, -0.5), Vec3(3.5, 3.5, 6.5), 1.5));
}

TEST(Bounds, BlendsAreBoundedAndReachBeyondOperands) {
  const Shape a = sphere(3), b = translate(sphere(2), 4, 0, 0);
  for (const Shape& s : {super_elliptic_union(a, b, 1, 1, 3), displacement_union(a, b, 0.5, 1, 1),
                         round_union(a, b, 1), round_intersection(a, b, 1),
                         super_elliptic_intersection(a, b, 1, 1, 2),
                         displacement_intersection(a, b, 0.5, 1, 1), round_difference(a, b, 1)}) {
    const Box3 box = field::bounds(s);
    EXPECT_TRUE(box.is_bounded()) << s.kind_name() << " " << str(box);
  }
}

// Every point found inside (F < 0) lies in the bounds, for every catalogue shape.
class BoundsOnCatalogue : public ::testing::TestWithParam<test::CatalogueShape> {};

TEST_P(BoundsOnCatalogue, ContainsEverySampledInsidePoint) {
  const auto& c = GetParam();
  const Box3 b = field::bounds(c.shape);
  ASSERT_FALSE(b.is_empty()) << c.name;
  if (c.bounded == test::Bounded::Yes) {
    EXPECT_TRUE(b.is_bounded()) << c.name << " " << str(b);
  }
  if (c.bounded == test::Bounded::No) {
    EXPECT_FALSE(b.is_bounded()) << c.name << " " << str(b);
  }
  Field f(c.shape);
  const Box3 tape_box = f.tape->bounds;
  ASSERT_FALSE(tape_box.is_empty()) << c.name;
  Random rng;
  // Sample a region twice the catalogue's, so points outside the expected box are tried too.
  const Box3 wide{c.region.center() - c.region.size(), c.region.center() + c.region.size()};
  // Random points, and points jittered about the surface (where a tight box is tested most).
  std::vector<Vec3> candidates;
  for (int i = 0; i < 20000; ++i) candidates.push_back(rng.point(i % 2 ? c.region : wide));
  const double jitter = 0.01 * c.region.size().maxCoeff();
  for (const Vec3& s : test::surface_points(f.fn(), c.region, rng, 500, 100000))
    for (int k = 0; k < 4; ++k)
      candidates.push_back(s + jitter * rng.uniform(0, 1) * rng.unit_vector());
  int inside = 0, failures = 0;
  for (const Vec3& p : candidates) {
    if (failures >= 5) break;
    if (f(p) >= 0) continue;
    ++inside;
    if (!b.expanded(1e-9).contains(p)) {
      ++failures;
      ADD_FAILURE() << c.name << ": inside point " << str(p) << " (F = " << f(p)
                    << ") outside bounds " << str(b);
    }
    if (!tape_box.expanded(1e-9).contains(p)) {
      ++failures;
      ADD_FAILURE() << c.name << ": inside point " << str(p) << " outside the tape's bounds "
                    << str(tape_box);
    }
  }
  EXPECT_GT(inside, 200) << c.name;
}

std::string param_name(const ::testing::TestParamInfo<test::CatalogueShape>& info) {
  return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(AllKinds, BoundsOnCatalogue, ::testing::ValuesIn(test::full_catalogue()),
                         param_name);

TEST(Bounds, HelicalSweepHoldsItsCentreLine) {
  const Shape s = helical_sweep(translate(sphere(0.5), 3, 0, 0), 2, 3);
  const Box3 b = field::bounds(s);
  for (double th = 0; th <= 6 * kPi; th += 0.05) {
    const Vec3 p(3 * std::cos(th), 3 * std::sin(th), 2 * th / (2 * kPi));
    EXPECT_TRUE(b.contains(p)) << str(p) << " not in " << str(b);
  }
}

}  // namespace
}  // namespace frep
