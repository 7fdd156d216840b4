// SPDX-License-Identifier: MIT
// Tests of SampledSurface (distance to a triangle mesh) and of the uniform tessellation of
// parametric surfaces that feeds it.
#include "frep/field/sampled_surface.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include "frep/error.hpp"
#include "frep/field/parametric_tessellation.hpp"
#include "frep/model/parametric.hpp"

namespace frep::field {
namespace {

using Triangles = std::vector<std::array<std::uint32_t, 3>>;
constexpr double kPi = std::numbers::pi;

struct Mesh {
  std::vector<Vec3> vertices;
  Triangles triangles;
};

Mesh tessellate(const model::Shape& shape, int samples, bool outward = true) {
  Mesh m;
  tessellate_uniform(model::parametric_surface(shape), samples, m.vertices, m.triangles);
  if (outward) orient_outward(m.vertices, m.triangles);
  return m;
}

double signed_volume(const Mesh& m) {
  double v6 = 0;
  for (const auto& t : m.triangles) {
    v6 += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  }
  return v6 / 6;
}

Vec3 normal_of(const Mesh& m, const std::array<std::uint32_t, 3>& t) {
  const Vec3& a = m.vertices[t[0]];
  return (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a);
}

// Every undirected edge in exactly two triangles, once in each direction.
::testing::AssertionResult is_closed_manifold(const Mesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    if (count != 1) {
      return ::testing::AssertionFailure()
             << "edge " << edge.first << "->" << edge.second << " used " << count << " times";
    }
    if (!directed.contains({edge.second, edge.first})) {
      return ::testing::AssertionFailure()
             << "edge " << edge.first << "->" << edge.second << " has no opposite";
    }
  }
  return ::testing::AssertionSuccess();
}

std::size_t undirected_edge_count(const Mesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  return edges.size();
}

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Reference unsigned distance by brute force and a different method than the library's
// (projection onto the plane, inside test by edge orientation, else the nearest edge).
double brute_distance(const Mesh& m, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : m.triangles) {
    const Vec3& a = m.vertices[t[0]];
    const Vec3& b = m.vertices[t[1]];
    const Vec3& c = m.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    double d =
        std::min({segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
    if (n.squaredNorm() > 0) {
      const Vec3 q = p - n * (n.dot(p - a) / n.squaredNorm());
      if (n.dot((b - a).cross(q - a)) >= 0 && n.dot((c - b).cross(q - b)) >= 0 &&
          n.dot((a - c).cross(q - c)) >= 0) {
        d = std::min(d, (p - q).norm());
      }
    }
    best = std::min(best, d);
  }
  return best;
}

// The largest gap between an inscribed mesh of a sphere of radius r (centred at 0) and the
// sphere: r minus the distance of the nearest triangle plane to the centre.
double sphere_chord_error(const Mesh& m, double r) {
  double worst = 0;
  for (const auto& t : m.triangles) {
    const Vec3 n = normal_of(m, t).normalized();
    worst = std::max(worst, r - std::abs(n.dot(m.vertices[t[0]])));
  }
  return worst;
}

// A regular tetrahedron: its dihedral angle (70.5°) is sharp enough that a single face normal
// gives the wrong sign in parts of the edge and vertex regions.
Mesh tetrahedron() {
  Mesh m;
  m.vertices = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  m.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  orient_outward(m.vertices, m.triangles);
  return m;
}

// The tetrahedron with the face at vertex 0 cut into a fan of `k` + 1 slivers there (plus a
// strip along the far edge): same solid, but a count-weighted vertex normal at 0 would be
// dominated by that face.
Mesh fanned_tetrahedron(int k) {
  Mesh m = tetrahedron();
  auto face = std::find_if(m.triangles.begin(), m.triangles.end(),
                           [](const auto& t) { return t[0] == 0 || t[1] == 0 || t[2] == 0; });
  auto f = *face;
  while (f[0] != 0) f = {f[1], f[2], f[0]};
  m.triangles.erase(face);
  const std::uint32_t b = f[1], c = f[2];
  const Vec3 a_pos = m.vertices[0], b_pos = m.vertices[b], c_pos = m.vertices[c];
  std::vector<std::uint32_t> chain = {b};
  for (int i = 1; i <= k; ++i) {
    const double t = static_cast<double>(i) / (k + 1);
    m.vertices.push_back(0.9 * ((1 - t) * b_pos + t * c_pos) + 0.1 * a_pos);
    chain.push_back(static_cast<std::uint32_t>(m.vertices.size() - 1));
  }
  chain.push_back(c);
  for (std::size_t i = 0; i + 1 < chain.size(); ++i)
    m.triangles.push_back({0, chain[i], chain[i + 1]});
  for (std::size_t i = chain.size() - 1; i >= 2; --i)
    m.triangles.push_back({b, chain[i], chain[i - 1]});
  return m;
}

TEST(SampledSurface, value_sign_uses_angle_weighted_vertex_normals) {
  const Mesh plain = tetrahedron();
  std::vector<Vec3> normals;  // of the three faces at vertex 0; the fanned one first
  for (const auto& t : plain.triangles) {
    if (t[0] == 0 || t[1] == 0 || t[2] == 0) normals.push_back(normal_of(plain, t).normalized());
  }
  ASSERT_EQ(normals.size(), 3u);
  const Mesh m = fanned_tetrahedron(12);
  ASSERT_TRUE(is_closed_manifold(m));
  ASSERT_NEAR(signed_volume(m), signed_volume(plain), 1e-12);
  const SampledSurface s(m.vertices, m.triangles, true);
  // Directions in vertex 0's outer region, mostly away from the fanned face: v0 is the closest
  // point, so the value is exactly +delta.
  const double delta = 0.2;
  for (const double w : {0.05, 0.1, 0.2, 1.0 / 3.0, 0.8}) {
    const Vec3 dir = (w * normals[0] + 0.5 * (1 - w) * (normals[1] + normals[2])).normalized();
    EXPECT_NEAR(s.value(m.vertices[0] + delta * dir), delta, 1e-12) << "w = " << w;
  }
}

TEST(SampledSurface, value_sphere_signed_distance) {
  const double r = 10;
  const Mesh m = tessellate(model::parametric_sphere(r), 128);
  const double chord = sphere_chord_error(m, r);
  ASSERT_GT(chord, 0);
  ASSERT_LT(chord, 0.01);
  const SampledSurface s(m.vertices, m.triangles, true);
  ASSERT_TRUE(s.closed());

  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> coord(-2 * r, 2 * r);
  int inside = 0, outside = 0;
  double max_error = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p(coord(rng), coord(rng), coord(rng));
    const double exact = p.norm() - r;
    const double got = s.value(p);
    // Distances to two surfaces differ by at most their gap; between them the sign may differ,
    // which adds the gap once more.
    max_error = std::max(max_error, std::abs(got - exact));
    EXPECT_NEAR(got, exact, 2 * chord + 1e-12) << "p = " << p.transpose();
    (exact < 0 ? inside : outside) += 1;
  }
  EXPECT_GT(inside, 200);
  EXPECT_GT(outside, 200);
  EXPECT_LT(max_error, 2 * chord);

  // Just outside a vertex its nearest point is the vertex itself (the mesh is inscribed), so the
  // value is exact there and its sign comes from the vertex pseudo-normal.
  for (std::size_t k = 0; k < m.vertices.size(); k += 97) {
    const Vec3 dir = m.vertices[k].normalized();
    EXPECT_NEAR(s.value(m.vertices[k] + 0.05 * dir), 0.05, 1e-9);
    EXPECT_LT(s.value(m.vertices[k] - 0.05 * dir), -0.05 + 2 * chord);
  }
}

TEST(SampledSurface, value_sign_at_sharp_edges_and_vertices) {
  const Mesh m = tetrahedron();
  const SampledSurface s(m.vertices, m.triangles, true);
  const double delta = 0.3;
  for (const auto& t : m.triangles) {
    const Vec3 n1 = normal_of(m, t).normalized();
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      // The other triangle on edge (a, b) runs it as (b, a).
      Vec3 n2 = Vec3::Zero();
      for (const auto& o : m.triangles) {
        for (int j = 0; j < 3; ++j) {
          if (o[j] == b && o[(j + 1) % 3] == a) n2 = normal_of(m, o).normalized();
        }
      }
      ASSERT_GT(n2.norm(), 0.5);
      const Vec3 mid = 0.5 * (m.vertices[a] + m.vertices[b]);
      // Directions in the edge's outer region, mostly along one face: n1·dir < 0 for the
      // second one, so a face normal alone would call the point inside.
      for (const double w : {0.1, 0.5, 0.9}) {
        const Vec3 dir = (w * n1 + (1 - w) * n2).normalized();
        EXPECT_NEAR(s.value(mid + delta * dir), delta, 1e-12) << "edge " << a << "-" << b;
      }
      // A vertex's outer region holds every positive mix of its faces' normals.
      EXPECT_NEAR(s.value(m.vertices[a] + delta * (m.vertices[a].normalized())), delta, 1e-12);
    }
  }
  // Inside, the distance is the nearest face plane's.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-1.5, 1.5);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(coord(rng), coord(rng), coord(rng));
    double plane = -std::numeric_limits<double>::infinity();
    for (const auto& t : m.triangles) {
      const Vec3 n = normal_of(m, t).normalized();
      plane = std::max(plane, n.dot(p - m.vertices[t[0]]));
    }
    const double unsigned_d = brute_distance(m, p);
    if (plane < 0) {
      ++inside;
      EXPECT_NEAR(s.value(p), plane, 1e-12) << "p = " << p.transpose();
    } else {
      EXPECT_NEAR(s.value(p), unsigned_d, 1e-12) << "p = " << p.transpose();
    }
  }
  EXPECT_GT(inside, 50);
}

