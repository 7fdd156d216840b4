// SPDX-License-Identifier: MIT
// A mesh as 32-bit float files (STL, 3MF) store it: what tolerance meshing checks its edits on.
// Private to the mesh layer.
#pragma once

#include "frep/mesh/tri_mesh.hpp"

namespace frep::mesh::detail {

inline void round_to_float(TriMesh& m) {
  for (Vec3& v : m.vertices)
    for (int i = 0; i < 3; ++i) v[i] = double(float(v[i]));
}

}  // namespace frep::mesh::detail
