// SPDX-License-Identifier: MIT
// Tests of validate(): a good mesh passes; each kind of defect fails its own flag.
#include "frep/mesh/validate.hpp"

#include <gtest/gtest.h>

#include <string>

#include "frep/error.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/model.hpp"
#include "util/mesh_checks.hpp"
#include "util/meshes.hpp"

namespace frep::mesh {
namespace {

using test::add_box;
using test::box_mesh;

const TriMesh& sphere_mesh() {
  static const TriMesh m = [] {
    MeshOptions o;
    o.resolution = 0.5;
    return mesh_shape(model::sphere(5), o);
  }();
  return m;
}

TEST(validate, good_sphere_passes) {
  const MeshValidity v = validate(sphere_mesh());
  EXPECT_TRUE(v.valid()) << v.summary();
  EXPECT_TRUE(v.closed);
  EXPECT_TRUE(v.manifold);
  EXPECT_TRUE(v.edge_manifold);
  EXPECT_TRUE(v.vertex_manifold);
  EXPECT_TRUE(v.consistently_oriented);
  EXPECT_TRUE(v.outward_oriented);
  EXPECT_FALSE(v.self_intersecting);
  EXPECT_FALSE(v.has_degenerate_faces);
  EXPECT_EQ(v.triangles, sphere_mesh().triangles.size());
  EXPECT_EQ(v.summary(), "valid");
}

TEST(validate, box_passes) {
  const MeshValidity v = validate(box_mesh(Vec3(0, 0, 0), Vec3(1, 2, 3)));
  EXPECT_TRUE(v.valid()) << v.summary();
  EXPECT_TRUE(test::is_valid_solid(box_mesh(Vec3(0, 0, 0), Vec3(1, 2, 3))));
  TriMesh open = box_mesh(Vec3(0, 0, 0), Vec3(1, 2, 3));
  open.triangles.pop_back();
  const ::testing::AssertionResult r = test::is_valid_solid(open);
  EXPECT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("3 boundary edges"), std::string::npos) << r.message();
}

TEST(validate, flipped_triangle_fails_orientation) {
  TriMesh m = sphere_mesh();
  std::swap(m.triangles[10][1], m.triangles[10][2]);
  const MeshValidity v = validate(m);
  EXPECT_FALSE(v.valid());
  EXPECT_FALSE(v.consistently_oriented);
  EXPECT_FALSE(v.outward_oriented);
  EXPECT_EQ(v.misoriented_edges, 3u);
  // Still a closed 2-manifold without intersections: only the winding is wrong.
  EXPECT_TRUE(v.closed);
  EXPECT_TRUE(v.manifold);
  EXPECT_FALSE(v.self_intersecting);
  EXPECT_NE(v.summary().find("3 misoriented edges"), std::string::npos) << v.summary();
}

TEST(validate, inside_out_mesh_is_not_outward) {
  TriMesh m = sphere_mesh();
  for (Triangle& t : m.triangles) std::swap(t[1], t[2]);
  const MeshValidity v = validate(m);
  EXPECT_TRUE(v.consistently_oriented);
  EXPECT_FALSE(v.outward_oriented);
  EXPECT_FALSE(v.valid());
}

TEST(validate, hole_fails_closed) {
  TriMesh m = sphere_mesh();
  m.triangles.erase(m.triangles.begin() + 7);
  const MeshValidity v = validate(m);
  EXPECT_FALSE(v.closed);
  EXPECT_EQ(v.boundary_edges, 3u);
  EXPECT_FALSE(v.valid());
  EXPECT_TRUE(v.manifold);  // a disc's rim is still manifold
  EXPECT_FALSE(v.self_intersecting);
}

TEST(validate, duplicated_face_fails_manifold) {
  TriMesh m = sphere_mesh();
  m.triangles.push_back(m.triangles[3]);
  const MeshValidity v = validate(m);
  EXPECT_FALSE(v.manifold);
  EXPECT_FALSE(v.edge_manifold);
  EXPECT_EQ(v.non_manifold_edges, 3u);
  EXPECT_FALSE(v.valid());
  // The copy lies exactly on the original: they overlap.
  EXPECT_TRUE(v.self_intersecting);
  EXPECT_GE(v.self_intersection_pairs, 1u);
}

TEST(validate, cubes_sharing_an_edge_fail_manifold) {
  TriMesh m = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  add_box(m, Vec3(1, 1, 0), Vec3(2, 2, 1));
  ASSERT_EQ(m.vertices.size(), 14u);  // two corners shared
  const MeshValidity v = validate(m);
  EXPECT_FALSE(v.manifold);
  EXPECT_FALSE(v.edge_manifold);
  EXPECT_EQ(v.non_manifold_edges, 1u);
  EXPECT_EQ(v.non_manifold_vertices, 2u);
  EXPECT_FALSE(v.valid());
  // No hole, both boxes outward, and touching along the shared edge is no intersection.
  EXPECT_TRUE(v.closed);
  EXPECT_TRUE(v.consistently_oriented);
  EXPECT_TRUE(v.outward_oriented);
  EXPECT_FALSE(v.self_intersecting);
}

TEST(validate, cubes_sharing_a_vertex_fail_vertex_manifold) {
  TriMesh m = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  add_box(m, Vec3(1, 1, 1), Vec3(2, 2, 2));
  ASSERT_EQ(m.vertices.size(), 15u);
  const MeshValidity v = validate(m);
  EXPECT_TRUE(v.edge_manifold);
  EXPECT_FALSE(v.vertex_manifold);
  EXPECT_EQ(v.non_manifold_vertices, 1u);
  EXPECT_FALSE(v.manifold);
  EXPECT_FALSE(v.self_intersecting);
  EXPECT_FALSE(v.valid());
}

TEST(validate, interpenetrating_cubes_self_intersect) {
  TriMesh m = box_mesh(Vec3(0, 0, 0), Vec3(2, 2, 2));
  add_box(m, Vec3(1, 1, 1), Vec3(3, 3, 3));
  ASSERT_EQ(m.vertices.size(), 16u);
  const MeshValidity v = validate(m);
  EXPECT_TRUE(v.self_intersecting);
  EXPECT_GT(v.self_intersection_pairs, 1u);
  EXPECT_FALSE(v.self_intersection_pairs_capped);
  EXPECT_FALSE(v.valid());
  // Each box alone is fine.
  EXPECT_TRUE(v.closed);
  EXPECT_TRUE(v.manifold);
  EXPECT_TRUE(v.consistently_oriented);

  ValidateOptions one;
  one.max_intersection_pairs = 1;
  const MeshValidity capped = validate(m, one);
  EXPECT_TRUE(capped.self_intersecting);
  EXPECT_EQ(capped.self_intersection_pairs, 1u);
  EXPECT_TRUE(capped.self_intersection_pairs_capped);
}

TEST(validate, self_intersection_found_without_a_halfedge_mesh) {
  // A flipped triangle keeps CGAL from building a halfedge mesh; the soup test must still see
  // the two boxes cross.
  TriMesh m = box_mesh(Vec3(0, 0, 0), Vec3(2, 2, 2));
  add_box(m, Vec3(1, 1, 1), Vec3(3, 3, 3));
  std::swap(m.triangles[0][1], m.triangles[0][2]);
  const MeshValidity v = validate(m);
  EXPECT_FALSE(v.consistently_oriented);
  EXPECT_TRUE(v.self_intersecting);
  // Apart, the same flipped boxes do not intersect.
  TriMesh apart = box_mesh(Vec3(0, 0, 0), Vec3(2, 2, 2));
  add_box(apart, Vec3(5, 5, 5), Vec3(6, 6, 6));
  std::swap(apart.triangles[0][1], apart.triangles[0][2]);
  EXPECT_FALSE(validate(apart).self_intersecting);
}

TEST(validate, cavity_must_face_inwards) {
  TriMesh hollow = box_mesh(Vec3(0, 0, 0), Vec3(4, 4, 4));
  add_box(hollow, Vec3(1, 1, 1), Vec3(3, 3, 3), /*inward=*/true);
  const MeshValidity good = validate(hollow);
  EXPECT_TRUE(good.valid()) << good.summary();
  TriMesh wrong = box_mesh(Vec3(0, 0, 0), Vec3(4, 4, 4));
  add_box(wrong, Vec3(1, 1, 1), Vec3(3, 3, 3));
  const MeshValidity bad = validate(wrong);
  EXPECT_TRUE(bad.consistently_oriented);
  EXPECT_FALSE(bad.outward_oriented);
  EXPECT_FALSE(bad.valid());
}

TEST(validate, degenerate_face_is_reported) {
  // A tetrahedron whose edge a-b is split by m on one side only, the gap closed by the
  // zero-area triangle (a, m, b): closed and manifold, but degenerate.
  TriMesh m;
  m.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0.5, 0, 0)};
  m.triangles = {{0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {4, 0, 2}, {4, 2, 1}, {0, 4, 1}};
  const MeshValidity v = validate(m);
  EXPECT_TRUE(v.closed);
  EXPECT_TRUE(v.manifold);
  EXPECT_TRUE(v.consistently_oriented);
  EXPECT_TRUE(v.has_degenerate_faces);
  EXPECT_EQ(v.degenerate_faces, 1u);
  EXPECT_FALSE(v.valid());
  // A repeated index is degenerate too.
  TriMesh r = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  r.triangles.push_back({0, 0, 1});
  EXPECT_EQ(validate(r).degenerate_faces, 1u);
}

TEST(validate, empty_mesh_is_not_valid) {
  const MeshValidity v = validate(TriMesh{});
  EXPECT_FALSE(v.valid());
  EXPECT_EQ(v.summary(), "empty mesh");
}

TEST(validate, bad_input_throws) {
  TriMesh m = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  m.triangles.push_back({0, 1, 99});
  try {
    validate(m);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidParameter);
    EXPECT_NE(std::string(e.what()).find("99"), std::string::npos) << e.what();
  }
  ValidateOptions zero;
  zero.max_intersection_pairs = 0;
  EXPECT_THROW(validate(box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1)), zero), Error);
}

}  // namespace
}  // namespace frep::mesh