TEST(SampledSurface, value_matches_brute_force_on_torus) {
  const double big = 10, small = 3;
  const Mesh m = tessellate(model::parametric_torus(big, small), 24);
  const SampledSurface s(m.vertices, m.triangles, true);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> coord(-16, 16);
  for (int i = 0; i < 400; ++i) {
    const Vec3 p(coord(rng), coord(rng), coord(rng));
    const double d = s.value(p);
    ASSERT_NEAR(std::abs(d), brute_distance(m, p), 1e-9) << "p = " << p.transpose();
    const double ring = std::hypot(std::hypot(p.x(), p.y()) - big, p.z()) - small;
    // Away from the facets (chord error < 0.5 at 24 samples) the sign is the torus's.
    if (std::abs(ring) > 0.5) {
      EXPECT_EQ(d < 0, ring < 0) << "p = " << p.transpose();
    }
  }
}

// Each query starts from the triangle nearest the thread's previous query: the answers must not
// depend on that. The same points, asked in a shuffled order and each after a far point, give
// bit-identical values and gradients, and value_and_gradient() gives value() and gradient().
TEST(SampledSurface, answers_do_not_depend_on_the_previous_query) {
  const Mesh m = tessellate(model::parametric_torus(10, 3), 48);
  const SampledSurface s(m.vertices, m.triangles, true);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-14, 14);
  std::vector<Vec3> points;
  // Near the surface (where hints matter most), at a vertex (a tie of several triangles), far.
  for (int i = 0; i < 300; ++i) {
    const Vec3 p(coord(rng), coord(rng), 0.3 * coord(rng));
    points.push_back(p);
  }
  for (int i = 0; i < 20; ++i)
    points.push_back(m.vertices[std::size_t(i) * 37 % m.vertices.size()]);
  points.push_back({500, -300, 40});
  std::vector<double> value;
  std::vector<Vec3> gradient;
  for (const Vec3& p : points) {
    value.push_back(s.value(p));
    gradient.push_back(s.gradient(p));
  }
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  for (const std::size_t i : order) {
    (void)s.value({-400, 250, -90});  // a far query in between: a hint far from points[i]
    const auto [v, g] = s.value_and_gradient(points[i]);
    EXPECT_EQ(v, value[i]) << "p = " << points[i].transpose();
    EXPECT_EQ(g, gradient[i]) << "p = " << points[i].transpose();
    EXPECT_NEAR(std::abs(v), brute_distance(m, points[i]), 1e-9) << "p = " << points[i].transpose();
  }
}

