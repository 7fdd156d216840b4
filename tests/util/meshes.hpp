// SPDX-License-Identifier: MIT
// Small hand-built meshes with known answers: boxes (welded by position), defects made on purpose.
#pragma once

#include <array>

#include "frep/geometry.hpp"
#include "frep/mesh/tri_mesh.hpp"

namespace frep::test {

/// Appends the box [lo, hi] (12 triangles, counter-clockwise seen from outside; `inward` flips
/// them), reusing an existing vertex at exactly the same position, so boxes that touch share
/// their corners and edges.
inline void add_box(mesh::TriMesh& m, const Vec3& lo, const Vec3& hi, bool inward = false) {
  std::array<std::uint32_t, 8> id{};
  for (int i = 0; i < 8; ++i) {
    const Vec3 p((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    std::uint32_t found = std::uint32_t(m.vertices.size());
    for (std::uint32_t v = 0; v < m.vertices.size(); ++v) {
      if (m.vertices[v] == p) found = v;
    }
    if (found == m.vertices.size()) m.vertices.push_back(p);
    id[i] = found;
  }
  // Corner i has x from bit 0, y from bit 1, z from bit 2.
  static constexpr int kFaces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6},
                                        {0, 1, 5}, {0, 5, 4}, {2, 6, 7}, {2, 7, 3},
                                        {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (const auto& f : kFaces) {
    if (inward) {
      m.triangles.push_back({id[f[0]], id[f[2]], id[f[1]]});
    } else {
      m.triangles.push_back({id[f[0]], id[f[1]], id[f[2]]});
    }
  }
}

inline mesh::TriMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  mesh::TriMesh m;
  add_box(m, lo, hi);
  return m;
}

}  // namespace frep::test
