// SPDX-License-Identifier: MIT
// Specializer: tapes specialised to a box agree with the full tape at every point of the box
// (random boxes over the whole catalogue and the samples), and really shrink where they should.
#include "frep/field/specialize.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "frep/field.hpp"
#include "frep/model.hpp"
#include "frep/parts/samples.hpp"
#include "util/field_checks.hpp"
#include "util/shapes.hpp"

namespace frep {
namespace {

using namespace model;
using test::Random;
using test::str;

// The specialised tape must give the same number (a zero may change sign at a min/max tie: ==
// treats -0 and +0 as equal), and a NaN where the full tape gives one.
bool same_value(double full, double special) {
  return full == special || (std::isnan(full) && std::isnan(special));
}

bool has_op(const field::Tape& t, field::Op op) {
  for (const auto& in : t.code)
    if (in.op == op) return true;
  return false;
}

using Case = test::CatalogueShape;

// Compares full and specialised tapes at the corners, centre and random points of `box`, by the
// point and the batch evaluator. Returns the number of disagreements (reported, at most a few).
int compare_in_box(const field::Tape& full, const field::Tape& special, const Box3& box,
                   Random& rng, const std::string& what) {
  field::PointEvaluator pf(std::make_shared<field::Tape>(full));
  field::PointEvaluator ps(std::make_shared<field::Tape>(special));
  const std::vector<Vec3> pts = test::sample_box(box, rng, 40);
  std::vector<double> x, y, z, out(pts.size());
  for (const Vec3& p : pts) {
    x.push_back(p.x());
    y.push_back(p.y());
    z.push_back(p.z());
  }
  field::BatchEvaluator batch;
  batch.eval(special, x, y, z, out);
  int bad = 0;
  for (std::size_t i = 0; i < pts.size() && bad < 3; ++i) {
    const double v = pf.eval(pts[i]), s = ps.eval(pts[i]);
    if (!same_value(v, s) || !same_value(v, out[i])) {
      ++bad;
      ADD_FAILURE() << what << ": full " << v << " vs specialised " << s << " (batch " << out[i]
                    << ") at " << str(pts[i]) << " in " << str(box);
    }
  }
  return bad;
}

class SpecializeOnCatalogue : public ::testing::TestWithParam<Case> {};

TEST_P(SpecializeOnCatalogue, AgreesWithFullTapeInRandomBoxes) {
  const Case& c = GetParam();
  const auto tape = field::compile(c.shape);
  Random rng(test::kSeed + 17);
  field::IntervalEvaluator ie;
  field::Tape special, nested;
  const double size = c.region.size().maxCoeff();
  int failures = 0, shrunk = 0;
  for (int i = 0; i < 80 && failures < 3; ++i) {
    const Box3 box = rng.box(c.region, 1e-3 * size, 0.7 * size);
    const field::Interval full = ie.eval(*tape, box);
    ASSERT_TRUE(ie.specialize(special));
    if (special.size() < tape->size()) ++shrunk;
    failures += compare_in_box(*tape, special, box, rng, c.name);
    // The specialised tape's bounds over its box are no wider than the full tape's.
    const field::Interval narrow = ie.eval(special, box);
    EXPECT_GE(narrow.lo, full.lo) << c.name << " " << str(box);
    EXPECT_LE(narrow.hi, full.hi) << c.name << " " << str(box);
    // Specialising again inside a sub-box (as the mesher does while it descends) stays exact.
    const Vec3 half = 0.25 * box.size();
    const Vec3 centre = rng.point(Box3{box.lo + half, box.hi - half});
    const Box3 sub{centre - half, centre + half};
    ie.eval(special, sub);
    ASSERT_TRUE(ie.specialize(nested));
    EXPECT_LE(nested.size(), special.size()) << c.name;
    failures += compare_in_box(*tape, nested, sub, rng, c.name + " (nested)");
  }
  RecordProperty("shrunk", shrunk);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, SpecializeOnCatalogue,
                         ::testing::ValuesIn(test::catalogue_and_samples()),
                         [](const auto& info) { return info.param.name; });

TEST(Specializer, FoldedPolarArrayLosesItsTrigonometryInOneSector) {
  const Shape bearing = parts::find_sample("ball_bearing")->build();
  const auto tape = field::compile(bearing);
  ASSERT_TRUE(has_op(*tape, field::Op::Atan2));
  // Around one ball (15 balls on the pitch radius 16.75 mm, mid-plane z = 7): the copy index
  // is constant, so the rotation is a constant and atan2, round, sin and cos all go.
  for (int k = 0; k < 15; ++k) {
    const double a = 2 * std::numbers::pi * k / 15;
    const Vec3 c(16.75 * std::cos(a), 16.75 * std::sin(a), 7);
    const Box3 box{c - Vec3::Constant(1.5), c + Vec3::Constant(1.5)};
    const auto s = field::specialize(*tape, box);
    EXPECT_FALSE(has_op(*s, field::Op::Atan2)) << "ball " << k << "\n" << s->dump();
    EXPECT_FALSE(has_op(*s, field::Op::Sin)) << "ball " << k;
    EXPECT_FALSE(has_op(*s, field::Op::Cos)) << "ball " << k;
    EXPECT_LT(3 * s->size(), tape->size()) << "ball " << k << "\n" << s->dump();
    Random rng(test::kSeed + std::uint32_t(k));
    compare_in_box(*tape, *s, box, rng, "ball " + std::to_string(k));
  }
}

TEST(Specializer, UnionOfDistantSolidsKeepsOnlyTheNearOne) {
  const Shape near = translate(sphere(1), -5, 0, 0);
  const Shape far = translate(box(1, 2, 3), 5, 0, 0);
  const auto tape = field::compile(unite(near, far));
  const Box3 box{Vec3(-7, -2, -2), Vec3(-3, 2, 2)};
  const auto s = field::specialize(*tape, box);
  // Exactly the near sphere's live instructions remain: nothing of the box, no min.
  const auto alone = field::specialize(*field::compile(near), box);
  EXPECT_EQ(s->size(), alone->size()) << s->dump();
  EXPECT_FALSE(has_op(*s, field::Op::Min)) << s->dump();
  // A box between the two keeps both.
  const auto both = field::specialize(*tape, Box3{Vec3(-1, -1, -1), Vec3(1, 1, 1)});
  EXPECT_TRUE(has_op(*both, field::Op::Min));
}

TEST(Specializer, OutputCanBecomeAConstant) {
  using namespace model::vars;
  const auto tape = field::compile(max(x, 1.0) + 0 * y);
  const Box3 box{Vec3(-5, -1, -1), Vec3(-1, 1, 1)};
  const auto s = field::specialize(*tape, box);
  ASSERT_EQ(s->size(), 1u) << s->dump();
  EXPECT_EQ(s->code[s->output].op, field::Op::Const);
  EXPECT_EQ(s->code[s->output].imm, 1.0);
  // The batch evaluator runs a constant tape.
  std::vector<double> v{-4, -3, -2}, out(3, 0.0);
  field::BatchEvaluator batch;
  batch.eval(*s, v, v, v, out);
  for (double o : out) EXPECT_EQ(o, 1.0);
}

TEST(Specializer, AbsOfOneSignBecomesTheOperandOrItsNegation) {
  using namespace model::vars;
  const auto tape = field::compile(implicit(abs(x - 2) + y * y + z * z - 1));
  for (const Box3& box : {Box3{Vec3(3, -1, -1), Vec3(4, 1, 1)},      // x - 2 > 0
                          Box3{Vec3(-1, -1, -1), Vec3(1, 1, 1)}}) {  // x - 2 < 0
    const auto s = field::specialize(*tape, box);
    EXPECT_FALSE(has_op(*s, field::Op::Abs)) << s->dump();
    Random rng;
    compare_in_box(*tape, *s, box, rng, "abs " + str(box));
  }
}

TEST(Specializer, SqrtOfSquareIsAbsWhereItIsRewritten) {
  // The rewrite sqrt(x²) -> |x| relies on binary rounding to nearest: check it over the range
  // the header promises (|x| in [1e-150, 1e150]) at a million random doubles.
  Random rng;
  int bad = 0;
  for (int i = 0; i < 1000000 && bad < 3; ++i) {
    const double x = (rng.integer(0, 1) ? -1 : 1) * rng.log_uniform(1e-150, 1e150);
    if (std::sqrt(x * x) != std::abs(x)) {
      ++bad;
      ADD_FAILURE() << "sqrt(x²) != |x| at x = " << x;
    }
  }
  // And the specialised tape of a cylinder's exterior term really uses it.
  using namespace model::vars;
  const auto tape = field::compile(implicit(sqrt(square(max(x - 1, 0.0)) + square(max(y, 0.0)))));
  const auto s = field::specialize(*tape, Box3{Vec3(0, -3, -1), Vec3(3, -1, 1)});  // y < 0
  EXPECT_FALSE(has_op(*s, field::Op::Sqrt)) << s->dump();
  Random r2;
  compare_in_box(*tape, *s, Box3{Vec3(0, -3, -1), Vec3(3, -1, 1)}, r2, "sqrt(square)");
}

TEST(Specializer, DeclinesWhenTooLittleWouldGo) {
  const auto tape = field::compile(sphere(2));
  field::IntervalEvaluator ie;
  ie.eval(*tape, Box3{Vec3::Constant(-1), Vec3::Constant(1)});
  field::Tape out;
  out.code.push_back({field::Op::X, 0, 0, 0, 0});
  EXPECT_FALSE(ie.specialize(out, 0.5));  // a sphere has nothing to drop
  EXPECT_EQ(out.size(), 1u);              // untouched
  EXPECT_TRUE(ie.specialize(out, 1.0));
  EXPECT_EQ(out.size(), tape->size());
}

TEST(Specializer, NeedsAnEvaluatedTape) {
  field::IntervalEvaluator ie;
  field::Tape out;
  EXPECT_THROW(ie.specialize(out), Error);
  field::Specializer sp;
  const auto tape = field::compile(sphere(1));
  std::vector<field::Interval> too_few(1);
  EXPECT_THROW(sp.specialize(*tape, too_few, out), Error);
}

}  // namespace
}  // namespace frep
