// SPDX-License-Identifier: MIT
// Sharp-feature recovery on the marching-tetrahedra mesh (see sharpen.hpp for the contract).
//
// Each grid cell holds its own patch of triangles (the mesher's triangles each lie in one
// cell). Where the surface normal turns sharply in a cell, the point that best fits the tangent
// planes at the patch's boundary (a QEF solve) lies on the crease; the patch is replaced by a
// fan from that point to the patch's boundary loop. When the point falls in a neighbouring cell
// (the linear interpolation cut the crease's corner there), the two cells' patches are merged
// and fanned together. Edges between neighbouring fans that cross the crease are then flipped
// onto it. Every new triangle is tested against every live triangle whose box it meets, so an
// edit that could make the mesh intersect itself is skipped; topology stays a closed manifold
// because a fan keeps its patch's boundary and a flip keeps its quad's.
#include "sharpen.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include "frep/field/gradient_eval.hpp"
#include "triangle_overlap.hpp"

namespace frep::mesh::detail {
namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;
using CellKey = std::uint64_t;

constexpr std::uint64_t kAxisMask = 0x1fffff;  // 21 bits per axis in a cell key

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return std::uint64_t(a) << 32 | b;
}

CellKey pack(std::int64_t i, std::int64_t j, std::int64_t k) {
  return std::uint64_t(i) | std::uint64_t(j) << 21 | std::uint64_t(k) << 42;
}
std::array<std::int64_t, 3> unpack(CellKey key) {
  return {std::int64_t(key & kAxisMask), std::int64_t(key >> 21 & kAxisMask),
          std::int64_t(key >> 42 & kAxisMask)};
}

// Everything sharpen_features works on: the triangles (the mesher's, then fans and flips
// appended), which are alive, and a grid hash of their boxes for the overlap checks.
class Workspace {
 public:
  // Only triangles passed to watch() take part in overlap checks: the caller watches every
  // triangle within two cells of any edit.
  Workspace(TriMesh& mesh, const SharpenOptions& o) : mesh_(mesh), o_(o) {
    alive_.assign(mesh.triangles.size(), true);
  }
  void watch(std::uint32_t t) {
    register_triangle(t);
    watched_.push_back(t);
  }
  /// The watched triangles and every added one.
  const std::vector<std::uint32_t>& watched() const { return watched_; }

  TriMesh& mesh() { return mesh_; }
  const SharpenOptions& options() const { return o_; }

  CellKey cell_of(const Vec3& p) const {
    const Vec3 q = (p - o_.origin) / o_.h;
    auto axis = [](double v) { return std::int64_t(std::clamp(std::floor(v), 0.0, 2097151.0)); };
    return pack(axis(q.x()), axis(q.y()), axis(q.z()));
  }
  Box3 cell_box(CellKey key) const {
    const auto c = unpack(key);
    const Vec3 lo = o_.origin + o_.h * Vec3(double(c[0]), double(c[1]), double(c[2]));
    return {lo, lo + Vec3::Constant(o_.h)};
  }
  TrianglePoints points(const Triangle& t) const {
    return {mesh_.vertices[t[0]], mesh_.vertices[t[1]], mesh_.vertices[t[2]]};
  }

  // True when none of `fresh` meets a live triangle other than those in `replaced`.
  bool fits(const std::vector<Triangle>& fresh, const std::unordered_set<std::uint32_t>& replaced) {
    for (const Triangle& f : fresh) {
      const TrianglePoints p = points(f);
      for (std::uint32_t t : nearby(p)) {
        if (!alive_[t] || replaced.count(t)) continue;
        if (triangles_overlap(p, points(mesh_.triangles[t]))) return false;
      }
    }
    for (std::size_t i = 0; i < fresh.size(); ++i)
      for (std::size_t j = i + 1; j < fresh.size(); ++j)
        if (triangles_overlap(points(fresh[i]), points(fresh[j]))) return false;
    return true;
  }

  void kill(std::uint32_t t) { alive_[t] = false; }
  std::uint32_t add(const Triangle& t) {
    const auto id = std::uint32_t(mesh_.triangles.size());
    mesh_.triangles.push_back(t);
    alive_.push_back(true);
    watch(id);
    return id;
  }
  bool alive(std::uint32_t t) const { return alive_[t]; }

