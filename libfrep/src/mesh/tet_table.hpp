// SPDX-License-Identifier: MIT
// The marching-tetrahedra table of the mesher: the Kuhn split of a cube into six tetrahedra and,
// for each sign configuration, the oriented face that separates inside from outside corners.
// Private to the mesh layer.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "frep/geometry.hpp"

namespace frep::mesh::detail {

// Cube corner c sits at offset (c & 1, c >> 1 & 1, c >> 2 & 1). The six tetrahedra share the
// diagonal 0-7; each follows one order of adding the axes, so every tetra edge goes from a
// corner to a corner with a superset of its bits, i.e. along a direction in {0,1}^3.
constexpr std::array<std::array<std::uint8_t, 4>, 6> kTetra = {{
    {0, 1, 3, 7},
    {0, 1, 5, 7},
    {0, 2, 3, 7},
    {0, 2, 6, 7},
    {0, 4, 5, 7},
    {0, 4, 6, 7},
}};

struct CubeEdge {
  std::uint8_t lo = 0, hi = 0;  // cube corners, bits(lo) a subset of bits(hi)
};

// The one face (triangle or quad) of a tetrahedron for a sign configuration, counter-clockwise
// seen from outside.
struct TetFace {
  std::uint8_t count = 0;  // 0, 3 or 4
  std::array<CubeEdge, 4> edges{};
};

using TetTable = std::array<std::array<TetFace, 16>, 6>;

inline Vec3 corner_offset(int c) {
  return Vec3(c & 1, (c >> 1) & 1, (c >> 2) & 1);
}

// Built once from the geometry of the unit cube, so the orientation of every entry is derived
// rather than typed: the face normal must point from the inside corners to the outside ones.
inline TetTable build_table() {
  TetTable table{};
  for (int t = 0; t < 6; ++t) {
    for (int config = 1; config < 15; ++config) {
      std::vector<int> in, out;  // local vertex ids
      for (int v = 0; v < 4; ++v) ((config >> v) & 1 ? in : out).push_back(v);
      std::vector<std::pair<int, int>> loop;
      if (in.size() == 1) {
        for (int o : out) loop.emplace_back(in[0], o);
      } else if (in.size() == 3) {
        for (int i : in) loop.emplace_back(i, out[0]);
      } else {
        // Consecutive edges share a corner, so this is the cycle around the quad.
        loop = {{in[0], out[0]}, {in[0], out[1]}, {in[1], out[1]}, {in[1], out[0]}};
      }
      const auto corner = [&](int v) { return corner_offset(kTetra[t][v]); };
      std::vector<Vec3> mid;
      for (auto [a, b] : loop) mid.push_back(0.5 * (corner(a) + corner(b)));
      Vec3 in_c = Vec3::Zero(), out_c = Vec3::Zero();
      for (int i : in) in_c += corner(i) / double(in.size());
      for (int o : out) out_c += corner(o) / double(out.size());
      const Vec3 normal = (mid[1] - mid[0]).cross(mid[2] - mid[0]);
      if (normal.dot(out_c - in_c) < 0) std::reverse(loop.begin(), loop.end());
      TetFace& face = table[t][config];
      face.count = static_cast<std::uint8_t>(loop.size());
      for (std::size_t e = 0; e < loop.size(); ++e) {
        std::uint8_t a = kTetra[t][loop[e].first], b = kTetra[t][loop[e].second];
        if ((a & b) != a) std::swap(a, b);
        face.edges[e] = {a, b};
      }
    }
  }
  return table;
}

inline const TetTable& tet_table() {
  static const TetTable table = build_table();
  return table;
}

}  // namespace frep::mesh::detail
