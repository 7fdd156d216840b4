// SPDX-License-Identifier: MIT
// The built-in sample models: the paper's examples built from the model layer.
#include "frep/parts/samples.hpp"

#include <cmath>

#include "frep/model.hpp"

namespace frep::parts {
namespace {

using namespace frep::model;

// Fig. 7: a cylindrical shaft merged with a conical (truncated-cone) head, rounded where they
// meet.
Shape rivet() {
  const double shaft_r = 2, shaft_h = 12;
  const Shape shaft = cylinder(shaft_r, shaft_h);
  const Shape head = translate(truncated_cone(4, 2, 3), 0, 0, shaft_h);
  return round_union(shaft, head, 0.5);
}

// Fig. 10-13: two races (cylinder rings cut by toroidal grooves, eq. 9) and 15 balls on the
// pitch circle with 0.2 mm clearance to the grooves.
Shape ball_bearing() {
  const double bore = 20, outside = 47, width = 14, ball_r = 3, clearance = 0.2;
  const double pitch_r = (bore + outside) / 4;
  const double groove_r = ball_r + clearance;
  const Shape groove = translate(torus(pitch_r, groove_r), 0, 0, width / 2);
  const Shape outer =
      subtract({cylinder(outside / 2, width), cylinder(pitch_r + 2, width + 2), groove});
  const Shape inner = subtract({cylinder(pitch_r - 2, width), cylinder(bore / 2, width), groove});
  const Shape balls = polar_array(translate(sphere(ball_r), pitch_r, 0, width / 2), 15);
  return unite({outer, inner, balls});
}

// Fig. 2: the quadrics of eq. 1-2 (ellipsoid, sphere, cone, cylinder), side by side.
Shape quadrics() {
  const Shape ellipsoid_q =
      quadric(QuadricCoefficients{.A = 1 / 25.0, .B = 1 / 9.0, .C = 1 / 4.0, .K = -1});
  const Shape sphere_q = quadric(QuadricCoefficients{.A = 1, .B = 1, .C = 1, .K = -16});
  // (x² + y²) cos²θ - z² sin²θ, θ = 30°, cut to a double cone of height 8.
  const double c2 = 0.75, s2 = 0.25;
  const Shape cone_q =
      intersect(quadric(QuadricCoefficients{.A = c2, .B = c2, .C = -s2}), box(10, 10, 8));
  const Shape cylinder_q =
      intersect(quadric(QuadricCoefficients{.A = 1, .B = 1, .K = -9}), box(8, 8, 8));
  return unite({translate(ellipsoid_q, -21, 0, 0), translate(sphere_q, -8, 0, 0),
                translate(cone_q, 3, 0, 0), translate(cylinder_q, 14, 0, 0)});
}

// Eq. 13: the corkscrew's handle, a super-elliptic blend of a sphere and a cylinder, cut to a
// finite length.
Shape handle() {
  using namespace frep::model::vars;
  const Expr rxy = sqrt(x * x + y * y), r = sqrt(x * x + y * y + z * z);
  const Expr H = 4 - pow(max(4 - rxy, 0.0), 3) - pow(max(7 - r, 0.0), 3);
  return intersect(implicit(H), box(16, 16, 24));
}

// A helical compression spring: a circle swept along a helix (the sweep node).
Shape spring() {
  const double wire_r = 0.8, mean_r = 6, pitch = 3, turns = 6;
  return helical_sweep(translate(sphere(wire_r), mean_r, 0, 0), pitch, turns);
}

// Fig. 14-16: the seashell helix (eq. 10, thickened), a shaft cylinder and the blended handle.
Shape corkscrew() {
  const Shape shell = scale(parametric_seashell(3, 0.25), 3.0);  // tip down, top near z = 0
  const Shape shaft = cylinder(1.2, 18);
  const Shape grip = translate(rotate(handle(), Vec3::UnitY(), 90), 0, 0, 20);
  return unite({shell, round_union(shaft, grip, 1.0)});
}

constexpr Sample kSamples[] = {
    {"rivet", "rivet with a conical head, rounded at the joint (paper fig. 7)", &rivet},
    {"ball_bearing", "radial ball bearing, 15 balls, 0.2 mm clearance (paper fig. 10-13)",
     &ball_bearing},
    {"quadrics", "ellipsoid, sphere, cone and cylinder as quadrics (paper fig. 2, eq. 1-2)",
     &quadrics},
    {"handle", "super-elliptic blend of a sphere and a cylinder (paper eq. 13)", &handle},
    {"spring", "helical compression spring: a circle swept along a helix", &spring},
    {"corkscrew", "seashell helix, shaft and blended handle (paper fig. 14-16, eq. 10-13)",
     &corkscrew},
};

}  // namespace

std::span<const Sample> samples() {
  return kSamples;
}

const Sample* find_sample(std::string_view name) {
  for (const auto& s : kSamples)
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace frep::parts
