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
//
// Speed: the mesher hands over its cells' runs of triangles, already tested for bending while
// they were in its cache, so the pass never scans the triangles to find cells; it looks cells
// up per run, not per triangle, in flat open-addressing maps. Only the few cells near a feature
// get triangle lists, and the mesh is compacted in place.
#include "sharpen.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include "frep/field/gradient_eval.hpp"
#include "frep/field/interval_eval.hpp"
#include "huge_pages.hpp"
#include "key_map.hpp"
#include "triangle_intersection.hpp"

namespace frep::mesh::detail {
namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;
using CellKey = std::uint64_t;

constexpr std::uint64_t kAxisMask = 0x1fffff;  // 21 bits per axis in a cell key

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return std::uint64_t(a) << 32 | b;
}

CellKey pack(std::int64_t i, std::int64_t j, std::int64_t k) {
  return cell_key(i, j, k);
}
std::array<std::int64_t, 3> unpack(CellKey key) {
  return {std::int64_t(key & kAxisMask), std::int64_t(key >> 21 & kAxisMask),
          std::int64_t(key >> 42 & kAxisMask)};
}

constexpr std::uint32_t kNone = KeyMap::kMissing;

// A set of cells, as bits in blocks of 8 x 8 x 8 cells: the mesher's runs come leaf by leaf,
// so a scan of them in order mostly stays in one block, and a lookup is a bit test.
class CellSet {
 public:
  explicit CellSet(std::size_t expected_cells) : blocks_(expected_cells / 8) {}
  void insert(CellKey c) {
    const auto fresh = std::uint32_t(bits_.size());
    const std::uint32_t b = blocks_.find_or_insert(block_of(c), fresh);
    if (b == fresh) bits_.push_back({});
    bits_[b][bit_of(c) >> 6] |= std::uint64_t(1) << (bit_of(c) & 63);
  }
  // Lookups that remember the last block.
  class Cursor {
   public:
    explicit Cursor(const CellSet& set) : set_(set) {}
    bool contains(CellKey c) {
      const CellKey block = block_of(c);
      if (block != block_) {
        block_ = block;
        const std::uint32_t b = set_.blocks_.find(block);
        bits_ = b == kNone ? nullptr : &set_.bits_[b];
      }
      return bits_ && ((*bits_)[bit_of(c) >> 6] >> (bit_of(c) & 63) & 1);
    }

   private:
    const CellSet& set_;
    CellKey block_ = ~CellKey(0);
    const std::array<std::uint64_t, 8>* bits_ = nullptr;
  };

 private:
  static CellKey block_of(CellKey c) {
    const auto q = unpack(c);
    return pack(q[0] >> 3, q[1] >> 3, q[2] >> 3);
  }
  static unsigned bit_of(CellKey c) {
    const auto q = unpack(c);
    return unsigned(q[0] & 7) | unsigned(q[1] & 7) << 3 | unsigned(q[2] & 7) << 6;
  }
  KeyMap blocks_;
  std::vector<std::array<std::uint64_t, 8>> bits_;
};

// Everything sharpen_features works on: the triangles (the mesher's, then fans and flips
// appended), which are alive, and where to find them for the overlap checks: the mesher's by
// their cell's run, the added ones in a grid hash of their boxes.
class Workspace {
 public:
  // Only watched triangles take part in overlap checks: the caller watches the cells within
  // one cell of any edit.
  Workspace(TriMesh& mesh, const SharpenOptions& o) : mesh_(mesh), o_(o) {}
  // Called before the first watch_run(), when it is known that there will be edits.
  // The maps grow as needed; sizing them close spares page faults on fresh memory.
  void start(std::size_t expected_runs, std::size_t expected_added_cells) {
    alive_.assign(mesh_.triangles.size(), true);
    grid_ = KeyMap(expected_added_cells);
    cell_runs_ = KeyMap(expected_runs);
  }
  // Watches the mesher's triangles [first, end) of `cell` (each cell has one run).
  void watch_run(CellKey cell, std::uint32_t first, std::uint32_t end) {
    cell_runs_.find_or_insert(cell, std::uint32_t(run_ranges_.size()));
    run_ranges_.push_back({first, end});
    for (std::uint32_t t = first; t < end; ++t) watched_.push_back(t);
  }
  /// The watched triangles and every added one.
  const std::vector<std::uint32_t>& watched() const { return watched_; }

