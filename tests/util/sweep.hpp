// SPDX-License-Identifier: MIT
// What the property tests over many meshes share: numbers from the environment (seeds, counts),
// a mesh as a 32-bit float file stores it, and its connected pieces counted independently of the
// library.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "frep/mesh/tri_mesh.hpp"

namespace frep::test {

/// The environment variable `name` as a number, or `fallback` when unset or not a number.
inline double env_number(const char* name, double fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  return end && *end == 0 ? x : fallback;
}

/// The mesh with its coordinates rounded to float, as STL and 3MF store them.
inline mesh::TriMesh rounded_to_float(const mesh::TriMesh& m) {
  mesh::TriMesh r = m;
  for (Vec3& v : r.vertices)
    for (int i = 0; i < 3; ++i) v[i] = double(float(v[i]));
  return r;
}

/// Pieces of the mesh connected through its triangles' corners (unused vertices not counted),
/// by a flood fill over the triangles: another method than the library's union-find, so that the
/// tests check it.
inline std::size_t connected_pieces(const mesh::TriMesh& m) {
  std::vector<std::vector<std::size_t>> around(m.vertices.size());
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
    for (const std::uint32_t v : m.triangles[i]) around[v].push_back(i);
  std::vector<bool> seen(m.triangles.size(), false);
  std::size_t pieces = 0;
  for (std::size_t start = 0; start < m.triangles.size(); ++start) {
    if (seen[start]) continue;
    ++pieces;
    std::vector<std::size_t> stack{start};
    seen[start] = true;
    while (!stack.empty()) {
      const std::size_t t = stack.back();
      stack.pop_back();
      for (const std::uint32_t v : m.triangles[t])
        for (const std::size_t u : around[v])
          if (!seen[u]) {
            seen[u] = true;
            stack.push_back(u);
          }
    }
  }
  return pieces;
}

}  // namespace frep::test
