// SPDX-License-Identifier: MIT
// Blends: documented formulas, reduction to the sharp operation far away, measured fillet radii.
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

double pos(double s) {
  return std::max(s, 0.0);
}
double r_or(double a, double b) {
  return a + b - std::sqrt(a * a + b * b);
}
double r_and(double a, double b) {
  return a + b + std::sqrt(a * a + b * b);
}

// Two overlapping operands with non-trivial fields, and random points around them.
class BlendFormulas : public ::testing::Test {
 protected:
  Shape a = sphere(3);
  Shape b = translate(rotate(box(2, 3, 4), Vec3(0, 1, 1), 25), 3.5, 0.5, 0);
  Field fa{a}, fb{b};
  Random rng;

  template <class Formula>
  void expect_formula(const Shape& blend, Formula&& formula, const char* name) {
    Field h(blend);
    for (int i = 0; i < 1000; ++i) {
      const Vec3 p = rng.point(test::cube_region(7));
      const double F1 = fa(p), F2 = fb(p);
      const double expected = formula(F1, F2);
      EXPECT_NEAR(h(p), expected, 1e-9 * (1 + std::abs(expected)))
          << name << " at " << str(p) << " (F1 = " << F1 << ", F2 = " << F2 << ")";
    }
  }
};

TEST_F(BlendFormulas, SuperEllipticUnion) {
  const double d1 = 1.5, d2 = 0.75, t = 2.5;
  expect_formula(
      super_elliptic_union(a, b, d1, d2, t),
      [&](double F1, double F2) {
        return 1 - std::pow(pos(1 - F1 / d1), t) - std::pow(pos(1 - F2 / d2), t);
      },
      "super_elliptic_union");
}

TEST_F(BlendFormulas, SuperEllipticIntersection) {
  const double d1 = 0.5, d2 = 1.25, t = 3;
  expect_formula(
      super_elliptic_intersection(a, b, d1, d2, t),
      [&](double F1, double F2) {
        return std::pow(pos(1 + F1 / d1), t) + std::pow(pos(1 + F2 / d2), t) - 1;
      },
      "super_elliptic_intersection");
}

TEST_F(BlendFormulas, DisplacementUnion) {
  const double a0 = 0.6, a1 = 1, a2 = 2;
  expect_formula(
      displacement_union(a, b, a0, a1, a2),
      [&](double F1, double F2) {
        return r_or(F1, F2) - a0 / (1 + (F1 / a1) * (F1 / a1) + (F2 / a2) * (F2 / a2));
      },
      "displacement_union");
}

TEST_F(BlendFormulas, DisplacementIntersection) {
  const double a0 = -0.4, a1 = 1.5, a2 = 0.5;
  expect_formula(
      displacement_intersection(a, b, a0, a1, a2),
      [&](double F1, double F2) {
        return r_and(F1, F2) - a0 / (1 + (F1 / a1) * (F1 / a1) + (F2 / a2) * (F2 / a2));
      },
      "displacement_intersection");
}

TEST_F(BlendFormulas, RoundUnion) {
  const double r = 1.2;
  expect_formula(
      round_union(a, b, r),
      [&](double F1, double F2) {
        return std::max(r, std::min(F1, F2)) - std::hypot(pos(r - F1), pos(r - F2));
      },
      "round_union");
}

TEST_F(BlendFormulas, RoundIntersection) {
  const double r = 0.8;
  expect_formula(
      round_intersection(a, b, r),
      [&](double F1, double F2) {
        return std::min(-r, std::max(F1, F2)) + std::hypot(pos(r + F1), pos(r + F2));
      },
      "round_intersection");
}

TEST_F(BlendFormulas, RoundDifference) {
  const double r = 0.8;
  expect_formula(
      round_difference(a, b, r),
      [&](double F1, double F2) {
        return std::min(-r, std::max(F1, -F2)) + std::hypot(pos(r + F1), pos(r - F2));
      },
      "round_difference");
}

// ---------------------------------------------------------------------------------------------
// Far from the blend zone every blend is the sharp operation.

