// SPDX-License-Identifier: MIT
// A catalogue of test shapes covering every model node kind, each with a region to sample.
#pragma once

#include <cmath>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include "frep/field/bounds.hpp"
#include "frep/geometry.hpp"
#include "frep/model.hpp"
#include "frep/parts/samples.hpp"

namespace frep::test {

/// Whether field::bounds of a catalogue shape must be finite.
enum class Bounded { Yes, No, Either };

struct CatalogueShape {
  std::string name;
  model::Shape shape;
  Box3 region;  ///< where random points are drawn: holds the solid's interesting part
  Bounded bounded = Bounded::Yes;
};

/// gtest prints a catalogue entry by its name.
inline void PrintTo(const CatalogueShape& c, std::ostream* os) {
  *os << c.name;
}

inline Box3 region(const Vec3& lo, const Vec3& hi) {
  return {lo, hi};
}
inline Box3 region(double h) {
  return {Vec3::Constant(-h), Vec3::Constant(h)};
}

/// The primitives (implicit, formula and parametric kinds).
inline std::vector<CatalogueShape> primitive_catalogue() {
  using namespace model;
  using namespace model::vars;
  const double pi = std::numbers::pi;
  std::vector<CatalogueShape> c;
  c.push_back({"sphere", sphere(3), region(5)});
  c.push_back({"ellipsoid", ellipsoid(5, 3, 2), region(7)});
  c.push_back({"box", box(2, 4, 6), region(5)});
  c.push_back({"cylinder", cylinder(2, 5), region({-4, -4, -2}, {4, 4, 7})});
  c.push_back({"cone", cone(3, 4), region({-5, -5, -2}, {5, 5, 6})});
  c.push_back({"truncated_cone", truncated_cone(3, 1, 4), region({-5, -5, -2}, {5, 5, 6})});
  c.push_back({"torus", torus(5, 1), region({-7, -7, -3}, {7, 7, 3})});
  c.push_back({"half_space", half_space(Vec3(1, 2, 2).normalized(), 1), region(5), Bounded::No});
  c.push_back({"quadric_hyperboloid",
               quadric(QuadricCoefficients{.A = 1, .B = 1, .C = -1, .K = -1}), region(4),
               Bounded::No});
  c.push_back({"quadric_tilted_ellipsoid",
               quadric(QuadricCoefficients{.A = 2,
                                           .B = 3,
                                           .C = 4,
                                           .D = 0.5,
                                           .E = 0.2,
                                           .F = -0.3,
                                           .G = 1,
                                           .H = -1,
                                           .J = 0.5,
                                           .K = -10}),
               region(4), Bounded::Either});
  c.push_back({"implicit_trig",
               implicit(sqrt(x * x + y * y + z * z) - 3 + 0.5 * sin(2 * x) * cos(3 * y)), region(5),
               Bounded::No});
  c.push_back({"implicit_exp_log", implicit(log(x * x + y * y + 1) + exp(0.3 * z) - 3), region(6),
               Bounded::No});
  c.push_back({"implicit_atan2", implicit(sqrt(x * x + y * y) - 2 - 0.5 * cos(3 * atan2(y, x) + z)),
               region(4), Bounded::No});
  c.push_back({"implicit_pow_abs", implicit(pow(abs(x), 3) + pow(abs(y), 3) + pow(abs(z), 3) - 8),
               region(3), Bounded::No});
  c.push_back(
      {"implicit_pow_odd", implicit(pow(x, 3) + y * y + z * z - 4), region(3), Bounded::No});
  c.push_back({"implicit_pow_variable_exponent",
               implicit(pow(x * x + 1, 0.25 * z + 0.5) + y * y - 4), region(3), Bounded::No});
  c.push_back({"implicit_mod",
               implicit(max(sqrt(x * x + y * y + z * z) - 4, abs(mod(x, 2) - 1) - 0.5)), region(5),
               Bounded::No});
  c.push_back({"implicit_floor", implicit(max(sqrt(x * x + y * y + z * z) - 4, z - 0.5 * floor(x))),
               region(5), Bounded::No});
  c.push_back({"implicit_misc_ops",
               implicit(square(x) / (1 + square(y)) + atan(z) + 0.1 * tan(0.1 * x) +
                        0.2 * asin(0.05 * y) + 0.2 * acos(0.05 * z) + 0.1 * sign(x) +
                        0.05 * round(y) + 0.05 * ceil(z) + min(x, y) * 0.1 - max(y, z) * 0.1 - 2),
               region(6), Bounded::No});
  c.push_back({"implicit_with_bounds",
               implicit(x * x + y * y + z * z - 4, Box3{Vec3::Constant(-2.5), Vec3::Constant(2.5)}),
               region(4)});
  c.push_back({"explicit", explicit_shape(2 + 0.5 * sin(x) * cos(y), -3, 3, -2, 2, 0),
               region({-4, -3, -1}, {4, 3, 4})});
  c.push_back({"parametric_ellipsoid", parametric_ellipsoid(5, 3, 2), region(7)});
  c.push_back({"parametric_sphere", parametric_sphere(4), region(6)});
  c.push_back(
      {"parametric_cylinder", parametric_cylinder(5, 3, 1), region({-7, -5, -2}, {7, 5, 9})});
  c.push_back(
      {"parametric_cone", parametric_cone(2, 2, 3, 3, 3), region({-3, -3, -2}, {3, 3, 11})});
  c.push_back({"parametric_truncated_cone", parametric_cone(2, 2, 7, 3, 2),
               region({-3, -3, -2}, {3, 3, 16})});
  c.push_back({"parametric_torus", parametric_torus(5, 1), region({-7, -7, -3}, {7, 7, 3})});
  c.push_back(
      {"parametric_seashell", parametric_seashell(3, 0.3), region({-5, -5, -10}, {5, 5, 3})});
  {
    ParametricDomain d{.u0 = 0,
                       .u1 = 2 * pi,
                       .v0 = 0,
                       .v1 = pi,
                       .periodic_u = true,
                       .pole_v0 = true,
                       .pole_v1 = true};
    c.push_back({"parametric_general_closed",
                 parametric(2 * cos(u) * sin(v), 2 * sin(u) * sin(v), 1.5 * cos(v), d), region(3)});
  }
  return c;
}

/// Composite shapes: booleans, R-functions, blends, transforms, patterns, modifiers, sweeps.
inline std::vector<CatalogueShape> composite_catalogue() {
  using namespace model;
  const Shape a = sphere(3);
  const Shape b = translate(box(3, 3, 3), 2.5, 0, 0);
  const Shape b2 = translate(sphere(2), 4, 0, 0);
  std::vector<CatalogueShape> c;
  c.push_back({"union", unite(a, b), region(6)});
  c.push_back({"union_of_three", unite({a, b, translate(cylinder(1, 4), 0, 0, 2)}), region(7)});
  c.push_back({"intersection", intersect(a, b), region(6)});
  c.push_back({"difference", subtract(a, b), region(6)});
  c.push_back({"r_union", r_unite({a, b}), region(6)});
  c.push_back({"r_intersection", r_intersect({a, b}), region(6)});
  c.push_back({"r_difference", r_subtract({a, b}), region(6)});
  c.push_back({"super_elliptic_union", super_elliptic_union(a, b2, 1, 1.5, 3), region(8)});
  c.push_back({"super_elliptic_intersection", super_elliptic_intersection(a, b2, 0.5, 0.5, 2.5),
               region(8)});
  c.push_back({"displacement_union", displacement_union(a, b2, 0.5, 1, 1), region(8)});
  c.push_back(
      {"displacement_intersection", displacement_intersection(a, b2, 0.3, 1, 2), region(8)});
  c.push_back({"round_union", round_union(a, b2, 1), region(8)});
  c.push_back({"round_intersection", round_intersection(a, b2, 0.5), region(8)});
  c.push_back({"round_difference", round_difference(a, b2, 0.5), region(8)});
  c.push_back({"translate", translate(box(2, 4, 6), 1, -2, 3), region({-3, -6, -2}, {5, 2, 8})});
  c.push_back({"rotate", rotate(box(2, 4, 6), Vec3(1, 1, 0), 30), region(6)});
  c.push_back({"scale", scale(torus(5, 1), Vec3(1, 2, 0.5)), region({-8, -14, -2}, {8, 14, 2})});
  c.push_back({"scale_mirror", scale(translate(cone(2, 3), 1, 0, 0), Vec3(-1, 1, 1)), region(5)});
  c.push_back({"shear", shear(box(2, 2, 2), 0.3, 0, 0.2, 0, 0, 0.1), region(3)});
  {
    Mat4 m = Mat4::Identity();
    m.topLeftCorner<3, 3>() << 1, 0.2, 0, -0.1, 1.5, 0.3, 0, 0, 0.8;
    m.topRightCorner<3, 1>() << 1, 2, -1;
    c.push_back({"affine", affine(cylinder(2, 3), m), region(6)});
  }
  c.push_back({"polar_array", polar_array(translate(sphere(1), 4, 0, 0), 6),
               region({-6, -6, -2}, {6, 6, 2})});
  c.push_back({"polar_array_partial", polar_array(translate(box(1, 1, 1), 3, 0, 0), 4, 90),
               region({-5, -5, -2}, {5, 5, 2})});
  c.push_back({"linear_array", linear_array(sphere(1), 4, Vec3(3, 0, 0)),
               region({-2, -2, -2}, {11, 2, 2})});
  c.push_back({"offset_grow", offset(box(2, 2, 2), 0.5), region(3)});
  c.push_back({"offset_shrink", offset(sphere(3), -1), region(4)});
  c.push_back({"shell", shell(sphere(3), 0.5), region(4)});
  c.push_back({"helical_sweep", helical_sweep(translate(sphere(0.5), 3, 0, 0), 2, 3),
               region({-4, -4, -1}, {4, 4, 7})});
  c.push_back({"involute_gear_spur", involute_gear(GearProfile{.teeth = 12}, 3),
               region({-8, -8, -1}, {8, 8, 4})});
  c.push_back({"involute_gear_herringbone",
               involute_gear(GearProfile{.module = 0.8, .teeth = 15, .shift = 0.2}, 4, 20, true),
               region({-8, -8, -1}, {8, 8, 5})});
  c.push_back({"rack", rack(RackProfile{.teeth = 4}, 3), region({-1, -1, -1}, {14, 7.5, 4})});
  c.push_back({"capsule", make_node(NodeKind::Capsule, {1.5, 3}), region({-3, -3, -3}, {3, 3, 6})});
  c.push_back({"bevel_gear", bevel_gear(BevelGear{.teeth = 12, .pitch_angle = 30, .face_width = 3}),
               region({-8, -8, -1}, {8, 8, 8})});
  c.push_back({"bevel_gear_tredgold",
               bevel_gear(BevelGear{
                   .teeth = 12, .pitch_angle = 30, .face_width = 3, .flank = BevelFlank::Tredgold}),
               region({-8, -8, -1}, {8, 8, 8})});
  return c;
}

inline std::vector<CatalogueShape> full_catalogue() {
  auto c = primitive_catalogue();
  for (auto& s : composite_catalogue()) c.push_back(std::move(s));
  return c;
}

/// full_catalogue() and every sample, each sample in its bounds widened by 1 mm.
inline std::vector<CatalogueShape> catalogue_and_samples() {
  auto c = full_catalogue();
  for (const auto& s : parts::samples()) {
    const model::Shape shape = s.build();
    c.push_back({std::string(s.name), shape, field::bounds(shape).expanded(1.0)});
  }
  return c;
}

}  // namespace frep::test
