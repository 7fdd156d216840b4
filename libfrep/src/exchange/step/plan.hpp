// SPDX-License-Identifier: MIT
// The OCCT-free half of the BRep lowering: which nodes lower exactly, how the general quadric
// splits into a known solid, which subtrees of a body are meshed, and the region each node needs.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "frep/exchange/brep.hpp"
#include "frep/geometry.hpp"
#include "frep/model/shape.hpp"

namespace frep::exchange::step {

/// A general quadric (paper eq. 1) recognised as a unit solid under an affine map:
/// x = linear * u + centre, where u lies in the unit ball (ellipsoid), the unit-radius infinite
/// cylinder about z (elliptic cylinder) or the double cone x² + y² <= z² (elliptic cone).
struct QuadricForm {
  enum class Kind { Ellipsoid, Cylinder, Cone };
  Kind kind;
  Mat3 linear;
  Vec3 centre;
};

/// The form of a Quadric node, or nullopt for the ones without an exact lowering (hyperboloids,
/// paraboloids, parabolic or hyperbolic cylinders, a quadric's outside, ...).
std::optional<QuadricForm> quadric_form(const model::Shape& s);

/// True when the node has an exact lowering by itself (its children aside).
bool kind_is_exact(const model::Shape& s);

/// The region (mm) inside which child `i` of `s` must be right for `s` to be right inside
/// `world`: the world moved by the inverse transform, or by every inverse copy of an array.
Box3 child_world(const model::Shape& s, std::size_t i, const Box3& world);

/// The region a body is lowered in: its bounds, enlarged so that no face of a clipped
/// unbounded operand (a half-space, a cylinder quadric) touches the body. Throws
/// Error(Unsupported) naming the body for an unbounded one.
Box3 body_world(const model::Shape& body, const std::string& name);

/// A subtree to mesh, with the region it matters in.
struct MeshPart {
  model::Shape shape;
  Box3 world;
};

/// The subtrees of `body` to mesh under `mode` (none when it lowers exactly; the whole body in
/// mesh mode or when no sharp boolean separates its exact parts from the others).
/// In exact mode throws Error(Unsupported) naming the body and the first non-exact node kind.
std::vector<MeshPart> plan_mesh_parts(const model::Shape& body, const std::string& name,
                                      BrepMode mode, const Box3& world);

/// True for Union, Intersection and Difference (sharp min / max).
bool is_sharp_boolean(model::NodeKind k);

}  // namespace frep::exchange::step