  TriMesh& mesh() { return mesh_; }
  const TriMesh& mesh() const { return mesh_; }
  const SharpenOptions& options() const { return o_; }

  CellKey cell_of(const Vec3& p) const {
    const Vec3 q = (p - o_.origin) / o_.h;
    // Truncating the clamped value is floor() on [0, 2^21), without a library call.
    auto axis = [](double v) { return std::int64_t(std::clamp(v, 0.0, 2097151.0)); };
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

  // Which live triangles a fit is checked against.
  enum class Against { All, Mesher, Added };

  // True when none of `fresh` meets a live triangle other than those in `replaced`.
  bool fits(const std::vector<Triangle>& fresh, const std::unordered_set<std::uint32_t>& replaced,
            Against against = Against::All) const {
    std::vector<TrianglePoints> corners;
    for (const Triangle& f : fresh) corners.push_back(points(f));
    return fits(fresh, corners, replaced, against);
  }
  // The same for triangles whose corners are given (an apex not added yet); safe to call from
  // several threads while nothing is edited. Against::Added leaves out the check of `fresh`
  // among themselves, which a check against the mesher's triangles did.
  bool fits(const std::vector<Triangle>& fresh, const std::vector<TrianglePoints>& corners,
            const std::unordered_set<std::uint32_t>& replaced, Against against) const {
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      const Triangle& f = fresh[k];
      const TrianglePoints& p = corners[k];
      const Box3 box = box_of(p);
      for (std::uint32_t t : nearby(box, against)) {
        if (!alive_[t] || replaced.count(t)) continue;
        const Triangle& other = mesh_.triangles[t];
        const TrianglePoints q = points(other);
        // Disjoint boxes (an exact comparison) cannot hold meeting triangles.
        const Box3 other_box = box_of(q);
        if ((other_box.lo.array() > box.hi.array()).any() ||
            (other_box.hi.array() < box.lo.array()).any())
          continue;
        if (triangles_intersect(f, p, other, q)) return false;
      }
    }
    if (against == Against::Added) return true;
    for (std::size_t i = 0; i < fresh.size(); ++i)
      for (std::size_t j = i + 1; j < fresh.size(); ++j)
        if (triangles_intersect(fresh[i], corners[i], fresh[j], corners[j])) return false;
    return true;
  }

  void kill(std::uint32_t t) {
    alive_[t] = false;
    killed_.push_back(t);
  }
  std::uint32_t add(const Triangle& t) {
    const auto id = std::uint32_t(mesh_.triangles.size());
    mesh_.triangles.push_back(t);
    alive_.push_back(true);
    register_triangle(id);
    watched_.push_back(id);
    return id;
  }
  bool alive(std::uint32_t t) const { return alive_[t]; }

  // Drops dead triangles and the vertices only they used, in place. Every live triangle that
  // shares a vertex with a dead one is watched (edits stay inside the watched neighbourhood,
  // and added triangles are watched), so only those need looking at to find unused vertices.
  void compact() {
    if (killed_.empty()) return;
    std::vector<std::uint32_t> unused;
    for (std::uint32_t t : killed_)
      for (std::uint32_t v : mesh_.triangles[t]) unused.push_back(v);
    std::sort(unused.begin(), unused.end());
    unused.erase(std::unique(unused.begin(), unused.end()), unused.end());
    std::vector<bool> used(unused.size(), false);
    for (std::uint32_t t : watched_) {
      if (!alive_[t]) continue;
      for (std::uint32_t v : mesh_.triangles[t]) {
        const auto it = std::lower_bound(unused.begin(), unused.end(), v);
        if (it != unused.end() && *it == v) used[std::size_t(it - unused.begin())] = true;
      }
    }
    std::size_t kept = 0;
    for (std::size_t i = 0; i < unused.size(); ++i)
      if (!used[i]) unused[kept++] = unused[i];
    unused.resize(kept);
    // Vertices keep their order: v moves down by the number of unused ones before it.
    std::vector<std::uint32_t> remap;
    if (!unused.empty()) {
      make_room(remap, mesh_.vertices.size());
      remap.resize(mesh_.vertices.size());
      std::size_t next = 0, u = 0;
      for (std::size_t v = 0; v < mesh_.vertices.size(); ++v) {
        if (u < unused.size() && unused[u] == v) {
          ++u;
          remap[v] = kNone;
          continue;
        }
        mesh_.vertices[next] = mesh_.vertices[v];
        remap[v] = std::uint32_t(next++);
      }
      mesh_.vertices.resize(next);
    }
    std::size_t out = 0;
    for (std::size_t t = 0; t < mesh_.triangles.size(); ++t) {
      if (!alive_[t]) continue;
      Triangle tri = mesh_.triangles[t];
      if (!remap.empty())
        for (std::uint32_t& v : tri) v = remap[v];
      mesh_.triangles[out++] = tri;
    }
    mesh_.triangles.resize(out);
  }

