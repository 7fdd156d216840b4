// SPDX-License-Identifier: MIT
// TriMesh: an indexed triangle mesh in millimetres, triangles counter-clockwise seen from
// outside. The exchange type of the mesh layer; heavy libraries stay behind .cpp files.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "frep/geometry.hpp"

namespace frep::mesh {

using Triangle = std::array<std::uint32_t, 3>;

struct TriMesh {
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;

  bool empty() const { return triangles.empty(); }
};

/// Signed volume (positive for an outward-oriented closed mesh), mm³.
double signed_volume(const TriMesh& m);
/// Total triangle area, mm².
double surface_area(const TriMesh& m);
/// Pieces of the mesh connected through its triangles' corners (unused vertices not counted):
/// a closed mesh's shells.
std::size_t connected_pieces(const TriMesh& m);
/// Box of the vertices actually used by triangles.
Box3 bounding_box(const TriMesh& m);

/// Edge-count checks: closed means every undirected edge has exactly two triangles, used once
/// in each direction (so also consistently oriented). Cheap; CGAL checks come with the mesher.
struct TopologyReport {
  std::size_t boundary_edges = 0;        ///< edges with one triangle
  std::size_t nonmanifold_edges = 0;     ///< edges with more than two
  std::size_t misoriented_edges = 0;     ///< edges used twice in the same direction
  std::size_t degenerate_triangles = 0;  ///< repeated vertex index or zero area
  bool closed() const { return boundary_edges == 0 && nonmanifold_edges == 0; }
  bool oriented() const { return misoriented_edges == 0; }
};
TopologyReport check_topology(const TriMesh& m);

}  // namespace frep::mesh
