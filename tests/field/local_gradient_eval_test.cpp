// SPDX-License-Identifier: MIT
// LocalGradientEvaluator: per-cell specialised tapes give the full tape's values and gradients
// over the whole catalogue and the samples, and a body far from a cell is not evaluated there.
#include "frep/field/local_gradient_eval.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "frep/field.hpp"
#include "frep/model.hpp"
#include "frep/parts/part.hpp"
#include "util/field_checks.hpp"
#include "util/shapes.hpp"

namespace frep {
namespace {

using test::Random;
using test::str;

using Case = test::CatalogueShape;

class LocalGradientOnCatalogue : public ::testing::TestWithParam<Case> {};

// Points in runs along random segments (as a mesh's samples come, so cells are reused and
// crossed) and single random points: the value is the full tape's (a zero may change its sign
// at a min/max tie), the gradient the full tape's up to rounding (sqrt(x²) becomes |x|).
TEST_P(LocalGradientOnCatalogue, GivesTheFullTapesValuesAndGradients) {
  const Case& c = GetParam();
  const auto tape = field::compile(c.shape);
  field::GradientEvaluator full(tape);
  field::LocalGradientEvaluator local(tape, field::LocalGradientEvaluator::cell_for(c.region));
  Random rng(test::kSeed + 41);
  int bad = 0;
  for (int run = 0; run < 12 && bad < 3; ++run) {
    const Vec3 a = rng.point(c.region), b = rng.point(c.region);
    for (int i = 0; i <= 40 && bad < 3; ++i) {
      const Vec3 p = i < 40 ? Vec3(a + (b - a) * (i / 40.0)) : rng.point(c.region);
      const field::ValueGradient f = full.eval(p), l = local.eval(p);
      const bool same = f.value == l.value || (std::isnan(f.value) && std::isnan(l.value));
      const double tol = 1e-9 * (1 + f.gradient.norm());
      const bool close = (f.gradient - l.gradient).norm() <= tol || !f.gradient.allFinite();
      if (!same || !close) {
        ++bad;
        ADD_FAILURE() << c.name << " at " << str(p) << ": full " << f.value << " "
                      << str(f.gradient) << ", local " << l.value << " " << str(l.gradient);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, LocalGradientOnCatalogue,
                         ::testing::ValuesIn(test::catalogue_and_samples()),
                         [](const auto& info) { return info.param.name; });

// Wraps an external field and counts its point queries (not its interval bounds).
class CountingField final : public field::ExternalField {
 public:
  explicit CountingField(std::shared_ptr<const field::ExternalField> f) : f_(std::move(f)) {}
  double value(const Vec3& p) const override {
    ++points;
    return f_->value(p);
  }
  field::Interval interval(const Box3& b) const override { return f_->interval(b); }
  Vec3 gradient(const Vec3& p) const override {
    ++points;
    return f_->gradient(p);
  }
  std::pair<double, Vec3> value_and_gradient(const Vec3& p) const override {
    ++points;
    return f_->value_and_gradient(p);
  }
  Box3 bounds() const override { return f_->bounds(); }
  mutable std::atomic<int> points{0};

 private:
  std::shared_ptr<const field::ExternalField> f_;
};

// A thickened seashell (a tessellated surface: a closest-point search per query) united with a
// sphere 60 mm away: near the sphere the seashell's branch of the min is specialised away, so it is
// not asked at all, while the full tape asks it at every point.
TEST(LocalGradientEvaluator, DoesNotEvaluateAFarBody) {
  using namespace model;
  const Shape s = unite(parametric_seashell(2, 0.3), translate(sphere(4), 60, 0, 0));
  auto tape = std::make_shared<field::Tape>(*field::compile(s));
  ASSERT_EQ(tape->externals.size(), 1u);
  auto counting = std::make_shared<CountingField>(tape->externals[0]);
  tape->externals[0] = counting;
  field::LocalGradientEvaluator local(tape, 1.0);
  field::GradientEvaluator full(tape);
  Random rng(test::kSeed + 43);
  const Box3 near_sphere{Vec3(55, -5, -5), Vec3(65, 5, 5)};
  std::vector<Vec3> pts;
  for (int i = 0; i < 2000; ++i) pts.push_back(rng.point(near_sphere));
  for (const Vec3& p : pts) {
    const double want = (p - Vec3(60, 0, 0)).norm() - 4;
    EXPECT_NEAR(local.eval(p).value, want, 1e-9) << str(p);
  }
  EXPECT_EQ(counting->points.load(), 0);
  for (const Vec3& p : pts) full.eval(p);
  EXPECT_EQ(counting->points.load(), 2000);
}

// Cells of 5 um at random points of a bearing's box, each point in a new cell: the cache fills,
// starts again, and the values stay the full tape's before and after (a point asked twice: the
// second from its cell's cached tape, freed when the cache starts again).
TEST(LocalGradientEvaluator, KeepsTheFullTapesValuesWhenItsCacheStartsAgain) {
  const auto* part = parts::find_part("ball_bearing");
  ASSERT_NE(part, nullptr);
  std::vector<model::Shape> bodies;
  for (const auto& b : parts::build(*part, {})) bodies.push_back(b.shape);
  const model::Shape bearing = model::unite(bodies);
  const auto tape = field::compile(bearing);
  field::GradientEvaluator full(tape);
  field::LocalGradientEvaluator local(tape, 0.005);
  Random rng(test::kSeed + 47);
  const Box3 box = field::bounds(bearing);
  std::size_t peak = 0;
  int bad = 0, after = 0;
  for (int i = 0; i < 400000 && bad < 3 && after < 2000; ++i) {
    const Vec3 p = rng.point(box);
    const double want = full.eval(p).value;
    for (int k = 0; k < 2; ++k) {
      const double got = local.eval(p).value;
      if (!(got == want)) {
        ++bad;
        ADD_FAILURE() << "at " << str(p) << ": full " << want << ", local " << got;
      }
    }
    if (after > 0 || local.cached_instructions() < peak) ++after;
    peak = std::max(peak, local.cached_instructions());
  }
  EXPECT_GT(after, 0) << "the cache never started again (peak " << peak << ")";
}

TEST(LocalGradientEvaluator, RejectsABadCell) {
  const auto tape = field::compile(model::sphere(1));
  for (const double cell : {0.0, -1.0, std::nan("")}) {
    try {
      field::LocalGradientEvaluator local(tape, cell);
      ADD_FAILURE() << "cell " << cell << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidParameter);
      EXPECT_NE(std::string(e.what()).find("cell"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(field::LocalGradientEvaluator::cell_for(Box3::empty()), 1.0);
  EXPECT_EQ(field::LocalGradientEvaluator::cell_for(Box3{Vec3::Zero(), Vec3(64, 2, 1)}), 1.0);
}

}  // namespace
}  // namespace frep
