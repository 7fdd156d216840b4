// SPDX-License-Identifier: MIT
// Tests of mesh_to_tolerance(): the deviation promised, measured against each shape's exact
// geometry written out here (a sphere's radius, a rotated cube's planes), the triangle counts
// of issue 15's targets, features that must survive, and bad tolerances.
#include "frep/mesh/tolerance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "frep/error.hpp"
#include "frep/mesh/mass_properties.hpp"
#include "frep/mesh/validate.hpp"
#include "frep/model.hpp"
#include "util/mesh_checks.hpp"
#include "util/sweep.hpp"

namespace frep::mesh {
namespace {

// Barycentric points of every triangle, the lattice of thirtieths: denser than the samples
// mesh_to_tolerance() checks and measures (quarters, sixths, tenths) and holding them all, so a
// triangle that strays between its own samples shows.
template <class Distance>
double worst_distance(const TriMesh& m, Distance&& distance) {
  constexpr int n = 30;
  double worst = 0;
  for (const Triangle& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double u = double(i) / n, v = double(j) / n;
        worst = std::max(worst, distance(Vec3(a + u * (b - a) + v * (c - a))));
      }
  }
  return worst;
}

// A rotation about a unit axis by degrees, written out (Rodrigues), independent of the model's
// transform code.
Eigen::Matrix3d rotation(const Vec3& axis, double degrees) {
  const double th = degrees * std::numbers::pi / 180;
  Eigen::Matrix3d k;
  k << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
  return Eigen::Matrix3d::Identity() + std::sin(th) * k + (1 - std::cos(th)) * k * k;
}

TEST(mesh_to_tolerance, sphere_within_a_hundredth_in_few_triangles) {
  const double r = 10, tol = 0.01;
  ToleranceStats st;
  const TriMesh m = mesh_to_tolerance(model::sphere(r), tol, {}, &st);
  EXPECT_TRUE(validate(m).valid()) << validate(m).summary();
  // The exact distance to a sphere is | |p| - r |.
  const double dev = worst_distance(m, [&](const Vec3& p) { return std::abs(p.norm() - r); });
  EXPECT_LE(dev, tol);
  // Issue 15: at most 15 k triangles (the optimum, equilateral triangles of sagitta 0.01 on a
  // sphere of area 4 pi r^2, is about 4.8 k).
  EXPECT_LE(m.triangles.size(), 15000u);
  EXPECT_LT(m.triangles.size(), st.uniform_triangles / 2) << "no coarsening happened";
  EXPECT_TRUE(st.met);
  // The stats' measure is this one on a sparser lattice (the field of a sphere is its
  // distance): never more, and close.
  EXPECT_LE(st.max_deviation, dev + 1e-12);
  EXPECT_GE(st.max_deviation, 0.9 * dev);
  // A solid within t of the surface differs in volume by at most t times its area.
  EXPECT_NEAR(mass_properties(m).volume, 4 * std::numbers::pi * r * r * r / 3,
              tol * 4 * std::numbers::pi * r * r);
}

// Vertices on the surface put every chord of a convex face inside: at 0.05 mm a sphere r = 10
// would lose about a third of the tolerance times its area (0.5 %). Balanced, the volume is the
// sphere's to first order, and a torus (convex outside, saddle-shaped inside) likewise.
TEST(mesh_to_tolerance, volume_is_not_biased_by_the_chords) {
  const double tol = 0.05;
  ToleranceStats st;
  const double r = 10;
  const TriMesh ball = mesh_to_tolerance(model::sphere(r), tol, {}, &st);
  EXPECT_TRUE(st.volume_balanced);
  EXPECT_TRUE(st.met);
  EXPECT_TRUE(validate(ball).valid()) << validate(ball).summary();
  const double v_ball = 4 * std::numbers::pi * r * r * r / 3;
  EXPECT_NEAR(mass_properties(ball).volume / v_ball, 1, 2e-4);
  // Torus R = 8, r = 3: volume 2 pi^2 R r^2, exact distance | |(rho - R, z)| - r |.
  const double big = 8, small = 3;
  const TriMesh ring = mesh_to_tolerance(model::torus(big, small), tol, {}, &st);
  EXPECT_TRUE(st.volume_balanced);
  EXPECT_TRUE(validate(ring).valid()) << validate(ring).summary();
  EXPECT_NEAR(mass_properties(ring).volume /
                  (2 * std::numbers::pi * std::numbers::pi * big * small * small),
              1, 2e-4);
  const double dev = worst_distance(ring, [&](const Vec3& p) {
    return std::abs(std::hypot(std::hypot(p.x(), p.y()) - big, p.z()) - small);
  });
  EXPECT_LE(dev, tol);
}

TEST(mesh_to_tolerance, rotated_cube_keeps_its_corners_in_few_triangles) {
  const double a = 10, tol = 0.01;
  const Vec3 axis = Vec3(1, 2, 3).normalized();
  const double angle = 27;
  const model::Shape cube = model::rotate(model::box(a, a, a), axis, angle);
  const TriMesh m = mesh_to_tolerance(cube, tol);
  EXPECT_TRUE(validate(m).valid()) << validate(m).summary();
  EXPECT_LE(m.triangles.size(), 300u);
  const Eigen::Matrix3d rot = rotation(axis, angle);
  // Distance to the cube's surface in its own frame: the box's signed distance, absolute.
  const auto distance = [&](const Vec3& p) {
    const Vec3 q = (rot.transpose() * p).cwiseAbs() - Vec3::Constant(a / 2);
    const double outside = q.cwiseMax(0.0).norm();
    return std::abs(outside > 0 ? outside : q.maxCoeff());
  };
  EXPECT_LE(worst_distance(m, distance), tol);
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner =
        rot * Vec3(c & 1 ? a / 2 : -a / 2, c & 2 ? a / 2 : -a / 2, c & 4 ? a / 2 : -a / 2);
    double nearest = HUGE_VAL;
    for (const Vec3& v : m.vertices) nearest = std::min(nearest, (v - corner).norm());
    EXPECT_LE(nearest, 2 * tol) << "corner " << c;
  }
}

