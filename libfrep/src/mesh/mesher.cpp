// SPDX-License-Identifier: MIT
// mesh_shape(): marching tetrahedra over a cubic grid, visited through an interval-pruned octree.
//
// Why this method: every cube is split into the same six tetrahedra around its main diagonal
// (the Kuhn split), so the faces of neighbouring cubes are split alike. With one sign per grid
// point (inside iff F < 0 and the point is not on the grid's outer layer) the zero set of the
// piecewise-linear interpolant is a closed 2-manifold, and marching tetrahedra reproduces its
// topology exactly: each crossing edge is one vertex, each tetrahedron one triangle or quad.
// Vertices are then moved along their edge onto the real surface, which changes no topology.
// The octree proves boxes empty or full with interval arithmetic, so the cost follows the area.
#include "frep/mesh/mesher.hpp"

#include "sharpen.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "frep/error.hpp"
#include "frep/field/batch_eval.hpp"
#include "frep/field/bounds.hpp"
#include "frep/field/interval_eval.hpp"
#include "frep/field/tape.hpp"

namespace frep::mesh {

namespace {

constexpr int kLeafCells = 8;                 // octree leaf side, in cells
constexpr std::size_t kMinItems = 128;        // octree boxes handed to the threads, at least
constexpr std::size_t kEstimateBoxes = 4096;  // octree boxes counted for the memory estimate
constexpr double kEdgeMin = 1e-3;  // crossings stay this far (in edge lengths) from corners
constexpr int kRefineSteps = 6;    // Illinois steps per crossing
// Peak bytes per surface cell: about 6 triangles and 3 vertices per cell (8 and 4 where a
// face is parallel to the grid), held in a thread's piece and in the merged mesh. Calibrated
// against the peak resident size on spheres, tori and boxes.
constexpr double kBytesPerSurfaceCell = 380.0;

// ---- marching-tetrahedra table -----------------------------------------------------------------

// Cube corner c sits at offset (c & 1, c >> 1 & 1, c >> 2 & 1). The six tetrahedra share the
// diagonal 0-7; each follows one order of adding the axes, so every tetra edge goes from a
// corner to a corner with a superset of its bits, i.e. along a direction in {0,1}^3.
constexpr std::array<std::array<std::uint8_t, 4>, 6> kTetra = {{
    {0, 1, 3, 7},
    {0, 1, 5, 7},
    {0, 2, 3, 7},
    {0, 2, 6, 7},
    {0, 4, 5, 7},
    {0, 4, 6, 7},
}};

struct CubeEdge {
  std::uint8_t lo = 0, hi = 0;  // cube corners, bits(lo) a subset of bits(hi)
};

// The one face (triangle or quad) of a tetrahedron for a sign configuration, counter-clockwise
// seen from outside.
struct TetFace {
  std::uint8_t count = 0;  // 0, 3 or 4
  std::array<CubeEdge, 4> edges{};
};

using TetTable = std::array<std::array<TetFace, 16>, 6>;

Vec3 corner_offset(int c) {
  return Vec3(c & 1, (c >> 1) & 1, (c >> 2) & 1);
}

// Built once from the geometry of the unit cube, so the orientation of every entry is derived
// rather than typed: the face normal must point from the inside corners to the outside ones.
TetTable build_table() {
  TetTable table{};
  for (int t = 0; t < 6; ++t) {
    for (int config = 1; config < 15; ++config) {
      std::vector<int> in, out;  // local vertex ids
      for (int v = 0; v < 4; ++v) ((config >> v) & 1 ? in : out).push_back(v);
      std::vector<std::pair<int, int>> loop;
      if (in.size() == 1) {
        for (int o : out) loop.emplace_back(in[0], o);
      } else if (in.size() == 3) {
        for (int i : in) loop.emplace_back(i, out[0]);
      } else {
        // Consecutive edges share a corner, so this is the cycle around the quad.
        loop = {{in[0], out[0]}, {in[0], out[1]}, {in[1], out[1]}, {in[1], out[0]}};
      }
      const auto corner = [&](int v) { return corner_offset(kTetra[t][v]); };
      std::vector<Vec3> mid;
      for (auto [a, b] : loop) mid.push_back(0.5 * (corner(a) + corner(b)));
      Vec3 in_c = Vec3::Zero(), out_c = Vec3::Zero();
      for (int i : in) in_c += corner(i) / double(in.size());
      for (int o : out) out_c += corner(o) / double(out.size());
      const Vec3 normal = (mid[1] - mid[0]).cross(mid[2] - mid[0]);
      if (normal.dot(out_c - in_c) < 0) std::reverse(loop.begin(), loop.end());
      TetFace& face = table[t][config];
      face.count = static_cast<std::uint8_t>(loop.size());
      for (std::size_t e = 0; e < loop.size(); ++e) {
        std::uint8_t a = kTetra[t][loop[e].first], b = kTetra[t][loop[e].second];
        if ((a & b) != a) std::swap(a, b);
        face.edges[e] = {a, b};
      }
    }
  }
  return table;
}

const TetTable& tet_table() {
  static const TetTable table = build_table();
  return table;
}

// ---- small containers --------------------------------------------------------------------------

// Open-addressing map from 64-bit edge keys to vertex indices. Keys are < 2^63, so the all-ones
// key marks an empty slot.
class KeyMap {
 public:
  explicit KeyMap(std::size_t expected = 0) { reset(expected); }

