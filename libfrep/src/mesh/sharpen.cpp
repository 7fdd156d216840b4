// SPDX-License-Identifier: MIT
// Sharp-feature recovery on the marching-tetrahedra mesh (see sharpen.hpp for the contract).
//
// Why local edits are safe: every triangle of the mesher's output lies in one grid cell, and a
// cell's patch meets the cell's boundary only along its boundary loop. A fan from a point
// strictly inside the cell to that loop stays in the (convex) cell and meets the boundary along
// the same loop, so only the fan's own triangles can collide, and they are checked pairwise. A
// flip between two fan cells stays in their (convex) union, where every triangle is incident to
// one of the two fan vertices, and those are checked too.
#include "sharpen.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <thread>
#include <unordered_map>

#include "frep/field/gradient_eval.hpp"
#include "triangle_overlap.hpp"

namespace frep::mesh::detail {
namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return std::uint64_t(a) << 32 | b;
}

Vec3 face_normal(const TriMesh& m, const Triangle& t) {
  return (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
}

TrianglePoints points(const TriMesh& m, const Triangle& t) {
  return {m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]};
}

// A cell whose patch is replaced by a fan around `point`.
struct Fan {
  std::size_t first = 0, count = 0;  // range in the cell-sorted triangle order
  Vec3 point;
  std::vector<std::uint32_t> loop;  // boundary loop, in the patch's orientation
  std::vector<Vec3> loop_normals;   // unit surface normals at the loop vertices
};

struct CellRange {
  std::uint64_t key;
  std::size_t first, count;
};

class CellAnalyzer {
 public:
  CellAnalyzer(const TriMesh& mesh, const std::vector<std::uint32_t>& order,
               const std::shared_ptr<const field::Tape>& tape, const SharpenOptions& o)
      : mesh_(mesh),
        order_(order),
        grad_(tape),
        options_(o),
        cos_feature_(std::cos(o.feature_angle_deg * std::numbers::pi / 180)) {}

  // The fan for a cell, or nothing when the cell has no feature or an edit would be unsafe.
  std::optional<Fan> analyze(const CellRange& cell) {
    const std::size_t k = cell.count;
    if (k < 2) return std::nullopt;
    // Cheap first test on face normals; gradients only where the patch bends.
    bool bends = false;
    std::vector<Vec3> normals(k);
    for (std::size_t i = 0; i < k; ++i) normals[i] = face_normal(mesh_, tri(cell, i)).normalized();
    for (std::size_t i = 0; i < k && !bends; ++i)
      for (std::size_t j = i + 1; j < k && !bends; ++j)
        bends = normals[i].dot(normals[j]) < cos_feature_;
    if (!bends) return std::nullopt;

    Fan fan;
    fan.first = cell.first;
    fan.count = k;
    if (!boundary_loop(cell, fan.loop)) return std::nullopt;
    // Surface normals at the loop: the tangent planes of the QEF.
    bool feature = false;
    for (std::uint32_t v : fan.loop) {
      const auto n = unit_normal(mesh_.vertices[v]);
      if (!n) return std::nullopt;
      fan.loop_normals.push_back(*n);
    }
    for (std::size_t i = 0; i < fan.loop.size() && !feature; ++i)
      for (std::size_t j = i + 1; j < fan.loop.size() && !feature; ++j)
        feature = fan.loop_normals[i].dot(fan.loop_normals[j]) < cos_feature_;
    if (!feature) return std::nullopt;
    if (!place_vertex(cell, fan)) return std::nullopt;
    if (!fan_is_valid(fan)) return std::nullopt;
    return fan;
  }

 private:
  // The field's unit gradient; where forward differentiation gives nothing (a kink met exactly,
  // e.g. sqrt(q²) at q = +0), central differences at a small fraction of the cell.
  std::optional<Vec3> unit_normal(const Vec3& p) {
    Vec3 g = grad_.eval(p).gradient;
    if (!(g.norm() > 1e-12) || !g.allFinite()) {
      const double d = 1e-4 * options_.h;
      for (int i = 0; i < 3; ++i) {
        Vec3 a = p, b = p;
        a[i] += d, b[i] -= d;
        g[i] = grad_.eval(a).value - grad_.eval(b).value;
      }
    }
    const double len = g.norm();
    if (!(len > 0) || !std::isfinite(len)) return std::nullopt;
    return g / len;
  }