 private:
  static Box3 box_of(const TrianglePoints& p) {
    return {p[0].cwiseMin(p[1]).cwiseMin(p[2]), p[0].cwiseMax(p[1]).cwiseMax(p[2])};
  }
  // The cells `b` meets, each once.
  template <class F>
  void for_cells(const Box3& b, F f) const {
    const auto lo = unpack(cell_of(b.lo)), hi = unpack(cell_of(b.hi));
    for (auto k = lo[2]; k <= hi[2]; ++k)
      for (auto j = lo[1]; j <= hi[1]; ++j)
        for (auto i = lo[0]; i <= hi[0]; ++i) f(pack(i, j, k));
  }
  // The grid of added triangles: per cell a singly linked list of triangles in nodes_, its
  // head in heads_.
  void register_triangle(std::uint32_t t) {
    for_cells(box_of(points(mesh_.triangles[t])), [&](CellKey c) {
      const auto fresh = std::uint32_t(heads_.size());
      const std::uint32_t h = grid_.find_or_insert(c, fresh);
      if (h == fresh) heads_.push_back(kNone);
      nodes_.push_back({t, heads_[h]});
      heads_[h] = std::uint32_t(nodes_.size() - 1);
    });
  }
  // The watched triangles that may meet box `b`: added ones registered in a cell it meets,
  // and the mesher's of every cell whose closed box it meets (a mesher triangle lies in its
  // cell but may touch the faces shared with neighbours, hence the slightly grown box).
  std::vector<std::uint32_t> nearby(const Box3& b, Against against) const {
    std::vector<std::uint32_t> out;
    if (against != Against::Mesher) {
      for_cells(b, [&](CellKey c) {
        const std::uint32_t h = grid_.find(c);
        if (h == kNone) return;
        for (std::uint32_t i = heads_[h]; i != kNone; i = nodes_[i].next)
          out.push_back(nodes_[i].triangle);
      });
    }
    if (against != Against::Added) {
      for_cells(b.expanded(1e-6 * o_.h), [&](CellKey c) {
        const std::uint32_t r = cell_runs_.find(c);
        if (r == kNone) return;
        for (std::uint32_t t = run_ranges_[r].first; t < run_ranges_[r].second; ++t)
          out.push_back(t);
      });
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  TriMesh& mesh_;
  const SharpenOptions& o_;
  struct Node {
    std::uint32_t triangle, next;
  };
  std::vector<bool> alive_;
  std::vector<std::uint32_t> watched_, killed_;
  KeyMap grid_, cell_runs_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> run_ranges_;
  std::vector<std::uint32_t> heads_;
  std::vector<Node> nodes_;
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
      : grad_(tape), o_(o), tape_(tape.get()) {}

  // Probes until the next focus() stay in `box`: they use the tape specialised to it, when
  // that drops enough of it to pay for the specialisation.
  void focus(const Box3& box) {
    ie_.eval(grad_.tape(), box);
    tape_ = ie_.specialize(local_, 0.8) ? &local_ : &grad_.tape();
  }

  // The field's unit gradient; where forward differentiation gives nothing (a kink met
  // exactly, e.g. sqrt(q²) at q = +0), central differences at a small fraction of a cell.
  std::optional<Vec3> normal(const Vec3& p) {
    Vec3 g = grad_.eval(*tape_, p).gradient;
    if (!(g.norm() > 1e-12) || !g.allFinite()) {
      const double d = 1e-4 * o_.h;
      for (int i = 0; i < 3; ++i) {
        Vec3 a = p, b = p;
        a[i] += d, b[i] -= d;
        g[i] = grad_.eval(*tape_, a).value - grad_.eval(*tape_, b).value;
      }
    }
    const double len = g.norm();
    if (!(len > 0) || !std::isfinite(len)) return std::nullopt;
    return g / len;
  }

  // The point nearest the mass point of `p` that minimises the squared distances to the planes
  // (p_i, n_i), ignoring directions they barely constrain.
  // `crease`, when given, gets the direction the planes leave free when exactly one is (the
  // point is on an edge, not a corner), else zero.
  static Vec3 qef(const std::vector<Vec3>& p, const std::vector<Vec3>& n, Vec3* crease = nullptr) {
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
    int free = 0;
    Vec3 free_dir = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      const double lambda = es.eigenvalues()(i);
      const Vec3 e = es.eigenvectors().col(i);
      if (lambda > 0.01 * top) {
        x += e * (e.dot(atb) / lambda);
      } else {
        ++free;
        free_dir = e;
      }
    }
    if (crease) *crease = free == 1 ? free_dir : Vec3::Zero();
    return x;
  }

  // Distance-like residual |F| / |∇F| at x.
  double residual(const Vec3& x) {
    const field::ValueGradient vg = grad_.eval(*tape_, x);
    const double g = vg.gradient.norm();
    return g > 0 ? std::abs(vg.value) / g : std::numeric_limits<double>::infinity();
  }

 private:
  field::GradientEvaluator grad_;
  const SharpenOptions& o_;
  field::IntervalEvaluator ie_;
  field::Tape local_;
  const field::Tape* tape_;  // the one probes use
};

bool bends(const std::vector<Vec3>& n, double cos_feature) {
  for (std::size_t i = 0; i < n.size(); ++i)
    for (std::size_t j = i + 1; j < n.size(); ++j)
      if (n[i].dot(n[j]) < cos_feature) return true;
  return false;
}

// The point of the line x + t d (d may be zero) in `box` nearest to x; x itself when x is in
// the box or the line misses it.
Vec3 slide_into(const Box3& box, const Vec3& x, const Vec3& d) {
  if (box.contains(x)) return x;
  double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (x[k] < box.lo[k] || x[k] > box.hi[k]) return x;
      continue;
    }
    double a = (box.lo[k] - x[k]) / d[k], b = (box.hi[k] - x[k]) / d[k];
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
  if (!(lo <= hi)) return x;
  return x + std::clamp(0.0, lo, hi) * d;
}

