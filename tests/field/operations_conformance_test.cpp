// SPDX-License-Identifier: MIT
// Modifiers, booleans, patterns and sweeps: their documented formulas over their operands'
// fields.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "frep/field.hpp"
#include "frep/model.hpp"
#include "reference_distances.hpp"
#include "util/field_checks.hpp"
#include "util/shapes.hpp"

namespace frep {
namespace {

using namespace model;
using test::box_sdf;
using test::Field;
using test::Random;
using test::str;
constexpr double kPi = std::numbers::pi;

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

}  // namespace
}  // namespace frep