  const Triangle& tri(const CellRange& c, std::size_t i) const {
    return mesh_.triangles[order_[c.first + i]];
  }

  // The patch's boundary as one simple loop, and the patch a disk (V - E + F = 1).
  bool boundary_loop(const CellRange& cell, std::vector<std::uint32_t>& loop) const {
    std::vector<Edge> directed;
    for (std::size_t i = 0; i < cell.count; ++i) {
      const Triangle& t = tri(cell, i);
      for (int e = 0; e < 3; ++e) directed.push_back({t[e], t[(e + 1) % 3]});
    }
    auto has = [&](const Edge& e) {
      return std::find(directed.begin(), directed.end(), e) != directed.end();
    };
    std::vector<Edge> boundary;
    std::size_t interior = 0;
    for (std::size_t i = 0; i < directed.size(); ++i) {
      if (std::count(directed.begin(), directed.end(), directed[i]) != 1) return false;
      if (has({directed[i].second, directed[i].first})) {
        ++interior;
      } else {
        boundary.push_back(directed[i]);
      }
    }
    if (boundary.size() < 3) return false;
    std::vector<std::uint32_t> vertices;
    for (const Edge& e : directed) vertices.push_back(e.first);
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    const std::size_t edges = interior / 2 + boundary.size();
    if (vertices.size() + cell.count != edges + 1) return false;
    // Chain: every loop vertex must start exactly one boundary edge.
    loop.clear();
    std::uint32_t v = boundary.front().first;
    for (std::size_t step = 0; step < boundary.size(); ++step) {
      loop.push_back(v);
      std::size_t found = 0;
      std::uint32_t next = 0;
      for (const Edge& e : boundary)
        if (e.first == v) ++found, next = e.second;
      if (found != 1) return false;
      v = next;
    }
    if (v != loop.front()) return false;
    std::vector<std::uint32_t> sorted = loop;
    std::sort(sorted.begin(), sorted.end());
    return std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
  }

  // The point minimising the squared distances to the loop's tangent planes, from their mass
  // point, ignoring directions the planes barely constrain; it must lie inside the cell and on
  // the surface.
  bool place_vertex(const CellRange& cell, Fan& fan) {
    Vec3 mass = Vec3::Zero();
    for (std::uint32_t v : fan.loop) mass += mesh_.vertices[v];
    mass /= double(fan.loop.size());
    Mat3 ata = Mat3::Zero();
    Vec3 atb = Vec3::Zero();
    for (std::size_t i = 0; i < fan.loop.size(); ++i) {
      const Vec3& n = fan.loop_normals[i];
      ata += n * n.transpose();
      atb += n * n.dot(mesh_.vertices[fan.loop[i]] - mass);
    }
    const Eigen::SelfAdjointEigenSolver<Mat3> es(ata);
    const double top = es.eigenvalues().maxCoeff();
    Vec3 x = mass;
    for (int i = 0; i < 3; ++i) {
      const double lambda = es.eigenvalues()(i);
      if (lambda > 0.01 * top)
        x += es.eigenvectors().col(i) * (es.eigenvectors().col(i).dot(atb) / lambda);
    }
    const double h = options_.h;
    const Vec3 lo =
        options_.origin + h * Vec3(double(cell.key & 0x1fffff), double(cell.key >> 21 & 0x1fffff),
                                   double(cell.key >> 42 & 0x1fffff));
    // Strictly inside the cell, where the safety argument holds; a crease passing close to the
    // cell's side is caught a hair inside it.
    const double margin = 1e-3 * h;
    const Vec3 inner_lo = lo.array() + margin, inner_hi = lo.array() + (h - margin);
    x = x.cwiseMax(inner_lo).cwiseMin(inner_hi);
    const field::ValueGradient vg = grad_.eval(x);
    const double g = vg.gradient.norm();
    if (!(g > 0) || std::abs(vg.value) / g > 0.05 * h) return false;
    fan.point = x;
    return true;
  }

