// SPDX-License-Identifier: MIT
// GradientEvaluator: ∇F against central finite differences on every node kind, and known normals.
#include "frep/field/gradient_eval.hpp"

#include <gtest/gtest.h>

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

class GradientOnCatalogue : public ::testing::TestWithParam<test::CatalogueShape> {};

TEST_P(GradientOnCatalogue, MatchesFiniteDifferencesAwayFromKinks) {
  const auto& c = GetParam();
  Field f(c.shape);
  const test::ScalarField fn = f.fn();
  Random rng;
  constexpr int kPoints = 300;
  int compared = 0, failures = 0;
  for (int i = 0; i < kPoints && failures < 5; ++i) {
    const Vec3 p = rng.point(c.region);
    Vec3 fd;
    if (!test::smooth_fd_gradient(fn, p, fd)) continue;  // a kink or a step is near
    ++compared;
    const Vec3 g = f.gradient.eval(p).gradient;
    if ((g - fd).norm() > 1e-5 * (1 + fd.norm())) {
      ++failures;
      ADD_FAILURE() << c.name << " at " << str(p) << ": gradient " << str(g)
                    << " vs finite differences " << str(fd);
    }
  }
  // The check must not pass by skipping: most random points are away from kinks.
  EXPECT_GE(compared, kPoints / 2) << c.name;
}

std::string param_name(const ::testing::TestParamInfo<test::CatalogueShape>& info) {
  return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(AllKinds, GradientOnCatalogue, ::testing::ValuesIn(test::full_catalogue()),
                         param_name);

TEST(GradientEvaluator, SphereGradientIsRadial) {
  Field f(sphere(3));
  Random rng;
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = rng.point(test::cube_region(6));
    if (p.norm() < 1e-3) continue;
    const auto vg = f.gradient.eval(p);
    EXPECT_NEAR(vg.value, p.norm() - 3, 1e-12);
    EXPECT_LT((vg.gradient - p.normalized()).norm(), 1e-12) << str(p);
  }
}

TEST(GradientEvaluator, HalfSpaceGradientIsNormal) {
  const Vec3 n = Vec3(2, -1, 2) / 3.0;
  Field f(half_space(n, 0.7));
  Random rng;
  for (int i = 0; i < 50; ++i) {
    const Vec3 p = rng.point(test::cube_region(100));
    EXPECT_LT((f.gradient.eval(p).gradient - n).norm(), 1e-12) << str(p);
  }
}

