// SPDX-License-Identifier: MIT
// Property: every built-in sample and every catalogue part (each body on its own) meshed to a
// tolerance drawn at random is a valid solid (as computed and rounded to float), and where
// mesh_to_tolerance() says it met the tolerance, the mesh lies within it: measured here on the
// shape's field at points of every triangle denser than the ones the mesher checks. Where the
// mesh was volume balanced, its volume is the solid's: compared with a sampled integral of the
// field's sign, the sag of an unbalanced mesh (a third of area x tolerance on a sphere) would fail.
//
// Environment: FREP_SEED (default 15) picks the tolerances, FREP_TOLERANCE_COUNT (default 1)
// how many per body, from 1/200 to 1/40 of the body's largest side.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "frep/error.hpp"
#include "frep/field/batch_eval.hpp"
#include "frep/field/bounds.hpp"
#include "frep/field/gradient_eval.hpp"
#include "frep/field/tape.hpp"
#include "frep/mesh/tolerance.hpp"
#include "frep/mesh/validate.hpp"
#include "frep/model/primitives.hpp"
#include "frep/parts/part.hpp"
#include "frep/parts/samples.hpp"
#include "util/sweep.hpp"

namespace {

using namespace frep;

// |F| / |grad F| at the 6 x 6 lattice points of every triangle (corners included).
double lattice_deviation(const model::Shape& shape, const mesh::TriMesh& m) {
  field::GradientEvaluator eval(field::compile(shape));
  double worst = 0;
  for (const mesh::Triangle& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    for (int i = 0; i <= 5; ++i)
      for (int j = 0; i + j <= 5; ++j) {
        const Vec3 p = a + (i / 5.0) * (b - a) + (j / 5.0) * (c - a);
        const field::ValueGradient vg = eval.eval(p);
        const double g = vg.gradient.norm();
        if (g > 0) worst = std::max(worst, std::abs(vg.value) / g);
      }
  }
  return worst;
}

// The solid's volume by stratified sampling of the sign of F: one point drawn at random in each
// of n^3 cells of the shape's bounds counts the cell as inside or not. Unbiased; only cells the
// surface crosses vary, each by at most h^3 / 2, and a surface of area A crosses fewer than
// 3 A / h^2 of them, which bounds the standard deviation.
struct SampledVolume {
  double volume = 0;
  double sigma = 0;  // upper bound of the standard deviation, for the given area
};

SampledVolume sampled_volume(const model::Shape& shape, double area, int n, std::mt19937_64& rng) {
  const Box3 b = field::bounds(shape);
  const Vec3 h = b.size() / n;
  field::BatchEvaluator eval(field::compile(shape));
  std::uniform_real_distribution<double> jitter(0, 1);
  std::vector<double> x(std::size_t(n) * n), y(x.size()), z(x.size()), f(x.size());
  std::size_t inside = 0;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::size_t q = std::size_t(j) * n + i;
        x[q] = b.lo.x() + (i + jitter(rng)) * h.x();
        y[q] = b.lo.y() + (j + jitter(rng)) * h.y();
        z[q] = b.lo.z() + (k + jitter(rng)) * h.z();
      }
    eval.eval(x, y, z, f);
    for (double v : f) inside += v < 0;
  }
  const double cell = h.prod(), edge = std::cbrt(cell);
  return {double(inside) * cell, 0.5 * cell * std::sqrt(3 * area / (edge * edge))};
}

struct Body {
  std::string name;
  model::Shape shape;
  double exact_volume = 0;  // mm3 by an analytic integral, 0 when unknown
};

// Every sample, and every body of every catalogue part at its defaults.
std::vector<Body> all_bodies() {
  std::vector<Body> bodies;
  for (const auto& s : parts::samples())
    bodies.push_back({"sample " + std::string(s.name), s.build()});
  for (const auto& p : parts::catalogue()) {
    const std::vector<parts::Body> built = parts::build(p);
    // A bearing's balls are alike: the first stands for them.
    for (std::size_t i = 0; i < built.size(); ++i)
      if (built[i].name.rfind("ball_", 0) != 0 || built[i].name == "ball_1")
        bodies.push_back(
            {"part " + std::string(p.name) + " body " + built[i].name, built[i].shape});
  }
  return bodies;
}

TEST(mesh_to_tolerance, ValidAtRandomTolerances) {
  const auto seed = std::uint64_t(test::env_number("FREP_SEED", 15));
  const int count = int(test::env_number("FREP_TOLERANCE_COUNT", 1));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> divisions(40, 200);
  const std::vector<Body> bodies = all_bodies();
  std::size_t meshes = 0, met = 0;
  for (const Body& body : bodies) {
    const double side = field::bounds(body.shape).size().maxCoeff();
    for (int k = 0; k < count; ++k) {
      const double tol = side / divisions(rng);
      const std::string where = body.name + " at tolerance " + format_number(tol) +
                                " (FREP_SEED=" + std::to_string(seed) + ")";
      mesh::ToleranceStats st;
      mesh::TriMesh m;
      try {
        m = mesh::mesh_to_tolerance(body.shape, tol, {}, &st);
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("thinner than the cells"), std::string::npos)
            << where << ": " << e.what();
        continue;
      }
      ++meshes;
      const mesh::MeshValidity v = mesh::validate(m);
      EXPECT_TRUE(v.valid()) << where << ": " << v.summary();
      const mesh::MeshValidity f = mesh::validate(test::rounded_to_float(m));
      EXPECT_TRUE(f.valid()) << where << ", rounded to float: " << f.summary();
      EXPECT_LE(st.triangles, st.uniform_triangles) << where;
      if (st.met) {
        ++met;
        // 5 % over for points between the mesher's own samples, which no finite sampling rules
        // out (measured: 2.2 % on a thread, whose |grad F| is not 1).
        EXPECT_LE(lattice_deviation(body.shape, m), 1.05 * tol) << where;
      }
    }
  }
  std::cout << "tolerance sweep seed " << seed << ": " << meshes << " meshes, " << met
            << " within their tolerance\n";
}

