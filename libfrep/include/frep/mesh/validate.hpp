// SPDX-License-Identifier: MIT
// validate(): is a TriMesh the boundary of a solid? Closed, manifold, outward, free of
// self-intersections and degenerate faces, decided with exact predicates (CGAL inside).
#pragma once

#include <cstddef>
#include <string>

#include "frep/mesh/tri_mesh.hpp"

namespace frep::mesh {

/// Options of validate(). Every field has a default.
struct ValidateOptions {
  /// Stop counting intersecting face pairs at this many (the flag is exact either way); >= 1.
  std::size_t max_intersection_pairs = 1000;
};

/// What validate() found. The flags describe the mesh as given: nothing is repaired or
/// re-oriented first, so a flipped triangle or a duplicated face shows up here.
struct MeshValidity {
  std::size_t triangles = 0;

  /// Every edge has exactly two triangles (no boundary edge, no edge with more than two).
  bool closed = false;
  /// No edge has more than two triangles.
  bool edge_manifold = false;
  /// The triangles around every vertex form one fan (one disc, or one half-disc at a boundary).
  bool vertex_manifold = false;
  /// edge_manifold and vertex_manifold.
  bool manifold = false;
  /// Every edge is used as often in one direction as in the other (for a manifold mesh: once
  /// each way), so neighbouring triangles agree on their winding.
  bool consistently_oriented = false;
  /// Consistently oriented with normals pointing out of the enclosed volume. For a closed,
  /// manifold, intersection-free mesh this holds each surface component against its nesting
  /// (a cavity faces inwards); otherwise it falls back to consistency and a positive volume.
  bool outward_oriented = false;
  /// Two distinct triangles meet in more than the vertex or edge they share (exact test).
  bool self_intersecting = false;
  /// Some triangle has a repeated vertex index or three collinear corners (exact test).
  bool has_degenerate_faces = false;

  std::size_t boundary_edges = 0;         ///< edges with one triangle
  std::size_t non_manifold_edges = 0;     ///< edges with three or more triangles
  std::size_t non_manifold_vertices = 0;  ///< vertices whose triangles form several fans
  std::size_t misoriented_edges = 0;      ///< edges with unequal uses in the two directions
  std::size_t degenerate_faces = 0;       ///< repeated index or collinear corners
  /// Intersecting pairs of distinct faces, counted up to ValidateOptions::max_intersection_pairs.
  std::size_t self_intersection_pairs = 0;
  /// True when the count above stopped at the cap (there may be more pairs).
  bool self_intersection_pairs_capped = false;

  /// The mesh bounds a solid: non-empty, closed, manifold, outward, no self-intersection and
  /// no degenerate face.
  bool valid() const {
    return triangles > 0 && closed && manifold && outward_oriented && !self_intersecting &&
           !has_degenerate_faces;
  }
  /// One line naming every failed check with its count, or "valid".
  std::string summary() const;
};

/// Checks `mesh` with exact geometric predicates. Cost: about linear in the triangles plus a
/// box-intersection pass for self-intersections. Throws Error(InvalidParameter) when a triangle
/// indexes past the vertex list or `options` is out of range.
MeshValidity validate(const TriMesh& mesh, const ValidateOptions& options = {});

}  // namespace frep::mesh
