// SPDX-License-Identifier: MIT
// The exact geometric checks of validate() and the exact triangle test of the local mesh
// edits: the mesh layer's only translation unit that includes CGAL.
#include "validate_cgal.hpp"

#include "triangle_intersection.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Intersections_3/Segment_3_Triangle_3.h>
#include <CGAL/Intersections_3/Triangle_3_Triangle_3.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>

#include <array>
#include <functional>
#include <iterator>
#include <limits>
#include <optional>
#include <vector>

namespace frep::mesh::detail {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
// Exact predicates on the double coordinates as they are: no construction is ever needed.
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Segment = Kernel::Segment_3;
using Triangle3 = Kernel::Triangle_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using FaceIndex = SurfaceMesh::Face_index;

// Thrown from an intersection callback to end the sweep once the cap is reached.
struct CapReached {};

bool repeated_index(const Triangle& t) {
  return t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
}

// Whether triangles s and t (corner indices; corners at ps, pt) meet in more than the corners
// they share by index: the rule PMP uses on a halfedge mesh (touching along a shared edge or at
// a shared vertex is not an intersection, overlapping is), so it also holds where no halfedge
// mesh can be built. Neither triangle may be degenerate.
bool intersect_beyond_shared(const Triangle& s, const std::array<Point, 3>& ps, const Triangle& t,
                             const std::array<Point, 3>& pt) {
  int si[3], ti[3], shared = 0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (s[i] == t[j]) {
        si[shared] = i;
        ti[shared] = j;
        ++shared;
      }
    }
  }
  if (shared == 3) return true;  // the same triangle twice: they overlap entirely
  if (shared == 2) {
    // The two third corners: an overlap needs them in one plane, on the same side of the
    // shared edge. Otherwise the triangles meet in the edge only.
    const Point &u = ps[si[0]], &v = ps[si[1]];
    const Point &ws = ps[3 - si[0] - si[1]], &wt = pt[3 - ti[0] - ti[1]];
    return CGAL::coplanar(u, v, ws, wt) &&
           CGAL::coplanar_orientation(u, v, ws, wt) == CGAL::POSITIVE;
  }
  const Triangle3 ts(ps[0], ps[1], ps[2]);
  const Triangle3 tt(pt[0], pt[1], pt[2]);
  if (shared == 1) {
    // Two triangles with a common corner meet in more than it exactly when the edge opposite
    // that corner in one of them reaches the other.
    const int i = si[0], j = ti[0];
    const Segment opposite_s(ps[(i + 1) % 3], ps[(i + 2) % 3]);
    const Segment opposite_t(pt[(j + 1) % 3], pt[(j + 2) % 3]);
    return CGAL::do_intersect(ts, opposite_t) || CGAL::do_intersect(tt, opposite_s);
  }
  return CGAL::do_intersect(ts, tt);
}

// intersect_beyond_shared() on two faces of a soup.
class SoupIntersection {
 public:
  SoupIntersection(const std::vector<Point>& p, const TriMesh& m) : p_(p), m_(m) {}

  bool operator()(std::size_t a, std::size_t b) const {
    const Triangle& s = m_.triangles[a];
    const Triangle& t = m_.triangles[b];
    return intersect_beyond_shared(s, {p_[s[0]], p_[s[1]], p_[s[2]]}, t,
                                   {p_[t[0]], p_[t[1]], p_[t[2]]});
  }

 private:
  const std::vector<Point>& p_;
  const TriMesh& m_;
};

void soup_self_intersections(const std::vector<Point>& points, const TriMesh& m,
                             const std::vector<bool>& degenerate, std::size_t max_pairs,
                             GeometricChecks& out) {
  using Box =
      CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::size_t,
                                                CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;
  std::vector<Box> boxes;
  boxes.reserve(m.triangles.size());
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    // Like PMP, a degenerate face gets no box: it is reported as degenerate instead.
    if (degenerate[f]) continue;
    const Triangle& t = m.triangles[f];
    boxes.emplace_back(points[t[0]].bbox() + points[t[1]].bbox() + points[t[2]].bbox(), f);
  }
  std::vector<const Box*> ptrs;
  ptrs.reserve(boxes.size());
  for (const Box& b : boxes) ptrs.push_back(&b);
  const SoupIntersection intersect(points, m);
  std::size_t count = 0;
  const auto callback = [&](const Box* a, const Box* b) {
    if (!intersect(a->info(), b->info())) return;
    if (++count >= max_pairs) throw CapReached{};
  };
  try {
    CGAL::box_self_intersection_d(ptrs.begin(), ptrs.end(), callback);
  } catch (const CapReached&) {
    out.pairs_capped = true;
  }
  out.intersecting_pairs = count;
}

