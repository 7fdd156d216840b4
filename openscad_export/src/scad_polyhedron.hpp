// SPDX-License-Identifier: MIT
// Private: numbers as OpenSCAD literals, and meshes made ready for polyhedron() (welded,
// validated, convexity measured) and printed in OpenSCAD's face order.
#pragma once

#include <string>
#include <string_view>

#include "frep/mesh/tri_mesh.hpp"

namespace frep::openscad::detail {

/// The shortest decimal text that reads back as the same double ("-0" prints as "0").
std::string number(double v);

/// A mesh ready for polyhedron().
struct PolyhedronMesh {
  mesh::TriMesh mesh;  ///< welded, counter-clockwise seen from outside (frep's order)
  int convexity = 2;   ///< for OpenSCAD's preview: the most front faces a ray meets
};

/// Welds `m` by exact position, drops triangles with a repeated corner, and validates the
/// result with exact predicates. Throws Error(Evaluation) with `what` in front of
/// MeshValidity::summary() when it is not the boundary of a solid.
PolyhedronMesh prepare_polyhedron(mesh::TriMesh m, const std::string& what);

/// The most surfaces a ray parallel to an axis crosses, halved (rays on a 48 x 48 grid per
/// axis), at least 2: OpenSCAD's convexity of a closed mesh.
int estimate_convexity(const mesh::TriMesh& m);

/// `function <name>() = [points, faces];` with faces reversed to OpenSCAD's order (clockwise
/// seen from outside), one point or face per line, ending in a newline.
std::string polyhedron_function(std::string_view name, const mesh::TriMesh& m);

}  // namespace frep::openscad::detail
