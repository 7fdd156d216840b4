// SPDX-License-Identifier: MIT
// The one list of model node kinds, with fixed ids and parameter names. Exporters, the .frep
// format and the bindings read this table; ids are never reused, new kinds are appended.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

namespace frep::model {

enum class NodeKind : std::uint16_t {
  // implicit primitives (placement: see the builders in primitives.hpp)
  Sphere = 1,
  Ellipsoid = 2,
  Box = 3,
  Cylinder = 4,
  Cone = 5,  ///< truncated when r2 > 0
  Torus = 6,
  HalfSpace = 7,
  Quadric = 8,
  // formulas
  Implicit = 10,
  Explicit = 11,
  // parametric surfaces r(u, v) (paper eq. 3-6, 9, 10)
  Parametric = 20,
  ParametricEllipsoid = 21,
  ParametricCylinder = 22,
  ParametricCone = 23,
  ParametricTorus = 24,
  ParametricSeashell = 25,
  // booleans
  Union = 30,
  Intersection = 31,
  Difference = 32,
  RUnion = 33,
  RIntersection = 34,
  RDifference = 35,
  // blends
  SuperEllipticUnion = 40,
  SuperEllipticIntersection = 41,
  DisplacementUnion = 42,
  DisplacementIntersection = 43,
  RoundUnion = 44,
  RoundIntersection = 45,
  RoundDifference = 46,
  // transforms
  Translate = 50,
  Rotate = 51,
  Scale = 52,
  Shear = 53,
  Affine = 54,
  // patterns, modifiers, sweeps
  PolarArray = 60,
  LinearArray = 61,
  Offset = 62,
  Shell = 63,
  HelicalSweep = 64,
  // exact mechanical elements (exporters build them natively; see gear.hpp)
  InvoluteGear = 70,
  Rack = 71,
};

/// How many children a kind takes.
enum class Arity : std::uint8_t { Leaf, One, Two, Many };

/// Static description of a node kind: its spelling, its parameters in storage order, its
/// children and how many formulas (Expr) it carries.
struct NodeKindInfo {
  NodeKind kind;
  std::string_view name;  ///< snake_case spelling used by .frep, Python and messages
  std::span<const std::string_view> params;
  Arity arity;
  int exprs;  ///< formulas stored with the node: 1 implicit/explicit, 3 parametric, else 0
};

/// The table entry of `kind`. Every enumerator has one.
const NodeKindInfo& info(NodeKind kind);

/// All kinds, in id order.
std::span<const NodeKindInfo> all_kinds();

/// True for the kinds that are parametric surfaces (Parametric..ParametricSeashell).
constexpr bool is_parametric(NodeKind k) {
  return static_cast<int>(k) >= 20 && static_cast<int>(k) <= 25;
}

/// Parameters shared, in this order, by every parametric kind before its own.
inline constexpr std::array<std::string_view, 11> kParametricDomainParams = {
    "u0",      "u1",      "v0",      "v1",      "periodic_u", "periodic_v",
    "pole_u0", "pole_u1", "pole_v0", "pole_v1", "thickness"};

}  // namespace frep::model