  bool fan_is_valid(const Fan& fan) const {
    const std::size_t n = fan.loop.size();
    std::vector<TrianglePoints> tris(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t u = fan.loop[i], v = fan.loop[(i + 1) % n];
      tris[i] = {fan.point, mesh_.vertices[u], mesh_.vertices[v]};
      const Vec3 normal = (tris[i][1] - tris[i][0]).cross(tris[i][2] - tris[i][0]);
      if (!(normal.norm() > 1e-10 * options_.h * options_.h)) return false;
      // Facing the way the surface faces at its two loop vertices.
      if (normal.dot(fan.loop_normals[i] + fan.loop_normals[(i + 1) % n]) <= 0) return false;
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (triangles_overlap(tris[i], tris[j])) return false;
    return true;
  }

  const TriMesh& mesh_;
  const std::vector<std::uint32_t>& order_;
  field::GradientEvaluator grad_;
  const SharpenOptions& options_;
  double cos_feature_;
};

std::uint64_t cell_key(const SharpenOptions& o, const TriMesh& m, const Triangle& t) {
  const Vec3 c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3;
  const Vec3 q = (c - o.origin) / o.h;
  const auto axis = [](double v) {
    return std::uint64_t(std::clamp(std::floor(v), 0.0, 2097151.0));
  };
  return axis(q.x()) | axis(q.y()) << 21 | axis(q.z()) << 42;
}

// Flips edges between neighbouring fans onto the feature line they share.
std::size_t flip_feature_edges(TriMesh& mesh, const std::vector<Fan>& fans,
                               const std::vector<std::uint32_t>& fan_vertex, double cos_feature) {
  std::unordered_map<std::uint64_t, std::uint32_t> directed;  // directed edge -> triangle
  directed.reserve(mesh.triangles.size() * 3);
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
    for (int e = 0; e < 3; ++e)
      directed[edge_key(mesh.triangles[t][e], mesh.triangles[t][(e + 1) % 3])] = t;
  // Triangles incident to each fan vertex (the only ones a flip near it can meet).
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> incident;
  std::unordered_map<std::uint32_t, const Fan*> fan_of;
  std::unordered_map<std::uint32_t, Vec3> normal_at;
  for (std::size_t f = 0; f < fans.size(); ++f) {
    fan_of[fan_vertex[f]] = &fans[f];
    for (std::size_t i = 0; i < fans[f].loop.size(); ++i)
      normal_at[fans[f].loop[i]] = fans[f].loop_normals[i];
  }
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t v : mesh.triangles[t])
      if (fan_of.count(v)) incident[v].push_back(t);

  std::size_t flips = 0;
  for (std::size_t f = 0; f < fans.size(); ++f) {
    const std::uint32_t c1 = fan_vertex[f];
    const auto& loop = fans[f].loop;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const std::uint32_t u = loop[i], v = loop[(i + 1) % loop.size()];
      auto t1_it = directed.find(edge_key(u, v));
      auto t2_it = directed.find(edge_key(v, u));
      if (t1_it == directed.end() || t2_it == directed.end()) continue;
      const std::uint32_t t1 = t1_it->second, t2 = t2_it->second;
      const Triangle a = mesh.triangles[t1], b = mesh.triangles[t2];
      if (a != Triangle{c1, u, v} && a != Triangle{u, v, c1} && a != Triangle{v, c1, u}) continue;
      std::uint32_t c2 = 0;
      for (std::uint32_t w : b)
        if (w != u && w != v) c2 = w;
      if (c2 == c1 || !fan_of.count(c2)) continue;
      // Only an edge that crosses the feature (its ends on different sides) is flipped.
      const auto nu = normal_at.find(u), nv = normal_at.find(v);
      if (nu == normal_at.end() || nv == normal_at.end() ||
          nu->second.dot(nv->second) >= cos_feature)
        continue;
      if (directed.count(edge_key(c1, c2)) || directed.count(edge_key(c2, c1))) continue;
      const Triangle a2{c1, u, c2}, b2{c2, v, c1};
      const Vec3 n_old = face_normal(mesh, a).normalized() + face_normal(mesh, b).normalized();
      const Vec3 na = face_normal(mesh, a2), nb = face_normal(mesh, b2);
      if (na.dot(n_old) <= 0 || nb.dot(n_old) <= 0) continue;
      bool ok = true;
      for (const Triangle& fresh : {a2, b2}) {
        for (std::uint32_t c : {c1, c2}) {
          for (std::uint32_t t : incident[c]) {
            if (t == t1 || t == t2) continue;
            if (triangles_overlap(points(mesh, fresh), points(mesh, mesh.triangles[t]))) ok = false;
          }
        }
      }
      if (!ok || triangles_overlap(points(mesh, a2), points(mesh, b2))) continue;
      directed.erase(edge_key(u, v));
      directed.erase(edge_key(v, u));
      mesh.triangles[t1] = a2;
      mesh.triangles[t2] = b2;
      for (int e = 0; e < 3; ++e) {
        directed[edge_key(a2[e], a2[(e + 1) % 3])] = t1;
        directed[edge_key(b2[e], b2[(e + 1) % 3])] = t2;
      }
      incident[c2].push_back(t1);
      incident[c1].push_back(t2);
      ++flips;
    }
  }
  return flips;
}