  // Drops dead triangles and unused vertices.
  void compact() {
    std::vector<Triangle> kept;
    kept.reserve(mesh_.triangles.size());
    for (std::size_t t = 0; t < mesh_.triangles.size(); ++t)
      if (alive_[t]) kept.push_back(mesh_.triangles[t]);
    mesh_.triangles = std::move(kept);
    constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> remap(mesh_.vertices.size(), kUnused);
    for (const Triangle& t : mesh_.triangles)
      for (std::uint32_t v : t) remap[v] = 0;
    std::uint32_t next = 0;
    for (std::size_t v = 0; v < remap.size(); ++v) {
      if (remap[v] == kUnused) continue;
      mesh_.vertices[next] = mesh_.vertices[v];
      remap[v] = next++;
    }
    mesh_.vertices.resize(next);
    for (Triangle& t : mesh_.triangles)
      for (std::uint32_t& v : t) v = remap[v];
  }

 private:
  template <class F>
  void for_cells(const TrianglePoints& p, F f) const {
    Box3 b = Box3::empty();
    for (const Vec3& v : p) b = b.united({v, v});
    const auto lo = unpack(cell_of(b.lo)), hi = unpack(cell_of(b.hi));
    for (auto k = lo[2]; k <= hi[2]; ++k)
      for (auto j = lo[1]; j <= hi[1]; ++j)
        for (auto i = lo[0]; i <= hi[0]; ++i) f(pack(i, j, k));
  }
  void register_triangle(std::uint32_t t) {
    for_cells(points(mesh_.triangles[t]), [&](CellKey c) { grid_[c].push_back(t); });
  }
  std::vector<std::uint32_t> nearby(const TrianglePoints& p) const {
    std::vector<std::uint32_t> out;
    for_cells(p, [&](CellKey c) {
      if (auto it = grid_.find(c); it != grid_.end())
        out.insert(out.end(), it->second.begin(), it->second.end());
    });
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  TriMesh& mesh_;
  const SharpenOptions& o_;
  std::vector<bool> alive_;
  std::vector<std::uint32_t> watched_;
  std::unordered_map<CellKey, std::vector<std::uint32_t>> grid_;
};

// The boundary of a set of triangles as one simple loop, when the set is a disk
// (V - E + F = 1); empty otherwise.
std::vector<std::uint32_t> disk_boundary(const TriMesh& m, const std::vector<std::uint32_t>& tris) {
  std::vector<Edge> directed;
  for (std::uint32_t t : tris)
    for (int e = 0; e < 3; ++e)
      directed.push_back({m.triangles[t][e], m.triangles[t][(e + 1) % 3]});
  std::sort(directed.begin(), directed.end());
  if (std::adjacent_find(directed.begin(), directed.end()) != directed.end()) return {};
  std::vector<Edge> boundary;
  std::size_t interior = 0;
  for (const Edge& e : directed) {
    if (std::binary_search(directed.begin(), directed.end(), Edge{e.second, e.first})) {
      ++interior;
    } else {
      boundary.push_back(e);
    }
  }
  if (boundary.size() < 3) return {};
  std::vector<std::uint32_t> vertices;
  for (const Edge& e : directed) vertices.push_back(e.first);
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  if (vertices.size() + tris.size() != interior / 2 + boundary.size() + 1) return {};
  // boundary is sorted by start vertex: each loop vertex must start exactly one edge.
  for (std::size_t i = 1; i < boundary.size(); ++i)
    if (boundary[i].first == boundary[i - 1].first) return {};
  std::vector<std::uint32_t> loop;
  std::uint32_t v = boundary.front().first;
  for (std::size_t step = 0; step < boundary.size(); ++step) {
    loop.push_back(v);
    const auto it = std::lower_bound(boundary.begin(), boundary.end(), Edge{v, 0});
    if (it == boundary.end() || it->first != v) return {};
    v = it->second;
  }
  if (v != loop.front()) return {};
  std::vector<std::uint32_t> sorted = loop;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return {};
  return loop;
}

// Surface normals and QEF points; one per thread.
class FeatureProbe {
 public:
  FeatureProbe(const std::shared_ptr<const field::Tape>& tape, const SharpenOptions& o)
      : grad_(tape), o_(o) {}

