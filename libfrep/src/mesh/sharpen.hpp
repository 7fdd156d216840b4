// SPDX-License-Identifier: MIT
// Sharp-feature recovery on a marching-tetrahedra mesh: cells whose surface bends sharply get
// one vertex on the feature (the tangent-plane QEF point), fanned to the cell's boundary loop,
// and edges between neighbouring feature vertices are flipped onto the feature line. Every
// edit is checked locally, so the mesh stays closed, manifold and free of self-intersections.
// Private to the mesh layer.
#pragma once

#include <memory>

#include "frep/field/tape.hpp"
#include "frep/mesh/tri_mesh.hpp"

namespace frep::mesh::detail {

struct SharpenOptions {
  /// Grid the mesh was extracted on: cell (i, j, k) spans origin + h [i, i + 1) × ...
  Vec3 origin = Vec3::Zero();
  double h = 1;
  /// Normals further apart than this (degrees) within one cell mark a feature.
  double feature_angle_deg = 30;
  /// Worker threads (>= 1).
  unsigned threads = 1;
};

struct SharpenStats {
  std::size_t fans = 0;   ///< cells whose patch was replaced by a fan
  std::size_t flips = 0;  ///< edges flipped onto feature lines
};

/// Edits `mesh` in place. Needs the mesh as produced by the mesher: every triangle inside one
/// grid cell, closed and oriented.
SharpenStats sharpen_features(TriMesh& mesh, const std::shared_ptr<const field::Tape>& tape,
                              const SharpenOptions& options);

}  // namespace frep::mesh::detail