  void reset(std::size_t expected) {
    std::size_t cap = 64;
    while (cap < 2 * expected) cap *= 2;
    keys_.assign(cap, kEmpty);
    values_.assign(cap, 0);
    mask_ = cap - 1;
    size_ = 0;
  }

  /// The index stored for `key`, storing `value` first when the key is new.
  std::uint32_t find_or_insert(std::uint64_t key, std::uint32_t value, bool& inserted) {
    if (2 * (size_ + 1) > keys_.size()) grow();
    std::size_t s = slot(key);
    while (keys_[s] != kEmpty) {
      if (keys_[s] == key) {
        inserted = false;
        return values_[s];
      }
      s = (s + 1) & mask_;
    }
    keys_[s] = key;
    values_[s] = value;
    ++size_;
    inserted = true;
    return value;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);

  std::size_t slot(std::uint64_t k) const {
    // A multiply-xorshift mix: neighbouring grid edges must not land in neighbouring slots.
    k ^= k >> 31;
    k *= 0x7fb5d329728ea185ULL;
    k ^= k >> 27;
    k *= 0x81dadef4bc2dd44dULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k) & mask_;
  }

  void grow() {
    std::vector<std::uint64_t> keys = std::move(keys_);
    std::vector<std::uint32_t> values = std::move(values_);
    keys_.assign(keys.size() * 2, kEmpty);
    values_.assign(keys.size() * 2, 0);
    mask_ = keys_.size() - 1;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] == kEmpty) continue;
      std::size_t s = slot(keys[i]);
      while (keys_[s] != kEmpty) s = (s + 1) & mask_;
      keys_[s] = keys[i];
      values_[s] = values[i];
    }
  }

  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> values_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

// ---- grid and octree ---------------------------------------------------------------------------

struct Grid {
  Vec3 origin = Vec3::Zero();
  double h = 1;
  std::array<int, 3> n{};  // cells per axis; points run 0..n

  // The one formula for a grid coordinate: every evaluation of a grid point must see the same
  // double, whichever leaf asks.
  double coord(int axis, int i) const { return origin[axis] + h * double(i); }
  Vec3 point(int i, int j, int k) const { return {coord(0, i), coord(1, j), coord(2, k)}; }
  std::uint64_t point_index(int i, int j, int k) const {
    return std::uint64_t(i) + std::uint64_t(n[0] + 1) *
                                  (std::uint64_t(j) + std::uint64_t(n[1] + 1) * std::uint64_t(k));
  }
  bool on_boundary(int i, int j, int k) const {
    return i == 0 || j == 0 || k == 0 || i == n[0] || j == n[1] || k == n[2];
  }
};

// A box of cells [lo, hi) of the grid; `size` is its nominal (power-of-two) side before
// clipping to the grid, which fixes where it splits.
struct OctBox {
  std::array<int, 3> lo{}, hi{};
  int size = 0;
  bool inside = false;  // proven inside: only its cells on the grid boundary can hold surface
};

enum class Status { Outside, Inside, Crossed };

// A thread's result for one work item: vertices keyed by their grid edge, triangles indexing
// into them.
struct Piece {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  /// The vertices on the item's faces, which neighbouring items may share: local ids in
  /// increasing order, and their edge keys.
  std::vector<std::uint32_t> shared;
  std::vector<std::uint64_t> shared_keys;
};

// Thrown inside a worker when another one failed, so it unwinds without reporting.
struct Abort {};