// Property: at the fine tolerances users mesh to (1/2000 to 1/500 of the side, the default
// being 1/2000), a body's mesh holds the solid's volume, against the sampled integral: within
// area x its deviation (no feature lost), and when within its tolerance and volume balanced,
// within 5 % of area x tolerance, where a mesh whose faces all sag inside by their chords would be
// about a third of area x tolerance under. FREP_VOLUME_BODIES (default 6) bodies drawn at random;
// FREP_BODY keeps those whose name holds it.
TEST(mesh_to_tolerance, VolumeAtRandomFineTolerances) {
  const auto seed = std::uint64_t(test::env_number("FREP_SEED", 15));
  const int count = int(test::env_number("FREP_VOLUME_BODIES", 6));
  std::mt19937_64 rng(seed), sampling(seed + 1);
  std::uniform_real_distribution<double> divisions(500, 2000);
  std::vector<Body> bodies = all_bodies();
  std::shuffle(bodies.begin(), bodies.end(), rng);
  if (bodies.size() > std::size_t(count)) bodies.erase(bodies.begin() + count, bodies.end());
  // Smooth solids of random size, whose meshes meet their tolerance, so that the balanced
  // volume is checked whatever the parts drawn: with their exact volumes (analytic integrals).
  std::uniform_real_distribution<double> size(0, 1);
  const double r = 2 + 18 * size(rng);
  bodies.push_back(
      {"sphere r " + format_number(r), model::sphere(r), 4.0 / 3 * std::numbers::pi * r * r * r});
  const double R = 5 + 10 * size(rng), rt = 1 + (R / 2 - 1) * size(rng);
  bodies.push_back({"torus " + format_number(R) + "/" + format_number(rt), model::torus(R, rt),
                    2 * std::numbers::pi * std::numbers::pi * R * rt * rt});
  const double a = 3 + 9 * size(rng), b = 3 + 9 * size(rng), c = 3 + 9 * size(rng);
  bodies.push_back(
      {"ellipsoid " + format_number(a) + "/" + format_number(b) + "/" + format_number(c),
       model::ellipsoid(a, b, c), 4.0 / 3 * std::numbers::pi * a * b * c});
  if (const char* only = std::getenv("FREP_BODY"))  // to reproduce one body's case
    std::erase_if(bodies, [&](const Body& b) { return b.name.find(only) == std::string::npos; });
  double worst = 0;  // largest |volume - sampled| beyond 4 sigma, / (area x tolerance)
  int claimed = 0;   // meshes within their tolerance and volume balanced
  for (const Body& body : bodies) {
    const double side = field::bounds(body.shape).size().maxCoeff();
    const double tol = side / divisions(rng);
    const std::string where = body.name + " at tolerance " + format_number(tol) +
                              " (FREP_SEED=" + std::to_string(seed) + ")";
    mesh::ToleranceStats st;
    const mesh::TriMesh m = mesh::mesh_to_tolerance(body.shape, tol, {}, &st);
    const double area = mesh::surface_area(m), volume = mesh::signed_volume(m);
    const SampledVolume ref = sampled_volume(body.shape, area, 100, sampling);
    const double off = std::abs(volume - ref.volume);
    worst = std::max(worst, std::max(0.0, off - 4 * ref.sigma) / (area * tol));
    std::cout << where << ": " << st.triangles << " triangles, deviation " << st.max_deviation / tol
              << " x tolerance, volume " << volume << " mm3, sampled " << ref.volume << " +- "
              << ref.sigma << ", off " << (off - 4 * ref.sigma) / (area * tol)
              << " x area x tolerance" << (st.volume_balanced ? "" : " (not balanced)")
              << std::endl;
    // A surface within d of the solid's bounds it within area x d; a lost feature would not be.
    EXPECT_LE(off, area * std::max(st.max_deviation, tol) + 4 * ref.sigma)
        << where << ": volume " << volume << " mm3, sampled " << ref.volume << " +- " << ref.sigma
        << " mm3";
    if (body.exact_volume > 0) {
      // The sampler against the integral, and the smooth solid's mesh against both.
      EXPECT_NEAR(ref.volume, body.exact_volume, 4 * ref.sigma) << where;
      EXPECT_TRUE(st.met) << where;
      EXPECT_TRUE(st.volume_balanced) << where;
      EXPECT_LE(std::abs(volume - body.exact_volume), 0.05 * area * tol)
          << where << ": volume " << volume << " mm3, exact " << body.exact_volume << " mm3";
    }
    if (st.met && st.volume_balanced) {
      ++claimed;
      EXPECT_LE(off, 0.05 * area * tol + 4 * ref.sigma)
          << where << ", volume balanced: volume " << volume << " mm3, sampled " << ref.volume
          << " +- " << ref.sigma << " mm3";
    }
  }
  std::cout << "volume sweep seed " << seed << ": worst " << worst
            << " x area x tolerance beyond 4 sigma; " << claimed
            << " within their tolerance and volume balanced\n";
}

}  // namespace
