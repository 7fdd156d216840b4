// SPDX-License-Identifier: MIT
// A uniform grid over the boxes of a mesh's triangles: the triangles near a box, and the exact
// distance from a point to the mesh. Private to the mesh layer (decimation, smoothing).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "frep/geometry.hpp"
#include "frep/mesh/tri_mesh.hpp"

namespace frep::mesh::detail {

/// Closest point of triangle abc to p.
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

class TriangleGrid {
 public:
  /// Indexes the triangles of `mesh` (which must outlive the grid) by their boxes grown by
  /// `margin` mm, so the grid stays valid while no vertex moves further than that.
  explicit TriangleGrid(const TriMesh& mesh, double margin = 0);

  /// Calls fn(triangle index) once for every triangle whose grown box may meet `box`.
  template <typename Fn>
  void for_each_near(const Box3& box, Fn&& fn) const {
    const auto a = cell_of(box.lo), b = cell_of(box.hi);
    ++stamp_now_;
    for (int z = a[2]; z <= b[2]; ++z)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int x = a[0]; x <= b[0]; ++x) {
          const std::size_t c = index(x, y, z);
          for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
            const std::uint32_t f = items_[k];
            if (stamp_[f] == stamp_now_) continue;
            stamp_[f] = stamp_now_;
            fn(f);
          }
        }
  }

  /// Distance (mm) from p to the nearest triangle at the mesh's current positions; exact as
  /// long as no vertex moved further than the margin since construction. +inf for no triangles.
  double distance(const Vec3& p) const;

 private:
  std::array<int, 3> cell_of(const Vec3& p) const;
  std::size_t index(int x, int y, int z) const {
    return (std::size_t(z) * std::size_t(n_[1]) + std::size_t(y)) * std::size_t(n_[0]) +
           std::size_t(x);
  }

  const TriMesh& mesh_;
  Vec3 lo_ = Vec3::Zero();
  double cell_ = 1, margin_ = 0;
  std::array<int, 3> n_{1, 1, 1};
  std::vector<std::uint32_t> start_, items_;
  mutable std::vector<std::uint32_t> stamp_;
  mutable std::uint32_t stamp_now_ = 0;
};

}  // namespace frep::mesh::detail