struct Context {
  Grid grid;
  std::shared_ptr<const field::Tape> tape;
  const std::atomic<bool>* cancel = nullptr;
  std::atomic<bool>* stop = nullptr;
  double margin = 0;  // an interval must clear 0 by this much to prove a box
  Box3 clip;          // the region asked for: a solid it cuts is capped on its faces

  void poll() const {
    if (cancel && cancel->load(std::memory_order_relaxed)) {
      throw Error(ErrorCode::Cancelled, "mesh_shape", "mesh_shape: cancelled");
    }
    if (stop && stop->load(std::memory_order_relaxed)) throw Abort{};
  }

  /// Where the segment from `a` (inside the clip box) to `b` leaves it, as a parameter in (0, 1].
  double exit_parameter(const Vec3& a, const Vec3& b) const {
    double t = 1;
    for (int k = 0; k < 3; ++k) {
      if (b[k] < clip.lo[k]) t = std::min(t, (clip.lo[k] - a[k]) / (b[k] - a[k]));
      if (b[k] > clip.hi[k]) t = std::min(t, (clip.hi[k] - a[k]) / (b[k] - a[k]));
    }
    return std::max(t, 0.0);
  }

  bool touches_boundary(const OctBox& b) const {
    for (int a = 0; a < 3; ++a) {
      if (b.lo[a] == 0 || b.hi[a] == grid.n[a]) return true;
    }
    return false;
  }

  Status classify(field::IntervalEvaluator& ie, const OctBox& b) const {
    Box3 box;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = grid.coord(a, b.lo[a]);
      box.hi[a] = grid.coord(a, b.hi[a]);
    }
    const field::Interval r = ie.eval(box);
    // The margin keeps a proof valid for the rounded point values a neighbouring leaf computes
    // at the shared face; a NaN bound proves nothing and falls through.
    if (r.lo > margin) return Status::Outside;
    if (r.hi < -margin) return Status::Inside;
    return Status::Crossed;
  }

  // Appends the children of `b` that may hold surface, in a fixed order.
  void split(field::IntervalEvaluator& ie, const OctBox& b, std::vector<OctBox>& out) const {
    const int half = b.size / 2;
    for (int oct = 0; oct < 8; ++oct) {
      OctBox c;
      c.size = half;
      bool empty = false;
      for (int a = 0; a < 3; ++a) {
        c.lo[a] = b.lo[a] + ((oct >> a) & 1) * half;
        c.hi[a] = std::min(c.lo[a] + half, b.hi[a]);
        if (c.lo[a] >= c.hi[a]) empty = true;
      }
      if (empty) continue;
      if (b.inside) {
        c.inside = true;
      } else {
        const Status s = classify(ie, c);
        if (s == Status::Outside) continue;
        c.inside = s == Status::Inside;
      }
      // A proven-inside box meets the surface only where the forced-outside layer cuts it.
      if (c.inside && !touches_boundary(c)) continue;
      out.push_back(c);
    }
  }
};

// One edge crossing waiting for its position: from the inside end a to the outside end b.
struct Crossing {
  Vec3 a, b;
  double fa = 0, fb = 0;
  double t_max = 1;  // where the edge leaves the region (b in the forced-outside layer), else 1
};

class Worker {
 public:
  explicit Worker(const Context& ctx) : ctx_(ctx), ie_(ctx.tape), be_(ctx.tape) {}

  field::IntervalEvaluator& interval() { return ie_; }

  Piece run(const OctBox& item) {
    piece_ = Piece{};
    item_ = item;
    crossings_.clear();
    quads_.clear();
    map_.reset(1024);
    walk(item);
    place_vertices();
    split_quads();
    return std::move(piece_);
  }

 private:
  void walk(const OctBox& b) {
    ctx_.poll();
    if (b.size <= kLeafCells) {
      leaf(b);
      return;
    }
    std::vector<OctBox> children;
    children.reserve(8);
    ctx_.split(ie_, b, children);
    for (const OctBox& c : children) walk(c);
  }

