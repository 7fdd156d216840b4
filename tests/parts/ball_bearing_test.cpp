// SPDX-License-Identifier: MIT
// Part ball_bearing: ISO 15 sizes, separate bodies with their materials, race and ball volumes
// against Pappus' theorem, valid meshes, and rejected balls that do not fit.
#include "frep/parts/ball_bearing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "frep/mesh/mass_properties.hpp"
#include "frep/mesh/tri_mesh.hpp"
#include "util/mesh_checks.hpp"
#include "util/parts.hpp"

namespace frep::parts {
namespace {

using test::body;
using test::build_part;
constexpr double kPi = std::numbers::pi;

// Area and centroid offset of the part of a disk of radius r beyond a chord at distance h from
// its centre (the groove's cross-section inside a race).
struct Segment {
  double area, centroid;
};
Segment segment(double r, double h) {
  const double area = r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h);
  return {area, 2 * std::pow(r * r - h * h, 1.5) / (3 * area)};
}

TEST(iso15_sizes, HoldTheTabulatedBoundaryDimensions) {
  const auto s6204 = find_iso15_size(6204);
  ASSERT_TRUE(s6204);
  EXPECT_EQ(s6204->d, 20);
  EXPECT_EQ(s6204->D, 47);
  EXPECT_EQ(s6204->B, 14);
  const auto s608 = find_iso15_size(608);
  ASSERT_TRUE(s608);
  EXPECT_EQ(s608->d, 8);
  EXPECT_EQ(s608->D, 22);
  EXPECT_EQ(s608->B, 7);
  // Every series 60, 62, 63 from bore 10 to 50 mm; the bore code is d / 5 from 04 on.
  for (int series : {6000, 6200, 6300})
    for (int code = 0; code <= 10; ++code) {
      const auto s = find_iso15_size(series + code);
      ASSERT_TRUE(s) << series + code;
      const double bores[] = {10, 12, 15, 17};
      EXPECT_EQ(s->d, code < 4 ? bores[code] : 5.0 * code) << s->trade_size;
      EXPECT_GT(s->D, s->d);
    }
  EXPECT_FALSE(find_iso15_size(6211));
}

TEST(ball_bearing, TradeSize6204HasItsBoreOutsideAndWidth) {
  const std::vector<Body> b = build_part("ball_bearing", {{"trade_size", 6204}});
  const mesh::TriMesh outer = test::mesh_of(body(b, "outer_race").shape, 0.2);
  const Box3 box = mesh::bounding_box(outer);
  EXPECT_NEAR(box.size().x(), 47, 0.02);
  EXPECT_NEAR(box.size().y(), 47, 0.02);
  EXPECT_NEAR(box.lo.z(), 0, 1e-3);
  EXPECT_NEAR(box.hi.z(), 14, 1e-3);
  // The bore: inside the inner race just beyond radius 10, outside just within it.
  test::Probe inner(body(b, "inner_race").shape);
  EXPECT_GT(inner(9.95, 0, 1), 0);
  EXPECT_LT(inner(10.05, 0, 1), 0);
  EXPECT_LT(inner(0, -10.05, 13), 0);
  // The union holds every body.
  test::Probe all(unite(b));
  EXPECT_LT(all(23.45, 0, 7), 0);
  EXPECT_GT(all(23.55, 0, 7), 0);
}

TEST(ball_bearing, BallsAreSeparateBodiesOnThePitchCircle) {
  const std::vector<Body> b = build_part("ball_bearing");
  const BallBearingGeometry g = ball_bearing_geometry(complete(*find_part("ball_bearing"), {}));
  // A real 6204 has 8 balls of 5/16" (7.94 mm): the derived count and size come out alike.
  EXPECT_EQ(g.balls, 8);
  EXPECT_NEAR(g.ball_diameter, 7.94, 0.2);
  ASSERT_EQ(b.size(), 2u + 8u);
  EXPECT_EQ(b[0].name, "outer_race");
  EXPECT_EQ(b[1].name, "inner_race");
  for (int i = 0; i < g.balls; ++i) {
    const Body& ball = b[std::size_t(2 + i)];
    EXPECT_EQ(ball.name, "ball_" + std::to_string(i + 1));
    ASSERT_TRUE(ball.material);
    EXPECT_EQ(ball.material->name, "bearing_steel");
    const double a = 2 * kPi * i / g.balls;
    test::Probe f(ball.shape);
    EXPECT_NEAR(f(g.pitch_radius * std::cos(a), g.pitch_radius * std::sin(a), 7),
                -g.ball_diameter / 2, 1e-9);
  }
  // A hybrid bearing: ceramic balls, steel races; a cage body of its own.
  const std::vector<Body> h = build_part("ball_bearing", {{"ball_material", 1}, {"cage", 1}});
  EXPECT_EQ(body(h, "ball_3").material->name, "silicon_nitride");
  EXPECT_EQ(body(h, "inner_race").material->name, "bearing_steel");
  EXPECT_EQ(body(h, "cage").material->name, "pom");
  EXPECT_EQ(body(build_part("ball_bearing", {{"cage", 2}}), "cage").material->name, "brass");
  EXPECT_EQ(build_part("ball_bearing", {{"balls", 11}}).size(), 13u);
}

TEST(ball_bearing, RaceAndBallVolumesMatchPappus) {
  const Values v = complete(*find_part("ball_bearing"), {{"trade_size", 6205}});
  const BallBearingGeometry g = ball_bearing_geometry(v);
  const std::vector<Body> b = build_part("ball_bearing", v);
  const double rg = g.groove_radius;
  const Segment so = segment(rg, g.outer_land - g.pitch_radius);
  const double outer = kPi * (g.D * g.D / 4 - g.outer_land * g.outer_land) * g.B -
                       2 * kPi * (g.pitch_radius + so.centroid) * so.area;
  const Segment si = segment(rg, g.pitch_radius - g.inner_land);
  const double inner = kPi * (g.inner_land * g.inner_land - g.d * g.d / 4) * g.B -
                       2 * kPi * (g.pitch_radius - si.centroid) * si.area;
  const double ball = 4.0 / 3 * kPi * std::pow(g.ball_diameter / 2, 3);
  const auto volume = [](const Body& x, double h) {
    return mesh::mass_properties(test::mesh_of(x.shape, h)).volume;
  };
  EXPECT_NEAR(volume(body(b, "outer_race"), 0.15), outer, 0.005 * outer);
  EXPECT_NEAR(volume(body(b, "inner_race"), 0.15), inner, 0.005 * inner);
  EXPECT_NEAR(volume(body(b, "ball_1"), 0.08), ball, 0.005 * ball);
}

TEST(ball_bearing, EveryBodyMeshesIntoAValidSolid) {
  for (const Body& b : build_part("ball_bearing", {{"trade_size", 608}, {"cage", 1}})) {
    SCOPED_TRACE(b.name);
    EXPECT_TRUE(test::is_valid_solid(test::mesh_of(b.shape)));
  }
}

TEST(ball_bearing, RejectsABallThatDoesNotFitNamingTheRange) {
  // 6204: section (47 - 20) / 2 = 13.5, so at most 0.8 * 13.5 - 2 * 0.2 = 10.4.
  const std::string big = test::rejection([] {
    build_part("ball_bearing", {{"ball_diameter", 11}});
  });
  EXPECT_EQ(big.substr(0, big.find('|')), "ball_diameter");
  EXPECT_NE(big.find("ball_bearing: ball_diameter = 11 does not fit"), std::string::npos) << big;
  EXPECT_NE(big.find("valid: 0 (derived) or 0 < ball_diameter <= 10.4"), std::string::npos) << big;
  EXPECT_EQ(test::rejection([] {
              build_part("ball_bearing", {{"ball_diameter", 10.4}});
            }),
            "no error");
  const std::string many = test::rejection([] { build_part("ball_bearing", {{"balls", 40}}); });
  EXPECT_EQ(many.substr(0, many.find('|')), "balls");
  EXPECT_NE(many.find("balls = 40 do not fit on the pitch circle"), std::string::npos) << many;
  EXPECT_NE(many.find("valid: 0 (derived) or [3, 11]"), std::string::npos) << many;
  const std::string size = test::rejection([] {
    build_part("ball_bearing", {{"trade_size", 6211}});
  });
  EXPECT_NE(size.find("trade_size = 6211 is not in the ISO 15 table; valid: 0 or 623"),
            std::string::npos)
      << size;
  const std::string tight = test::rejection([] {
    build_part("ball_bearing", {{"trade_size", 0}, {"d", 20}, {"D", 22}});
  });
  EXPECT_NE(tight.find("D = 22 leaves no room for balls; valid: D >= d + 4 = 24"),
            std::string::npos)
      << tight;
}

}  // namespace
}  // namespace frep::parts
