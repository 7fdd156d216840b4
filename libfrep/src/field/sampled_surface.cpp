// SPDX-License-Identifier: MIT
// SampledSurface: an AABB tree with closest-point queries, signed by pseudo-normals.
#include "frep/field/sampled_surface.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "frep/error.hpp"

namespace frep::field {
namespace {

using Triangle = std::array<std::uint32_t, 3>;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kLeafSize = 4;
constexpr int kSahBins = 16;
// Beyond this depth the build splits at the median, which bounds the depth (and so the
// traversal stack) whatever the triangle distribution.
constexpr int kSahMaxDepth = 40;
constexpr int kStackSize = 128;

// Where on a triangle the closest point lies: inside, on edge k (corner k to k+1), on corner k.
enum class Feature : std::uint8_t { Face, Edge0, Edge1, Edge2, Vertex0, Vertex1, Vertex2 };

struct Closest {
  Vec3 point;
  Feature feature;
};

Feature edge_feature(int k) {
  return static_cast<Feature>(static_cast<int>(Feature::Edge0) + k);
}
Feature vertex_feature(int k) {
  return static_cast<Feature>(static_cast<int>(Feature::Vertex0) + k);
}

// Closest point on the three edges; used for degenerate triangles, where the face case of the
// region test would divide by a vanishing area.
Closest closest_on_edges(const Vec3& p, const std::array<Vec3, 3>& c) {
  Closest best{c[0], Feature::Vertex0};
  double best_d2 = kInf;
  for (int k = 0; k < 3; ++k) {
    const Vec3& a = c[k];
    const Vec3 ab = c[(k + 1) % 3] - a;
    const double len2 = ab.squaredNorm();
    double t = len2 > 0 ? (p - a).dot(ab) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const Vec3 q = a + t * ab;
    const double d2 = (p - q).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      const Feature f = t <= 0   ? vertex_feature(k)
                        : t >= 1 ? vertex_feature((k + 1) % 3)
                                 : edge_feature(k);
      best = {q, f};
    }
  }
  return best;
}

// Closest point on a triangle by its Voronoi regions (vertex, edge, face), in the order that
// lets each test reuse the dot products of the previous ones.
Closest closest_on_triangle(const Vec3& p, const std::array<Vec3, 3>& c, bool degenerate) {
  if (degenerate) return closest_on_edges(p, c);
  const Vec3& a = c[0];
  const Vec3& b = c[1];
  const Vec3& cc = c[2];
  const Vec3 ab = b - a;
  const Vec3 ac = cc - a;

  const Vec3 ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, Feature::Vertex0};

  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, Feature::Vertex1};

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double den = d1 - d3;
    return {den > 0 ? Vec3(a + (d1 / den) * ab) : a, Feature::Edge0};
  }

  const Vec3 cp = p - cc;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {cc, Feature::Vertex2};

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double den = d2 - d6;
    return {den > 0 ? Vec3(a + (d2 / den) * ac) : a, Feature::Edge2};
  }

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double den = (d4 - d3) + (d5 - d6);
    return {den > 0 ? Vec3(b + ((d4 - d3) / den) * (cc - b)) : b, Feature::Edge1};
  }

  const double sum = va + vb + vc;
  const double v = vb / sum;
  const double w = vc / sum;
  // Rounding on a near-degenerate triangle can land here with weights outside the triangle.
  if (!(sum > 0) || !(v >= 0 && w >= 0 && v + w <= 1)) return closest_on_edges(p, c);
  return {a + v * ab + w * ac, Feature::Face};
}

double box_distance2(const Vec3& lo, const Vec3& hi, const Vec3& p) {
  const Vec3 d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return d.squaredNorm();
}

double box_area(const Box3& b) {
  if (b.is_empty()) return 0;
  const Vec3 s = b.size();
  return s.x() * s.y() + s.y() * s.z() + s.z() * s.x();
}

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

}  // namespace

struct SampledSurface::Hit {
  double d2 = kInf;
  std::uint32_t slot = 0;  // triangle in tree order
  Closest closest{Vec3::Zero(), Feature::Face};
};

struct SampledSurface::Tree {
  // Internal node: count == 0, left child at index + 1, right child at `first`.
  // Leaf: triangles [first, first + count) in tree order.
  struct Node {
    Vec3 lo, hi;
    std::uint32_t first = 0;
    std::uint32_t count = 0;
  };

  struct BuildItem {
    Box3 box;
    Vec3 centroid;
    std::uint32_t triangle;
  };