// A fan not made yet: the patch it replaces, its apex, the new triangles (apex first) and their
// corners.
struct FanPlan {
  std::vector<std::uint32_t> tris;
  Vec3 apex;
  std::vector<Triangle> fresh;
  std::vector<TrianglePoints> corners;
};

// A cell whose surface bends: its triangles, boundary loop, normals there, and QEF point.
struct FeatureCell {
  CellKey key = 0;
  std::vector<std::uint32_t> tris, loop;
  std::vector<Vec3> normals;
  Vec3 point;
  Vec3 crease = Vec3::Zero();  // the crease's direction at the point; zero at a corner
};

}  // namespace

bool cell_bends(const Vec3* positions, const Triangle* tris, std::size_t count, double h,
                double cos_feature) {
  if (count < 2) return false;
  // Only triangles of at least 2% of a cell face's area vote.
  const double min_area2 = std::pow(0.02 * h * h, 2);
  Vec3 normals[16];
  std::size_t voters = 0;
  for (std::size_t t = 0; t < count && voters < 16; ++t) {
    const Vec3 &a = positions[tris[t][0]], &b = positions[tris[t][1]], &c = positions[tris[t][2]];
    const Vec3 n = (b - a).cross(c - a);
    if (n.squaredNorm() > 4 * min_area2) normals[voters++] = n.normalized();
  }
  for (std::size_t i = 0; i < voters; ++i)
    for (std::size_t j = i + 1; j < voters; ++j)
      if (normals[i].dot(normals[j]) < cos_feature) return true;
  return false;
}

double feature_cosine(double feature_angle_deg) {
  return std::cos(feature_angle_deg * std::numbers::pi / 180);
}