TEST(Blends, RoundBlendsEqualSharpBeyondRadius) {
  const Shape a = sphere(3), b = translate(sphere(2), 4, 0, 0);
  const double r = 1;
  Field fa(a), fb(b), ru(round_union(a, b, r)), ri(round_intersection(a, b, r)),
      rd(round_difference(a, b, r));
  Random rng;
  int n_union = 0, n_inter = 0, n_diff = 0;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 p = rng.point(test::cube_region(7));
    const double F1 = fa(p), F2 = fb(p);
    if (F1 >= r || F2 >= r) {
      ++n_union;
      EXPECT_NEAR(ru(p), std::min(F1, F2), 1e-12) << str(p);
    }
    if (F1 <= -r || F2 <= -r) {
      ++n_inter;
      EXPECT_NEAR(ri(p), std::max(F1, F2), 1e-12) << str(p);
    }
    if (F1 <= -r || -F2 <= -r) {
      ++n_diff;
      EXPECT_NEAR(rd(p), std::max(F1, -F2), 1e-12) << str(p);
    }
    // Everywhere: material is added only outside both (union) / removed only inside both.
    if (std::min(F1, F2) < 0) {
      EXPECT_LT(ru(p), 0) << str(p);
    }
    if (std::max(F1, F2) > 0) {
      EXPECT_GT(ri(p), 0) << str(p);
    }
  }
  EXPECT_GT(n_union, 500);
  EXPECT_GT(n_inter, 50);
  EXPECT_GT(n_diff, 50);
}

