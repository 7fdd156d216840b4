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

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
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

constexpr int kLeafCells = 8;          // octree leaf side, in cells
constexpr std::size_t kMinItems = 1024;  // octree boxes handed to the threads, at least
constexpr double kEdgeMin = 1e-3;      // crossings stay this far (in edge lengths) from corners
constexpr int kRefineSteps = 6;        // Illinois steps per crossing
// Peak bytes per surface cell: about 4.5 triangles and 2.3 vertices per cell, each held in a
// thread's piece, in the merged mesh and in the welding table (measured on spheres and boxes).
constexpr double kBytesPerSurfaceCell = 330.0;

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

Vec3 corner_offset(int c) { return Vec3(c & 1, (c >> 1) & 1, (c >> 2) & 1); }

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
    return std::uint64_t(i) +
           std::uint64_t(n[0] + 1) * (std::uint64_t(j) + std::uint64_t(n[1] + 1) * std::uint64_t(k));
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
  std::vector<std::uint64_t> keys;
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
};

// Thrown inside a worker when another one failed, so it unwinds without reporting.
struct Abort {};

struct Context {
  Grid grid;
  std::shared_ptr<const field::Tape> tape;
  const std::atomic<bool>* cancel = nullptr;
  std::atomic<bool>* stop = nullptr;
  double margin = 0;  // an interval must clear 0 by this much to prove a box

  void poll() const {
    if (cancel && cancel->load(std::memory_order_relaxed)) {
      throw Error(ErrorCode::Cancelled, "mesh_shape", "mesh_shape: cancelled");
    }
    if (stop && stop->load(std::memory_order_relaxed)) throw Abort{};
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
  bool midpoint = false;  // b is forced outside but the field is negative there: no root
};

class Worker {
 public:
  explicit Worker(const Context& ctx) : ctx_(ctx), ie_(ctx.tape), be_(ctx.tape) {}

  field::IntervalEvaluator& interval() { return ie_; }

  Piece run(const OctBox& item) {
    piece_ = Piece{};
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
          const bool in =
              values_[p] < 0 && !g.on_boundary(b.lo[0] + i, b.lo[1] + j, b.lo[2] + k);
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
    const auto id = map_.find_or_insert(key, std::uint32_t(piece_.keys.size()), inserted);
    if (!inserted) return id;
    piece_.keys.push_back(key);
    const int d = e.hi ^ e.lo;
    const Vec3 p_lo = g.point(i, j, k);
    const Vec3 p_hi = g.point(i + (d & 1), j + ((d >> 1) & 1), k + ((d >> 2) & 1));
    const double f_lo = values_[base + offset[e.lo]], f_hi = values_[base + offset[e.hi]];
    Crossing c;
    if ((mask >> e.lo) & 1) {
      c = {p_lo, p_hi, f_lo, f_hi, false};
    } else {
      c = {p_hi, p_lo, f_hi, f_lo, false};
    }
    c.midpoint = c.fb < 0;  // only a forced boundary point is outside with a negative field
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
      if (!crossings_[q].midpoint) active.push_back(std::uint32_t(q));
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
      const double t = std::clamp(t_out[q], kEdgeMin, 1.0 - kEdgeMin);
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
    s << "mesh_shape: the field is NaN at (" << format_number(p.x()) << ", "
      << format_number(p.y()) << ", " << format_number(p.z()) << ")";
    throw Error(ErrorCode::Evaluation, "field", s.str());
  }