TEST(SampledSurface, value_open_surface_is_unsigned) {
  // The unit square in z = 0, as two triangles.
  const std::vector<Vec3> square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const SampledSurface s(square, {{0, 1, 2}, {0, 2, 3}}, false);
  EXPECT_FALSE(s.closed());
  EXPECT_NEAR(s.value({0.5, 0.5, -0.3}), 0.3, 1e-15);
  EXPECT_NEAR(s.value({0.25, 0.75, 0.3}), 0.3, 1e-15);
  EXPECT_NEAR(s.value({2, 0.5, 0}), 1, 1e-15);
  EXPECT_NEAR(s.value({2, 2, 1}), std::sqrt(3.0), 1e-15);
  EXPECT_EQ(s.value({0.5, 0.5, 0}), 0);

  // The paper's open tube (eq. 5), radius 2 and height 2π: positive on both sides.
  const Mesh tube = tessellate(model::parametric_cylinder(2, 2, 1), 64, false);
  const SampledSurface t(tube.vertices, tube.triangles, false);
  EXPECT_NEAR(t.value({0, 0, kPi}), 2, 0.01);
  EXPECT_NEAR(t.value({3, 0, kPi}), 1, 0.01);
  EXPECT_NEAR(t.value({0, 0, -1}), std::sqrt(5.0), 0.01);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-4, 8);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p(coord(rng) - 2, coord(rng) - 2, coord(rng));
    ASSERT_NEAR(t.value(p), brute_distance(tube, p), 1e-9) << "p = " << p.transpose();
  }
}