TEST(Blends, SuperEllipticEqualsSharpSignBeyondReach) {
  const Shape a = sphere(3), b = translate(sphere(2), 4, 0, 0);
  const double d1 = 1, d2 = 0.5;
  Field fa(a), fb(b), su(super_elliptic_union(a, b, d1, d2, 2)),
      si(super_elliptic_intersection(a, b, d1, d2, 2));
  Random rng;
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p = rng.point(test::cube_region(8));
    const double F1 = fa(p), F2 = fb(p);
    if (std::abs(F1) < 1e-9 || std::abs(F2) < 1e-9) continue;
    if (F2 >= d2) {
      ++checked;
      EXPECT_EQ(su(p) < 0, F1 < 0) << str(p);
    }
    if (F1 >= d1) {
      EXPECT_EQ(su(p) < 0, F2 < 0) << str(p);
    }
    if (F2 <= -d2) {
      EXPECT_EQ(si(p) > 0, F1 > 0) << str(p);
    }
    if (F1 <= -d1) {
      EXPECT_EQ(si(p) > 0, F2 > 0) << str(p);
    }
    if (F1 >= d1 && F2 >= d2) {
      EXPECT_GT(su(p), 0) << str(p);
    }
    if (F1 <= -d1 && F2 <= -d2) {
      EXPECT_LT(si(p), 0) << str(p);
    }
    if (std::min(F1, F2) < 0) {
      EXPECT_LT(su(p), 0) << str(p);
    }
    if (std::max(F1, F2) > 0) {
      EXPECT_GT(si(p), 0) << str(p);
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(Blends, DisplacementConvergesToSharpFarFromEdge) {
  // Union of {x <= 0} and {y <= 0}: far out along the face y = 0 (large x) the blended surface
  // approaches y = 0 as the displacement a0 / (1 + (x/a1)²) fades.
  const double a0 = 1, a1 = 1, a2 = 1;
  Field h(displacement_union(half_space({1, 0, 0}, 0), half_space({0, 1, 0}, 0), a0, a1, a2));
  double previous = 1e9;
  for (double x : {10.0, 30.0, 100.0, 1000.0}) {
    const double y0 = test::bisect_ray(h.fn(), Vec3(x, 0, 0), Vec3(0, 1, 0), -1, 1);
    EXPECT_LT(std::abs(y0), 2 * a0 / (1 + x * x / (a1 * a1))) << "x = " << x;
    EXPECT_LT(std::abs(y0), previous);
    previous = std::abs(y0);
  }
  // And it adds material near the edge: the corner of the gap is filled.
  EXPECT_LT(h(0.1, 0.1, 0), 0);
  Field sharp(unite(half_space({1, 0, 0}, 0), half_space({0, 1, 0}, 0)));
  EXPECT_GT(sharp(0.1, 0.1, 0), 0);
}

TEST(Blends, DisplacementSignsFollowSharpFarAway) {
  const Shape a = sphere(3), b = translate(sphere(2), 4, 0, 0);
  Field fa(a), fb(b), du(displacement_union(a, b, 0.5, 0.5, 0.5)),
      di(displacement_intersection(a, b, 0.5, 0.5, 0.5));
  Random rng;
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p = rng.point(test::cube_region(8));
    const double F1 = fa(p), F2 = fb(p);
    // Far from both surfaces the displacement is below 0.5 / (1 + 16 + 16), under 0.02.
    if (std::abs(F1) < 2 || std::abs(F2) < 2) continue;
    ++checked;
    EXPECT_EQ(du(p) < 0, std::min(F1, F2) < 0) << str(p);
    EXPECT_EQ(di(p) < 0, std::max(F1, F2) < 0) << str(p);
  }
  EXPECT_GT(checked, 300);
}

// ---------------------------------------------------------------------------------------------
// The constant-radius round leaves a circular fillet of radius r: measured.

// Solid = complement of the wedge of opening `alpha_deg` between the polar angles 0 and alpha,
// as the union of {y <= 0} and the half-space bounded by the line at angle alpha.
struct Wedge {
  double alpha;  // radians
  Vec3 n1() const { return {0, 1, 0}; }
  Vec3 n2() const { return {std::sin(alpha), -std::cos(alpha), 0}; }
  // Fillet centre: on the bisector, r away from both faces.
  Vec3 centre(double r) const {
    const double d = r / std::sin(alpha / 2);
    return {d * std::cos(alpha / 2), d * std::sin(alpha / 2), 0};
  }
};

TEST(RoundUnion, FilletOnPerpendicularPlanesHasRadius) {
  const double r = 2;
  Field f(round_union(half_space({1, 0, 0}, 0), half_space({0, 1, 0}, 0), r));
  // Along the diagonal x = y = t the surface is at t = r (1 - 1/√2).
  const double t = test::bisect_ray(f.fn(), Vec3(0, 0, 0), Vec3(1, 1, 0), -1, r);
  EXPECT_NEAR(t, r * (1 - 1 / std::sqrt(2.0)), 1e-9);
  // Rays from the fillet centre (r, r, z) towards the edge meet the surface r away.
  for (double z : {0.0, 3.7, -12.0}) {
    const Vec3 c(r, r, z);
    EXPECT_GT(f(c), 0);
    for (double deg = 185; deg < 270; deg += 5) {
      const Vec3 dir(std::cos(deg * kPi / 180), std::sin(deg * kPi / 180), 0);
      const double s = test::bisect_ray(f.fn(), c, dir, 0, 3 * r);
      EXPECT_NEAR(s, r, 1e-9) << "direction " << deg << " deg, z = " << z;
    }
  }
  // Beyond the tangent points the faces are the planes themselves.
  EXPECT_NEAR(f(0, 5, 0), 0, 1e-12);
  EXPECT_NEAR(f(5, 0, 0), 0, 1e-12);
  EXPECT_NEAR(f(-1, 7, 0), -1, 1e-12);
}

TEST(RoundIntersection, FilletOnConvexEdgeHasRadius) {
  const double r = 2;
  Field f(round_intersection(half_space({1, 0, 0}, 0), half_space({0, 1, 0}, 0), r));
  const double t = test::bisect_ray(f.fn(), Vec3(0, 0, 0), Vec3(1, 1, 0), -2 * r, 1);
  EXPECT_NEAR(t, -r * (1 - 1 / std::sqrt(2.0)), 1e-9);
  const Vec3 c(-r, -r, 1.5);
  EXPECT_LT(f(c), 0);
  for (double deg = 5; deg < 90; deg += 5) {
    const Vec3 dir(std::cos(deg * kPi / 180), std::sin(deg * kPi / 180), 0);
    const double s = test::bisect_ray(f.fn(), c, dir, 0, 3 * r);
    EXPECT_NEAR(s, r, 1e-9) << "direction " << deg << " deg";
  }
  EXPECT_NEAR(f(0, -5, 0), 0, 1e-12);
  EXPECT_NEAR(f(-5, 0, 0), 0, 1e-12);
}

TEST(RoundDifference, FilletOnConvexEdgeHasRadius) {
  // {y <= 0} minus {x >= 0} leaves the quadrant x, y <= 0 with its edge rounded.
  const double r = 1.5;
  Field f(round_difference(half_space({0, 1, 0}, 0), half_space({-1, 0, 0}, 0), r));
  const Vec3 c(-r, -r, 0);
  for (double deg = 5; deg < 90; deg += 5) {
    const Vec3 dir(std::cos(deg * kPi / 180), std::sin(deg * kPi / 180), 0);
    EXPECT_NEAR(test::bisect_ray(f.fn(), c, dir, 0, 3 * r), r, 1e-9) << deg << " deg";
  }
}

// blends.hpp: at other angles than 90° "the fillet still meets both faces tangentially but is
// not a circular arc". Measured on each face of the wedge: the fillet leaves the face where
// the other operand reaches r, beyond that point the surface is the plane itself, before it
// the surface has moved off the plane, and at the junction its normal is the face's.
void check_fillet_meets_faces_tangentially(const Wedge& w, double r, bool union_blend) {
  Field f(union_blend ? round_union(half_space(w.n1(), 0), half_space(w.n2(), 0), r)
                      : round_intersection(half_space(-w.n1(), 0), half_space(-w.n2(), 0), r));
  const double a = w.alpha;
  // Each face: its direction from the edge, and its normal pointing into the gap/wedge.
  const Vec3 along[2] = {Vec3(1, 0, 0), Vec3(std::cos(a), std::sin(a), 0)};
  const Vec3 into[2] = {w.n1(), w.n2()};
  const double junction = r / std::sin(a);  // where the other face's distance is r
  for (int face = 0; face < 2; ++face) {
    SCOPED_TRACE(::testing::Message() << "face " << face + 1);
    auto offset_at = [&](double t) {
      return test::bisect_ray(f.fn(), t * along[face], into[face], -0.5 * r, 0.5 * r);
    };
    for (double t : {junction + 1e-3, junction + 0.5, junction + 5}) {
      EXPECT_NEAR(offset_at(t), 0, 1e-12) << "t = " << t;
    }
    const double before = offset_at(junction - 0.2);
    EXPECT_GT(before, 1e-4) << "the fillet does not leave the face before the junction";
    const double near = offset_at(junction - 1e-3);
    EXPECT_GE(near, 0);
    EXPECT_LT(near, 1e-5) << "the fillet does not join the face continuously";
    const Vec3 p = (junction - 1e-3) * along[face] + near * into[face];
    const Vec3 n = f.gradient.eval(p).gradient.normalized();
    const Vec3 expected = union_blend ? into[face] : Vec3(-into[face]);
    EXPECT_LT((n - expected).norm(), 1e-2) << "normal " << str(n) << " at the junction";
  }
}

TEST(RoundUnion, FilletAtOtherAnglesMeetsFacesTangentially) {
  for (double deg : {60.0, 120.0, 90.0}) {
    SCOPED_TRACE(::testing::Message() << deg << " deg");
    check_fillet_meets_faces_tangentially(Wedge{deg * kPi / 180}, 1.5, true);
  }
  // And the corner of the gap is filled, which the sharp union leaves empty.
  const Wedge w{kPi / 3};
  Field f(round_union(half_space(w.n1(), 0), half_space(w.n2(), 0), 1.5));
  const Vec3 corner = 0.1 * Vec3(std::cos(kPi / 6), std::sin(kPi / 6), 0);
  EXPECT_LT(f(corner), 0);
}

TEST(RoundIntersection, FilletAtOtherAnglesMeetsFacesTangentially) {
  for (double deg : {60.0, 120.0, 90.0}) {
    SCOPED_TRACE(::testing::Message() << deg << " deg");
    check_fillet_meets_faces_tangentially(Wedge{deg * kPi / 180}, 1.5, false);
  }
  // And the edge of the wedge is cut away.
  const Wedge w{kPi / 3};
  Field f(round_intersection(half_space(-w.n1(), 0), half_space(-w.n2(), 0), 1.5));
  EXPECT_GT(f(0.1 * Vec3(std::cos(kPi / 6), std::sin(kPi / 6), 0)), 0);
}

}  // namespace
}  // namespace frep
