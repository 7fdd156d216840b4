// SPDX-License-Identifier: MIT
// Part rivet: the paper's conical rivet by default (the sample), the three heads' dimensions
// and volumes, the smoothing blend at the joint, valid meshes, a rejected blend radius.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "frep/mesh/mass_properties.hpp"
#include "frep/mesh/tri_mesh.hpp"
#include "frep/parts/samples.hpp"
#include "util/mesh_checks.hpp"
#include "util/parts.hpp"

namespace frep::parts {
namespace {

using test::build_part;
constexpr double kPi = std::numbers::pi;

model::Shape rivet(const Values& v = {}) {
  return build_part("rivet", v).front().shape;
}

double volume(const model::Shape& s) {
  return mesh::mass_properties(test::mesh_of(s, 0.04)).volume;
}

TEST(rivet, DefaultIsThePapersConicalRivet) {
  EXPECT_TRUE(model::equal(rivet(), find_sample("rivet")->build()));
  const auto b = build_part("rivet");
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b.front().material->name, "steel");
}

TEST(rivet, HeadsHaveTheirDimensionsAndVolumes) {
  const double d = 4, L = 12, r = d / 2;
  const double shank = kPi * r * r * L;
  // Conical: frustum from radius d to d / 2 over 0.75 d.
  const double h0 = 0.75 * d;
  const double cone = kPi * h0 / 3 * (d * d + d * r + r * r);
  const model::Shape conical = rivet({{"smoothing", 0}});
  EXPECT_NEAR(volume(conical), shank + cone, 0.005 * (shank + cone));
  // Round: a spherical cap of base radius 0.875 d and height 0.6 d.
  const double a = 0.875 * d, k = 0.6 * d;
  const double cap = kPi * k * (3 * a * a + k * k) / 6;
  const model::Shape round = rivet({{"head", 1}, {"smoothing", 0}});
  EXPECT_NEAR(volume(round), shank + cap, 0.005 * (shank + cap));
  Box3 box = mesh::bounding_box(test::mesh_of(round, 0.04));
  EXPECT_NEAR(box.hi.z(), L + k, 0.01);
  EXPECT_NEAR(box.size().x(), 1.75 * d, 0.02);
  // Countersunk 90°: a frustum from d / 2 to d over d / 2.
  const double sunk = kPi * (d / 2) / 3 * (r * r + r * d + d * d);
  const model::Shape countersunk = rivet({{"head", 2}, {"smoothing", 0}});
  EXPECT_NEAR(volume(countersunk), shank + sunk, 0.005 * (shank + sunk));
  box = mesh::bounding_box(test::mesh_of(countersunk, 0.04));
  EXPECT_NEAR(box.hi.z(), L + d / 2, 0.01);
  EXPECT_NEAR(box.size().x(), 2 * d, 0.02);
  EXPECT_NEAR(box.lo.z(), 0, 0.01);
}

TEST(rivet, SmoothingFillsTheJointCorner) {
  // Just outside the shank, just under the head: the fillet's material.
  const Vec3 corner(2.05, 0, 11.95);
  test::Probe sharp(rivet({{"smoothing", 0}})), smooth(rivet({{"smoothing", 0.5}}));
  EXPECT_GT(sharp(corner), 0);
  EXPECT_LT(smooth(corner), 0);
  // Away from the joint the blend changes nothing.
  EXPECT_NEAR(sharp(2.5, 0, 6), smooth(2.5, 0, 6), 1e-12);
  EXPECT_GT(volume(rivet({{"smoothing", 0.5}})), volume(rivet({{"smoothing", 0}})));
}

TEST(rivet, EveryHeadMeshesIntoAValidSolid) {
  for (int head : {0, 1, 2}) {
    SCOPED_TRACE(head);
    EXPECT_TRUE(test::is_valid_solid(test::mesh_of(rivet({{"head", head}}))));
  }
}

TEST(rivet, RejectsASmoothingWiderThanTheJoint) {
  const std::string m = test::rejection([] { build_part("rivet", {{"smoothing", 1.5}}); });
  EXPECT_EQ(m,
            "smoothing|part rivet: smoothing = 1.5 is too large for d = 4; valid: 0 <= "
            "smoothing <= 0.25 d = 1");
}

}  // namespace
}  // namespace frep::parts
