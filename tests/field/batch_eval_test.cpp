// SPDX-License-Identifier: MIT
// BatchEvaluator: the register program gives the point evaluator's numbers bit for bit, reuses
// registers, runs any tape through set_tape(), and copies and aliases safely.
#include "frep/field/batch_eval.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "frep/field.hpp"
#include "frep/model.hpp"
#include "frep/parts/samples.hpp"
#include "util/field_checks.hpp"
#include "util/shapes.hpp"

namespace frep {
namespace {

using test::Random;

struct Points {
  std::vector<double> x, y, z;
};

Points random_points(Random& rng, const Box3& region, std::size_t n) {
  Points p;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 v = rng.point(region);
    p.x.push_back(v.x());
    p.y.push_back(v.y());
    p.z.push_back(v.z());
  }
  return p;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b) ||
         (std::isnan(a) && std::isnan(b));
}

TEST(BatchEvaluator, GivesThePointEvaluatorsNumbersBitForBit) {
  Random rng;
  for (const auto& c : test::full_catalogue()) {
    const auto tape = field::compile(c.shape);
    field::PointEvaluator pe(tape);
    field::BatchEvaluator be(tape);
    // Odd lengths cross the block boundary; points on a grid repeat arguments of library calls
    // (the batch evaluator reuses those results).
    Points p = random_points(rng, c.region, 611);
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 9; ++j) {
        p.x.push_back(c.region.lo.x() + 0.3 * i);
        p.y.push_back(c.region.lo.y() + 0.3 * j);
        p.z.push_back(0.1);
      }
    std::vector<double> out(p.x.size());
    be.eval(p.x, p.y, p.z, out);
    int bad = 0;
    for (std::size_t i = 0; i < out.size() && bad < 3; ++i) {
      const double v = pe.eval(p.x[i], p.y[i], p.z[i]);
      if (!same_bits(v, out[i])) {
        ++bad;
        ADD_FAILURE() << c.name << ": batch " << out[i] << " vs point " << v << " at (" << p.x[i]
                      << ", " << p.y[i] << ", " << p.z[i] << ")";
      }
    }
  }
}

TEST(BatchEvaluator, ReusesRegistersOfDeadValues) {
  // The bearing's 106 instructions hold far fewer live values at once.
  const auto tape = field::compile(parts::find_sample("ball_bearing")->build());
  field::BatchEvaluator be(tape);
  EXPECT_GT(be.registers(), 0u);
  EXPECT_LT(2 * be.registers(), tape->size());
}

TEST(BatchEvaluator, RunsAnyTapeThroughSetTape) {
  const auto a = field::compile(model::sphere(2));
  const auto b = field::compile(model::box(2, 4, 6));
  field::BatchEvaluator be;
  std::vector<double> x{0, 3}, y{0, 0}, z{0, 0}, out(2);
  be.eval(*a, x, y, z, out);
  EXPECT_DOUBLE_EQ(out[0], -2);
  EXPECT_DOUBLE_EQ(out[1], 1);
  be.set_tape(*b);
  be.eval(x, y, z, out);
  EXPECT_DOUBLE_EQ(out[0], -1);  // half the smallest side
  EXPECT_DOUBLE_EQ(out[1], 2);
  EXPECT_EQ(&be.tape(), b.get());
}

TEST(BatchEvaluator, CopyEvaluatesWithItsOwnRegisters) {
  const auto tape = field::compile(model::torus(5, 1));
  field::BatchEvaluator original(tape);
  field::BatchEvaluator copy = original;
  Random rng;
  Points p = random_points(rng, test::cube_region(7), 300);
  std::vector<double> a(300), b(300);
  original.eval(p.x, p.y, p.z, a);
  {
    field::BatchEvaluator other(field::compile(model::sphere(1)));
    copy = other;  // the copy now runs the sphere
  }
  copy.eval(p.x, p.y, p.z, b);
  field::PointEvaluator sphere(field::compile(model::sphere(1)));
  for (std::size_t i = 0; i < 300; ++i) {
    EXPECT_EQ(b[i], sphere.eval(p.x[i], p.y[i], p.z[i]));
    EXPECT_NE(a[i], b[i]);
  }
}

TEST(BatchEvaluator, OutputMayBeAnInput) {
  const auto tape = field::compile(model::sphere(1));
  field::BatchEvaluator be(tape);
  field::PointEvaluator pe(tape);
  Random rng;
  Points p = random_points(rng, test::cube_region(2), 700);
  const Points q = p;
  be.eval(p.x, p.y, p.z, p.x);
  for (std::size_t i = 0; i < 700; ++i) EXPECT_EQ(p.x[i], pe.eval(q.x[i], q.y[i], q.z[i]));
}

TEST(BatchEvaluator, OutputThatIsAnInputOrAConstant) {
  field::BatchEvaluator be;
  std::vector<double> x{1, 2, 3}, y{4, 5, 6}, z{7, 8, 9}, out(3);
  be.eval(*field::compile(model::vars::y), x, y, z, out);
  EXPECT_EQ(out, y);
  const auto constant = field::compile(model::Expr(2.5));
  be.eval(*constant, x, y, z, out);
  EXPECT_EQ(out, (std::vector<double>{2.5, 2.5, 2.5}));
}

}  // namespace
}  // namespace frep
