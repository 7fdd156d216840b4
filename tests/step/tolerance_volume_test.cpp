// SPDX-License-Identifier: MIT
// Issue 15's volume target: the 6204 bearing meshed at 0.01 mm holds its exact volume within
// 0.05 %, body by body. The exact volumes come from the bodies' exact BReps (OCCT's integration
// of the races' revolved profiles and the balls' spheres), a method that shares nothing with
// the mesher.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "frep/exchange/brep.hpp"
#include "frep/mesh/mass_properties.hpp"
#include "frep/mesh/tolerance.hpp"
#include "frep/mesh/validate.hpp"
#include "frep/model/shape.hpp"
#include "frep/parts/part.hpp"

namespace frep {
namespace {

TEST(ToleranceVolume, BearingBodiesWithinFiveHundredthsOfAPercentAtAHundredth) {
  const std::vector<parts::Body> bodies = parts::build(*parts::find_part("ball_bearing"), {});
  exchange::BrepOptions exact;
  exact.mode = exchange::BrepMode::Exact;
  const std::vector<exchange::BrepBody> breps = exchange::to_brep(bodies, exact);
  ASSERT_EQ(breps.size(), bodies.size());
  bool ball_done = false;  // the balls are one shape moved: one is enough
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const bool ball = bodies[i].name.rfind("ball_", 0) == 0;
    if (ball && ball_done) continue;
    ball_done = ball_done || ball;
    SCOPED_TRACE(bodies[i].name);
    mesh::MeshOptions o;
    o.threads = 2;
    const mesh::TriMesh m = mesh::mesh_to_tolerance(bodies[i].shape, 0.01, o);
    EXPECT_TRUE(mesh::validate(m).valid());
    EXPECT_NEAR(mesh::mass_properties(m).volume / breps[i].volume, 1, 5e-4);
  }
}

}  // namespace
}  // namespace frep