TEST(SampledSurface, value_never_nan) {
  const Mesh m = tessellate(model::parametric_sphere(1), 16);
  const SampledSurface s(m.vertices, m.triangles, true);
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(s.value({inf, 0, 0}), inf);
  EXPECT_FALSE(std::isnan(s.value({nan, 0, 0})));
  EXPECT_FALSE(std::isnan(s.value({1e300, -1e300, 0})));
  EXPECT_FALSE(s.gradient({nan, 0, 0}).hasNaN());
  // On a vertex, an edge and a face: zero, with a finite gradient.
  const Vec3 on_edge = 0.5 * (m.vertices[m.triangles[5][0]] + m.vertices[m.triangles[5][1]]);
  for (const Vec3& p : {m.vertices[3], on_edge}) {
    EXPECT_NEAR(s.value(p), 0, 1e-15);
    EXPECT_FALSE(s.gradient(p).hasNaN());
  }
}

TEST(SampledSurface, interval) {
  const double r = 10;
  const Mesh m = tessellate(model::parametric_sphere(r), 48);
  const SampledSurface s(m.vertices, m.triangles, true);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> centre(-15, 15);
  std::uniform_real_distribution<double> size(0.01, 8);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int i = 0; i < 300; ++i) {
    const Vec3 c(centre(rng), centre(rng), centre(rng));
    const Vec3 half(size(rng), size(rng), size(rng));
    const Box3 box{c - half, c + half};
    const Interval iv = s.interval(box);
    ASSERT_LE(iv.lo, iv.hi);
    // Exactly the Lipschitz-1 width, so a box far enough away is proven outside.
    EXPECT_NEAR(iv.hi - iv.lo, 2 * half.norm(), 1e-9);
    for (int k = 0; k < 30; ++k) {
      // Corners included: they reach the bound's worst case.
      const Vec3 t =
          k < 8 ? Vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1) : Vec3(unit(rng), unit(rng), unit(rng));
      const Vec3 p = box.lo + t.cwiseProduct(box.hi - box.lo);
      const double v = s.value(p);
      ASSERT_TRUE(iv.contains(v)) << "box " << box.lo.transpose() << " / " << box.hi.transpose()
                                  << " value " << v << " not in [" << iv.lo << ", " << iv.hi << "]";
    }
  }
  EXPECT_TRUE(s.interval({Vec3(20, 20, 20), Vec3(21, 21, 21)}).all_outside());
  EXPECT_TRUE(s.interval({Vec3(-1, -1, -1), Vec3(1, 1, 1)}).all_inside());
  const Interval whole = s.interval(Box3::infinite());
  EXPECT_TRUE(std::isinf(whole.lo) && std::isinf(whole.hi) && whole.lo < 0);
}