  std::vector<Node> nodes;
  // Per triangle, in tree order, so a leaf reads contiguous memory.
  std::vector<std::array<Vec3, 3>> corners;
  std::vector<std::uint8_t> degenerate;
  std::vector<Vec3> face_normal;                 // unit, or zero when degenerate
  std::vector<std::array<Vec3, 3>> edge_normal;  // edge k: sum of the adjacent face normals
  std::vector<Triangle> indices;
  std::vector<Vec3> vertex_normal;  // angle-weighted, per input vertex
  Box3 box;
  double on_surface_tolerance = 0;
  // Tells this tree's hints (see closest()) from those of a tree freed before it.
  std::uint64_t id = 0;

  Tree(const std::vector<Vec3>& vertices, const std::vector<Triangle>& triangles);

  std::uint32_t build(std::vector<BuildItem>& items, std::uint32_t begin, std::uint32_t end,
                      int depth);
  Hit closest(const Vec3& p) const;
  Vec3 pseudo_normal(const Hit& hit) const;
  bool inside(const Vec3& p, const Hit& hit) const {
    return (p - hit.closest.point).dot(pseudo_normal(hit)) < 0;
  }
};

SampledSurface::Tree::Tree(const std::vector<Vec3>& vertices,
                           const std::vector<Triangle>& triangles) {
  static std::atomic<std::uint64_t> next_id{1};
  id = next_id.fetch_add(1, std::memory_order_relaxed);
  for (const Vec3& v : vertices) box = box.united({v, v});
  on_surface_tolerance = 1e-10 * std::max(box.size().norm(), 1e-300);

  const auto count = static_cast<std::uint32_t>(triangles.size());
  std::vector<BuildItem> items(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    const Vec3& a = vertices[triangles[t][0]];
    const Vec3& b = vertices[triangles[t][1]];
    const Vec3& c = vertices[triangles[t][2]];
    items[t] = {Box3{a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c)}, (a + b + c) / 3.0, t};
  }
  nodes.reserve(2 * (count / kLeafSize + 1));
  build(items, 0, count, 0);

  // Per-triangle data in tree order; vertex normals per input vertex.
  corners.resize(count);
  degenerate.resize(count);
  face_normal.resize(count);
  edge_normal.resize(count);
  indices.resize(count);
  vertex_normal.assign(vertices.size(), Vec3::Zero());
  for (std::uint32_t s = 0; s < count; ++s) {
    const Triangle& tri = triangles[items[s].triangle];
    indices[s] = tri;
    for (int k = 0; k < 3; ++k) corners[s][k] = vertices[tri[k]];
    const auto& [a, b, c] = corners[s];
    const Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    const bool degen = !(len > 1e-14 * (b - a).norm() * (c - a).norm());
    degenerate[s] = degen ? 1 : 0;
    face_normal[s] = degen ? Vec3::Zero() : Vec3(n / len);
    for (int k = 0; k < 3; ++k) {
      const Vec3 e1 = corners[s][(k + 1) % 3] - corners[s][k];
      const Vec3 e2 = corners[s][(k + 2) % 3] - corners[s][k];
      vertex_normal[tri[k]] += std::atan2(e1.cross(e2).norm(), e1.dot(e2)) * face_normal[s];
    }
  }

  // Edge pseudo-normals: sort the edge uses by their undirected key, then sum each run (a
  // sort beats a hash map here, and the sums come out in a fixed order).
  struct EdgeUse {
    std::uint64_t key;
    std::uint32_t use;  // 3 * slot + local edge
  };
  std::vector<EdgeUse> uses(3 * static_cast<std::size_t>(count));
  for (std::uint32_t s = 0; s < count; ++s) {
    for (std::uint32_t k = 0; k < 3; ++k) {
      uses[3 * s + k] = {edge_key(indices[s][k], indices[s][(k + 1) % 3]), 3 * s + k};
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.key < y.key || (x.key == y.key && x.use < y.use);
  });
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    Vec3 sum = Vec3::Zero();
    for (; j < uses.size() && uses[j].key == uses[i].key; ++j) sum += face_normal[uses[j].use / 3];
    for (; i < j; ++i) edge_normal[uses[i].use / 3][uses[i].use % 3] = sum;
  }
}

