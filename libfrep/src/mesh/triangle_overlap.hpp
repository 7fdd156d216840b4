// SPDX-License-Identifier: MIT
// A conservative test for two triangles overlapping beyond what they share, used by local mesh
// edits to keep a mesh free of self-intersections. Private to the mesh layer.
#pragma once

#include <array>

#include "frep/geometry.hpp"

namespace frep::mesh::detail {

using TrianglePoints = std::array<Vec3, 3>;

/// True when the two triangles, each shrunk by `shrink` (a fraction of its size) towards its
/// centroid, still intersect. Shrinking separates triangles that only share a vertex or an edge
/// at a proper angle, while folded or crossing ones keep overlapping. Conservative: a
/// degenerate or nearly touching pair counts as overlapping. Separating-axis test over the two
/// normals, the nine edge-edge directions and the six in-plane edge normals.
bool triangles_overlap(const TrianglePoints& a, const TrianglePoints& b, double shrink = 1e-4);

}  // namespace frep::mesh::detail
