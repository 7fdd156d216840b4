// SPDX-License-Identifier: MIT
// TriangleGrid: triangle boxes binned into a uniform grid; nearest-triangle search in shells.
#include "triangle_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace frep::mesh::detail {

Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Barycentric regions in turn: the three corners, the three edges, then the face.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double den = va + vb + vc;
  if (!(std::abs(den) > 0)) return a;  // degenerate: the edge cases above already covered it
  return a + ab * (vb / den) + ac * (vc / den);
}

TriangleGrid::TriangleGrid(const TriMesh& mesh, double margin) : mesh_(mesh), margin_(margin) {
  const std::size_t nt = mesh.triangles.size();
  stamp_.assign(nt, 0);
  const Box3 box = bounding_box(mesh).expanded(margin);
  if (nt == 0 || box.is_empty()) {
    start_.assign(2, 0);
    return;
  }
  double edge = 0;
  for (const Triangle& t : mesh.triangles)
    edge += (mesh.vertices[t[1]] - mesh.vertices[t[0]]).norm();
  edge /= double(nt);
  // About one triangle edge per cell, at most ~4 M cells.
  const Vec3 size = box.size().cwiseMax(1e-9);
  cell_ = std::max({edge, std::cbrt(size.prod() / 4e6), 1e-9});
  lo_ = box.lo;
  for (int a = 0; a < 3; ++a) n_[a] = std::max(1, int(std::ceil(size[a] / cell_)));
  start_.assign(std::size_t(n_[0]) * std::size_t(n_[1]) * std::size_t(n_[2]) + 1, 0);
  std::vector<std::uint32_t> fill;
  // Count, then fill one flat array.
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      for (std::size_t i = 1; i < start_.size(); ++i) start_[i] += start_[i - 1];
      items_.resize(start_.back());
      fill.assign(start_.begin(), start_.end() - 1);
    }
    for (std::uint32_t f = 0; f < nt; ++f) {
      const Triangle& t = mesh.triangles[f];
      Vec3 tlo = mesh.vertices[t[0]], thi = tlo;
      for (int i = 1; i < 3; ++i) {
        tlo = tlo.cwiseMin(mesh.vertices[t[i]]);
        thi = thi.cwiseMax(mesh.vertices[t[i]]);
      }
      const auto a = cell_of(tlo.array() - margin), b = cell_of(thi.array() + margin);
      for (int z = a[2]; z <= b[2]; ++z)
        for (int y = a[1]; y <= b[1]; ++y)
          for (int x = a[0]; x <= b[0]; ++x) {
            const std::size_t c = index(x, y, z);
            if (pass == 0) {
              ++start_[c + 1];
            } else {
              items_[fill[c]++] = f;
            }
          }
    }
  }
}

std::array<int, 3> TriangleGrid::cell_of(const Vec3& p) const {
  std::array<int, 3> c{};
  for (int a = 0; a < 3; ++a) {
    const double t = std::floor((p[a] - lo_[a]) / cell_);
    c[a] = int(std::clamp(t, 0.0, double(n_[a] - 1)));
  }
  return c;
}

double TriangleGrid::distance(const Vec3& p) const {
  double best = std::numeric_limits<double>::infinity();
  if (items_.empty()) return best;
  const auto c = cell_of(p);
  const int most = std::max({n_[0], n_[1], n_[2]});
  for (int r = 0; r <= most; ++r) {
    for (int z = std::max(0, c[2] - r); z <= std::min(n_[2] - 1, c[2] + r); ++z)
      for (int y = std::max(0, c[1] - r); y <= std::min(n_[1] - 1, c[1] + r); ++y)
        for (int x = std::max(0, c[0] - r); x <= std::min(n_[0] - 1, c[0] + r); ++x) {
          // Only the shell at this radius: the inside was searched before.
          if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != r) continue;
          const std::size_t i = index(x, y, z);
          for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) {
            const Triangle& t = mesh_.triangles[items_[k]];
            const Vec3 q = closest_on_triangle(p, mesh_.vertices[t[0]], mesh_.vertices[t[1]],
                                               mesh_.vertices[t[2]]);
            best = std::min(best, (q - p).norm());
          }
        }
    // A triangle not yet seen has its (grown) box outside the searched cells, which reach at
    // least r cells from p in every direction (p's cell is the nearest one when p is outside).
    if (best <= r * cell_) break;
  }
  return best;
}

}  // namespace frep::mesh::detail
