// SPDX-License-Identifier: MIT
// Contact between two solids in place (the paper's ObjCtc): the least clearance or the
// interference depth, a point on each surface, the contact normal and plane.
#pragma once

#include <atomic>

#include "frep/geometry.hpp"
#include "frep/model/shape.hpp"

namespace frep::mesh {

/// Options of contact(). Every field has a default.
struct ContactOptions {
  /// Mesh cell size in mm used to find the closest (or deepest) region; <= 0 picks 1/60 of the
  /// smaller shape's largest side. Features smaller than about twice this may be missed.
  double resolution = 0;
  /// > 0: the solids are meshed within this many mm of their surfaces by mesh_to_tolerance()
  /// (`resolution` caps its cell), fewer triangles on flat faces; the refinement on the exact
  /// fields gives the same accuracy. 0: uniform meshes of `resolution`.
  double tolerance = 0;
  /// Meshing threads; 0 uses every hardware thread.
  int threads = 0;
  /// Vertex pairs (spread over the surfaces) refined on the exact fields, >= 1.
  int candidates = 24;
  /// Set to true from anywhere to stop; contact() then throws Error(Cancelled).
  const std::atomic<bool>* cancel = nullptr;
};

/// The result of contact(). Lengths in mm.
struct Contact {
  /// > 0: the least distance between the two surfaces (a gap); < 0: minus the interference
  /// depth, the largest distance from a point of one surface inside the other solid to that
  /// solid's surface; 0: touching.
  double clearance = 0;
  Vec3 point_a = Vec3::Zero();  ///< on the surface of a
  Vec3 point_b = Vec3::Zero();  ///< on the surface of b
  /// Unit contact normal, pointing from a towards b: moving a by clearance * normal closes a
  /// gap; moving it by clearance * normal (clearance < 0) clears an interference.
  Vec3 normal = Vec3::UnitZ();
  /// The contact plane {x : normal · x = plane_offset}, through the midpoint of the two points.
  double plane_offset = 0;
  /// Bound on the error of `clearance` against the local optimum found: for a gap, the
  /// residual of the refined pair (distance of each point from its surface plus the
  /// misalignment of the segment with the normals); for an interference, the mesh resolution.
  double accuracy = 0;
  double resolution = 0;  ///< the cell size used
  bool interference() const { return clearance < 0; }
};

/// Measures the contact of solids `a` and `b` (F < 0 inside, each bounded). Both are meshed at
/// options.resolution, near each other where their bounds overlap; the closest vertex pairs (or,
/// for an interference, the vertices deepest inside the other solid) are then refined on the
/// exact fields: each point is projected onto its surface with Newton steps on F and ∇F and the
/// pair is improved by alternating closest-point projections, then by Newton steps on the
/// distance over a's tangent plane (which converge where alternating projections stall: gaps of
/// microns between nearly conformal surfaces, a ball in its groove). The gap found is therefore a
/// local minimum of the distance, exact to about 1e-9 mm for smooth surfaces, and the global one
/// when its region is wider than about two cells. Throws Error(InvalidParameter) for an unbounded
/// shape or a bad option, and what mesh_shape() throws.
Contact contact(const model::Shape& a, const model::Shape& b, const ContactOptions& options = {});

}  // namespace frep::mesh