void mesh_checks(const std::vector<Point>& points, const TriMesh& m, std::size_t max_pairs,
                 GeometricChecks& out) {
  std::vector<std::array<std::size_t, 3>> polygons;
  polygons.reserve(m.triangles.size());
  for (const Triangle& t : m.triangles) polygons.push_back({t[0], t[1], t[2]});
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);

  // PMP reports each degenerate face as the pair (f, f) first; those are counted separately,
  // so the cap leaves room for them.
  const std::size_t limit =
      std::min<std::size_t>(max_pairs + out.degenerate_faces, std::numeric_limits<unsigned>::max());
  std::size_t pairs = 0;
  const auto count_distinct = [&](const std::pair<FaceIndex, FaceIndex>& p) {
    if (p.first != p.second) ++pairs;
  };
  PMP::self_intersections(sm, boost::make_function_output_iterator(count_distinct),
                          CGAL::parameters::maximum_number(unsigned(limit)));
  out.intersecting_pairs = std::min(pairs, max_pairs);
  out.pairs_capped = pairs >= max_pairs;

  out.closed = CGAL::is_closed(sm);
  if (!out.closed || sm.is_empty()) return;
  if (pairs == 0 && out.degenerate_faces == 0) {
    // Every surface component against its nesting: outward at even depth (a body), inward at
    // odd depth (a cavity). does_bound_a_volume() is not enough: it accepts an inside-out
    // mesh as the boundary of the unbounded volume.
    std::vector<std::size_t> levels;
    std::vector<bool> outward;
    const auto volume_ids = sm.add_property_map<FaceIndex, std::size_t>("f:frep_volume", 0).first;
    PMP::volume_connected_components(sm, volume_ids,
                                     CGAL::parameters::nesting_levels(std::ref(levels))
                                         .is_cc_outward_oriented(std::ref(outward)));
    out.outward = !levels.empty() && levels.size() == outward.size();
    for (std::size_t cc = 0; out.outward && cc < levels.size(); ++cc) {
      out.outward = outward[cc] == (levels[cc] % 2 == 0);
    }
  } else {
    // Nesting is undefined for intersecting surfaces; PMP's test of the component holding the
    // topmost vertex is the best that is defined.
    out.outward = PMP::is_outward_oriented(sm);
  }
}

// Neighbours across an edge (most pairs an edit tests) fold over one another only when their
// third corners lie on one side of the edge, in one plane. Deciding that a fold is exactly flat
// takes exact arithmetic, so this is conservative instead: a fold closed to within 1e-9 rad
// counts as one, which no validate() failure escapes. Empty when the triangles are not
// consistently oriented neighbours, or one is a needle whose height over the edge rounding
// could swamp: the exact test decides those.
std::optional<bool> edge_neighbours_fold(const Triangle& s, const TrianglePoints& ps,
                                         const Triangle& t, const TrianglePoints& pt) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (s[i] != t[(j + 1) % 3] || s[(i + 1) % 3] != t[j]) continue;
      const Vec3 &u = ps[i], &v = ps[(i + 1) % 3];
      const Vec3 e = (v - u).normalized();
      const Vec3 a0 = ps[(i + 2) % 3] - u, b0 = pt[(j + 2) % 3] - u;
      const Vec3 a = a0 - e * e.dot(a0), b = b0 - e * e.dot(b0);
      const double la = a.norm(), lb = b.norm();
      if (la < 1e-6 * a0.norm() || lb < 1e-6 * b0.norm()) return std::nullopt;
      return a.dot(b) > 0 && a.cross(b).norm() <= 1e-9 * la * lb;
    }
  }
  return std::nullopt;
}

}  // namespace

bool triangles_intersect(const Triangle& s, const TrianglePoints& ps, const Triangle& t,
                         const TrianglePoints& pt) {
  auto exact = [](const TrianglePoints& p) {
    return std::array<Point, 3>{Point(p[0].x(), p[0].y(), p[0].z()),
                                Point(p[1].x(), p[1].y(), p[1].z()),
                                Point(p[2].x(), p[2].y(), p[2].z())};
  };
  const std::array<Point, 3> qs = exact(ps), qt = exact(pt);
  if (CGAL::collinear(qs[0], qs[1], qs[2]) || CGAL::collinear(qt[0], qt[1], qt[2])) return true;
  if (const std::optional<bool> folded = edge_neighbours_fold(s, ps, t, pt)) return *folded;
  return intersect_beyond_shared(s, qs, t, qt);
}

GeometricChecks geometric_checks(const TriMesh& m, bool polygon_mesh, std::size_t max_pairs) {
  GeometricChecks out;
  std::vector<Point> points;
  points.reserve(m.vertices.size());
  for (const Vec3& v : m.vertices) points.emplace_back(v.x(), v.y(), v.z());

  std::vector<bool> degenerate(m.triangles.size(), false);
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const Triangle& t = m.triangles[f];
    if (repeated_index(t) || CGAL::collinear(points[t[0]], points[t[1]], points[t[2]])) {
      degenerate[f] = true;
      ++out.degenerate_faces;
    }
  }
  if (polygon_mesh) {
    mesh_checks(points, m, max_pairs, out);
  } else {
    soup_self_intersections(points, m, degenerate, max_pairs, out);
  }
  return out;
}

}  // namespace frep::mesh::detail
