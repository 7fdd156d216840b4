// SPDX-License-Identifier: MIT
// Tests of decimate(): a budget met within an error bound, the mesh still a valid solid.
#include "frep/mesh/decimate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/model.hpp"
#include "frep/parts/part.hpp"
#include "util/mesh_checks.hpp"

namespace frep::mesh {
namespace {

using std::numbers::pi;

MeshOptions at(double resolution) {
  MeshOptions o;
  o.resolution = resolution;
  return o;
}

// Distance from p to triangle abc, by the closest point of the plane clamped to the edges.
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double n2 = n.squaredNorm();
  if (n2 > 0) {
    const Vec3 q = p - n * (n.dot(p - a) / n2);  // projection onto the plane
    const bool inside = n.dot((b - a).cross(q - a)) >= 0 && n.dot((c - b).cross(q - b)) >= 0 &&
                        n.dot((a - c).cross(q - c)) >= 0;
    if (inside) return (p - q).norm();
  }
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
    const Vec3 e = v - u;
    const double t = std::clamp(e.dot(p - u) / std::max(e.squaredNorm(), 1e-300), 0.0, 1.0);
    best = std::min(best, (p - (u + t * e)).norm());
  }
  return best;
}

double distance_to_mesh(const Vec3& p, const TriMesh& m) {
  double best = std::numeric_limits<double>::infinity();
  for (const Triangle& t : m.triangles)
    best = std::min(
        best, point_triangle_distance(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]));
  return best;
}

TEST(decimate, sphere_to_five_percent_stays_a_valid_solid) {
  const double r = 10, max_error = 0.05;
  TriMesh m = mesh_shape(model::sphere(r), at(0.5));
  const TriMesh before = m;
  const double v0 = signed_volume(m);
  DecimateOptions o;
  o.target_triangles = m.triangles.size() / 20;
  o.max_error = max_error;
  o.surface_distance = [r](const Vec3& p) { return p.norm() - r; };
  const DecimateStats st = decimate(m, o);
  RecordProperty("triangles",
                 std::to_string(st.triangles_before) + " -> " + std::to_string(st.triangles_after));
  EXPECT_EQ(st.triangles_before, before.triangles.size());
  EXPECT_EQ(st.triangles_after, m.triangles.size());
  EXPECT_TRUE(st.reached_target);
  EXPECT_LE(m.triangles.size(), o.target_triangles);
  EXPECT_TRUE(test::is_valid_solid(m));
  EXPECT_NEAR(signed_volume(m), v0, 0.01 * v0);
  EXPECT_NEAR(signed_volume(m), 4.0 / 3.0 * pi * r * r * r, 0.01 * v0);
  // Kept vertices stay on the sphere; the input's vertices stay within the bound of the new
  // surface (checked here by brute force on a sample, independently of the stats).
  for (const Vec3& p : m.vertices) EXPECT_LE(std::abs(p.norm() - r), max_error);
  EXPECT_LE(st.max_error, max_error * (1 + 1e-6));
  EXPECT_GT(st.max_error, 0.0);
  double sampled = 0;
  for (std::size_t i = 0; i < before.vertices.size(); i += 97)
    sampled = std::max(sampled, distance_to_mesh(before.vertices[i], m));
  EXPECT_LE(sampled, st.max_error * (1 + 1e-9));
  // Coarse triangles bulge inward between their corners: by about the bound, not more.
  EXPECT_GE(st.max_surface_error, 0.0);
  EXPECT_LE(st.max_surface_error, 2 * max_error);
}

TEST(decimate, box_keeps_its_corners) {
  const Vec3 half(5, 3, 2);
  TriMesh m = mesh_shape(model::box(2 * half.x(), 2 * half.y(), 2 * half.z()), at(0.5));
  const TriMesh before = m;
  DecimateOptions o;
  o.max_error = 0.01;
  const DecimateStats st = decimate(m, o);
  EXPECT_TRUE(test::is_valid_solid(m));
  EXPECT_LT(st.triangles_after, st.triangles_before / 10);  // flat faces cost nothing
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
                      (c & 4) ? half.z() : -half.z());
    const double was = distance_to_mesh(corner, before), now = distance_to_mesh(corner, m);
    EXPECT_LE(now, was + o.max_error) << "corner " << c;
  }
  const Box3 b0 = bounding_box(before), b1 = bounding_box(m);
  EXPECT_LE((b0.lo - b1.lo).cwiseAbs().maxCoeff(), o.max_error);
  EXPECT_LE((b0.hi - b1.hi).cwiseAbs().maxCoeff(), o.max_error);
}