SharpenStats sharpen_features(TriMesh& mesh, const std::vector<CellRun>& runs,
                              const std::shared_ptr<const field::Tape>& tape,
                              const SharpenOptions& options) {
  SharpenStats stats;
  const double cos_feature = feature_cosine(options.feature_angle_deg);
  const unsigned threads = std::max(1u, options.threads);
  Workspace ws(mesh, options);
  const std::size_t n = mesh.triangles.size();
  const std::size_t original_vertices = mesh.vertices.size();

  // The bending cells' keys, sorted (each cell has one run, so they are distinct).
  std::vector<CellKey> keys;
  for (const CellRun& r : runs)
    if (r.bends) keys.push_back(r.cell);
  if (keys.empty()) return stats;
  std::sort(keys.begin(), keys.end());
  // Triangles of run r: [runs[r].first, end_of(r)).
  auto end_of = [&](std::size_t r) {
    return r + 1 < runs.size() ? runs[r + 1].first : std::uint32_t(n);
  };
  KeyMap bending(keys.size());
  for (std::uint32_t i = 0; i < keys.size(); ++i) bending.find_or_insert(keys[i], i);
  std::vector<std::vector<std::uint32_t>> bending_tris(keys.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (!runs[r].bends) continue;
    std::vector<std::uint32_t>& tris = bending_tris[bending.find(runs[r].cell)];
    for (std::uint32_t t = runs[r].first; t < end_of(r); ++t) tris.push_back(t);
  }

  // Probe the bending cells in parallel: loop, normals at the loop, QEF point.
  std::vector<std::optional<FeatureCell>> probed(keys.size());
  std::unordered_map<std::uint32_t, Vec3> normal_at;  // filled after the threads join
  {
    std::vector<std::thread> pool;
    auto work = [&](unsigned th) {
      FeatureProbe probe(tape, options);
      for (std::size_t i = th; i < keys.size(); i += threads) {
        FeatureCell c;
        c.key = keys[i];
        c.tris = bending_tris[i];
        c.loop = disk_boundary(mesh, c.tris);
        if (c.loop.empty()) continue;
        probe.focus(ws.cell_box(c.key).expanded(1e-3 * options.h));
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
        c.point = FeatureProbe::qef(pts, c.normals, &c.crease);
        probed[i] = std::move(c);
      }
    };
    for (unsigned th = 1; th < threads; ++th) pool.emplace_back(work, th);
    work(0);
    for (auto& t : pool) t.join();
  }
  std::size_t feature_cells = 0;
  for (const auto& c : probed) {
    if (!c) continue;
    ++feature_cells;
    for (std::size_t i = 0; i < c->loop.size(); ++i) normal_at[c->loop[i]] = c->normals[i];
  }
  if (feature_cells == 0) return stats;
  // Every edit stays within the cells of feature cells and of their QEF points (merge targets);
  // their one-cell neighbourhood holds every triangle an edit's checks must see.
  CellSet active(feature_cells);
  KeyMap targets(feature_cells);  // merge targets that are not bending cells
  std::vector<std::vector<std::uint32_t>> target_tris;
  for (const auto& c : probed) {
    if (!c) continue;
    const CellKey point_cell = ws.cell_of(c->point);
    if (bending.find(point_cell) == kNone &&
        targets.find_or_insert(point_cell, std::uint32_t(target_tris.size())) == target_tris.size())
      target_tris.emplace_back();
    for (CellKey k : {c->key, point_cell}) {
      const auto q = unpack(k);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const std::int64_t i = q[0] + dx, j = q[1] + dy, kk = q[2] + dz;
            if (i < 0 || j < 0 || kk < 0) continue;
            active.insert(pack(i, j, kk));
          }
    }
  }
  ws.start(6 * feature_cells, 4 * feature_cells);
  CellSet::Cursor in_active(active);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const CellKey key = runs[r].cell;
    if (!in_active.contains(key)) continue;
    ws.watch_run(key, runs[r].first, end_of(r));
    const std::uint32_t target = targets.find(key);
    if (target != kNone)
      for (std::uint32_t t = runs[r].first; t < end_of(r); ++t) target_tris[target].push_back(t);
  }
  // A cell's triangles, or null when it has none.
  auto tris_of = [&](CellKey k) -> const std::vector<std::uint32_t>* {
    if (const std::uint32_t c = bending.find(k); c != kNone) return &bending_tris[c];
    const std::uint32_t c = targets.find(k);
    return c != kNone && !target_tris[c].empty() ? &target_tris[c] : nullptr;
  };
  // Fans, serially (each is checked against what is already there). Cells whose point fell in
  // a neighbour go first, merged with that neighbour.
  FeatureProbe probe(tape, options);
  const std::size_t watched_before_fans = ws.watched().size();
  std::unordered_set<CellKey> claimed;
  // A fan from an apex (not added yet: kNone in `fresh`) to the boundary loop of `tris`, when
  // the apex is strictly inside one of `cells`, on the surface, and every new triangle faces
  // the surface's way. Reads only, so threads may plan fans at once.
  auto plan_fan = [&](FeatureProbe& probe, std::vector<std::uint32_t> tris,
                      const std::vector<CellKey>& cells,
                      const Vec3* given_point) -> std::optional<FanPlan> {
    const std::vector<std::uint32_t> loop = disk_boundary(mesh, tris);
    if (loop.empty()) return std::nullopt;
    std::vector<Vec3> pts, normals;
    for (std::uint32_t v : loop) {
      auto it = normal_at.find(v);
      const auto n =
          it != normal_at.end() ? std::optional<Vec3>(it->second) : probe.normal(mesh.vertices[v]);
      if (!n) return std::nullopt;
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
    if (!inside || probe.residual(x) > 0.05 * options.h) return std::nullopt;
    FanPlan plan{std::move(tris), x, {}, {}};
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const std::size_t j = (i + 1) % loop.size();
      const Vec3 n = (pts[i] - x).cross(pts[j] - x);
      if (!(n.norm() > 1e-10 * options.h * options.h)) return std::nullopt;
      if (n.dot(normals[i] + normals[j]) <= 0) return std::nullopt;  // facing the surface's way
      plan.fresh.push_back({kNone, loop[i], loop[j]});
      plan.corners.push_back({x, pts[i], pts[j]});
    }
    return plan;
  };
  // Adds a planned fan when it fits `against` the live triangles.
  auto apply_fan = [&](FanPlan& plan, const std::vector<CellKey>& cells,
                       Workspace::Against against) -> bool {
    const auto apex = std::uint32_t(mesh.vertices.size());
    for (Triangle& t : plan.fresh) t[0] = apex;
    const std::unordered_set<std::uint32_t> replaced(plan.tris.begin(), plan.tris.end());
    if (!ws.fits(plan.fresh, plan.corners, replaced, against)) return false;
    mesh.vertices.push_back(plan.apex);
    for (std::uint32_t t : plan.tris) ws.kill(t);
    for (const Triangle& t : plan.fresh) ws.add(t);
    for (CellKey c : cells) claimed.insert(c);
    return true;
  };
  auto try_fan = [&](std::vector<std::uint32_t> tris, const std::vector<CellKey>& cells,
                     const Vec3* given_point) -> bool {
    std::optional<FanPlan> plan = plan_fan(probe, std::move(tris), cells, given_point);
    return plan && apply_fan(*plan, cells, Workspace::Against::All);
  };
  // Each cell's own fan (the second pass below), planned and checked against the mesher's
  // triangles by all threads: the costly part. The serial pass then checks a fan only against
  // what earlier edits added (those it was checked against and that are gone only free room).
  std::vector<std::optional<FanPlan>> own_fan(probed.size());
  {
    auto work = [&](unsigned th) {
      FeatureProbe thread_probe(tape, options);
      for (std::size_t i = th; i < probed.size(); i += threads) {
        const auto& c = probed[i];
        if (!c) continue;
        // A point that fell in a neighbour (fanned with another cell first, or left alone)
        // slides along its crease into the cell: still on the crease, and the fan stays in its
        // cell.
        const Vec3 point =
            slide_into(ws.cell_box(c->key).expanded(-2e-3 * options.h), c->point, c->crease);
        std::optional<FanPlan> plan = plan_fan(thread_probe, c->tris, {c->key}, &point);
        const std::unordered_set<std::uint32_t> replaced(c->tris.begin(), c->tris.end());
        if (plan && ws.fits(plan->fresh, plan->corners, replaced, Workspace::Against::Mesher))
          own_fan[i] = std::move(plan);
      }
    };
    std::vector<std::thread> pool;
    for (unsigned th = 1; th < threads; ++th) pool.emplace_back(work, th);
    work(0);
    for (auto& t : pool) t.join();
  }
  for (const auto& c : probed) {
    if (!c || claimed.count(c->key) ||
        ws.cell_box(c->key).expanded(-1e-3 * options.h).contains(c->point))
      continue;
    const CellKey other = ws.cell_of(c->point);
    const std::vector<std::uint32_t>* more = tris_of(other);
    if (other == c->key || claimed.count(other) || !more) continue;
    std::vector<std::uint32_t> tris = c->tris;
    tris.insert(tris.end(), more->begin(), more->end());
    if (try_fan(tris, {c->key, other}, nullptr)) ++stats.fans;
  }
  for (std::size_t i = 0; i < probed.size(); ++i) {
    const auto& c = probed[i];
    if (!c || claimed.count(c->key) || !own_fan[i]) continue;
    if (apply_fan(*own_fan[i], {c->key}, Workspace::Against::Added)) ++stats.fans;
  }

  // Flips: an edge between two fans whose ends lie on different sides of the crease.
  // The vertices added are exactly the fans' apexes (a fan that does not fit removes its own).
  auto is_apex = [&](std::uint32_t v) { return v >= original_vertices; };
  // Directed edges of the triangles with an apex: both triangles of a flip have one (those are
  // the fans' and the flips' own, all watched). The map gives a slot in `owner`, the edge's
  // triangle (kNone once the edge is gone).
  const std::size_t first_added = watched_before_fans;
  const std::size_t added = ws.watched().size() - first_added;
  KeyMap edge_slot(3 * added);
  std::vector<std::uint32_t> owner;
  owner.reserve(3 * added + 64);
  auto set_edge = [&](std::uint32_t a, std::uint32_t b, std::uint32_t t) {
    const auto fresh = std::uint32_t(owner.size());
    const std::uint32_t s = edge_slot.find_or_insert(edge_key(a, b), fresh);
    if (s == fresh) owner.push_back(t);
    owner[s] = t;
  };
  auto edge_owner = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint32_t s = edge_slot.find(edge_key(a, b));
    return s == kNone ? kNone : owner[s];
  };
  for (std::size_t i = first_added; i < ws.watched().size(); ++i) {
    const std::uint32_t t = ws.watched()[i];
    if (!ws.alive(t)) continue;
    for (int e = 0; e < 3; ++e) set_edge(mesh.triangles[t][e], mesh.triangles[t][(e + 1) % 3], t);
  }
  // The first triangle of a flip is a fan's (apex first); flips append to watched().
  const std::vector<std::uint32_t> candidates(ws.watched().begin() + std::ptrdiff_t(first_added),
                                              ws.watched().end());
  for (std::uint32_t t1 : candidates) {
    if (!ws.alive(t1) || !is_apex(mesh.triangles[t1][0])) continue;
    const Triangle a = mesh.triangles[t1];
    const std::uint32_t c1 = a[0], u = a[1], v = a[2];
    const std::uint32_t t2 = edge_owner(v, u);
    if (t2 == kNone) continue;
    const Triangle b = mesh.triangles[t2];
    std::uint32_t c2 = c1;
    for (std::uint32_t w : b)
      if (w != u && w != v) c2 = w;
    if (c2 == c1 || !is_apex(c2)) continue;
    const auto nu = normal_at.find(u), nv = normal_at.find(v);
    if (nu == normal_at.end() || nv == normal_at.end() || nu->second.dot(nv->second) >= cos_feature)
      continue;
    if (edge_owner(c1, c2) != kNone || edge_owner(c2, c1) != kNone) continue;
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
    set_edge(u, v, kNone);
    set_edge(v, u, kNone);
    const std::uint32_t n1 = ws.add(a2), n2 = ws.add(b2);
    for (int e = 0; e < 3; ++e) {
      set_edge(a2[e], a2[(e + 1) % 3], n1);
      set_edge(b2[e], b2[(e + 1) % 3], n2);
    }
    ++stats.flips;
  }
  ws.compact();
  return stats;
}

}  // namespace frep::mesh::detail