  void leaf(const OctBox& b) {
    const Grid& g = ctx_.grid;
    const int m0 = b.hi[0] - b.lo[0] + 1, m1 = b.hi[1] - b.lo[1] + 1, m2 = b.hi[2] - b.lo[2] + 1;
    const std::size_t count = std::size_t(m0) * m1 * m2;
    values_.resize(count);
    inside_.resize(count);
    if (b.inside) {
      // Proven inside: no need to evaluate, and -1 marks boundary points as "field negative".
      std::fill(values_.begin(), values_.end(), -1.0);
    } else {
      xs_.resize(count);
      ys_.resize(count);
      zs_.resize(count);
      std::size_t p = 0;
      for (int k = 0; k < m2; ++k) {
        for (int j = 0; j < m1; ++j) {
          for (int i = 0; i < m0; ++i, ++p) {
            xs_[p] = g.coord(0, b.lo[0] + i);
            ys_[p] = g.coord(1, b.lo[1] + j);
            zs_[p] = g.coord(2, b.lo[2] + k);
          }
        }
      }
      be_.eval(xs_, ys_, zs_, values_);
      for (std::size_t q = 0; q < count; ++q) {
        if (std::isnan(values_[q])) throw_nan(Vec3(xs_[q], ys_[q], zs_[q]));
      }
    }
    std::size_t p = 0;
    int any_inside = 0;
    for (int k = 0; k < m2; ++k) {
      for (int j = 0; j < m1; ++j) {
        for (int i = 0; i < m0; ++i, ++p) {
          const bool in = values_[p] < 0 && !g.on_boundary(b.lo[0] + i, b.lo[1] + j, b.lo[2] + k);
          inside_[p] = in ? 1 : 0;
          any_inside |= inside_[p];
        }
      }
    }
    if (!any_inside) return;

    std::array<std::size_t, 8> offset{};
    for (int c = 0; c < 8; ++c) {
      offset[c] = (c & 1) + std::size_t(m0) * (((c >> 1) & 1) + std::size_t(m1) * ((c >> 2) & 1));
    }
    const TetTable& table = tet_table();
    for (int k = 0; k + 1 < m2; ++k) {
      for (int j = 0; j + 1 < m1; ++j) {
        for (int i = 0; i + 1 < m0; ++i) {
          const std::size_t base = i + std::size_t(m0) * (j + std::size_t(m1) * k);
          unsigned mask = 0;
          for (int c = 0; c < 8; ++c) mask |= unsigned(inside_[base + offset[c]]) << c;
          if (mask == 0 || mask == 255) continue;
          const std::array<int, 3> cell = {b.lo[0] + i, b.lo[1] + j, b.lo[2] + k};
          for (int t = 0; t < 6; ++t) {
            unsigned config = 0;
            for (int v = 0; v < 4; ++v) config |= ((mask >> kTetra[t][v]) & 1u) << v;
            const TetFace& face = table[t][config];
            if (face.count == 0) continue;
            std::array<std::uint32_t, 4> ids{};
            for (int e = 0; e < face.count; ++e) {
              ids[e] = vertex(cell, face.edges[e], base, offset, mask);
            }
            if (face.count == 3) {
              piece_.triangles.push_back({ids[0], ids[1], ids[2]});
            } else {
              quads_.push_back(ids);
            }
          }
        }
      }
    }
  }

  // The local vertex of a cube edge, created (with its pending crossing) on first use.
  std::uint32_t vertex(const std::array<int, 3>& cell, CubeEdge e, std::size_t base,
                       const std::array<std::size_t, 8>& offset, unsigned mask) {
    const Grid& g = ctx_.grid;
    const int i = cell[0] + (e.lo & 1), j = cell[1] + ((e.lo >> 1) & 1),
              k = cell[2] + ((e.lo >> 2) & 1);
    const std::uint64_t key = (g.point_index(i, j, k) << 3) | unsigned(e.hi ^ e.lo);
    bool inserted = false;
    const auto id = map_.find_or_insert(key, std::uint32_t(crossings_.size()), inserted);
    if (!inserted) return id;
    const int d = e.hi ^ e.lo;
    // Only an edge lying in a face plane of the item can belong to another item's cells.
    const std::array<int, 3> at = {i, j, k};
    for (int a = 0; a < 3; ++a) {
      if (((d >> a) & 1) == 0 && (at[a] == item_.lo[a] || at[a] == item_.hi[a])) {
        piece_.shared.push_back(id);
        piece_.shared_keys.push_back(key);
        break;
      }
    }
    const Vec3 p_lo = g.point(i, j, k);
    const Vec3 p_hi = g.point(i + (d & 1), j + ((d >> 1) & 1), k + ((d >> 2) & 1));
    const double f_lo = values_[base + offset[e.lo]], f_hi = values_[base + offset[e.hi]];
    Crossing c;
    if ((mask >> e.lo) & 1) {
      c = {p_lo, p_hi, f_lo, f_hi, 1.0};
    } else {
      c = {p_hi, p_lo, f_hi, f_lo, 1.0};
    }
    if (ctx_.grid.on_boundary(i, j, k) ||
        ctx_.grid.on_boundary(i + (d & 1), j + ((d >> 1) & 1), k + ((d >> 2) & 1))) {
      c.t_max = ctx_.exit_parameter(c.a, c.b);
    }
    crossings_.push_back(c);
    return id;
  }