TEST(decimate, error_bound_wins_over_the_budget) {
  TriMesh m = mesh_shape(model::sphere(5), at(0.5));
  DecimateOptions o;
  o.target_triangles = 100;
  o.max_error = 1e-3;
  const DecimateStats st = decimate(m, o);
  EXPECT_FALSE(st.reached_target);
  EXPECT_GT(st.triangles_after, o.target_triangles);
  EXPECT_LT(st.triangles_after, st.triangles_before);
  EXPECT_LE(st.max_error, o.max_error * (1 + 1e-6));
  EXPECT_TRUE(test::is_valid_solid(m));
}

// The corkscrew as the STEP writer decimates it (cells of 1/40 of its size, error 1/1000): its
// helix's turns and flat end caps are where collapses could fold triangles over their
// neighbours (OpenMesh's normal-flip guard alone left 7 crossing pairs here).
TEST(decimate, corkscrew_stays_free_of_self_intersections) {
  const model::Shape s = parts::build(*parts::find_part("corkscrew")).front().shape;
  const double size = field::bounds(s).size().maxCoeff();
  MeshOptions mo;
  mo.resolution = size / 40;
  TriMesh m = mesh_shape(s, mo);
  DecimateOptions o;
  o.max_error = size / 1000;
  const DecimateStats st = decimate(m, o);
  EXPECT_LT(st.triangles_after, st.triangles_before / 2);
  EXPECT_LE(st.max_error, o.max_error);
  EXPECT_TRUE(test::is_valid_solid(m));
}

// A large mesh bounded by the surface is decimated in slabs at once, their seams last: on one
// thread or three the same mesh, valid, within the bound of the true surface (a torus in a
// seeded random pose, its distance computed here), and about as coarse as the whole mesh
// decimated in one piece (the seams leave no band of small triangles).
TEST(decimate, slabs_on_any_thread_count_give_one_valid_mesh_within_the_bound) {
  std::mt19937 rng(20261221);
  std::uniform_real_distribution<double> unit(-1, 1), angle(0, 180);
  for (int trial = 0; trial < 2; ++trial) {
    const double R = 10, r = 3, max_error = 0.02;
    const Vec3 axis = Vec3(unit(rng), unit(rng), unit(rng)).normalized();
    const double degrees = angle(rng);
    const Eigen::Matrix3d into_torus =
        Eigen::AngleAxisd(-degrees * pi / 180, axis).toRotationMatrix();
    const auto distance = [&](const Vec3& p) {
      const Vec3 q = into_torus * p;
      return std::abs(std::hypot(std::hypot(q.x(), q.y()) - R, q.z()) - r);
    };
    const TriMesh input = mesh_shape(model::rotate(model::torus(R, r), axis, degrees), at(0.3));
    ASSERT_GE(input.triangles.size(), 40000u) << "too small to be cut into slabs";
    const auto decimated = [&](int threads, bool slabs) {
      TriMesh m = input;
      SCOPED_TRACE(slabs ? "in slabs" : "whole");
      DecimateOptions o;
      o.max_error = max_error;
      o.surface_distance = distance;
      o.bound_surface_distance = true;
      o.threads = threads;
      if (slabs) o.surface_distance_per_worker = [&] { return distance; };
      EXPECT_EQ(decimate(m, o).slabs > 1, slabs);
      return m;
    };
    const TriMesh one = decimated(1, true), three = decimated(3, true), whole = decimated(1, false);
    EXPECT_EQ(one.vertices, three.vertices) << "trial " << trial;
    EXPECT_EQ(one.triangles, three.triangles) << "trial " << trial;
    EXPECT_TRUE(test::is_valid_solid(one)) << "trial " << trial;
    EXPECT_LT(one.triangles.size(), input.triangles.size() / 5);
    EXPECT_LE(double(one.triangles.size()), 1.1 * double(whole.triangles.size()))
        << "trial " << trial << ": whole " << whole.triangles.size();
    // Vertices and edge midpoints are among the points each collapse is checked at.
    double worst = 0;
    for (const Vec3& v : one.vertices) worst = std::max(worst, distance(v));
    for (const Triangle& t : one.triangles)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, distance((one.vertices[t[c]] + one.vertices[t[(c + 1) % 3]]) / 2));
    EXPECT_LE(worst, max_error) << "trial " << trial;
  }
}

TEST(decimate, bad_options_throw) {
  TriMesh m = mesh_shape(model::sphere(1), at(0.2));
  const auto message = [&](const DecimateOptions& o) {
    try {
      decimate(m, o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  DecimateOptions o;
  o.max_error = 0;
  EXPECT_NE(message(o).find("max_error"), std::string::npos);
  o = {};
  o.max_normal_deviation_deg = 180;
  EXPECT_NE(message(o).find("max_normal_deviation_deg"), std::string::npos);
  o = {};
  o.max_aspect_ratio = 0.5;
  EXPECT_NE(message(o).find("max_aspect_ratio"), std::string::npos);
  TriMesh bad = m;
  bad.triangles.push_back(bad.triangles.front());  // a third triangle on three edges
  EXPECT_THROW(decimate(bad), Error);
}

}  // namespace
}  // namespace frep::mesh
