// SPDX-License-Identifier: MIT
// Every built-in sample, at three resolutions, meshes into a valid solid (exact CGAL checks:
// closed, manifold, outward, no self-intersection, no degenerate face).
#include <gtest/gtest.h>

#include <string>

#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/parts/part.hpp"
#include "frep/parts/samples.hpp"
#include "util/mesh_checks.hpp"

namespace {

using namespace frep;

class SampleAtResolution : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(SampleAtResolution, MeshesIntoAValidSolid) {
  const auto& [name, divisions] = GetParam();
  const parts::Sample* sample = parts::find_sample(name);
  ASSERT_NE(sample, nullptr);
  const model::Shape shape = sample->build();
  const Box3 b = field::bounds(shape);
  mesh::MeshOptions o;
  o.resolution = b.size().maxCoeff() / divisions;
  const mesh::TriMesh m = mesh::mesh_shape(shape, o);
  EXPECT_TRUE(test::is_valid_solid(m)) << name << " at resolution " << o.resolution;
}

std::vector<std::string> sample_names() {
  std::vector<std::string> out;
  for (const auto& s : parts::samples()) out.emplace_back(s.name);
  return out;
}

INSTANTIATE_TEST_SUITE_P(AllSamples, SampleAtResolution,
                         ::testing::Combine(::testing::ValuesIn(sample_names()),
                                            ::testing::Values(25, 60, 100)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" +
                                  std::to_string(std::get<1>(info.param));
                         });

// Every catalogue part with its default parameters, every body meshed on its own (as `frep
// export` does), at three resolutions: 100 divisions is the command line's default, where every
// body must mesh. At coarser cells a body thinner than a cell everywhere (the roller chain's
// plates, 1.6 mm thick in a 130 mm run) has no grid point inside: that must be the clear error
// saying so, never a broken mesh.
class PartAtResolution : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(PartAtResolution, EveryBodyMeshesIntoAValidSolid) {
  const auto& [name, divisions] = GetParam();
  const parts::Part* part = parts::find_part(name);
  ASSERT_NE(part, nullptr);
  for (const parts::Body& body : parts::build(*part)) {
    mesh::MeshOptions o;
    o.resolution = field::bounds(body.shape).size().maxCoeff() / divisions;
    try {
      EXPECT_TRUE(test::is_valid_solid(mesh::mesh_shape(body.shape, o)))
          << name << " body " << body.name << " at resolution " << o.resolution;
    } catch (const Error& e) {
      EXPECT_LT(divisions, 100) << name << " body " << body.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("thinner than the cells"), std::string::npos)
          << e.what();
    }
  }
}

std::vector<std::string> part_names() {
  std::vector<std::string> out;
  for (const auto& p : parts::catalogue()) out.emplace_back(p.name);
  return out;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, PartAtResolution,
                         ::testing::Combine(::testing::ValuesIn(part_names()),
                                            ::testing::Values(25, 60, 100)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" +
                                  std::to_string(std::get<1>(info.param));
                         });

// Cells larger than the 0.2 mm ball-race clearance still give a valid solid (the balls may
// then merge with the races, but the mesh never breaks).
TEST(SampleAtResolution, BearingWithCellsLargerThanItsGaps) {
  const model::Shape bearing = parts::find_sample("ball_bearing")->build();
  for (double h : {0.34, 1.0}) {
    mesh::MeshOptions o;
    o.resolution = h;
    EXPECT_TRUE(test::is_valid_solid(mesh::mesh_shape(bearing, o))) << "resolution " << h;
  }
}

}  // namespace
