// SPDX-License-Identifier: MIT
// The paper's boundary smoothing of intersection curves (Dupac 2012, section 3.4, eq. 7-8,
// fig. 3-5): the curve where two operands of a CSG mesh meet is found as a chain of edges and
// straightened in place, each vertex moving only in the tangent plane of the surface.
//
// Which edges make the curves: smooth_intersection_curves() takes the borders between the
// triangles nearest to different operands (operand_chains()), because the mesher may cut a
// crease with a band of triangles, where a dihedral threshold finds broken and doubled chains
// while the operand border is always one closed curve per intersection. feature_chains() (by
// dihedral angle) is there for meshes whose creases are one edge wide.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "frep/geometry.hpp"
#include "frep/mesh/tri_mesh.hpp"
#include "frep/model/shape.hpp"

namespace frep::mesh {

/// One curve on a mesh: vertex indices in order along it. A closed chain's last vertex links
/// back to its first (which is not repeated). An open chain ends at vertices where the curve
/// branches or stops; those ends are never moved.
struct FeatureChain {
  std::vector<std::uint32_t> vertices;
  bool closed = false;
};

/// Length of `chain` on `mesh`, mm.
double chain_length(const TriMesh& mesh, const FeatureChain& chain);

/// The edges whose dihedral angle (between the normals of their two triangles) exceeds
/// `angle_deg` degrees, linked into chains. Suits a mesh whose creases are sharp (one edge
/// wide); on a mesh that cuts creases with a band of triangles the chains come out broken
/// and doubled, and operand_chains() is the better source. Border edges (one triangle) never
/// count. Throws Error(InvalidParameter) for an angle outside (0, 180) or a mesh that is not
/// 2-manifold.
std::vector<FeatureChain> feature_chains(const TriMesh& mesh, double angle_deg = 30);

/// The edges whose two triangles carry different labels, linked into chains: the borders
/// between the regions of equal label. Throws Error(InvalidParameter) when face_labels does not
/// have one entry per triangle or the mesh is not 2-manifold.
std::vector<FeatureChain> label_chains(const TriMesh& mesh, std::span<const int> face_labels);

/// The operands of a CSG shape: the children of its top boolean or blend node (nested nodes
/// of the same kind are flattened, so unite(unite(a, b), c) gives a, b, c), each wrapped in
/// the transforms above that node so it lives in the shape's own coordinates. Throws
/// Error(InvalidParameter) when, below its transforms, `shape` is not a boolean or blend.
std::vector<model::Shape> csg_operands(const model::Shape& shape);

/// Labels each triangle with the index of the operand nearest to it: the smallest |F_k| at the
/// triangle's centroid, then cleaned: a triangle takes the label that two of its three
/// neighbours share (islands of one or two triangles near a crease disappear). On a mesh of
/// the CSG of `operands` the label borders are then the intersection curves, whatever the
/// mesher did at the crease. Throws Error(InvalidParameter) for an empty operand list, plus
/// whatever field::compile throws for an operand.
std::vector<int> operand_labels(const TriMesh& mesh, std::span<const model::Shape> operands);

/// A normal callback for BoundarySmoothingOptions::normal: the gradient of `shape`'s field
/// (of the active operand at a crease, so a vertex keeps to the surface it lies on).
std::function<Vec3(const Vec3&)> field_normal(const model::Shape& shape);

/// A callback for BoundarySmoothingOptions::surface_normals: the field gradients of the
/// operands whose |F| at the point is at most `tolerance` mm (the surfaces it lies on). Throws
/// Error(InvalidParameter) for an empty operand list or a tolerance that is not > 0.
std::function<std::vector<Vec3>(const Vec3&)> operand_normals(
    std::span<const model::Shape> operands, double tolerance);

/// The intersection curves of a mesh of `shape`: label_chains() of operand_labels() of
/// csg_operands(shape). Throws as those do.
std::vector<FeatureChain> operand_chains(const TriMesh& mesh, const model::Shape& shape);

/// Options of smooth_boundaries(). Every field has a default.
struct BoundarySmoothingOptions {
  /// θ of eq. 8, degrees in (90, 180): a vertex is settled once its curve angle reaches θ.
  double stop_angle_deg = 135;
  /// Most iterations of eq. 7 (>= 0); the paper bounds them only by eq. 8.
  int max_iterations = 30;
  /// Rings of vertices around the chains that follow them with a decaying share (>= 0).
  int falloff_rings = 2;
  /// Share of ring k: falloff^k of the mean move of its neighbours one ring closer, in (0, 1].
  double falloff = 0.5;
  /// Largest total move of any vertex from where it started, mm; <= 0 picks the mean edge
  /// length of the chains. Moves are cut back to it, so it bounds the change of shape.
  double max_displacement = 0;
  /// Largest turn of a triangle's normal from its starting orientation, degrees in (0, 90];
  /// a move that turns a triangle further is undone (see smooth_boundaries()).
  double max_face_turn_deg = 60;
  /// The surface normal at a point (any length > 0; its sign does not matter), e.g. a field's
  /// gradient. Empty: the area-weighted normal of the mesh at the vertex, updated every
  /// iteration.
  std::function<Vec3(const Vec3&)> normal = {};
  /// The normals of every surface through a point (any length > 0, any sign): one on a face,
  /// two on a crease, three or more at a corner. When given it replaces `normal`, and a vertex
  /// moves in the tangent plane of one surface, along the crease line (n1 × n2) of two, and
  /// not at all at a corner, so a vertex on a crease stays on it. An empty result falls back
  /// to the mesh normal. See operand_normals().
  std::function<std::vector<Vec3>(const Vec3&)> surface_normals = {};
};

/// What smooth_boundaries() did.
struct BoundarySmoothingStats {
  std::size_t chains = 0;             ///< chains given
  std::size_t chain_vertices = 0;     ///< movable chain vertices (chain ends excluded)
  int iterations = 0;                 ///< iterations run (0 when every vertex was settled)
  std::size_t settled = 0;            ///< movable chain vertices settled by eq. 8 at the end
  std::size_t moved = 0;              ///< vertices that moved (chains and falloff rings)
  std::size_t clamped = 0;            ///< moves cut back to max_displacement
  std::size_t rejected = 0;           ///< moves undone to keep a triangle valid
  double max_displacement = 0;        ///< largest total move of a vertex, mm
  double max_displacement_limit = 0;  ///< the bound used, mm
  double length_before = 0;           ///< total chain length before, mm
  double length_after = 0;            ///< and after, mm
};

/// Smooths the chains in place by the paper's eq. 7 with the tangent-plane projection of fig. 5,
/// stopping each vertex by eq. 8. Per iteration, for every movable chain vertex i that is not
/// settled, with n the unit surface normal at p_i (from the options, else the mesh's):
///   p'_i = p_{i-1} / 4 + p_i / 2 + p_{i+1} / 4        (eq. 7, from the previous iteration)
///   d_i  = p'_i - p_i,   p_i <- p'_i - (d_i · n) n    (only the tangential part of d_i is kept)
/// With surface_normals the step is restricted further: along the crease line on a crease,
/// none at a corner, and n is the normalised sum of the surfaces' normals.
/// Eq. 8, as read here (the printed relation sign is lost): with t-_i = n × (p_{i-1} - p_i) and
/// t+_i = n × (p_{i+1} - p_i), vertex i is settled when
///   (t-_i · t+_i) / (|t-_i| |t+_i|) <= cos θ,   θ = stop_angle_deg (135°),
/// i.e. when the two chain edges at i, seen along n (the cross product with n drops their
/// normal parts and turns both by the same quarter turn), open by at least θ: 180° on a
/// straight curve, less at a zigzag. Only this reading lets the iteration, which straightens
/// the curve, reach the criterion. Settled vertices are not moved in that iteration; the
/// iterations stop when all are settled, none can move, or after max_iterations.
/// The falloff rings follow with a decaying share, restricted the same way (a vertex a tiny
/// edge, under 5% of the mean chain edge, away from a moving one follows it fully). Every
/// move is cut to max_displacement from the vertex's start, and a move is undone when one of
/// the vertex's triangles would, against its start, keep under 1% of its area or turn by more
/// than max_face_turn_deg, get an edge sharper than both its start and 90° (a fold), or cross
/// a triangle it did not cross before the step (a conservative separating-axis test). Only
/// vertex positions change, so a closed 2-manifold mesh stays one, with the same triangles.
/// Throws Error(InvalidParameter) for options out of range (naming the field), a chain index
/// past the vertices, or a mesh OpenMesh cannot hold (not 2-manifold).
BoundarySmoothingStats smooth_boundaries(TriMesh& mesh, std::span<const FeatureChain> chains,
                                         const BoundarySmoothingOptions& options = {});

/// smooth_boundaries() on the intersection curves of `shape`'s top CSG node (operand_chains()).
/// Unless options.normal or options.surface_normals is given, the normals come from
/// operand_normals() of the operands with a tolerance of 2% of the mean chain edge, so chain
/// vertices keep to the operand surfaces they lie on and to the crease where they are on two.
BoundarySmoothingStats smooth_intersection_curves(TriMesh& mesh, const model::Shape& shape,
                                                  const BoundarySmoothingOptions& options = {});

}  // namespace frep::mesh
