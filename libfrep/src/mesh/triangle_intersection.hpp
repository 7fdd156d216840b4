// SPDX-License-Identifier: MIT
// The exact test local mesh edits use to stay free of self-intersections: the same rule as
// validate(), so an edit that passes it cannot make validate() fail. Private to the mesh layer;
// defined in validate_cgal.cpp, the layer's one CGAL translation unit.
#pragma once

#include <array>

#include "frep/geometry.hpp"
#include "frep/mesh/tri_mesh.hpp"

namespace frep::mesh::detail {

using TrianglePoints = std::array<Vec3, 3>;

/// True when triangle `s` (corner indices) at points `ps` and triangle `t` at `pt` meet in more
/// than the corners they share by index: touching at a shared corner or along a shared edge
/// is not an intersection, folding over one another is. Exact predicates on the doubles as
/// they are, except for two triangles on one edge (consistently oriented), which count as
/// folded when their planes close to within 1e-9 rad on one side: conservative, and cheap
/// where exact flatness would need exact arithmetic. A triangle with collinear corners counts
/// as intersecting whatever it meets.
bool triangles_intersect(const Triangle& s, const TrianglePoints& ps, const Triangle& t,
                         const TrianglePoints& pt);

}  // namespace frep::mesh::detail
