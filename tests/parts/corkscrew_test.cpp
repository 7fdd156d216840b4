// SPDX-License-Identifier: MIT
// Part corkscrew: the helix below the shaft, the handle across its top, a valid mesh.
#include <gtest/gtest.h>

#include "frep/mesh/tri_mesh.hpp"
#include "util/mesh_checks.hpp"
#include "util/parts.hpp"

namespace frep::parts {
namespace {

TEST(corkscrew, HelixShaftAndHandleHaveTheirLengths) {
  const auto b = test::build_part("corkscrew", {{"helix_length", 30}, {"handle_length", 40}});
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b.front().material->name, "stainless_steel");
  const mesh::TriMesh m = test::mesh_of(b.front().shape);
  EXPECT_TRUE(test::is_valid_solid(m));
  const Box3 box = mesh::bounding_box(m);
  EXPECT_NEAR(box.lo.z(), -30, 1.0);     // the helix's tip, thickness aside
  EXPECT_NEAR(box.size().x(), 40, 0.5);  // the handle lies along x
  test::Probe f(b.front().shape);
  EXPECT_LT(f(0, 0, 9), 0);                    // the shaft
  EXPECT_GT(f(1.3, 0, 9), 0);                  // of radius 1.2
  EXPECT_LT(f(18, 0, 18 + 2 * 40 / 24.0), 0);  // the handle's bar
}

TEST(corkscrew, DefaultMeshesIntoAValidSolid) {
  EXPECT_TRUE(test::is_valid_solid(test::mesh_of(test::build_part("corkscrew").front().shape)));
}

}  // namespace
}  // namespace frep::parts
