// SPDX-License-Identifier: MIT
// Private: the geometric half of validate(), on CGAL's exact predicates (validate_cgal.cpp).
#pragma once

#include <cstddef>

#include "frep/mesh/tri_mesh.hpp"

namespace frep::mesh::detail {

/// What the exact geometric checks found.
struct GeometricChecks {
  std::size_t degenerate_faces = 0;    ///< repeated index or collinear corners
  std::size_t intersecting_pairs = 0;  ///< distinct faces, up to the cap
  bool pairs_capped = false;           ///< counting stopped at the cap
  bool closed = false;                 ///< CGAL::is_closed on the halfedge mesh
  bool outward = false;                ///< CGAL's orientation verdict (see below)
};

/// Runs the exact checks on `mesh` (indices already checked to be in range).
/// `polygon_mesh` says that the caller has established what PMP::is_polygon_soup_a_polygon_mesh
/// requires (no repeated index in a triangle, every directed edge used once, every vertex one
/// fan): the triangles are then built into a CGAL::Surface_mesh and checked there with PMP
/// (self_intersections, is_closed, does_bound_a_volume / is_outward_oriented), and `closed` and
/// `outward` are filled. Otherwise only the soup is used: degenerate faces and
/// self-intersections with shared vertex indices as the adjacency, `closed`/`outward` false.
GeometricChecks geometric_checks(const TriMesh& mesh, bool polygon_mesh, std::size_t max_pairs);

}  // namespace frep::mesh::detail
