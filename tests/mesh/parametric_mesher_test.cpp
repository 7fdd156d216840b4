// SPDX-License-Identifier: MIT
// Tests of mesh_parametric(): closed solids with the right volume, exact vertices, bounded
// chord error, welded seams, fanned poles, thickened shells, refused open surfaces.
#include "frep/mesh/parametric_mesher.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "frep/error.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/mesh/validate.hpp"
#include "frep/model.hpp"
#include "util/mesh_checks.hpp"

namespace frep::mesh {
namespace {

using std::numbers::pi;

ParametricMeshOptions at(double resolution) {
  ParametricMeshOptions o;
  o.resolution = resolution;
  return o;
}

// Largest |distance| of the vertices, and of the edge midpoints, to a surface given by its
// exact signed distance.
struct Errors {
  double vertex = 0, chord = 0;
};
Errors errors(const TriMesh& m, const std::function<double(const Vec3&)>& distance) {
  Errors e;
  for (const Vec3& p : m.vertices) e.vertex = std::max(e.vertex, std::abs(distance(p)));
  for (const Triangle& t : m.triangles)
    for (int i = 0; i < 3; ++i) {
      const Vec3 mid = 0.5 * (m.vertices[t[i]] + m.vertices[t[(i + 1) % 3]]);
      e.chord = std::max(e.chord, std::abs(distance(mid)));
    }
  return e;
}

// Two vertices at one position would mean an unwelded seam or pole.
std::size_t duplicate_vertices(const TriMesh& m, double eps) {
  std::vector<Vec3> v = m.vertices;
  std::sort(v.begin(), v.end(), [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  std::size_t dups = 0;
  for (std::size_t i = 0; i + 1 < v.size(); ++i)
    for (std::size_t j = i + 1; j < v.size() && v[j].x() - v[i].x() <= eps; ++j)
      if ((v[j] - v[i]).norm() <= eps) ++dups;
  return dups;
}

double smallest_angle_deg(const Vec3& a, const Vec3& b, const Vec3& c) {
  const auto angle = [](const Vec3& p, const Vec3& q, const Vec3& r) {
    return std::acos(std::clamp((q - p).normalized().dot((r - p).normalized()), -1.0, 1.0));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)}) * 180 / pi;
}

TEST(mesh_parametric, sphere_is_a_closed_solid_with_its_volume) {
  const double r = 10;
  const TriMesh m = mesh_parametric(model::parametric_sphere(r));
  EXPECT_TRUE(test::is_valid_solid(m));
  const double v = 4.0 / 3.0 * pi * r * r * r;
  EXPECT_NEAR(signed_volume(m), v, 0.005 * v);
  EXPECT_NEAR(surface_area(m), 4 * pi * r * r, 0.005 * 4 * pi * r * r);
  // Default resolution: 1/100 of the box, tolerance 1/100 of that.
  const double tolerance = 2 * r / 100 / 100;
  const Errors e = errors(m, [r](const Vec3& p) { return p.norm() - r; });
  EXPECT_LT(e.vertex, 1e-12 * r);  // vertices are evaluated, not interpolated
  EXPECT_LE(e.chord, tolerance);
  EXPECT_EQ(duplicate_vertices(m, 1e-9), 0u);
  RecordProperty("triangles", std::to_string(m.triangles.size()));
  RecordProperty("chord_error", std::to_string(e.chord));
}

TEST(mesh_parametric, ellipsoid_volume) {
  const TriMesh m = mesh_parametric(model::parametric_ellipsoid(5, 3, 2));
  EXPECT_TRUE(test::is_valid_solid(m));
  const double v = 4.0 / 3.0 * pi * 5 * 3 * 2;
  EXPECT_NEAR(signed_volume(m), v, 0.005 * v);
  // Vertices on the surface: (x/a)² + (y/b)² + (z/c)² = 1 up to rounding.
  double worst = 0;
  for (const Vec3& p : m.vertices)
    worst = std::max(worst, std::abs(std::pow(p.x() / 5, 2) + std::pow(p.y() / 3, 2) +
                                     std::pow(p.z() / 2, 2) - 1));
  EXPECT_LT(worst, 1e-12);
}

TEST(mesh_parametric, torus_is_closed_and_welded_on_both_seams) {
  const double R = 10, r = 2;
  const TriMesh m = mesh_parametric(model::parametric_torus(R, r));
  EXPECT_TRUE(test::is_valid_solid(m));
  const double v = 2 * pi * pi * R * r * r;
  EXPECT_NEAR(signed_volume(m), v, 0.005 * v);
  // A closed torus has Euler characteristic 0: V - E + F with E = 3F / 2.
  EXPECT_EQ(long(m.vertices.size()) - long(m.triangles.size()) / 2, 0);
  const double tolerance = 2 * (R + r) / 100 / 100;
  const Errors e =
      errors(m, [&](const Vec3& p) { return std::hypot(std::hypot(p.x(), p.y()) - R, p.z()) - r; });
  EXPECT_LT(e.vertex, 1e-12 * R);
  EXPECT_LE(e.chord, tolerance);
  EXPECT_EQ(duplicate_vertices(m, 1e-9), 0u);
}

TEST(mesh_parametric, chord_error_follows_the_tolerance) {
  // A thin tube: its curvature, not the resolution, sets the samples around it.
  const double R = 10, r = 0.5;
  ParametricMeshOptions o = at(0.2);
  o.tolerance = 5e-4;
  const TriMesh m = mesh_parametric(model::parametric_torus(R, r), o);
  EXPECT_TRUE(test::is_valid_solid(m));
  const Errors e =
      errors(m, [&](const Vec3& p) { return std::hypot(std::hypot(p.x(), p.y()) - R, p.z()) - r; });
  EXPECT_LE(e.chord, o.tolerance);
  // Edges of 0.2 around the tube would sag by 0.2² / (8 r) = 0.01, twenty times the tolerance.
  const TriMesh coarse = mesh_parametric(model::parametric_torus(R, r), at(0.2));
  EXPECT_GT(m.triangles.size(), 2 * coarse.triangles.size());
}

TEST(mesh_parametric, pole_is_one_vertex_with_a_fan_of_fat_triangles) {
  const double r = 10;
  const TriMesh m = mesh_parametric(model::parametric_sphere(r), at(0.5));
  // The paper's sphere has its poles at v = 0 and v = π: (0, 0, ±r).
  for (const double z : {r, -r}) {
    std::vector<std::uint32_t> at_pole;
    for (std::uint32_t v = 0; v < m.vertices.size(); ++v)
      if ((m.vertices[v] - Vec3(0, 0, z)).norm() < 1e-9) at_pole.push_back(v);
    ASSERT_EQ(at_pole.size(), 1u) << "pole at z = " << z;
    std::size_t fan = 0;
    for (const Triangle& t : m.triangles) {
      if (t[0] != at_pole[0] && t[1] != at_pole[0] && t[2] != at_pole[0]) continue;
      ++fan;
      EXPECT_GT(smallest_angle_deg(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]), 30.0);
    }
    EXPECT_GE(fan, 3u);
    EXPECT_LE(fan, 12u);  // the first row is short: a few samples, not one per meridian
  }
}

TEST(mesh_parametric, triangles_grow_about_fourfold_when_the_resolution_halves) {
  const auto sphere = model::parametric_sphere(10);
  const double n1 = double(mesh_parametric(sphere, at(0.2)).triangles.size());
  const double n2 = double(mesh_parametric(sphere, at(0.1)).triangles.size());
  RecordProperty("ratio", std::to_string(n2 / n1));
  EXPECT_GT(n2 / n1, 3.5);
  EXPECT_LT(n2 / n1, 4.5);
}

TEST(mesh_parametric, paper_cylinder_and_cone_are_capped) {
  const TriMesh cyl = mesh_parametric(model::parametric_cylinder(2, 3, 1));
  EXPECT_TRUE(test::is_valid_solid(cyl));
  const double vc = pi * 2 * 3 * (2 * pi);  // elliptic section π r1 r2, height 2π r3
  EXPECT_NEAR(signed_volume(cyl), vc, 0.005 * vc);
  const TriMesh cone = mesh_parametric(model::parametric_cone(3, 1, 1, 1, 3));  // to the apex
  EXPECT_TRUE(test::is_valid_solid(cone));
  EXPECT_NEAR(signed_volume(cone), pi * 9 * 3 / 3, 0.005 * pi * 9);
  const TriMesh frustum = mesh_parametric(model::parametric_cone(3, 1, 1, 1, 2));
  EXPECT_TRUE(test::is_valid_solid(frustum));
  const double vf = pi * 2 / 3 * (9 + 3 + 1);  // radii 3 and 1, height 2
  EXPECT_NEAR(signed_volume(frustum), vf, 0.005 * vf);
}

TEST(mesh_parametric, transforms_above_the_surface_move_the_vertices) {
  using namespace model;
  const Shape s = translate(rotate(scale(parametric_sphere(2), Vec3(1, 2, 3)), Vec3(1, 1, 0), 30),
                            Vec3(5, -1, 2));
  EXPECT_TRUE(is_parametric_chain(s));
  const TriMesh m = mesh_parametric(s);
  EXPECT_TRUE(test::is_valid_solid(m));
  const double v = 4.0 / 3.0 * pi * 2 * 4 * 6;
  EXPECT_NEAR(signed_volume(m), v, 0.005 * v);
  // Every vertex on the transformed ellipsoid: map it back and check (x/2)² + (y/4)² + (z/6)².
  const Mat4 inv = transform_matrix(s.child(0)).inverse();  // the rotation under the translate
  double worst = 0;
  for (const Vec3& p : m.vertices) {
    const Vec3 q = (inv * (p - Vec3(5, -1, 2)).homogeneous()).head<3>();
    worst = std::max(worst, std::abs(std::pow(q.x() / 2, 2) + std::pow(q.y() / 4, 2) +
                                     std::pow(q.z() / 6, 2) - 1));
  }
  EXPECT_LT(worst, 1e-9);
  // A mirror turns the winding; the mesh must still face outwards.
  const TriMesh mirrored = mesh_parametric(scale(parametric_torus(5, 1), Vec3(-1, 1, 1)));
  EXPECT_TRUE(test::is_valid_solid(mirrored));
}

TEST(mesh_parametric, seashell_with_thickness_is_a_closed_shell) {
  const double thickness = 0.25;
  const TriMesh m = mesh_parametric(model::parametric_seashell(3, thickness));
  const MeshValidity v = validate(m);
  EXPECT_TRUE(v.closed);
  EXPECT_TRUE(v.manifold);
  EXPECT_TRUE(v.outward_oriented);
  EXPECT_FALSE(v.has_degenerate_faces);
  // A shell holds its thickness times its mid-surface's area: compare with a shell a
  // hundredth as thick (whose volume over thickness is that area). The offset shrinks where
  // the tube is thinner than the wall (near the pole) and at the cusp along the axis, so the
  // thick shell may hold a little less.
  const double thin = 0.0025;
  const double area = signed_volume(mesh_parametric(model::parametric_seashell(3, thin))) / thin;
  EXPECT_GT(area, 50.0);
  EXPECT_LT(signed_volume(m) / thickness, 1.001 * area);
  EXPECT_GT(signed_volume(m) / thickness, 0.97 * area);
  RecordProperty("volume_over_thickness_times_area",
                 std::to_string(signed_volume(m) / thickness / area));
  // The paper's seashell touches its own axis with a cusp, where the offset sheets cross
  // (documented in parametric_mesher.hpp); recorded here, not hidden.
  RecordProperty("self_intersection_pairs", std::to_string(v.self_intersection_pairs));
}

TEST(mesh_parametric, open_tube_with_thickness_is_a_valid_solid) {
  using namespace model::vars;
  const model::ParametricDomain d{
      .u0 = 0, .u1 = 2 * pi, .v0 = 0, .v1 = 5, .periodic_u = true, .thickness = 0.2};
  const TriMesh m = mesh_parametric(model::parametric(2 * cos(u), 2 * sin(u), v, d), at(0.1));
  EXPECT_TRUE(test::is_valid_solid(m));
  const double vol = pi * (2.1 * 2.1 - 1.9 * 1.9) * 5;
  EXPECT_NEAR(signed_volume(m), vol, 0.005 * vol);
}

TEST(mesh_parametric, open_surface_without_thickness_is_refused) {
  try {
    mesh_parametric(model::parametric_seashell(3));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidParameter);
    EXPECT_EQ(e.where(), "thickness");
    const std::string msg = e.what();
    EXPECT_NE(msg.find("parametric_seashell"), std::string::npos) << msg;
    EXPECT_NE(msg.find("thickness = 0"), std::string::npos) << msg;
    EXPECT_NE(msg.find("thickness > 0"), std::string::npos) << msg;
  }
}