void remove_unused_vertices(TriMesh& mesh) {
  constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> remap(mesh.vertices.size(), kUnused);
  for (const Triangle& t : mesh.triangles)
    for (std::uint32_t v : t) remap[v] = 0;
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < remap.size(); ++v) {
    if (remap[v] == kUnused) continue;
    mesh.vertices[next] = mesh.vertices[v];
    remap[v] = next++;
  }
  mesh.vertices.resize(next);
  for (Triangle& t : mesh.triangles)
    for (std::uint32_t& v : t) v = remap[v];
}

}  // namespace

SharpenStats sharpen_features(TriMesh& mesh, const std::shared_ptr<const field::Tape>& tape,
                              const SharpenOptions& options) {
  SharpenStats stats;
  const std::size_t n = mesh.triangles.size();
  std::vector<std::uint64_t> keys(n);
  for (std::size_t t = 0; t < n; ++t) keys[t] = cell_key(options, mesh, mesh.triangles[t]);
  std::vector<std::uint32_t> order(n);
  for (std::uint32_t t = 0; t < n; ++t) order[t] = t;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return keys[a] != keys[b] ? keys[a] < keys[b] : a < b;
  });
  std::vector<CellRange> cells;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && keys[order[j]] == keys[order[i]]) ++j;
    cells.push_back({keys[order[i]], i, j - i});
    i = j;
  }

  // Analyse cells in parallel; each thread keeps its fans, merged in cell order.
  const unsigned threads = std::max(1u, options.threads);
  std::vector<std::vector<std::pair<std::size_t, Fan>>> found(threads);
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      CellAnalyzer analyzer(mesh, order, tape, options);
      for (std::size_t c = t; c < cells.size(); c += threads)
        if (auto fan = analyzer.analyze(cells[c])) found[t].push_back({c, std::move(*fan)});
    });
  }
  for (auto& th : pool) th.join();
  std::vector<std::pair<std::size_t, Fan>> all;
  for (auto& f : found)
    for (auto& e : f) all.push_back(std::move(e));
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  stats.fans = all.size();
  if (all.empty()) return stats;

  // Apply: drop each fan cell's patch, add its vertex and fan.
  std::vector<bool> dropped(n, false);
  std::vector<Fan> fans;
  std::vector<std::uint32_t> fan_vertex;
  for (auto& [c, fan] : all) {
    for (std::size_t i = 0; i < fan.count; ++i) dropped[order[fan.first + i]] = true;
    fan_vertex.push_back(std::uint32_t(mesh.vertices.size()));
    mesh.vertices.push_back(fan.point);
    fans.push_back(std::move(fan));
  }
  std::vector<Triangle> out;
  out.reserve(n);
  for (std::size_t t = 0; t < n; ++t)
    if (!dropped[t]) out.push_back(mesh.triangles[t]);
  for (std::size_t f = 0; f < fans.size(); ++f) {
    const auto& loop = fans[f].loop;
    for (std::size_t i = 0; i < loop.size(); ++i)
      out.push_back({fan_vertex[f], loop[i], loop[(i + 1) % loop.size()]});
  }
  mesh.triangles = std::move(out);
  stats.flips = flip_feature_edges(mesh, fans, fan_vertex,
                                   std::cos(options.feature_angle_deg * std::numbers::pi / 180));
  remove_unused_vertices(mesh);  // the patches' inner vertices
  return stats;
}

}  // namespace frep::mesh::detail