std::uint32_t SampledSurface::Tree::build(std::vector<BuildItem>& items, std::uint32_t begin,
                                          std::uint32_t end, int depth) {
  const auto index = static_cast<std::uint32_t>(nodes.size());
  nodes.emplace_back();
  Box3 bounds, centroids;
  for (std::uint32_t i = begin; i < end; ++i) {
    bounds = bounds.united(items[i].box);
    centroids = centroids.united({items[i].centroid, items[i].centroid});
  }
  nodes[index].lo = bounds.lo;
  nodes[index].hi = bounds.hi;
  const std::uint32_t count = end - begin;
  if (count <= kLeafSize) {
    nodes[index].first = begin;
    nodes[index].count = count;
    return index;
  }

  int axis = 0;
  const Vec3 extent = centroids.size();
  if (extent.y() > extent[axis]) axis = 1;
  if (extent.z() > extent[axis]) axis = 2;
  const double lo = centroids.lo[axis];
  const double width = extent[axis];

  std::uint32_t mid = begin + count / 2;
  bool split_done = false;
  if (depth < kSahMaxDepth && width > 0) {
    // Binned surface-area heuristic along the widest centroid axis.
    auto bin_of = [&](const BuildItem& item) {
      const int b = static_cast<int>((item.centroid[axis] - lo) / width * kSahBins);
      return std::clamp(b, 0, kSahBins - 1);
    };
    std::array<Box3, kSahBins> bin_box;
    std::array<std::uint32_t, kSahBins> bin_count{};
    for (std::uint32_t i = begin; i < end; ++i) {
      const int b = bin_of(items[i]);
      bin_box[b] = bin_box[b].united(items[i].box);
      ++bin_count[b];
    }
    std::array<double, kSahBins> left_cost{};
    Box3 acc;
    std::uint32_t n = 0;
    for (int b = 0; b < kSahBins - 1; ++b) {
      acc = acc.united(bin_box[b]);
      n += bin_count[b];
      left_cost[b] = box_area(acc) * n;
    }
    double best_cost = kInf;
    int best_bin = -1;
    acc = Box3::empty();
    n = 0;
    for (int b = kSahBins - 1; b > 0; --b) {
      acc = acc.united(bin_box[b]);
      n += bin_count[b];
      const std::uint32_t left_n = count - n;
      if (n == 0 || left_n == 0) continue;
      const double cost = left_cost[b - 1] + box_area(acc) * n;
      if (cost < best_cost) {
        best_cost = cost;
        best_bin = b;
      }
    }
    if (best_bin > 0) {
      auto it = std::partition(items.begin() + begin, items.begin() + end,
                               [&](const BuildItem& item) { return bin_of(item) < best_bin; });
      mid = static_cast<std::uint32_t>(it - items.begin());
      split_done = mid > begin && mid < end;
    }
  }
  if (!split_done) {
    mid = begin + count / 2;
    std::nth_element(items.begin() + begin, items.begin() + mid, items.begin() + end,
                     [axis](const BuildItem& x, const BuildItem& y) {
                       return x.centroid[axis] < y.centroid[axis];
                     });
  }

  build(items, begin, mid, depth + 1);  // lands at index + 1
  const std::uint32_t right = build(items, mid, end, depth + 1);
  nodes[index].first = right;
  nodes[index].count = 0;
  return index;
}

SampledSurface::Hit SampledSurface::Tree::closest(const Vec3& p) const {
  // Queries come in runs along a surface (a mesher's samples, a decimation's triangles): the
  // triangle nearest the thread's last query bounds this one's distance before the descent,
  // which then skips nearly every box. So that the answer does not depend on the hint, ties go
  // to the lowest slot and a box is opened while it may hold a triangle as near as the best
  // (its distance within `slack` of the best's, more than the rounding of either).
  struct Hint {
    std::uint64_t tree = 0;
    std::uint32_t slot = 0;
  };
  thread_local Hint hint;
  Hit best;
  double open_d2 = kInf;  // boxes nearer than this are opened
  const double slack = 1e-12 * (p.cwiseAbs().maxCoeff() + box.size().maxCoeff());
  auto offer = [&](std::uint32_t s) {
    const Closest c = closest_on_triangle(p, corners[s], degenerate[s] != 0);
    const double d2 = (p - c.point).squaredNorm();
    if (d2 < best.d2 || (d2 == best.d2 && s < best.slot)) {
      best = {d2, s, c};
      const double d = std::sqrt(d2) + slack;
      open_d2 = d * d;
    }
  };
  if (hint.tree == id && hint.slot < corners.size()) offer(hint.slot);
  struct Pending {
    std::uint32_t node;
    double d2;
  };
  std::array<Pending, kStackSize> stack;
  int top = 0;
  stack[top++] = {0, box_distance2(nodes[0].lo, nodes[0].hi, p)};
  while (top > 0) {
    const Pending next = stack[--top];
    if (next.d2 > open_d2) continue;
    std::uint32_t index = next.node;
    // Walk down toward the nearer child, leaving the farther one on the stack.
    while (nodes[index].count == 0) {
      std::uint32_t near = index + 1;
      std::uint32_t far = nodes[index].first;
      double near_d2 = box_distance2(nodes[near].lo, nodes[near].hi, p);
      double far_d2 = box_distance2(nodes[far].lo, nodes[far].hi, p);
      if (far_d2 < near_d2) {
        std::swap(near, far);
        std::swap(near_d2, far_d2);
      }
      if (far_d2 <= open_d2) stack[top++] = {far, far_d2};
      if (near_d2 > open_d2) {
        index = std::numeric_limits<std::uint32_t>::max();
        break;
      }
      index = near;
    }
    if (index == std::numeric_limits<std::uint32_t>::max()) continue;
    const Node& leaf = nodes[index];
    for (std::uint32_t s = leaf.first; s < leaf.first + leaf.count; ++s) offer(s);
  }
  if (best.d2 < kInf) hint = {id, best.slot};
  return best;
}

