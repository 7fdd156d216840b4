// SPDX-License-Identifier: MIT
// Meshes made ready for OpenSCAD's polyhedron(): welding, validation, convexity, text.
#include "scad_polyhedron.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <unordered_map>
#include <vector>

#include "frep/error.hpp"
#include "frep/mesh/validate.hpp"

namespace frep::openscad::detail {
namespace {

struct BitsHash {
  std::size_t operator()(const std::array<std::uint64_t, 3>& k) const {
    std::size_t h = 0;
    for (auto w : k) h = (h ^ std::hash<std::uint64_t>{}(w)) * 0x9e3779b97f4a7c15ull;
    return h;
  }
};

std::array<std::uint64_t, 3> bits_of(const Vec3& p) {
  std::array<std::uint64_t, 3> k{};
  for (int i = 0; i < 3; ++i) {
    const double d = p[i] + 0.0;  // -0 and +0 are one position
    std::memcpy(&k[std::size_t(i)], &d, sizeof d);
  }
  return k;
}

}  // namespace

std::string number(double v) {
  if (v == 0) return "0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

PolyhedronMesh prepare_polyhedron(mesh::TriMesh m, const std::string& what) {
  // Weld: one index per distinct position, so OpenSCAD sees shared edges as shared.
  std::unordered_map<std::array<std::uint64_t, 3>, std::uint32_t, BitsHash> index;
  std::vector<std::uint32_t> remap(m.vertices.size());
  mesh::TriMesh out;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const auto [it, fresh] =
        index.emplace(bits_of(m.vertices[i]), std::uint32_t(out.vertices.size()));
    if (fresh) out.vertices.push_back(m.vertices[i] + Vec3::Zero());
    remap[i] = it->second;
  }
  for (const auto& t : m.triangles) {
    for (auto v : t)
      if (v >= m.vertices.size())
        throw Error(ErrorCode::InvalidParameter, "mesh",
                    what + ": a triangle indexes vertex " + std::to_string(v) + " of " +
                        std::to_string(m.vertices.size()));
    const mesh::Triangle r{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) continue;  // collapsed by the weld
    out.triangles.push_back(r);
  }
  // Drop vertices no triangle uses (OpenSCAD would keep them as stray points).
  std::vector<std::uint32_t> used(out.vertices.size(), UINT32_MAX);
  mesh::TriMesh compact;
  for (auto& t : out.triangles)
    for (auto& v : t) {
      if (used[v] == UINT32_MAX) {
        used[v] = std::uint32_t(compact.vertices.size());
        compact.vertices.push_back(out.vertices[v]);
      }
      v = used[v];
    }
  compact.triangles = std::move(out.triangles);

  const mesh::MeshValidity validity = mesh::validate(compact);
  if (!validity.valid())
    throw Error(ErrorCode::Evaluation, what,
                what + ": the mesh is not a valid solid (" + validity.summary() +
                    "); no polyhedron is written");
  PolyhedronMesh p;
  p.convexity = estimate_convexity(compact);
  p.mesh = std::move(compact);
  return p;
}

int estimate_convexity(const mesh::TriMesh& m) {
  constexpr int kGrid = 48;
  const Box3 box = mesh::bounding_box(m);
  if (box.is_empty()) return 2;
  int most = 0;
  std::vector<int> hits(std::size_t(kGrid * kGrid));
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const double u0 = box.lo[u], v0 = box.lo[v];
    const double du = std::max(box.size()[u], 1e-30) / kGrid;
    const double dv = std::max(box.size()[v], 1e-30) / kGrid;
    // Off-centre ray positions, so rays rarely graze the vertices of regular meshes.
    auto ray_u = [&](int i) { return u0 + (i + 0.5 + 0.0137) * du; };
    auto ray_v = [&](int j) { return v0 + (j + 0.5 + 0.0291) * dv; };
    std::fill(hits.begin(), hits.end(), 0);
    for (const auto& t : m.triangles) {
      const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
      const double lo_u = std::min({a[u], b[u], c[u]}), hi_u = std::max({a[u], b[u], c[u]});
      const double lo_v = std::min({a[v], b[v], c[v]}), hi_v = std::max({a[v], b[v], c[v]});
      const int i0 = std::max(0, int(std::floor((lo_u - u0) / du - 0.6)));
      const int i1 = std::min(kGrid - 1, int(std::ceil((hi_u - u0) / du)));
      const int j0 = std::max(0, int(std::floor((lo_v - v0) / dv - 0.6)));
      const int j1 = std::min(kGrid - 1, int(std::ceil((hi_v - v0) / dv)));
      for (int i = i0; i <= i1; ++i) {
        const double pu = ray_u(i);
        if (pu < lo_u || pu > hi_u) continue;
        for (int j = j0; j <= j1; ++j) {
          const double pv = ray_v(j);
          if (pv < lo_v || pv > hi_v) continue;
          auto side = [&](const Vec3& p, const Vec3& q) {
            return (q[u] - p[u]) * (pv - p[v]) - (q[v] - p[v]) * (pu - p[u]);
          };
          const double s0 = side(a, b), s1 = side(b, c), s2 = side(c, a);
          if ((s0 > 0 && s1 > 0 && s2 > 0) || (s0 < 0 && s1 < 0 && s2 < 0))
            ++hits[std::size_t(i * kGrid + j)];
        }
      }
    }
    most = std::max(most, *std::max_element(hits.begin(), hits.end()));
  }
  return std::max(2, (most + 1) / 2);
}

std::string polyhedron_function(std::string_view name, const mesh::TriMesh& m) {
  std::string s;
  s.reserve(m.vertices.size() * 64 + m.triangles.size() * 24 + 64);
  s += "function ";
  s += name;
  s += "() = [\n  [ // points, mm\n";
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Vec3& p = m.vertices[i];
    s += "    [" + number(p.x()) + ", " + number(p.y()) + ", " + number(p.z()) + "]";
    s += i + 1 < m.vertices.size() ? ",\n" : "\n";
  }
  s += "  ],\n  [ // faces, clockwise seen from outside\n";
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    // frep winds counter-clockwise seen from outside; OpenSCAD wants the reverse.
    s += "    [" + std::to_string(t[0]) + ", " + std::to_string(t[2]) + ", " +
         std::to_string(t[1]) + "]";
    s += i + 1 < m.triangles.size() ? ",\n" : "\n";
  }
  s += "  ]\n];\n";
  return s;
}

}  // namespace frep::openscad::detail