  // Moves every pending crossing onto the surface along its edge: Illinois (regula falsi that
  // halves a stale end), all crossings of the piece evaluated as one batch per step.
  void place_vertices() {
    const std::size_t n = crossings_.size();
    piece_.positions.resize(n);
    std::vector<double> t_lo(n, 0.0), t_hi(n, 1.0), f_lo(n), f_hi(n), t_out(n, 0.5);
    std::vector<signed char> last(n, 0);
    std::vector<std::uint32_t> active;
    active.reserve(n);
    for (std::size_t q = 0; q < n; ++q) {
      f_lo[q] = crossings_[q].fa;
      f_hi[q] = crossings_[q].fb;
      if (crossings_[q].fb < 0) {
        t_out[q] = crossings_[q].t_max;  // forced outside, field negative: only the cut is here
      } else if (f_hi[q] == 0) {
        t_out[q] = 1.0;  // the root is the outside end itself; a secant would never get there
      } else {
        active.push_back(std::uint32_t(q));
      }
    }
    const auto estimate = [&](std::size_t q) {
      const double t = t_lo[q] - f_lo[q] * (t_hi[q] - t_lo[q]) / (f_hi[q] - f_lo[q]);
      // Infinite or equal ends give no secant: bisect.
      return std::isfinite(t) && t > t_lo[q] && t < t_hi[q] ? t : 0.5 * (t_lo[q] + t_hi[q]);
    };
    std::vector<double> ts;
    for (int step = 0; step < kRefineSteps && !active.empty(); ++step) {
      ctx_.poll();
      const std::size_t m = active.size();
      xs_.resize(m);
      ys_.resize(m);
      zs_.resize(m);
      values_.resize(m);
      ts.resize(m);
      for (std::size_t r = 0; r < m; ++r) {
        const std::size_t q = active[r];
        ts[r] = estimate(q);
        const Vec3 p = crossings_[q].a + ts[r] * (crossings_[q].b - crossings_[q].a);
        xs_[r] = p.x();
        ys_[r] = p.y();
        zs_[r] = p.z();
      }
      be_.eval(std::span<const double>(xs_.data(), m), std::span<const double>(ys_.data(), m),
               std::span<const double>(zs_.data(), m), std::span<double>(values_.data(), m));
      std::size_t kept = 0;
      for (std::size_t r = 0; r < m; ++r) {
        const std::size_t q = active[r];
        const double f = values_[r];
        if (std::isnan(f)) throw_nan(Vec3(xs_[r], ys_[r], zs_[r]));
        if (f < 0) {
          t_lo[q] = ts[r];
          f_lo[q] = f;
          if (last[q] < 0) f_hi[q] *= 0.5;
          last[q] = -1;
        } else {
          t_hi[q] = ts[r];
          f_hi[q] = f;
          if (last[q] > 0) f_lo[q] *= 0.5;
          last[q] = 1;
        }
        if (f == 0 || t_hi[q] - t_lo[q] < 1e-9) {
          t_out[q] = ts[r];
        } else {
          active[kept++] = std::uint32_t(q);
        }
      }
      active.resize(kept);
    }
    for (std::uint32_t q : active) t_out[q] = estimate(q);
    for (std::size_t q = 0; q < n; ++q) {
      // Clamped away from the corners so no triangle collapses to a line.
      const double t =
          std::clamp(std::min(t_out[q], crossings_[q].t_max), kEdgeMin, 1.0 - kEdgeMin);
      piece_.positions[q] = crossings_[q].a + t * (crossings_[q].b - crossings_[q].a);
    }
  }