TEST(SampledSurface, gradient) {
  const double r = 10;
  const Mesh m = tessellate(model::parametric_sphere(r), 96);
  const SampledSurface s(m.vertices, m.triangles, true);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(-20, 20);
  int tested = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p(coord(rng), coord(rng), coord(rng));
    if (std::abs(p.norm() - r) < 1 || p.norm() < 2) continue;  // near a facet or the centre
    ++tested;
    const Vec3 g = s.gradient(p);
    EXPECT_NEAR(g.norm(), 1, 1e-12);
    // Outward both outside and inside: the gradient of a signed distance.
    EXPECT_GT(g.dot(p.normalized()), 0.995) << "p = " << p.transpose();
  }
  EXPECT_GT(tested, 500);
  // On the surface: the (normalised) pseudo-normal, here close to the radial direction.
  for (std::size_t k = 0; k < m.vertices.size(); k += 131) {
    const Vec3 g = s.gradient(m.vertices[k]);
    EXPECT_NEAR(g.norm(), 1, 1e-12);
    EXPECT_GT(g.dot(m.vertices[k].normalized()), 0.999);
  }
}

TEST(SampledSurface, bounds) {
  const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {-3, 1, 5}};
  const SampledSurface s(v, {{0, 1, 2}}, false);  // vertex 3 unused, still in the box
  EXPECT_EQ(s.bounds().lo, Vec3(-3, 0, 0));
  EXPECT_EQ(s.bounds().hi, Vec3(1, 2, 5));
}

