// SPDX-License-Identifier: MIT
// Tests of mass_properties(): boxes against closed forms, a sphere within the mesh error, the
// parallel-axis rule, and bad input.
#include "frep/mesh/mass_properties.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "frep/error.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/model.hpp"
#include "util/mesh_checks.hpp"
#include "util/meshes.hpp"

namespace frep::mesh {
namespace {

using std::numbers::pi;
using test::box_mesh;

constexpr double kSteel = 7850;  // kg/m3

// The inertia of a solid box of mass m and sides a, b, c about its centre (kg·mm² for mm).
Mat3 box_inertia(double m, double a, double b, double c) {
  return (Vec3(b * b + c * c, a * a + c * c, a * a + b * b) * (m / 12)).asDiagonal();
}

void expect_near(const Mat3& got, const Mat3& want, double tol) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(got(i, j), want(i, j), tol) << "at " << i << j;
  }
}

TEST(mass_properties, box_is_exact) {
  const Vec3 lo(-1, -1.5, -2), hi(1, 1.5, 2);  // 2 x 3 x 4 mm about the origin
  const MassProperties p = mass_properties(box_mesh(lo, hi), kSteel);
  EXPECT_NEAR(p.volume, 24, 1e-12);
  EXPECT_NEAR(p.area, 2 * (6 + 8 + 12), 1e-12);
  EXPECT_NEAR(p.centroid.norm(), 0, 1e-14);
  const double mass = kSteel * 1e-9 * 24;  // kg
  EXPECT_NEAR(p.mass, mass, 1e-18);
  EXPECT_DOUBLE_EQ(p.density, kSteel);
  const Mat3 want = box_inertia(mass, 2, 3, 4);
  expect_near(p.inertia, want, 1e-15);
  expect_near(p.inertia_origin, want, 1e-15);  // the centroid is the origin
  // Ascending principal moments: about z (smallest sides), then y, then x.
  EXPECT_NEAR(p.principal_moments[0], want(2, 2), 1e-15);
  EXPECT_NEAR(p.principal_moments[2], want(0, 0), 1e-15);
  EXPECT_NEAR(std::abs(p.principal_axes.col(0).z()), 1, 1e-12);
  EXPECT_NEAR(p.principal_axes.determinant(), 1, 1e-12);
}

TEST(mass_properties, translated_box_centroid) {
  const Vec3 lo(100, -50, 7), hi(103, -48, 8);
  const MassProperties p = mass_properties(box_mesh(lo, hi), kSteel);
  EXPECT_NEAR((p.centroid - Vec3(101.5, -49, 7.5)).norm(), 0, 1e-12);
  EXPECT_NEAR(p.volume, 6, 1e-12);
  // About its own centroid it is the box at the origin.
  expect_near(p.inertia, box_inertia(p.mass, 3, 2, 1), 1e-15);
}

TEST(mass_properties, parallel_axis_consistency) {
  // A box rotated off the axes and moved: full tensors with products of inertia.
  TriMesh m = box_mesh(Vec3(0, 0, 0), Vec3(3, 2, 1));
  const Mat3 r = (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())).toRotationMatrix();
  const Vec3 shift(12, -7, 30);
  for (Vec3& v : m.vertices) v = r * v + shift;
  const MassProperties p = mass_properties(m, 2700);
  const Vec3 c = p.centroid;
  EXPECT_NEAR((c - (r * Vec3(1.5, 1, 0.5) + shift)).norm(), 0, 1e-12);
  const Mat3 steiner =
      p.inertia + p.mass * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  expect_near(p.inertia_origin, steiner, 1e-12 * p.inertia_origin.norm());
  // The centroidal tensor is the axis-aligned box's, rotated.
  expect_near(p.inertia, r * box_inertia(p.mass, 3, 2, 1) * r.transpose(), 1e-15);
  const Mat3 aligned = box_inertia(p.mass, 3, 2, 1);  // ascending along x, y, z
  const Vec3 sorted(aligned(0, 0), aligned(1, 1), aligned(2, 2));
  EXPECT_NEAR((p.principal_moments - sorted).norm(), 0, 1e-15);
}

TEST(mass_properties, far_from_origin_keeps_digits) {
  const Vec3 far(1e6, -2e6, 3e6);
  const MassProperties p = mass_properties(box_mesh(far, far + Vec3(2, 3, 4)), kSteel);
  EXPECT_NEAR(p.volume, 24, 1e-6);
  expect_near(p.inertia, box_inertia(p.mass, 2, 3, 4), 1e-9 * p.inertia.norm());
}

TEST(mass_properties, sphere_within_mesh_error) {
  const double r = 10;
  MeshOptions o;
  o.resolution = 0.25;
  const TriMesh m = mesh_shape(model::translate(model::sphere(r), 5, -3, 2), o);
  ASSERT_TRUE(test::is_valid_solid(m));  // the integration assumes a closed, outward mesh
  const MassProperties p = mass_properties(m, kSteel);
  // Vertices lie on the sphere and the chords cut inside it: a few 1e-4 at this resolution.
  const double volume = 4.0 / 3 * pi * r * r * r;
  EXPECT_NEAR(p.volume, volume, 2e-3 * volume);
  EXPECT_NEAR(p.area, 4 * pi * r * r, 2e-3 * 4 * pi * r * r);
  EXPECT_NEAR((p.centroid - Vec3(5, -3, 2)).norm(), 0, 1e-3);
  const double moment = 0.4 * p.mass * r * r;  // solid sphere: 2/5 m r²
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.inertia(i, i), moment, 5e-3 * moment);
  EXPECT_LT(std::abs(p.inertia(0, 1)) + std::abs(p.inertia(0, 2)) + std::abs(p.inertia(1, 2)),
            1e-3 * moment);
}

TEST(mass_properties, zero_density_gives_geometry_only) {
  const MassProperties p = mass_properties(box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  EXPECT_NEAR(p.volume, 1, 1e-15);
  EXPECT_EQ(p.mass, 0);
  EXPECT_EQ(p.inertia, Mat3::Zero());
}

TEST(mass_properties, bad_input_throws) {
  try {
    mass_properties(box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1)), -5);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidParameter);
    EXPECT_NE(std::string(e.what()).find("density = -5"), std::string::npos) << e.what();
  }
  TriMesh inside_out = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  for (Triangle& t : inside_out.triangles) std::swap(t[1], t[2]);
  try {
    mass_properties(inside_out, kSteel);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("-1 mm3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mass_properties(TriMesh{}, kSteel), Error);
}

}  // namespace
}  // namespace frep::mesh