Vec3 SampledSurface::Tree::pseudo_normal(const Hit& hit) const {
  switch (hit.closest.feature) {
    case Feature::Face:
      return face_normal[hit.slot];
    case Feature::Edge0:
      return edge_normal[hit.slot][0];
    case Feature::Edge1:
      return edge_normal[hit.slot][1];
    case Feature::Edge2:
      return edge_normal[hit.slot][2];
    case Feature::Vertex0:
      return vertex_normal[indices[hit.slot][0]];
    case Feature::Vertex1:
      return vertex_normal[indices[hit.slot][1]];
    case Feature::Vertex2:
      return vertex_normal[indices[hit.slot][2]];
  }
  return face_normal[hit.slot];
}

SampledSurface::SampledSurface(std::vector<Vec3> vertices, std::vector<Triangle> triangles,
                               bool closed)
    : closed_(closed) {
  if (vertices.empty() || triangles.empty()) {
    throw Error(ErrorCode::InvalidParameter, "triangles",
                "SampledSurface: empty mesh (" + std::to_string(vertices.size()) + " vertices, " +
                    std::to_string(triangles.size()) + " triangles)");
  }
  if (vertices.size() > std::numeric_limits<std::uint32_t>::max() ||
      triangles.size() > std::numeric_limits<std::uint32_t>::max() / 2) {
    throw Error(
        ErrorCode::InvalidParameter, "triangles",
        "SampledSurface: mesh too large (" + std::to_string(triangles.size()) + " triangles)");
  }
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) {
      throw Error(ErrorCode::InvalidParameter, "vertices",
                  "SampledSurface: vertex " + std::to_string(i) + " is not finite");
    }
  }
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (const std::uint32_t index : triangles[t]) {
      if (index >= vertices.size()) {
        throw Error(ErrorCode::InvalidParameter, "triangles",
                    "SampledSurface: triangle " + std::to_string(t) + " has vertex index " +
                        std::to_string(index) + ", out of range for " +
                        std::to_string(vertices.size()) + " vertices");
      }
    }
  }
  tree_ = std::make_unique<Tree>(vertices, triangles);
}

SampledSurface::~SampledSurface() = default;

double SampledSurface::value(const Vec3& p) const {
  // Far away (or undefined) is outside; keeps the query loop away from inf/NaN comparisons.
  if (!p.allFinite()) return kInf;
  return value_at(p, tree_->closest(p));
}

double SampledSurface::value_at(const Vec3& p, const Hit& hit) const {
  // Beyond ~1e154 mm squared distances overflow and nothing is found; the distance to the box
  // centre is then right to far better than a part in 1e100, and such a point is outside.
  if (!(hit.d2 < kInf)) return (p - tree_->box.center()).stableNorm();
  const double d = std::sqrt(hit.d2);
  if (!closed_) return d;
  return tree_->inside(p, hit) ? -d : d;
}

Interval SampledSurface::interval(const Box3& box) const {
  if (!box.is_bounded()) return {-kInf, kInf};
  const double centre = value(box.center());
  const double half = 0.5 * box.size().norm();
  // A few ulps of slack so rounding in the distance never makes the bound unsound.
  const double slack = 1e-12 * (std::abs(centre) + half + tree_->box.size().norm());
  return {centre - half - slack, centre + half + slack};
}

Vec3 SampledSurface::gradient(const Vec3& p) const {
  if (!p.allFinite()) return Vec3::Zero();
  return gradient_at(p, tree_->closest(p));
}

std::pair<double, Vec3> SampledSurface::value_and_gradient(const Vec3& p) const {
  if (!p.allFinite()) return {kInf, Vec3::Zero()};
  const Hit hit = tree_->closest(p);
  return {value_at(p, hit), gradient_at(p, hit)};
}

Vec3 SampledSurface::gradient_at(const Vec3& p, const Hit& hit) const {
  if (!(hit.d2 < kInf)) return (p - tree_->box.center()).stableNormalized();
  const Vec3 away = p - hit.closest.point;
  const double d = away.norm();
  if (d > tree_->on_surface_tolerance) {
    const double sign = closed_ && tree_->inside(p, hit) ? -1.0 : 1.0;
    return away * (sign / d);
  }
  // On the surface the direction to the closest point is undefined; the pseudo-normal is the
  // limit from outside.
  const Vec3 n = tree_->pseudo_normal(hit);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::UnitZ();
}

Box3 SampledSurface::bounds() const {
  return tree_->box;
}

}  // namespace frep::field