TEST(mesh_to_tolerance, rotated_cylinder_keeps_its_rims_within_the_tolerance) {
  // Curved creases: the rims, where tangent planes meet off the circle and the sharpening
  // pass's apexes may lie further than a hundredth from it.
  const double r = 5, len = 10, tol = 0.01;
  const Vec3 axis = Vec3(1, 2, 3).normalized();
  const double angle = 27;
  ToleranceStats st;
  const TriMesh m =
      mesh_to_tolerance(model::rotate(model::cylinder(r, len), axis, angle), tol, {}, &st);
  EXPECT_TRUE(validate(m).valid()) << validate(m).summary();
  EXPECT_TRUE(validate(test::rounded_to_float(m)).valid());
  const Eigen::Matrix3d rot = rotation(axis, angle);
  // Distance to the finite cylinder in its own frame (radial and axial excess).
  const auto distance = [&](const Vec3& p) {
    const Vec3 q = rot.transpose() * p;
    const double dr = std::hypot(q.x(), q.y()) - r, dz = std::max(-q.z(), q.z() - len);
    const double outside = std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
    return std::abs(outside > 0 ? outside : std::max(dr, dz));
  };
  EXPECT_LE(worst_distance(m, distance), tol);
  EXPECT_TRUE(st.met);
  // Flat caps and a side sized to the tolerance: far below the certified mesh.
  EXPECT_LT(m.triangles.size(), 1000u);
}

TEST(mesh_to_tolerance, two_spheres_a_tenth_apart_stay_two_bodies) {
  // Issue 15: a gap of 0.1 mm is 5 tolerances wide at 0.02 and must not close.
  const model::Shape two = model::unite({model::translate(model::sphere(5), Vec3(-5.05, 0, 0)),
                                         model::translate(model::sphere(5), Vec3(5.05, 0, 0))});
  const TriMesh m = mesh_to_tolerance(two, 0.02);
  EXPECT_TRUE(validate(m).valid()) << validate(m).summary();
  EXPECT_EQ(test::connected_pieces(m), 2u);
  const double dev = worst_distance(m, [](const Vec3& p) {
    return std::min(std::abs((p - Vec3(-5.05, 0, 0)).norm() - 5),
                    std::abs((p - Vec3(5.05, 0, 0)).norm() - 5));
  });
  EXPECT_LE(dev, 0.02);
}

TEST(mesh_to_tolerance, a_plate_thinner_than_the_first_cell_is_still_meshed) {
  // 0.2 mm thick, 20 mm wide: the first cell for 0.05 mm (1/40 of the side) is 0.5 mm.
  const model::Shape plate = model::box(20, 20, 0.2);
  const TriMesh m = mesh_to_tolerance(plate, 0.05);
  EXPECT_TRUE(validate(m).valid()) << validate(m).summary();
  // A solid within t of the surface differs in volume by at most t times its area (816 mm2).
  EXPECT_NEAR(mass_properties(m).volume, 80, 0.05 * 816);
  EXPECT_EQ(test::connected_pieces(m), 1u);
}

TEST(mesh_to_tolerance, mesh_options_tolerance_takes_the_same_path) {
  MeshOptions o;
  o.tolerance = 0.05;
  const TriMesh a = mesh_shape(model::sphere(4), o);
  const TriMesh b = mesh_to_tolerance(model::sphere(4), 0.05);
  EXPECT_EQ(a.triangles.size(), b.triangles.size());
  EXPECT_EQ(a.vertices, b.vertices);
}

TEST(mesh_to_tolerance, bad_tolerances_name_the_parameter_and_range) {
  const model::Shape s = model::sphere(10);  // largest side 20
  for (const double t : {0.0, -1.0, std::nan(""), HUGE_VAL, 25.0}) {
    try {
      mesh_to_tolerance(s, t);
      ADD_FAILURE() << "tolerance " << t << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidParameter);
      EXPECT_EQ(e.where(), "tolerance");
      const std::string what = e.what();
      EXPECT_NE(what.find("tolerance = "), std::string::npos) << what;
      EXPECT_NE(what.find("0 < tolerance <= 20"), std::string::npos) << what;
    }
  }
}

TEST(mesh_to_tolerance, a_tolerance_beyond_memory_is_refused_with_one_that_fits) {
  MeshOptions o;
  o.memory_limit = std::size_t(64) << 20;
  try {
    mesh_to_tolerance(model::sphere(10), 1e-5, o);
    FAIL() << "1e-5 mm within 64 MB accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "tolerance");
    const std::string what = e.what();
    const auto at = what.find("use tolerance >= ");
    ASSERT_NE(at, std::string::npos) << what;
    // The suggestion must really fit.
    const double fits = std::stod(what.substr(at + 17));
    EXPECT_GT(fits, 1e-5);
    EXPECT_NO_THROW(mesh_to_tolerance(model::sphere(10), fits, o)) << what;
  }
}

}  // namespace
}  // namespace frep::mesh
