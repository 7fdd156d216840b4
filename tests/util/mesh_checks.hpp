// SPDX-License-Identifier: MIT
// The one mesh check of the test suite: EXPECT_TRUE(test::is_valid_solid(mesh)) runs the exact
// CGAL-backed validate() and, on failure, prints what failed with its counts.
#pragma once

#include <gtest/gtest.h>

#include "frep/mesh/tri_mesh.hpp"
#include "frep/mesh/validate.hpp"

namespace frep::test {

/// Success when `m` bounds a solid: closed, manifold, outward, no self-intersection and no
/// degenerate triangle; otherwise a failure carrying MeshValidity::summary().
inline ::testing::AssertionResult is_valid_solid(const mesh::TriMesh& m) {
  const mesh::MeshValidity v = mesh::validate(m);
  if (v.valid()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << v.summary() << " (" << v.triangles << " triangles)";
}

}  // namespace frep::test
