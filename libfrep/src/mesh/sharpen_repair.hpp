// SPDX-License-Identifier: MIT
// Crease repair for tolerance meshing: triangles the sharpening pass left off a crease or a
// corner (a chamfer across it) get vertices on the feature, by edge and face splits, flips,
// vertex moves and collapses, each checked exactly like the sharpening pass's edits. Private
// to the mesh layer.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "frep/field/tape.hpp"
#include "frep/mesh/tri_mesh.hpp"

namespace frep::mesh::detail {

struct CreaseRepairOptions {
  /// A triangle is repaired while a sample of it lies further than this from the surface
  /// (|F| / |grad F|, mm).
  double limit = 0;
  /// Cell size of the mesh (mm): the scale of its triangles and of how far a split may reach.
  double h = 1;
  /// Side of the cells the overlap checks look triangles up in (mm); 0: h. Edits stay within
  /// two cells of the bad triangles, so a mesh of larger triangles (decimated) needs larger.
  double index_cell = 0;
  /// Rounds of splits: a chamfer over a crease needs two edge splits, a corner a face split
  /// after them.
  int rounds = 6;
  /// Set to true from anywhere to stop; repair_creases() then throws Error(Cancelled).
  const std::atomic<bool>* cancel = nullptr;
};

struct CreaseRepairStats {
  std::size_t edge_splits = 0;   ///< edges split at a point on the crease
  std::size_t face_splits = 0;   ///< triangles split at a point on the feature (a corner)
  std::size_t vertex_moves = 0;  ///< vertices next to a crease moved onto it
  std::size_t flips = 0;         ///< edges flipped between vertices on a crease
  std::size_t collapses = 0;     ///< vertices next to a crease vertex joined to it
  std::size_t left = 0;          ///< triangles still over the limit afterwards
};

/// Edits the triangles `bad` of `mesh` (indices; those over options.limit) and the ones the
/// edits make, for at most options.rounds rounds: splits at points of the surface that fit the
/// tangent planes found around them (a crease line, a corner), flips, and moves or collapses
/// of vertices beside a crease. An edit is made only when its new vertex lies on the surface,
/// its triangles are well shaped, face the surface's way, are no further from it than before
/// and meet no other triangle (exactly, as computed and rounded to float), so a closed,
/// manifold mesh free of self-intersections stays so. Throws Error(Cancelled) on a cancel. Dead
/// triangles and unused vertices are removed at the end; the other vertices keep their indices'
/// order.
CreaseRepairStats repair_creases(TriMesh& mesh, const std::vector<std::uint32_t>& bad,
                                 const std::shared_ptr<const field::Tape>& tape,
                                 const CreaseRepairOptions& options);

}  // namespace frep::mesh::detail
