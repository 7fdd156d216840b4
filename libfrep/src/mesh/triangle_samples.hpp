// SPDX-License-Identifier: MIT
// Where a triangle is checked against the surface it approximates (tolerance meshing: the
// certified mesh, its refinement, each collapse of its decimation). Private to the mesh layer.
#pragma once

#include "frep/geometry.hpp"

namespace frep::mesh::detail {

// Which of a triangle's samples to visit: the inner ones lie where a flat triangle over a curved
// surface sags most, so a test likely to fail is cheapest when it looks at those first.
enum class TriangleSamples { all, inner, on_edges };

// The samples a triangle is judged by: the points of the lattice of 1/n of its edges, corners
// excluded (n = 4: edge quarters and midpoints, three inner points).
template <class Visit>
void for_each_triangle_sample(const Vec3& a, const Vec3& b, const Vec3& c, Visit&& visit, int n = 4,
                              TriangleSamples which = TriangleSamples::all) {
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const int k = n - i - j;
      if (i == n || j == n || k == n) continue;
      const bool on_edge = i == 0 || j == 0 || k == 0;
      if ((which == TriangleSamples::inner && on_edge) ||
          (which == TriangleSamples::on_edges && !on_edge))
        continue;
      visit(Vec3((i * a + j * b + k * c) / n));
    }
}

}  // namespace frep::mesh::detail