  // The field's unit gradient; where forward differentiation gives nothing (a kink met
  // exactly, e.g. sqrt(q²) at q = +0), central differences at a small fraction of a cell.
  std::optional<Vec3> normal(const Vec3& p) {
    Vec3 g = grad_.eval(p).gradient;
    if (!(g.norm() > 1e-12) || !g.allFinite()) {
      const double d = 1e-4 * o_.h;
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

  // The point nearest the mass point of `p` that minimises the squared distances to the planes
  // (p_i, n_i), ignoring directions they barely constrain.
  static Vec3 qef(const std::vector<Vec3>& p, const std::vector<Vec3>& n) {
    Vec3 mass = Vec3::Zero();
    for (const Vec3& q : p) mass += q;
    mass /= double(p.size());
    Mat3 ata = Mat3::Zero();
    Vec3 atb = Vec3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) {
      ata += n[i] * n[i].transpose();
      atb += n[i] * n[i].dot(p[i] - mass);
    }
    const Eigen::SelfAdjointEigenSolver<Mat3> es(ata);
    const double top = es.eigenvalues().maxCoeff();
    Vec3 x = mass;
    for (int i = 0; i < 3; ++i) {
      const double lambda = es.eigenvalues()(i);
      const Vec3 e = es.eigenvectors().col(i);
      if (lambda > 0.01 * top) x += e * (e.dot(atb) / lambda);
    }
    return x;
  }

  // Distance-like residual |F| / |∇F| at x.
  double residual(const Vec3& x) {
    const field::ValueGradient vg = grad_.eval(x);
    const double g = vg.gradient.norm();
    return g > 0 ? std::abs(vg.value) / g : std::numeric_limits<double>::infinity();
  }

 private:
  field::GradientEvaluator grad_;
  const SharpenOptions& o_;
};

bool bends(const std::vector<Vec3>& n, double cos_feature) {
  for (std::size_t i = 0; i < n.size(); ++i)
    for (std::size_t j = i + 1; j < n.size(); ++j)
      if (n[i].dot(n[j]) < cos_feature) return true;
  return false;
}

// A cell whose surface bends: its triangles, boundary loop, normals there, and QEF point.
struct FeatureCell {
  CellKey key = 0;
  std::vector<std::uint32_t> tris, loop;
  std::vector<Vec3> normals;
  Vec3 point;
};

}  // namespace

SharpenStats sharpen_features(TriMesh& mesh, const std::shared_ptr<const field::Tape>& tape,
                              const SharpenOptions& options) {
  SharpenStats stats;
  const double cos_feature = std::cos(options.feature_angle_deg * std::numbers::pi / 180);
  Workspace ws(mesh, options);

  // Each triangle's cell (its centroid's: each lies inside one). The mesher emits a cell's
  // triangles together, so runs of one key are tested for bending without any map; a cell
  // split over several runs may be missed, which only leaves it unsharpened.
  const std::size_t n = mesh.triangles.size();
  std::vector<CellKey> key_of(n);
  for (std::size_t t = 0; t < n; ++t) {
    const TrianglePoints p = ws.points(mesh.triangles[t]);
    key_of[t] = ws.cell_of((p[0] + p[1] + p[2]) / 3);
  }
  // Slivers (which marching tetrahedra makes) have unreliable normals: only triangles of a
  // reasonable area vote.
  const double min_area2 = std::pow(0.02 * options.h * options.h, 2);
  std::unordered_set<CellKey> bending;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    while (j < n && key_of[j] == key_of[i]) ++j;
    if (j - i >= 2) {
      std::vector<Vec3> fn;
      for (std::size_t t = i; t < j; ++t) {
        const TrianglePoints p = ws.points(mesh.triangles[t]);
        const Vec3 c = (p[1] - p[0]).cross(p[2] - p[0]);
        if (c.squaredNorm() > 4 * min_area2) fn.push_back(c.normalized());
      }
      if (bends(fn, cos_feature)) bending.insert(key_of[i]);
    }
    i = j;
  }
  if (bending.empty()) return stats;
  std::unordered_map<CellKey, std::vector<std::uint32_t>> by_cell;
  for (std::uint32_t t = 0; t < n; ++t)
    if (bending.count(key_of[t])) by_cell[key_of[t]].push_back(t);
  std::vector<CellKey> keys(bending.begin(), bending.end());
  std::sort(keys.begin(), keys.end());