TEST(mesh_parametric, refuses_what_it_cannot_mesh) {
  EXPECT_THROW(mesh_parametric(model::sphere(1)), Error);
  EXPECT_FALSE(is_parametric_chain(model::translate(model::sphere(1), 1, 0, 0)));
  ParametricMeshOptions o = at(1e-4);
  o.max_triangles = 1000;
  try {
    mesh_parametric(model::parametric_sphere(10), o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("max_triangles"), std::string::npos) << e.what();
  }
  std::atomic<bool> cancel{true};
  ParametricMeshOptions c;
  c.cancel = &cancel;
  try {
    mesh_parametric(model::parametric_sphere(10), c);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Cancelled);
  }
}

TEST(mesh_shape, hands_parametric_solids_to_the_direct_tessellation) {
  const auto torus = model::rotate(model::parametric_torus(10, 2), Vec3::UnitX(), 90);
  MeshOptions o;
  o.resolution = 0.3;
  const TriMesh direct = mesh_shape(torus, o);
  EXPECT_EQ(direct.triangles.size(), mesh_parametric(torus, at(0.3)).triangles.size());
  EXPECT_TRUE(test::is_valid_solid(direct));
  EXPECT_TRUE(prefers_direct_tessellation(torus));
  // Shells keep the field mesher (their distance field is a valid solid everywhere).
  EXPECT_FALSE(prefers_direct_tessellation(model::parametric_seashell(3, 0.25)));
}

}  // namespace
}  // namespace frep::mesh