TEST(GradientEvaluator, BoxAndCylinderFaceNormals) {
  Field b(box(2, 4, 6));
  EXPECT_LT((b.gradient.eval({0.9, 0, 0}).gradient - Vec3(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((b.gradient.eval({0, -1.95, 0.5}).gradient - Vec3(0, -1, 0)).norm(), 1e-12);
  EXPECT_LT((b.gradient.eval({0.1, 0.2, 4}).gradient - Vec3(0, 0, 1)).norm(), 1e-12);
  // Outside a corner the distance gradient points from the corner.
  EXPECT_LT((b.gradient.eval({2, 3, 4}).gradient - Vec3(1, 1, 1).normalized()).norm(), 1e-12);
  Field c(cylinder(2, 5));
  EXPECT_LT((c.gradient.eval({0, 3, 2.5}).gradient - Vec3(0, 1, 0)).norm(), 1e-12);
  EXPECT_LT((c.gradient.eval({0.3, 0.2, 5.5}).gradient - Vec3(0, 0, 1)).norm(), 1e-12);
  EXPECT_LT((c.gradient.eval({0.3, 0.2, -0.5}).gradient - Vec3(0, 0, -1)).norm(), 1e-12);
}

TEST(GradientEvaluator, SignedDistancesHaveUnitGradient) {
  const std::vector<test::CatalogueShape> sdfs = {
      {"sphere", sphere(3), test::cube_region(6)},
      {"box", box(2, 4, 6), test::cube_region(6)},
      {"cylinder", cylinder(2, 5), {Vec3(-4, -4, -2), Vec3(4, 4, 7)}},
      {"torus", torus(5, 1), {Vec3(-7, -7, -3), Vec3(7, 7, 3)}},
      {"half_space", half_space(Vec3(1, 1, 0).normalized(), 2), test::cube_region(6)},
      {"rotated_box", rotate(translate(box(2, 4, 6), 1, 0, 0), Vec3(1, 2, 3), 40),
       test::cube_region(6)},
      {"scaled_sphere", scale(sphere(1), 2.5), test::cube_region(6)},
      {"offset_box", offset(box(2, 2, 2), 1), test::cube_region(4)},
  };
  Random rng;
  for (const auto& c : sdfs) {
    Field f(c.shape);
    const test::ScalarField fn = f.fn();
    int checked = 0;
    for (int i = 0; i < 300; ++i) {
      const Vec3 p = rng.point(c.region);
      Vec3 fd;
      if (!test::smooth_fd_gradient(fn, p, fd)) continue;
      ++checked;
      EXPECT_NEAR(f.gradient.eval(p).gradient.norm(), 1, 1e-9) << c.name << " at " << str(p);
    }
    EXPECT_GT(checked, 100) << c.name;
  }
}

TEST(GradientEvaluator, UnionTakesActiveBranch) {
  Field f(unite(translate(sphere(1), 3, 0, 0), translate(sphere(2), -3, 0, 0)));
  // Nearer the first sphere: its gradient; nearer the second: the second's.
  const Vec3 p(3.5, 0.5, 0), q(-1, 1, 0);
  EXPECT_LT((f.gradient.eval(p).gradient - (p - Vec3(3, 0, 0)).normalized()).norm(), 1e-12);
  EXPECT_LT((f.gradient.eval(q).gradient - (q - Vec3(-3, 0, 0)).normalized()).norm(), 1e-12);
}

TEST(GradientEvaluator, KinksGiveOneBranchNotNaN) {
  using namespace model::vars;
  Field m(implicit(max(x, y)));
  const Vec3 g = m.gradient.eval({1, 1, 0}).gradient;
  EXPECT_TRUE(g.isApprox(Vec3(1, 0, 0)) || g.isApprox(Vec3(0, 1, 0))) << str(g);
  Field a(implicit(abs(x) + y));
  const Vec3 ga = a.gradient.eval({0, 0, 0}).gradient;
  EXPECT_FALSE(ga.hasNaN()) << str(ga);
  EXPECT_DOUBLE_EQ(ga.y(), 1);
  EXPECT_LE(std::abs(ga.x()), 1);
}

TEST(GradientEvaluator, ChainRuleThroughRotation) {
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Shape child = translate(box(2, 4, 6), 1, 0.5, 0);
  Field base(child), rotated(rotate(child, Vec3(1, 2, 3), 0.7 * 180 / std::numbers::pi));
  Random rng;
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = rng.point(test::cube_region(5));
    const auto a = base.gradient.eval(p);
    const auto b = rotated.gradient.eval(R * p);
    EXPECT_NEAR(b.value, a.value, 1e-9) << str(p);
    EXPECT_LT((b.gradient - R * a.gradient).norm(), 1e-9) << str(p);
  }
}

TEST(GradientEvaluator, FormulaDerivatives) {
  using namespace model::vars;
  // d/dx of each function, checked against its calculus derivative at x = 0.3.
  struct Case {
    Expr e;
    double derivative;
  };
  const double t = 0.3;
  const std::vector<Case> cases = {
      {sin(x), std::cos(t)},
      {cos(x), -std::sin(t)},
      {tan(x), 1 / (std::cos(t) * std::cos(t))},
      {exp(x), std::exp(t)},
      {log(x), 1 / t},
      {sqrt(x), 0.5 / std::sqrt(t)},
      {asin(x), 1 / std::sqrt(1 - t * t)},
      {acos(x), -1 / std::sqrt(1 - t * t)},
      {atan(x), 1 / (1 + t * t)},
      {square(x), 2 * t},
      {pow(x, 3), 3 * t * t},
      {pow(2, x), std::log(2.0) * std::pow(2.0, t)},
      {atan2(x, Expr(2)), 2 / (4 + t * t)},
      {atan2(Expr(2), x), -2 / (4 + t * t)},
      {x / (1 + x), 1 / ((1 + t) * (1 + t))},
      {mod(x, 0.25), 1},
      {floor(x) + x, 1},
      {-x, -1},
      {abs(x), 1},
  };
  for (const auto& c : cases) {
    Field f(implicit(c.e + 0 * y));
    const auto vg = f.gradient.eval({t, 0.5, -0.5});
    EXPECT_NEAR(vg.gradient.x(), c.derivative, 1e-12 * (1 + std::abs(c.derivative)))
        << to_string(c.e);
    EXPECT_NEAR(vg.gradient.y(), 0, 1e-12) << to_string(c.e);
    EXPECT_NEAR(vg.gradient.z(), 0, 1e-12) << to_string(c.e);
  }
}

// eval(tape, p) with a tape specialised to a box gives the full tape's value and gradient in
// that box (the sharpening pass probes normals so), while being shorter.
TEST(GradientEvaluator, SpecialisedTapeAgreesInItsBox) {
  const Shape s = unite(subtract(box(10, 10, 10), translate(sphere(3), 5, 5, 5)),
                        translate(cylinder(2, 8), 20, 0, 0));
  const auto tape = field::compile(s);
  field::GradientEvaluator grad(tape);
  field::IntervalEvaluator ie;
  field::Tape local;
  const Box3 cell{Vec3(4.4, 4.4, 1.9), Vec3(4.6, 4.6, 2.1)};  // near the sphere's bottom
  ie.eval(*tape, cell);
  ASSERT_TRUE(ie.specialize(local));
  EXPECT_LT(local.size(), tape->size());
  Random rng;
  for (int i = 0; i < 50; ++i) {
    const Vec3 p = rng.point(cell);
    const field::ValueGradient full = grad.eval(p), special = grad.eval(local, p);
    EXPECT_NEAR(special.value, full.value, 1e-12) << str(p);
    EXPECT_LT((special.gradient - full.gradient).norm(), 1e-12) << str(p);
  }
}

}  // namespace
}  // namespace frep