TEST(SampledSurface, constructor_rejects_bad_meshes) {
  const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  try {
    SampledSurface s(v, {{0, 1, 2}, {0, 2, 12345}}, false);
    FAIL() << "an index out of range was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidParameter);
    EXPECT_NE(std::string(e.what()).find("12345"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("triangle 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SampledSurface(v, {}, true), Error);
  EXPECT_THROW(SampledSurface({}, {{0, 0, 0}}, true), Error);
  EXPECT_THROW(SampledSurface({{0, 0, 0}, {1, 0, 0}, {0, std::nan(""), 0}}, {{0, 1, 2}}, false),
               Error);
}

TEST(SampledSurface, tessellate_uniform_sphere_is_closed) {
  const int n = 128;
  const double r = 10;
  const Mesh raw = tessellate(model::parametric_sphere(r), n, false);
  // A seam welded and two poles collapsed: n columns of n - 1 rings, plus the poles.
  EXPECT_EQ(raw.vertices.size(), static_cast<std::size_t>(n * (n - 1) + 2));
  EXPECT_EQ(raw.triangles.size(), static_cast<std::size_t>(2 * n * (n - 1)));
  EXPECT_TRUE(is_closed_manifold(raw));
  const auto euler = static_cast<long>(raw.vertices.size()) -
                     static_cast<long>(undirected_edge_count(raw)) +
                     static_cast<long>(raw.triangles.size());
  EXPECT_EQ(euler, 2);
  // The poles are single vertices on the axis.
  EXPECT_EQ(std::count_if(raw.vertices.begin(), raw.vertices.end(),
                          [&](const Vec3& p) { return std::abs(std::abs(p.z()) - r) < 1e-12; }),
            2);
  // For eq. 4, ∂r/∂u × ∂r/∂v = -r sin v · r(u, v) points inward, and the triangles follow it.
  for (const auto& t : raw.triangles) {
    ASSERT_LT(normal_of(raw, t).dot(raw.vertices[t[0]] + raw.vertices[t[1]] + raw.vertices[t[2]]),
              0);
  }
  EXPECT_LT(signed_volume(raw), 0);

  Mesh m = raw;
  orient_outward(m.vertices, m.triangles);
  EXPECT_TRUE(is_closed_manifold(m));
  const double exact = 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_GT(signed_volume(m), 0);
  EXPECT_NEAR(signed_volume(m), exact, 0.01 * exact);
}

TEST(SampledSurface, tessellate_uniform_torus_is_closed) {
  const int n = 128;
  const double big = 10, small = 3;
  const Mesh m = tessellate(model::parametric_torus(big, small), n, false);
  EXPECT_EQ(m.vertices.size(), static_cast<std::size_t>(n * n));
  EXPECT_EQ(m.triangles.size(), static_cast<std::size_t>(2 * n * n));
  EXPECT_TRUE(is_closed_manifold(m));
  const auto euler = static_cast<long>(m.vertices.size()) -
                     static_cast<long>(undirected_edge_count(m)) +
                     static_cast<long>(m.triangles.size());
  EXPECT_EQ(euler, 0);
  // Eq. 9's ∂r/∂u × ∂r/∂v points out of the tube: every triangle agrees with it.
  for (const auto& t : m.triangles) {
    const Vec3 c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3;
    const Vec3 ring = big * Vec3(c.x(), c.y(), 0).normalized();
    ASSERT_GT(normal_of(m, t).dot(c - ring), 0);
  }
  Mesh oriented = m;
  orient_outward(oriented.vertices, oriented.triangles);
  EXPECT_EQ(oriented.triangles, m.triangles);  // already outward: unchanged
  const double exact = 2 * kPi * kPi * big * small * small;
  EXPECT_GT(signed_volume(m), 0);
  EXPECT_NEAR(signed_volume(m), exact, 0.01 * exact);
}

TEST(SampledSurface, tessellate_uniform_open_tube_has_two_rims) {
  const int n = 32;
  const Mesh m = tessellate(model::parametric_cylinder(2, 2, 1), n, false);
  EXPECT_EQ(m.vertices.size(), static_cast<std::size_t>(n * (n + 1)));
  EXPECT_EQ(m.triangles.size(), static_cast<std::size_t>(2 * n * n));
  EXPECT_FALSE(is_closed_manifold(m));
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  int rim = 0;
  for (const auto& [edge, count] : edges) {
    EXPECT_LE(count, 2);
    if (count == 1) {
      ++rim;
      const double z = m.vertices[edge.first].z();
      EXPECT_TRUE(std::abs(z) < 1e-12 || std::abs(z - 2 * kPi) < 1e-12) << z;
    }
  }
  EXPECT_EQ(rim, 2 * n);
}

TEST(SampledSurface, orient_outward_flips_an_inward_mesh) {
  Mesh m = tessellate(model::parametric_torus(5, 1), 32, false);
  const double volume = signed_volume(m);
  ASSERT_GT(volume, 0);
  Mesh flipped = m;
  for (auto& t : flipped.triangles) std::swap(t[0], t[1]);
  ASSERT_LT(signed_volume(flipped), 0);
  orient_outward(flipped.vertices, flipped.triangles);
  EXPECT_NEAR(signed_volume(flipped), volume, 1e-9 * volume);
  EXPECT_TRUE(is_closed_manifold(flipped));
  // Far from the origin the result must not change.
  for (auto& p : flipped.vertices) p += Vec3(1e6, -2e6, 3e6);
  for (auto& t : flipped.triangles) std::swap(t[0], t[1]);
  orient_outward(flipped.vertices, flipped.triangles);
  for (auto& p : flipped.vertices) p -= Vec3(1e6, -2e6, 3e6);
  EXPECT_GT(signed_volume(flipped), 0);
}

TEST(SampledSurface, tessellate_uniform_rejects_bad_input) {
  const model::ParametricSurface sphere = model::parametric_surface(model::parametric_sphere(1));
  std::vector<Vec3> v;
  Triangles t;
  EXPECT_THROW(tessellate_uniform(sphere, 2, v, t), Error);
  model::ParametricSurface empty = sphere;
  empty.domain.u1 = empty.domain.u0;
  EXPECT_THROW(tessellate_uniform(empty, 16, v, t), Error);
  // A formula that is not finite away from any pole.
  using namespace model::vars;
  model::ParametricSurface bad = sphere;
  bad.r[0] = model::log(u - 1);
  try {
    tessellate_uniform(bad, 16, v, t);
    FAIL() << "a non-finite sample was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Evaluation);
  }
}

}  // namespace
}  // namespace frep::field