  // Quads split along their shorter diagonal, for better-shaped triangles; either diagonal
  // lies inside its tetrahedron, so the choice never affects the topology.
  void split_quads() {
    const auto& p = piece_.positions;
    for (const auto& q : quads_) {
      if ((p[q[0]] - p[q[2]]).squaredNorm() <= (p[q[1]] - p[q[3]]).squaredNorm()) {
        piece_.triangles.push_back({q[0], q[1], q[2]});
        piece_.triangles.push_back({q[0], q[2], q[3]});
      } else {
        piece_.triangles.push_back({q[1], q[2], q[3]});
        piece_.triangles.push_back({q[1], q[3], q[0]});
      }
    }
  }

  [[noreturn]] static void throw_nan(const Vec3& p) {
    std::ostringstream s;
    s << "mesh_shape: the field is NaN at (" << format_number(p.x()) << ", " << format_number(p.y())
      << ", " << format_number(p.z()) << ")";
    throw Error(ErrorCode::Evaluation, "field", s.str());
  }

  const Context& ctx_;
  field::IntervalEvaluator ie_;
  field::BatchEvaluator be_;
  Piece piece_;
  OctBox item_;
  KeyMap map_;
  std::vector<Crossing> crossings_;
  std::vector<std::array<std::uint32_t, 4>> quads_;
  std::vector<double> xs_, ys_, zs_, values_;
  std::vector<std::uint8_t> inside_;
};

// ---- setup -------------------------------------------------------------------------------------

std::string box_text(const Box3& b) {
  std::ostringstream s;
  s << "[" << format_number(b.lo.x()) << " " << format_number(b.lo.y()) << " "
    << format_number(b.lo.z()) << "]..[" << format_number(b.hi.x()) << " "
    << format_number(b.hi.y()) << " " << format_number(b.hi.z()) << "]";
  return s.str();
}

// Two significant digits, rounded up, so the suggested resolution really fits.
double round_up_2(double v) {
  const double p = std::pow(10.0, std::floor(std::log10(v)) - 1);
  return std::ceil(v / p) * p;
}

// Also gives the box a solid is cut to where it reaches the grid's forced-outside layer.
Grid make_grid(const model::Shape& shape, const MeshOptions& options, Box3& clip) {
  if (std::isnan(options.resolution) || std::isinf(options.resolution)) {
    throw_out_of_range("mesh_shape", "resolution", options.resolution,
                       "a finite number of mm (<= 0 picks one automatically)");
  }
  Box3 region = options.region;
  const bool given = !region.is_empty();
  if (!given) {
    region = field::bounds(shape);
    if (region.is_empty()) {
      throw Error(ErrorCode::InvalidParameter, "region",
                  "mesh_shape: no surface: the shape's bounds are empty");
    }
    if (!region.is_bounded()) {
      throw Error(ErrorCode::InvalidParameter, "region",
                  "mesh_shape: the shape is unbounded (bounds " + box_text(region) +
                      "); give MeshOptions::region");
    }
  } else if (!region.is_bounded() || (region.size().array() <= 0).any()) {
    throw Error(ErrorCode::InvalidParameter, "region",
                "mesh_shape: region " + box_text(region) +
                    " must be finite with a positive size on every axis");
  }
  const double largest = region.size().maxCoeff();
  double h = options.resolution > 0 ? options.resolution : largest / 100.0;
  if (!(h > 0)) {
    throw Error(ErrorCode::InvalidParameter, "region",
                "mesh_shape: region " + box_text(region) + " is too thin to pick a resolution");
  }
  // The shape's own bounds get two spare cells per side so its surface never meets the
  // forced-outside layer. A given region gets half a cell: the forced layer then lies half a
  // cell outside it, and a solid it cuts is capped on the region's faces, where the crossings
  // between that layer and the first inner grid plane fall.
  if (given) clip = region;
  region = region.expanded(given ? 0.5 * h : 2 * h);

  Grid g;
  g.h = h;
  double points = 1;
  for (int a = 0; a < 3; ++a) {
    // A side that is a whole number of cells (up to rounding) gets no extra cell.
    const double cells = std::max(1.0, std::ceil(region.size()[a] / h - 1e-9));
    points *= cells + 1;
    if (cells > (1 << 28) || points > std::pow(2.0, 60)) {
      const double fit =
          round_up_2(h * std::max(cells / double(1 << 28), std::cbrt(points / std::pow(2.0, 60))));
      throw Error(ErrorCode::InvalidParameter, "resolution",
                  "mesh_shape: resolution " + format_number(h) + " makes a grid too large for " +
                      box_text(region) + "; use resolution >= " + format_number(fit));
    }
    g.n[a] = int(cells);
  }
  // Centred on the region, so a symmetric shape in a symmetric region meshes symmetrically.
  for (int a = 0; a < 3; ++a) g.origin[a] = region.center()[a] - 0.5 * h * g.n[a];
  if (!given) {
    // Bounds too tight for the solid would still give a closed mesh, cut half a cell inside
    // the grid's outer layer.
    for (int a = 0; a < 3; ++a) {
      clip.lo[a] = g.coord(a, 0) + 0.5 * h;
      clip.hi[a] = g.coord(a, g.n[a]) - 0.5 * h;
    }
  }
  return g;
}

