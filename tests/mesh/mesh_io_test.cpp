// SPDX-License-Identifier: MIT
// Tests of the mesh readers and writers: round trips, atomic writes, and error messages.
#include "frep/mesh/mesh_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "frep/error.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/model.hpp"

namespace frep::mesh {
namespace {

namespace fs = std::filesystem;

MeshOptions at(double resolution) {
  MeshOptions o;
  o.resolution = resolution;
  return o;
}

// A fresh folder per test, removed afterwards.
class MeshIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("frep_mesh_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write_text(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
  }
  std::size_t files() const {
    return std::size_t(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};
// Cases are named after the header they test: mesh_io.<case>.
using mesh_io = MeshIoTest;

// A small closed test mesh with off-grid coordinates (so text formats must keep every digit).
const TriMesh& torus_mesh() {
  static const TriMesh m =
      mesh_shape(model::translate(model::torus(4, 1.5), 0.1234567, -3.3, 2.7), at(0.4));
  return m;
}

void expect_same_solid(const TriMesh& a, const TriMesh& b, double rel) {
  EXPECT_EQ(a.triangles.size(), b.triangles.size());
  const double va = signed_volume(a);
  EXPECT_NEAR(signed_volume(b), va, rel * va);
  const TopologyReport r = check_topology(b);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.oriented());
}

TEST_F(mesh_io, format_from_path) {
  EXPECT_EQ(format_from_path("a/b.stl"), MeshFormat::StlBinary);
  EXPECT_EQ(format_from_path("B.STL"), MeshFormat::StlBinary);
  EXPECT_EQ(format_from_path("x.ascii.stl"), MeshFormat::StlAscii);
  EXPECT_EQ(format_from_path("x.obj"), MeshFormat::Obj);
  EXPECT_EQ(format_from_path("x.off"), MeshFormat::Off);
  EXPECT_EQ(format_from_path("x.ply"), MeshFormat::Ply);
  try {
    format_from_path("model.3mf");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidParameter);
    EXPECT_NE(std::string(e.what()).find(".3mf"), std::string::npos) << e.what();
  }
}

TEST_F(mesh_io, round_trip_every_format) {
  const TriMesh& m = torus_mesh();
  ASSERT_GT(m.triangles.size(), 1000u);
  for (const char* name : {"t.stl", "t.ascii.stl", "t.obj", "t.off", "t.ply"}) {
    SCOPED_TRACE(name);
    write_mesh(path(name), m);
    const TriMesh back = read_mesh(path(name));
    // Binary STL stores floats; the others keep doubles exactly.
    const bool single = std::string(name) == "t.stl";
    expect_same_solid(m, back, single ? 1e-5 : 1e-12);
    EXPECT_EQ(back.vertices.size(), m.vertices.size());  // STL corners welded back
    if (!single) {
      // Exact coordinates (STL reorders vertices, so compare as sets via the box and volume).
      EXPECT_EQ(bounding_box(back).lo, bounding_box(m).lo);
      EXPECT_EQ(bounding_box(back).hi, bounding_box(m).hi);
    }
  }
  // Exact text: the OBJ/OFF/PLY vertex lists are the mesh's, in order.
  EXPECT_EQ(read_mesh(path("t.obj")).vertices, m.vertices);
  EXPECT_EQ(read_mesh(path("t.off")).triangles, m.triangles);
  EXPECT_EQ(read_mesh(path("t.ply")).vertices, m.vertices);
  EXPECT_EQ(files(), 5u);  // no temporaries left behind
}

TEST_F(mesh_io, explicit_ascii_stl) {
  write_mesh(path("a.stl"), torus_mesh(), MeshFormat::StlAscii);
  std::ifstream in(path("a.stl"));
  std::string first;
  in >> first;
  EXPECT_EQ(first, "solid");
  expect_same_solid(torus_mesh(), read_mesh(path("a.stl")), 1e-12);
}

TEST_F(mesh_io, binary_stl_layout) {
  write_mesh(path("b.stl"), torus_mesh());
  EXPECT_EQ(fs::file_size(path("b.stl")), 84 + 50 * torus_mesh().triangles.size());
  std::ifstream in(path("b.stl"), std::ios::binary);
  std::string head(5, ' ');
  in.read(head.data(), 5);
  EXPECT_NE(head, "solid");  // would make readers take it for ASCII
}

TEST_F(mesh_io, overwrite_replaces_file) {
  write_text("o.obj", "garbage");
  write_mesh(path("o.obj"), torus_mesh());
  EXPECT_EQ(read_mesh(path("o.obj")).triangles.size(), torus_mesh().triangles.size());
}

TEST_F(mesh_io, write_into_missing_folder_throws) {
  const std::string p = path("missing/sub/x.stl");
  try {
    write_mesh(p, torus_mesh());
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Io);
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_EQ(files(), 0u);
}

TEST_F(mesh_io, read_missing_file_names_path) {
  const std::string p = path("nothing.obj");
  try {
    read_mesh(p);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Io);
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST_F(mesh_io, parse_error_names_file_and_line) {
  write_text("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 x\nf 1 2 3\n");
  try {
    read_mesh(path("bad.obj"));
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Parse);
    EXPECT_NE(std::string(e.what()).find(path("bad.obj") + ":4"), std::string::npos) << e.what();
  }
  write_text("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  try {
    read_mesh(path("bad.off"));
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Parse);
    EXPECT_NE(std::string(e.what()).find(":6"), std::string::npos) << e.what();
  }
  write_text("bad.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nendloop\n");
  EXPECT_THROW(read_mesh(path("bad.stl")), Error);
}

TEST_F(mesh_io, reads_polygons_and_foreign_headers) {
  // A unit cube of quads, with OBJ's slashed and negative indices and an OFF with a comment.
  write_text("q.obj",
             "# cube\no cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\n"
             "v 0 1 1\nvn 0 0 1\nf 1/1/1 4/1/1 3/1/1 2/1/1\nf 5//1 6//1 7//1 8//1\nf 1 2 6 5\n"
             "f 2 3 7 6\nf 3 4 8 7\nf -8 -4 -1 -5\n");
  const TriMesh cube = read_mesh(path("q.obj"));
  EXPECT_EQ(cube.triangles.size(), 12u);
  EXPECT_NEAR(signed_volume(cube), 1.0, 1e-12);
  EXPECT_TRUE(check_topology(cube).closed());
  write_mesh(path("q.off"), cube);
  write_text("c.off",
             "# a comment\nOFF 4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
             "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const TriMesh tet = read_mesh(path("c.off"));
  EXPECT_NEAR(signed_volume(tet), 1.0 / 6.0, 1e-12);
  EXPECT_TRUE(check_topology(tet).oriented());
  write_text("a.ply",
             "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
             "property float z\nproperty uchar red\nelement face 1\n"
             "property list uchar int vertex_indices\nend_header\n"
             "0 0 0 255\n1 0 0 255\n1 1 0 255\n0 1 0 255\n4 0 1 2 3\n");
  const TriMesh quad = read_mesh(path("a.ply"));
  EXPECT_EQ(quad.triangles.size(), 2u);
  EXPECT_NEAR(surface_area(quad), 1.0, 1e-12);
}

}  // namespace
}  // namespace frep::mesh