  const Context& ctx_;
  field::IntervalEvaluator ie_;
  field::BatchEvaluator be_;
  Piece piece_;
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

Grid make_grid(const model::Shape& shape, const MeshOptions& options) {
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
  // forced-outside layer.
  if (!given) region = region.expanded(2 * h);

  Grid g;
  g.h = h;
  double points = 1;
  for (int a = 0; a < 3; ++a) {
    // A side that is a whole number of cells (up to rounding) gets no extra cell.
    const double cells = std::max(1.0, std::ceil(region.size()[a] / h - 1e-9));
    points *= cells + 1;
    if (cells > (1 << 28) || points > std::pow(2.0, 60)) {
      const double fit = round_up_2(h * std::max(cells / double(1 << 28),
                                                 std::cbrt(points / std::pow(2.0, 60))));
      throw Error(ErrorCode::InvalidParameter, "resolution",
                  "mesh_shape: resolution " + format_number(h) + " makes a grid too large for " +
                      box_text(region) + "; use resolution >= " + format_number(fit));
    }
    g.n[a] = int(cells);
  }
  // Centred on the region, so a symmetric shape in a symmetric region meshes symmetrically.
  for (int a = 0; a < 3; ++a) g.origin[a] = region.center()[a] - 0.5 * h * g.n[a];
  return g;
}

}  // namespace

TriMesh mesh_shape(const model::Shape& shape, const MeshOptions& options) {
  Context ctx;
  ctx.grid = make_grid(shape, options);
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

  // Breadth-first from the root until there are enough boxes to share among threads (or the
  // boxes are leaves); this level also gives the memory estimate.
  Worker main_worker(ctx);
  OctBox root;
  root.hi = g.n;
  root.size = kLeafCells;
  while (root.size < std::max({g.n[0], g.n[1], g.n[2]})) root.size *= 2;
  const Status root_status = ctx.classify(main_worker.interval(), root);
  if (root_status == Status::Outside) {
    throw Error(ErrorCode::InvalidParameter, "region",
                "mesh_shape: no surface in the region: the field is positive everywhere in it");
  }
  root.inside = root_status == Status::Inside;
  std::vector<OctBox> items = {root};
  while (items.size() < kMinItems && items.front().size > kLeafCells) {
    ctx.poll();
    std::vector<OctBox> next;
    next.reserve(items.size() * 8);
    for (const OctBox& b : items) ctx.split(main_worker.interval(), b, next);
    items = std::move(next);
    if (items.empty()) {
      throw Error(ErrorCode::InvalidParameter, "region",
                  "mesh_shape: no surface in the region: the field is positive everywhere in it");
    }
  }
  const double side = std::min(items.front().size, std::max({g.n[0], g.n[1], g.n[2]}));
  const double surface_cells = double(items.size()) * side * side;
  const double bytes = surface_cells * kBytesPerSurfaceCell;
  if (bytes > double(options.memory_limit)) {
    const double fit = round_up_2(g.h * std::sqrt(bytes / double(options.memory_limit)));
    std::ostringstream s;
    s << "mesh_shape: resolution " << format_number(g.h) << " needs about "
      << format_number(std::ceil(bytes / 1048576.0)) << " MB (about "
      << format_number(std::round(surface_cells)) << " surface cells), over the memory limit of "
      << format_number(std::floor(double(options.memory_limit) / 1048576.0))
      << " MB; use resolution >= " << format_number(fit);
    throw Error(ErrorCode::InvalidParameter, "resolution", s.str());
  }
  report(0.02);

  // Workers take items in any order but store each piece at its item's index, so the merge
  // below sees the same sequence for any number of threads.
  unsigned threads = options.threads > 0 ? unsigned(options.threads)
                                         : std::max(1u, std::thread::hardware_concurrency());
  threads = unsigned(std::min<std::size_t>(threads, items.size()));
  std::vector<Piece> pieces(items.size());
  std::atomic<std::size_t> next_item{0}, done{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto work = [&](Worker& w, bool caller) {
    try {
      for (std::size_t i; !stop.load() && (i = next_item.fetch_add(1)) < items.size();) {
        pieces[i] = w.run(items[i]);
        const std::size_t d = done.fetch_add(1) + 1;
        if (caller) report(0.02 + 0.88 * double(d) / double(items.size()));
      }
    } catch (const Abort&) {
    } catch (...) {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      stop.store(true);
    }
  };
  {
    std::vector<std::thread> pool;
    std::atomic<unsigned> finished{0};
    try {
      for (unsigned t = 1; t < threads; ++t) {
        pool.emplace_back([&] {
          Worker w(ctx);
          work(w, false);
          finished.fetch_add(1);
        });
      }
    } catch (...) {
      // Could not start a thread: the ones started still finish the job.
      threads = unsigned(pool.size()) + 1;
    }
    work(main_worker, true);
    // The caller keeps reporting while the other threads finish their last items.
    while (finished.load() + 1 < threads && !stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (options.cancel && options.cancel->load()) stop.store(true);
      report(0.02 + 0.88 * double(done.load()) / double(items.size()));
    }
    for (std::thread& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
  ctx.poll();  // a cancel seen only by the waiting loop above

  // Weld: each grid edge becomes one vertex, numbered by first use in item order.
  std::size_t local_vertices = 0, triangle_count = 0;
  for (const Piece& p : pieces) {
    local_vertices += p.keys.size();
    triangle_count += p.triangles.size();
  }
  if (triangle_count == 0) {
    throw Error(ErrorCode::InvalidParameter, "region",
                "mesh_shape: no surface in the region: the field is positive at every grid point");
  }
  if (local_vertices >= std::numeric_limits<std::uint32_t>::max()) {
    throw Error(ErrorCode::InvalidParameter, "resolution",
                "mesh_shape: resolution " + format_number(g.h) +
                    " gives more than 2^32 vertices; use a coarser resolution");
  }
  TriMesh mesh;
  mesh.triangles.reserve(triangle_count);
  mesh.vertices.reserve(local_vertices);
  KeyMap weld(local_vertices);
  std::vector<std::uint32_t> remap;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    Piece& p = pieces[i];
    remap.resize(p.keys.size());
    for (std::size_t v = 0; v < p.keys.size(); ++v) {
      bool inserted = false;
      remap[v] = weld.find_or_insert(p.keys[v], std::uint32_t(mesh.vertices.size()), inserted);
      if (inserted) mesh.vertices.push_back(p.positions[v]);
    }
    for (const Triangle& t : p.triangles) {
      mesh.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
    }
    p = Piece{};  // give the memory back as the mesh grows
    if (i % 64 == 0) {
      ctx.poll();
      report(0.9 + 0.1 * double(i) / double(pieces.size()));
    }
  }
  mesh.vertices.shrink_to_fit();
  report(1.0);
  return mesh;
}

}  // namespace frep::mesh
