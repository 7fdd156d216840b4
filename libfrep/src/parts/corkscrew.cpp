// SPDX-License-Identifier: MIT
// The paper's corkscrew (fig. 14-16): a seashell helix (eq. 10, thickened), a shaft cylinder and
// a handle from the super-elliptic blend of eq. 13, rounded onto the shaft.
#include <cmath>
#include <numbers>

#include "families.hpp"
#include "frep/model/blends.hpp"
#include "frep/model/booleans.hpp"
#include "frep/model/expr.hpp"
#include "frep/model/formula.hpp"
#include "frep/model/parametric.hpp"
#include "frep/model/primitives.hpp"
#include "frep/model/transforms.hpp"
#include "part_util.hpp"

namespace frep::parts {
namespace {

using namespace model;

// Height of the unit seashell of eq. 10 (thickness 0): z runs from 2 - e - e² up to 0,
// whatever k (see parametric_seashell).
const double kShellHeight = std::numbers::e * std::numbers::e + std::numbers::e - 2;
// The handle of eq. 13 in its own units: a bar of radius 4 - 4^(1/3) with a bulb, cut to 24.
constexpr double kHandleLength = 24;

Shape unit_handle() {
  using namespace frep::model::vars;
  const Expr rxy = sqrt(x * x + y * y), r = sqrt(x * x + y * y + z * z);
  const Expr H = 4 - pow(max(4 - rxy, 0.0), 3) - pow(max(7 - r, 0.0), 3);
  return model::intersect(implicit(H), box(16, 16, kHandleLength));
}

std::vector<Body> make_corkscrew(const Values& v) {
  const double s = v.at("helix_length") / kShellHeight;
  const double hs = v.at("handle_length") / kHandleLength;
  const double shaft_length = v.at("shaft_length"), smoothing = v.at("smoothing");
  // The seashell's tip points down; its top (the pole at u = 0) sits at the origin, the foot of
  // the shaft.
  const Shape shell = scale(parametric_seashell(v.at("turns"), v.at("thickness") / s), s);
  const Shape shaft = cylinder(v.at("shaft_diameter") / 2, shaft_length);
  const Shape grip =
      translate(scale(rotate(unit_handle(), Vec3::UnitY(), 90), hs), 0, 0, shaft_length + 2 * hs);
  const Shape top = smoothing > 0 ? round_union(shaft, grip, smoothing) : model::unite(shaft, grip);
  return {{"corkscrew", model::unite(shell, top), detail::material("stainless_steel")}};
}

}  // namespace

std::vector<Part> corkscrew_parts() {
  Part p;
  p.name = "corkscrew";
  p.description =
      "corkscrew: seashell helix, shaft and super-elliptic handle (paper fig. 14-16, eq. 10-13)";
  p.params = {
      {"turns", 3, 1, 10, "", "turns of the helix (k of eq. 10)", false},
      {"helix_length", 24, 5, 300, "mm", "height of the helix below the shaft", false},
      {"thickness", 0.75, 0.05, 10, "mm", "thickness of the helix's blade", false},
      {"shaft_diameter", 2.4, 0.5, 30, "mm", "diameter of the shaft", false},
      {"shaft_length", 18, 2, 500, "mm", "length of the shaft, from the helix's top to the handle",
       false},
      {"handle_length", 24, 5, 500, "mm", "length of the handle; its section scales with it",
       false},
      {"smoothing", 1, 0, 10, "mm", "radius of the round blend of shaft and handle; 0 = sharp",
       false},
  };
  p.make = make_corkscrew;
  return {p};
}

}  // namespace frep::parts
