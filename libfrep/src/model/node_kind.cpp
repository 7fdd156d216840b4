// SPDX-License-Identifier: MIT
// The node kind table.
#include "frep/model/node_kind.hpp"

#include <algorithm>
#include <stdexcept>

namespace frep::model {
namespace {

using P = std::string_view;
constexpr P kNone[] = {""};
constexpr P kSphere[] = {"r"};
constexpr P kEllipsoid[] = {"a", "b", "c"};
constexpr P kBox[] = {"x", "y", "z"};
constexpr P kCylinder[] = {"r", "h"};
constexpr P kCone[] = {"r1", "r2", "h"};
constexpr P kTorus[] = {"R", "r"};
constexpr P kHalfSpace[] = {"nx", "ny", "nz", "d"};
constexpr P kQuadric[] = {"A", "B", "C", "D", "E", "F", "G", "H", "J", "K"};
constexpr P kExplicit[] = {"x0", "x1", "y0", "y1", "base"};
#define FREP_DOMAIN                                                                               \
  "u0", "u1", "v0", "v1", "periodic_u", "periodic_v", "pole_u0", "pole_u1", "pole_v0", "pole_v1", \
      "thickness"
constexpr P kParametric[] = {FREP_DOMAIN};
constexpr P kParEllipsoid[] = {FREP_DOMAIN, "r1", "r2", "r3"};
constexpr P kParCylinder[] = {FREP_DOMAIN, "r1", "r2", "r3"};
constexpr P kParCone[] = {FREP_DOMAIN, "r1", "r2", "r3", "k"};
constexpr P kParTorus[] = {FREP_DOMAIN, "R", "r"};
constexpr P kParSeashell[] = {FREP_DOMAIN, "k"};
#undef FREP_DOMAIN
constexpr P kSuperElliptic[] = {"d1", "d2", "t"};
constexpr P kDisplacement[] = {"a0", "a1", "a2"};
constexpr P kRound[] = {"r"};
constexpr P kTranslate[] = {"x", "y", "z"};
constexpr P kRotate[] = {"ax", "ay", "az", "angle"};
constexpr P kScale[] = {"sx", "sy", "sz"};
constexpr P kShear[] = {"xy", "xz", "yx", "yz", "zx", "zy"};
constexpr P kAffine[] = {"m00", "m01", "m02", "m03", "m10", "m11",
                         "m12", "m13", "m20", "m21", "m22", "m23"};
constexpr P kPolar[] = {"n", "angle"};
constexpr P kLinear[] = {"n", "dx", "dy", "dz"};
constexpr P kOffset[] = {"d"};
constexpr P kShell[] = {"t"};
constexpr P kHelix[] = {"pitch", "turns"};
constexpr P kGear[] = {"module",    "teeth",     "pressure_angle", "shift",       "backlash",
                       "clearance", "thickness", "helix_angle",    "herringbone", "fillet"};
constexpr P kRack[] = {"module",    "teeth",     "pressure_angle", "backlash",
                       "clearance", "thickness", "height",         "fillet"};

constexpr std::span<const P> none() {
  return std::span<const P>(kNone, 0);
}

const NodeKindInfo kTable[] = {
    {NodeKind::Sphere, "sphere", kSphere, Arity::Leaf, 0},
    {NodeKind::Ellipsoid, "ellipsoid", kEllipsoid, Arity::Leaf, 0},
    {NodeKind::Box, "box", kBox, Arity::Leaf, 0},
    {NodeKind::Cylinder, "cylinder", kCylinder, Arity::Leaf, 0},
    {NodeKind::Cone, "cone", kCone, Arity::Leaf, 0},
    {NodeKind::Torus, "torus", kTorus, Arity::Leaf, 0},
    {NodeKind::HalfSpace, "half_space", kHalfSpace, Arity::Leaf, 0},
    {NodeKind::Quadric, "quadric", kQuadric, Arity::Leaf, 0},
    {NodeKind::Implicit, "implicit", none(), Arity::Leaf, 1},
    {NodeKind::Explicit, "explicit", kExplicit, Arity::Leaf, 1},
    {NodeKind::Parametric, "parametric", kParametric, Arity::Leaf, 3},
    {NodeKind::ParametricEllipsoid, "parametric_ellipsoid", kParEllipsoid, Arity::Leaf, 3},
    {NodeKind::ParametricCylinder, "parametric_cylinder", kParCylinder, Arity::Leaf, 3},
    {NodeKind::ParametricCone, "parametric_cone", kParCone, Arity::Leaf, 3},
    {NodeKind::ParametricTorus, "parametric_torus", kParTorus, Arity::Leaf, 3},
    {NodeKind::ParametricSeashell, "parametric_seashell", kParSeashell, Arity::Leaf, 3},
    {NodeKind::Union, "union", none(), Arity::Many, 0},
    {NodeKind::Intersection, "intersection", none(), Arity::Many, 0},
    {NodeKind::Difference, "difference", none(), Arity::Many, 0},
    {NodeKind::RUnion, "r_union", none(), Arity::Many, 0},
    {NodeKind::RIntersection, "r_intersection", none(), Arity::Many, 0},
    {NodeKind::RDifference, "r_difference", none(), Arity::Many, 0},
    {NodeKind::SuperEllipticUnion, "super_elliptic_union", kSuperElliptic, Arity::Two, 0},
    {NodeKind::SuperEllipticIntersection, "super_elliptic_intersection", kSuperElliptic, Arity::Two,
     0},
    {NodeKind::DisplacementUnion, "displacement_union", kDisplacement, Arity::Two, 0},
    {NodeKind::DisplacementIntersection, "displacement_intersection", kDisplacement, Arity::Two, 0},
    {NodeKind::RoundUnion, "round_union", kRound, Arity::Two, 0},
    {NodeKind::RoundIntersection, "round_intersection", kRound, Arity::Two, 0},
    {NodeKind::RoundDifference, "round_difference", kRound, Arity::Two, 0},
    {NodeKind::Translate, "translate", kTranslate, Arity::One, 0},
    {NodeKind::Rotate, "rotate", kRotate, Arity::One, 0},
    {NodeKind::Scale, "scale", kScale, Arity::One, 0},
    {NodeKind::Shear, "shear", kShear, Arity::One, 0},
    {NodeKind::Affine, "affine", kAffine, Arity::One, 0},
    {NodeKind::PolarArray, "polar_array", kPolar, Arity::One, 0},
    {NodeKind::LinearArray, "linear_array", kLinear, Arity::One, 0},
    {NodeKind::Offset, "offset", kOffset, Arity::One, 0},
    {NodeKind::Shell, "shell", kShell, Arity::One, 0},
    {NodeKind::HelicalSweep, "helical_sweep", kHelix, Arity::One, 0},
    {NodeKind::InvoluteGear, "involute_gear", kGear, Arity::Leaf, 0},
    {NodeKind::Rack, "rack", kRack, Arity::Leaf, 0},
};

}  // namespace

const NodeKindInfo& info(NodeKind kind) {
  for (const auto& k : kTable)
    if (k.kind == kind) return k;
  throw std::logic_error("frep: node kind without a table entry");
}

std::span<const NodeKindInfo> all_kinds() {
  return kTable;
}

}  // namespace frep::model