// Runs body(thread, i) for every i < count on `threads` threads, the caller being thread 0;
// the caller calls tick(items done) between its items and while it waits for the others.
// The first failure stops everyone and is rethrown; a cancel is checked as items finish.
template <typename Body, typename Tick>
void parallel_for(unsigned threads, std::size_t count, std::atomic<bool>& stop, const Context& ctx,
                  Body&& body, Tick&& tick) {
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<unsigned> running{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto work = [&](unsigned t) {
    try {
      for (std::size_t i; !stop.load() && (i = next.fetch_add(1)) < count;) {
        body(t, i);
        done.fetch_add(1);
        if (t == 0) tick(done.load());
      }
    } catch (const Abort&) {
    } catch (...) {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      stop.store(true);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) {
    running.fetch_add(1);
    try {
      pool.emplace_back([&, t] {
        work(t);
        running.fetch_sub(1);
      });
    } catch (...) {
      running.fetch_sub(1);  // no thread: the others take its share
      break;
    }
  }
  work(0);
  while (running.load() > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (ctx.cancel && ctx.cancel->load()) stop.store(true);
    try {
      tick(done.load());
    } catch (...) {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      stop.store(true);
    }
  }
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  ctx.poll();  // a cancel seen only while waiting
}

}  // namespace

TriMesh mesh_shape(const model::Shape& shape, const MeshOptions& options) {
  Context ctx;
  ctx.grid = make_grid(shape, options, ctx.clip);
  ctx.tape = field::compile(shape);
  ctx.cancel = options.cancel;
  std::atomic<bool> stop{false};
  ctx.stop = &stop;
  ctx.margin = 1e-7 * ctx.grid.h;
  const Grid& g = ctx.grid;
  if (options.threads < 0) {
    throw_out_of_range("mesh_shape", "threads", options.threads, "threads >= 0 (0 = all cores)");
  }
  const auto report = [&](double f) {
    if (options.progress) options.progress(std::clamp(f, 0.0, 1.0));
  };
  report(0.0);

  // Breadth-first from the root. The first level with kMinItems boxes is cut into work items
  // (a fixed split, whatever the thread count, so the output is too); the level with
  // kEstimateBoxes boxes gives the memory estimate.
  unsigned threads = options.threads > 0 ? unsigned(options.threads)
                                         : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::unique_ptr<Worker>> workers;
  workers.push_back(std::make_unique<Worker>(ctx));
  field::IntervalEvaluator& ie = workers[0]->interval();
  OctBox root;
  root.hi = g.n;
  root.size = kLeafCells;
  while (root.size < std::max({g.n[0], g.n[1], g.n[2]})) root.size *= 2;
  const Status root_status = ctx.classify(ie, root);
  const auto no_surface = [] {
    return Error(ErrorCode::InvalidParameter, "region",
                 "mesh_shape: no surface in the region: the field is positive everywhere in it");
  };
  if (root_status == Status::Outside) throw no_surface();
  root.inside = root_status == Status::Inside;
  std::vector<OctBox> level = {root}, items;
  for (;;) {
    const bool leaves = level.front().size <= kLeafCells;
    if (items.empty() && (level.size() >= kMinItems || leaves)) items = level;
    if (level.size() >= kEstimateBoxes || leaves) break;
    ctx.poll();
    std::vector<OctBox> next;
    next.reserve(level.size() * 8);
    for (const OctBox& b : level) ctx.split(ie, b, next);
    if (next.empty()) throw no_surface();
    level = std::move(next);
  }
  // A surface crossing N boxes of side s cells crosses about N s² cells.
  const double side = std::min(level.front().size, std::max({g.n[0], g.n[1], g.n[2]}));
  const double surface_cells = double(level.size()) * side * side;
  const double bytes = surface_cells * kBytesPerSurfaceCell;
  if (bytes > double(options.memory_limit)) {
    // Surface cells grow as 1/h²; 10% spare for the estimate's own granularity.
    const double fit = round_up_2(1.1 * g.h * std::sqrt(bytes / double(options.memory_limit)));
    std::ostringstream s;
    s << "mesh_shape: resolution " << format_number(g.h) << " needs about "
      << format_number(std::ceil(bytes / 1048576.0)) << " MB (about "
      << format_number(std::round(surface_cells)) << " surface cells), over the memory limit of "
      << format_number(std::floor(double(options.memory_limit) / 1048576.0))
      << " MB; use resolution >= " << format_number(fit);
    throw Error(ErrorCode::InvalidParameter, "resolution", s.str());
  }
  level = {};
  report(0.02);

  threads = unsigned(std::min<std::size_t>(threads, items.size()));
  for (unsigned t = 1; t < threads; ++t) workers.push_back(std::make_unique<Worker>(ctx));
  // Pieces are stored at their item's index, so the merge sees one order for any threads.
  std::vector<Piece> pieces(items.size());
  parallel_for(
      threads, items.size(), stop, ctx,
      [&](unsigned t, std::size_t i) { pieces[i] = workers[t]->run(items[i]); },
      [&](std::size_t done) { report(0.02 + 0.88 * double(done) / double(items.size())); });

  // Weld, first pass (serial, only vertices on item faces): a shared edge keeps the number it
  // got in the first piece that has it; the other vertices are numbered in piece order.
  std::size_t shared = 0, triangle_count = 0;
  for (const Piece& p : pieces) {
    shared += p.shared.size();
    triangle_count += p.triangles.size();
  }
  if (triangle_count == 0) {
    throw Error(ErrorCode::InvalidParameter, "region",
                "mesh_shape: no surface in the region: the field is positive at every grid point");
  }
  std::vector<std::size_t> vertex_base(pieces.size() + 1, 0), triangle_base(pieces.size() + 1, 0);
  std::vector<std::vector<std::uint32_t>> shared_index(pieces.size());
  {
    KeyMap weld(shared);
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      const Piece& p = pieces[i];
      std::size_t repeats = 0;
      shared_index[i].resize(p.shared.size());
      for (std::size_t j = 0; j < p.shared.size(); ++j) {
        const std::size_t fresh = vertex_base[i] + p.shared[j] - repeats;
        bool inserted = false;
        shared_index[i][j] = weld.find_or_insert(p.shared_keys[j], std::uint32_t(fresh), inserted);
        if (!inserted) ++repeats;
      }
      vertex_base[i + 1] = vertex_base[i] + p.positions.size() - repeats;
      triangle_base[i + 1] = triangle_base[i] + p.triangles.size();
      if (vertex_base[i + 1] >= std::numeric_limits<std::uint32_t>::max()) {
        throw Error(ErrorCode::InvalidParameter, "resolution",
                    "mesh_shape: resolution " + format_number(g.h) +
                        " gives more than 2^32 vertices; use a coarser resolution");
      }
    }
  }
  report(0.92);

  // Second pass (parallel, by piece): copy positions and renumber triangles into place.
  TriMesh mesh;
  mesh.vertices.resize(vertex_base.back());
  mesh.triangles.resize(triangle_base.back());
  parallel_for(
      threads, pieces.size(), stop, ctx,
      [&](unsigned, std::size_t i) {
        Piece& p = pieces[i];
        std::vector<std::uint32_t> remap(p.positions.size());
        std::size_t next = vertex_base[i], j = 0;
        for (std::size_t v = 0; v < p.positions.size(); ++v) {
          if (j < p.shared.size() && p.shared[j] == v) {
            remap[v] = shared_index[i][j++];
            if (remap[v] != next) continue;  // welded to an earlier piece's vertex
          } else {
            remap[v] = std::uint32_t(next);
          }
          mesh.vertices[next++] = p.positions[v];
        }
        Triangle* out = mesh.triangles.data() + triangle_base[i];
        for (const Triangle& t : p.triangles) *out++ = {remap[t[0]], remap[t[1]], remap[t[2]]};
        p = Piece{};
      },
      [&](std::size_t done) { report(0.92 + 0.08 * double(done) / double(pieces.size())); });
  if (options.sharp_features) {
    detail::sharpen_features(mesh, ctx.tape,
                             {.origin = g.origin, .h = g.h, .feature_angle_deg = options.feature_angle,
                              .threads = threads});
  }
  report(1.0);
  return mesh;
}

}  // namespace frep::mesh
