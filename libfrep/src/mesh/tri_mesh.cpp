// SPDX-License-Identifier: MIT
// Measures and edge-count topology checks of TriMesh.
#include "frep/mesh/tri_mesh.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace frep::mesh {

namespace {

// Triangles with an index past the vertex list cannot be measured; every function skips them
// and check_topology() counts them as degenerate.
bool in_range(const TriMesh& m, const Triangle& t) {
  const std::size_t n = m.vertices.size();
  return t[0] < n && t[1] < n && t[2] < n;
}

}  // namespace

double signed_volume(const TriMesh& m) {
  // Tetrahedra from the box centre rather than the origin: a part far from the origin then
  // keeps its digits instead of losing them to cancellation.
  const Box3 box = bounding_box(m);
  if (box.is_empty()) return 0.0;
  const Vec3 o = box.center();
  double six_v = 0.0;
  for (const Triangle& t : m.triangles) {
    if (!in_range(m, t)) continue;
    const Vec3 a = m.vertices[t[0]] - o;
    const Vec3 b = m.vertices[t[1]] - o;
    const Vec3 c = m.vertices[t[2]] - o;
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

double surface_area(const TriMesh& m) {
  double twice = 0.0;
  for (const Triangle& t : m.triangles) {
    if (!in_range(m, t)) continue;
    const Vec3& a = m.vertices[t[0]];
    twice += (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a).norm();
  }
  return 0.5 * twice;
}

std::size_t connected_pieces(const TriMesh& m) {
  std::vector<std::uint32_t> parent(m.vertices.size());
  for (std::uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
  const auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<bool> used(m.vertices.size(), false);
  for (const Triangle& t : m.triangles) {
    if (!in_range(m, t)) continue;
    for (const std::uint32_t v : t) used[v] = true;
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::size_t n = 0;
  for (std::uint32_t i = 0; i < parent.size(); ++i)
    if (used[i] && find(i) == i) ++n;
  return n;
}

Box3 bounding_box(const TriMesh& m) {
  Box3 box = Box3::empty();
  for (const Triangle& t : m.triangles) {
    if (!in_range(m, t)) continue;
    for (std::uint32_t v : t) {
      box.lo = box.lo.cwiseMin(m.vertices[v]);
      box.hi = box.hi.cwiseMax(m.vertices[v]);
    }
  }
  return box;
}

TopologyReport check_topology(const TriMesh& m) {
  TopologyReport r;
  // Each directed edge as (min << 32 | max) with its direction in a separate bit array; sorting
  // the keys groups the uses of every undirected edge without a hash map.
  struct Use {
    std::uint64_t key;
    bool forward;
  };
  std::vector<Use> uses;
  uses.reserve(m.triangles.size() * 3);
  for (const Triangle& t : m.triangles) {
    if (!in_range(m, t) || t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++r.degenerate_triangles;
      if (!in_range(m, t)) continue;
    } else {
      const Vec3& a = m.vertices[t[0]];
      const Vec3 e1 = m.vertices[t[1]] - a;
      const Vec3 e2 = m.vertices[t[2]] - a;
      const double longest = std::max({e1.squaredNorm(), e2.squaredNorm(),
                                       (m.vertices[t[2]] - m.vertices[t[1]]).squaredNorm()});
      // Zero area up to rounding: the cross product is a few ulps of the edge lengths.
      if (e1.cross(e2).norm() <= 1e-12 * longest) ++r.degenerate_triangles;
    }
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t u = t[i], v = t[(i + 1) % 3];
      if (u == v) continue;  // a collapsed edge has no neighbour to match
      const std::uint64_t lo = std::min(u, v), hi = std::max(u, v);
      uses.push_back({(lo << 32) | hi, u < v});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const Use& a, const Use& b) { return a.key < b.key; });
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    std::size_t forward = 0;
    while (j < uses.size() && uses[j].key == uses[i].key) forward += uses[j++].forward ? 1 : 0;
    const std::size_t count = j - i;
    if (count == 1) {
      ++r.boundary_edges;
    } else if (count > 2) {
      ++r.nonmanifold_edges;
    } else if (forward != 1) {
      ++r.misoriented_edges;
    }
    i = j;
  }
  return r;
}

}  // namespace frep::mesh
