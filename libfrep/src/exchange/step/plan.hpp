// SPDX-License-Identifier: MIT
// The OCCT-free half of the BRep lowering: how the general quadric splits into a known solid, the
// STEP writer's check of the kinds that lower exactly only sometimes, and the body's plan.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "frep/exchange/brep.hpp"
#include "frep/exchange/native_plan.hpp"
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

/// The STEP writer's check for the kinds the node kind table marks Native::Checked: a quadric
/// with a form above, a helical sweep whose profile keeps off the axis and within one pitch, a
/// round (exact when its operands meet at right angles; the lowering checks that and refuses
/// otherwise, and auto mode then meshes the body).
bool step_check(const model::Shape& s);

/// The subtrees of `body` to mesh under `mode` (none when it lowers exactly; the whole body in
/// mesh mode or when no sharp boolean separates its exact parts from the others), by the
/// exporters' shared planning walk (frep/exchange/native_plan.hpp). In exact mode throws
/// Error(Unsupported) naming the body and the first non-exact node kind.
std::vector<MeshPart> plan_mesh_parts(const model::Shape& body, const std::string& name,
                                      BrepMode mode, const Box3& world);

/// True when the BevelGear node `s` has an exact lowering (lower_bevel.cpp): its tooth outline
/// keeps within its half pitch and its tip cone opens by less than 90 degrees.
bool bevel_gear_lowers(const model::Shape& s);

/// True for the booleans lowered as OCCT booleans: Union, Intersection, Difference and their
/// R-function forms (the same solids).
bool is_sharp_boolean(model::NodeKind k);

}  // namespace frep::exchange::step