  // Probe the bending cells in parallel: loop, normals at the loop, QEF point.
  std::vector<std::optional<FeatureCell>> probed(keys.size());
  std::unordered_map<std::uint32_t, Vec3> normal_at;  // filled after the threads join
  {
    const unsigned threads = std::max(1u, options.threads);
    std::vector<std::thread> pool;
    for (unsigned th = 0; th < threads; ++th) {
      pool.emplace_back([&, th] {
        FeatureProbe probe(tape, options);
        for (std::size_t i = th; i < keys.size(); i += threads) {
          FeatureCell c;
          c.key = keys[i];
          c.tris = by_cell.at(keys[i]);
          c.loop = disk_boundary(mesh, c.tris);
          if (c.loop.empty()) continue;
          std::vector<Vec3> pts;
          bool ok = true;
          for (std::uint32_t v : c.loop) {
            const auto n = probe.normal(mesh.vertices[v]);
            if (!n)
              ok = false;
            else
              c.normals.push_back(*n);
            pts.push_back(mesh.vertices[v]);
          }
          if (!ok || !bends(c.normals, cos_feature)) continue;
          c.point = FeatureProbe::qef(pts, c.normals);
          probed[i] = std::move(c);
        }
      });
    }
    for (auto& t : pool) t.join();
  }
  for (const auto& c : probed)
    if (c)
      for (std::size_t i = 0; i < c->loop.size(); ++i) normal_at[c->loop[i]] = c->normals[i];
  // Every edit stays within the cells of feature cells and of their QEF points (merge targets);
  // their one-cell neighbourhood holds every triangle an edit's checks must see.
  std::unordered_set<CellKey> active;
  for (const auto& c : probed) {
    if (!c) continue;
    for (CellKey k : {c->key, ws.cell_of(c->point)}) {
      const auto q = unpack(k);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const std::int64_t i = q[0] + dx, j = q[1] + dy, kk = q[2] + dz;
            if (i >= 0 && j >= 0 && kk >= 0) active.insert(pack(i, j, kk));
          }
    }
  }
  for (std::uint32_t t = 0; t < n; ++t) {
    if (!active.count(key_of[t])) continue;
    ws.watch(t);
    if (!bending.count(key_of[t])) by_cell[key_of[t]].push_back(t);  // merge targets
  }

  // Fans, serially (each is checked against what is already there). Cells whose point fell in
  // a neighbour go first, merged with that neighbour.
  FeatureProbe probe(tape, options);
  std::unordered_set<CellKey> claimed;
  std::vector<std::uint32_t> apexes;
  auto try_fan = [&](std::vector<std::uint32_t> tris, const std::vector<CellKey>& cells,
                     const Vec3* given_point) -> bool {
    const std::vector<std::uint32_t> loop = disk_boundary(mesh, tris);
    if (loop.empty()) return false;
    std::vector<Vec3> pts, normals;
    for (std::uint32_t v : loop) {
      auto it = normal_at.find(v);
      const auto n =
          it != normal_at.end() ? std::optional<Vec3>(it->second) : probe.normal(mesh.vertices[v]);
      if (!n) return false;
      pts.push_back(mesh.vertices[v]);
      normals.push_back(*n);
    }
    const Vec3 x = given_point ? *given_point : FeatureProbe::qef(pts, normals);
    // Strictly inside one of the cells, and on the surface.
    const double margin = 1e-3 * options.h;
    bool inside = false;
    for (CellKey c : cells) {
      const Box3 b = ws.cell_box(c).expanded(-margin);
      inside = inside || b.contains(x);
    }
    if (!inside || probe.residual(x) > 0.05 * options.h) return false;
    const auto apex = std::uint32_t(mesh.vertices.size());
    std::vector<Triangle> fresh;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const std::size_t j = (i + 1) % loop.size();
      const Triangle t{apex, loop[i], loop[j]};
      const Vec3 n = (mesh.vertices[loop[i]] - x).cross(mesh.vertices[loop[j]] - x);
      if (!(n.norm() > 1e-10 * options.h * options.h)) return false;
      if (n.dot(normals[i] + normals[j]) <= 0) return false;  // facing the surface's way
      fresh.push_back(t);
    }
    mesh.vertices.push_back(x);
    const std::unordered_set<std::uint32_t> replaced(tris.begin(), tris.end());
    if (!ws.fits(fresh, replaced)) {
      mesh.vertices.pop_back();
      return false;
    }
    for (std::uint32_t t : tris) ws.kill(t);
    for (const Triangle& t : fresh) ws.add(t);
    for (CellKey c : cells) claimed.insert(c);
    apexes.push_back(apex);
    return true;
  };
  for (const auto& c : probed) {
    if (!c || claimed.count(c->key) ||
        ws.cell_box(c->key).expanded(-1e-3 * options.h).contains(c->point))
      continue;
    const CellKey other = ws.cell_of(c->point);
    if (other == c->key || claimed.count(other) || !by_cell.count(other)) continue;
    std::vector<std::uint32_t> tris = c->tris;
    const auto& more = by_cell.at(other);
    tris.insert(tris.end(), more.begin(), more.end());
    if (try_fan(tris, {c->key, other}, nullptr)) ++stats.fans;
  }
  for (const auto& c : probed) {
    if (!c || claimed.count(c->key)) continue;
    if (try_fan(c->tris, {c->key}, &c->point)) ++stats.fans;
  }

  // Flips: an edge between two fans whose ends lie on different sides of the crease.
  std::unordered_set<std::uint32_t> is_apex(apexes.begin(), apexes.end());
  // Directed edges of the watched triangles: every triangle a flip can touch is one of them.
  std::unordered_map<std::uint64_t, std::uint32_t> directed;
  directed.reserve(ws.watched().size() * 3);
  for (std::uint32_t t : ws.watched()) {
    if (!ws.alive(t)) continue;
    for (int e = 0; e < 3; ++e)
      directed[edge_key(mesh.triangles[t][e], mesh.triangles[t][(e + 1) % 3])] = t;
  }
  const std::vector<std::uint32_t> candidates = ws.watched();  // flips append to watched()
  for (std::uint32_t t1 : candidates) {
    if (!ws.alive(t1) || !is_apex.count(mesh.triangles[t1][0])) continue;
    const Triangle a = mesh.triangles[t1];
    const std::uint32_t c1 = a[0], u = a[1], v = a[2];
    auto back = directed.find(edge_key(v, u));
    if (back == directed.end()) continue;
    const std::uint32_t t2 = back->second;
    const Triangle b = mesh.triangles[t2];
    std::uint32_t c2 = c1;
    for (std::uint32_t w : b)
      if (w != u && w != v) c2 = w;
    if (c2 == c1 || !is_apex.count(c2)) continue;
    const auto nu = normal_at.find(u), nv = normal_at.find(v);
    if (nu == normal_at.end() || nv == normal_at.end() || nu->second.dot(nv->second) >= cos_feature)
      continue;
    if (directed.count(edge_key(c1, c2)) || directed.count(edge_key(c2, c1))) continue;
    const Triangle a2{c1, u, c2}, b2{c2, v, c1};
    const TrianglePoints pa = ws.points(a), pb = ws.points(b), qa = ws.points(a2),
                         qb = ws.points(b2);
    const Vec3 n_old = (pa[1] - pa[0]).cross(pa[2] - pa[0]).normalized() +
                       (pb[1] - pb[0]).cross(pb[2] - pb[0]).normalized();
    if ((qa[1] - qa[0]).cross(qa[2] - qa[0]).dot(n_old) <= 0 ||
        (qb[1] - qb[0]).cross(qb[2] - qb[0]).dot(n_old) <= 0)
      continue;
    if (!ws.fits({a2, b2}, {t1, t2})) continue;
    ws.kill(t1);
    ws.kill(t2);
    directed.erase(edge_key(u, v));
    directed.erase(edge_key(v, u));
    const std::uint32_t n1 = ws.add(a2), n2 = ws.add(b2);
    for (int e = 0; e < 3; ++e) {
      directed[edge_key(a2[e], a2[(e + 1) % 3])] = n1;
      directed[edge_key(b2[e], b2[(e + 1) % 3])] = n2;
    }
    ++stats.flips;
  }
  ws.compact();
  return stats;
}

}  // namespace frep::mesh::detail
