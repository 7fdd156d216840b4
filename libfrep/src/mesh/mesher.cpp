// SPDX-License-Identifier: MIT
// mesh_shape(): marching tetrahedra over a cubic grid, visited through an interval-pruned octree.
//
// Why this method: every cube is split into the same six tetrahedra around its main diagonal
// (the Kuhn split), so the faces of neighbouring cubes are split alike. With one sign per grid
// point (inside iff F <= 0 and the point is not on the grid's outer layer) the zero set of the
// piecewise-linear interpolant is a closed 2-manifold, and marching tetrahedra reproduces its
// topology exactly: each crossing edge is one vertex, each tetrahedron one triangle or quad.
// Vertices are then moved along their edge onto the real surface, which changes no topology.
// The octree proves boxes empty or full with interval arithmetic, so the cost follows the area.
//
// Speed: each crossed box specialises its parent's tape to itself (specialize.hpp), so a leaf
// evaluates a few dozen instructions instead of the whole shape, with the same values; a leaf
// does all its own work (grid values, tetrahedra, vertex placement by a safeguarded secant,
// quad split) while its data is in the cache; workers append to arrays on huge pages, and with
// one or two threads (two take items from both ends of the list) worker 0's arrays become the
// mesh, compacted in place.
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
#include "frep/mesh/parametric_mesher.hpp"
#include "huge_pages.hpp"
#include "key_map.hpp"
#include "parallel_for.hpp"
#include "tet_table.hpp"

namespace frep::mesh {

namespace {

using detail::Abort;
using detail::advise_huge_pages;
using detail::CubeEdge;
using detail::KeyMap;
using detail::kTetra;
using detail::make_room;
using detail::parallel_for;
using detail::tet_table;
using detail::TetFace;
using detail::TetTable;

constexpr int kLeafCells = 8;                 // octree leaf side, in cells
constexpr std::size_t kMinItems = 128;        // octree boxes handed to the threads, at least
constexpr std::size_t kEstimateBoxes = 4096;  // octree boxes counted for the memory estimate
constexpr double kEdgeMin = 1e-3;  // crossings stay this far (in edge lengths) from corners
constexpr int kRefineSteps = 60;   // Illinois steps per crossing, at most (most take 1 or 2)
// A crossing is placed once a secant step would move it by less than this, in edge lengths (the
// linear guess on a smooth surface is about h·curvature/8 off, 1e-3 for a sphere r = 10 in cells
// of 0.1 mm, and each step roughly squares the error).
constexpr double kRefineTolerance = 1e-4;
constexpr int kMaxDepth = 32;  // octree levels below a work item (boxes of 2^31 cells)
// A box gets its own specialised tape when at most this fraction of its parent's stays.
constexpr double kSpecializeRatio = 0.95;
// Peak bytes per surface cell: about 6 triangles and 3 vertices per cell (8 and 4 where a
// face is parallel to the grid), held in a thread's piece and in the merged mesh. Calibrated
// against the peak resident size on spheres, tori and boxes.
constexpr double kBytesPerSurfaceCell = 380.0;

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

// Everything a worker produces, for all its items one after the other. Plain vectors, so a
// single worker's arrays can become the mesh's without a copy.
struct Output {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  std::vector<std::uint32_t> shared;  // per item: item-local ids of vertices on its faces
  std::vector<std::uint64_t> shared_keys;
  std::vector<detail::CellRun> runs;  // per item, when sharpening: first triangles item-local
};

// A thread's result for one work item, held in its worker's Output: vertices keyed by their
// grid edge, triangles indexing them from 0, and the vertices on the item's faces, which
// neighbouring items may share (item-local ids in increasing order, and their edge keys).
struct Piece {
  unsigned worker = 0;
  std::size_t vertex_begin = 0, vertex_count = 0;
  std::size_t triangle_begin = 0, triangle_count = 0;
  std::size_t shared_begin = 0, shared_count = 0;
  std::size_t run_begin = 0, run_count = 0;
};

struct Context {
  Grid grid;
  std::shared_ptr<const field::Tape> tape;
  const std::atomic<bool>* cancel = nullptr;
  std::atomic<bool>* stop = nullptr;
  double margin = 0;       // an interval must clear 0 by this much to prove a box
  Box3 clip;               // the region asked for: a solid it cuts is capped on its faces
  bool specialize = true;  // octree boxes evaluate tapes specialised to them
  bool cell_runs = false;  // record each cell's triangles for the sharpening pass
  double cos_feature = 1;  // its bending threshold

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

  Box3 box_of(const OctBox& b) const {
    Box3 box;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = grid.coord(a, b.lo[a]);
      box.hi[a] = grid.coord(a, b.hi[a]);
    }
    return box;
  }

  Status classify(field::IntervalEvaluator& ie, const field::Tape& tape, const OctBox& b) const {
    const field::Interval r = ie.eval(tape, box_of(b));
    // The margin keeps a proof valid for the rounded point values a neighbouring leaf computes
    // at the shared face; a NaN bound proves nothing and falls through.
    if (r.lo > margin) return Status::Outside;
    if (r.hi < -margin) return Status::Inside;
    return Status::Crossed;
  }

  // Child `oct` of `b` (octant bits x, y, z); false when clipping to the grid leaves nothing.
  static bool child(const OctBox& b, int oct, OctBox& c) {
    const int half = b.size / 2;
    c.size = half;
    c.inside = false;
    for (int a = 0; a < 3; ++a) {
      c.lo[a] = b.lo[a] + ((oct >> a) & 1) * half;
      c.hi[a] = std::min(c.lo[a] + half, b.hi[a]);
      if (c.lo[a] >= c.hi[a]) return false;
    }
    return true;
  }

  // Appends the children of `b` that may hold surface, in a fixed order.
  void split(field::IntervalEvaluator& ie, const OctBox& b, std::vector<OctBox>& out) const {
    for (int oct = 0; oct < 8; ++oct) {
      OctBox c;
      if (!child(b, oct, c)) continue;
      if (b.inside) {
        c.inside = true;
      } else {
        const Status s = classify(ie, *tape, c);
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
  Worker(const Context& ctx, unsigned id) : ctx_(ctx), id_(id), tapes_(kMaxDepth) {}

  field::IntervalEvaluator& interval() { return ie_; }
  Output& output() { return out_; }
  /// Room for about this many triangles before the first item (a guess: arrays still grow).
  void reserve(std::size_t triangles) {
    make_room(out_.triangles, triangles);
    make_room(out_.positions, triangles / 2);
    if (ctx_.cell_runs) make_room(out_.runs, triangles / 3);
  }

  Piece run(const OctBox& item) {
    item_ = item;
    map_.reset(1024);
    Piece piece;
    piece.worker = id_;
    piece.vertex_begin = item_vertex_begin_ = out_.positions.size();
    piece.triangle_begin = item_triangle_begin_ = out_.triangles.size();
    piece.shared_begin = out_.shared.size();
    piece.run_begin = out_.runs.size();
    const field::Tape* tape = ctx_.tape.get();
    if (ctx_.specialize && !item.inside) {
      ie_.eval(*tape, ctx_.box_of(item));
      if (ie_.specialize(tapes_[0], kSpecializeRatio)) tape = &tapes_[0];
    }
    walk(item, *tape, 0);
    piece.vertex_count = out_.positions.size() - piece.vertex_begin;
    piece.triangle_count = out_.triangles.size() - piece.triangle_begin;
    piece.shared_count = out_.shared.size() - piece.shared_begin;
    piece.run_count = out_.runs.size() - piece.run_begin;
    return piece;
  }

 private:
  // Depth-first in octant order (the order fixes the output). Each crossed box gets the tape
  // specialised to it, when that drops enough, which its children then evaluate; tapes_[d]
  // holds the one of the current box at depth d, overwritten only once its subtree is done.
  void walk(const OctBox& b, const field::Tape& tape, int depth) {
    ctx_.poll();
    if (b.size <= kLeafCells) {
      leaf(b, tape);
      return;
    }
    for (int oct = 0; oct < 8; ++oct) {
      OctBox c;
      if (!Context::child(b, oct, c)) continue;
      const field::Tape* t = &tape;
      if (b.inside) {
        c.inside = true;
      } else {
        const Status s = ctx_.classify(ie_, tape, c);

        if (s == Status::Outside) continue;
        c.inside = s == Status::Inside;
        if (!c.inside && ctx_.specialize && depth + 1 < kMaxDepth &&
            ie_.specialize(tapes_[depth + 1], kSpecializeRatio)) {
          t = &tapes_[depth + 1];
        }
      }
      // A proven-inside box meets the surface only where the forced-outside layer cuts it.
      if (c.inside && !ctx_.touches_boundary(c)) continue;
      walk(c, *t, depth + 1);
    }
  }

  // Everything of one leaf: its grid values, its tetrahedra's faces, their vertices placed on
  // the surface and its quads split, so the leaf's scratch stays in the cache.
  void leaf(const OctBox& b, const field::Tape& tape) {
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
      // Rows of x from one table, so the fill vectorises; every coordinate is still the one
      // g.coord() gives for its grid index.
      axis_.resize(m0);
      for (int i = 0; i < m0; ++i) axis_[i] = g.coord(0, b.lo[0] + i);
      std::size_t p = 0;
      for (int k = 0; k < m2; ++k) {
        const double z = g.coord(2, b.lo[2] + k);
        for (int j = 0; j < m1; ++j, p += std::size_t(m0)) {
          const double y = g.coord(1, b.lo[1] + j);
          std::copy(axis_.begin(), axis_.end(), xs_.begin() + std::ptrdiff_t(p));
          std::fill_n(ys_.begin() + std::ptrdiff_t(p), m0, y);
          std::fill_n(zs_.begin() + std::ptrdiff_t(p), m0, z);
        }
      }
      be_.eval(tape, xs_, ys_, zs_, values_);
      for (std::size_t q = 0; q < count; ++q) {
        if (std::isnan(values_[q])) throw_nan(Vec3(xs_[q], ys_[q], zs_[q]));
      }
    }
    std::size_t p = 0;
    int any_inside = 0;
    for (int k = 0; k < m2; ++k) {
      for (int j = 0; j < m1; ++j) {
        for (int i = 0; i < m0; ++i, ++p) {
          // F = 0 counts as inside: solids that touch (a head standing on a shaft, F = min(0, 0)
          // on the shared face) then fuse instead of leaving a crack between two shells.
          const bool in = values_[p] <= 0 && !g.on_boundary(b.lo[0] + i, b.lo[1] + j, b.lo[2] + k);
          inside_[p] = in ? 1 : 0;
          any_inside |= inside_[p];
        }
      }
    }
    if (!any_inside) return;

    // Edges inside the leaf find their vertex in a per-leaf table (stamped, never cleared);
    // only edges in the leaf's face planes, which other leaves share, go through the map.
    if (++stamp_ == 0) {
      std::fill(stamps_.begin(), stamps_.end(), 0u);
      stamp_ = 1;
    }
    if (stamps_.size() < 8 * count) {
      stamps_.resize(8 * count, 0u);
      local_ids_.resize(8 * count);
    }
    leaf_ = b;
    leaf_dims_ = {m0, m1, m2};
    // At most 7 new vertices per grid point and 12 triangles per cell: no reallocation below.
    make_room(out_.positions, 7 * count);
    make_room(out_.triangles, 12 * std::size_t(m0 - 1) * (m1 - 1) * (m2 - 1));
    crossings_.clear();
    quads_.clear();
    first_vertex_ = std::uint32_t(out_.positions.size() - item_vertex_begin_);
    std::array<std::size_t, 8> offset{};
    for (int c = 0; c < 8; ++c) {
      offset[c] = (c & 1) + std::size_t(m0) * (((c >> 1) & 1) + std::size_t(m1) * ((c >> 2) & 1));
    }
    const TetTable& table = tet_table();
    const std::size_t first_run = out_.runs.size();
    for (int k = 0; k + 1 < m2; ++k) {
      for (int j = 0; j + 1 < m1; ++j) {
        for (int i = 0; i + 1 < m0; ++i) {
          const std::size_t base = i + std::size_t(m0) * (j + std::size_t(m1) * k);
          unsigned mask = 0;
          for (int c = 0; c < 8; ++c) mask |= unsigned(inside_[base + offset[c]]) << c;
          if (mask == 0 || mask == 255) continue;
          const std::array<int, 3> cell = {i, j, k};
          const std::size_t cell_first = out_.triangles.size();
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
              out_.triangles.push_back({ids[0], ids[1], ids[2]});
            } else {
              // Its two triangles' slots, filled once the vertices are placed: a cell's
              // triangles stay together.
              quads_.push_back({out_.triangles.size(), ids});
              out_.triangles.resize(out_.triangles.size() + 2);
            }
          }
          if (ctx_.cell_runs && out_.triangles.size() > cell_first) {
            out_.runs.push_back({detail::cell_key(b.lo[0] + i, b.lo[1] + j, b.lo[2] + k),
                                 std::uint32_t(cell_first - item_triangle_begin_), false});
          }
        }
      }
    }
    place_vertices(tape);
    split_quads();
    if (ctx_.cell_runs) mark_bending_runs(first_run);
  }

  // Tests the leaf's runs (from `first_run` on) for bending while their triangles are cached.
  void mark_bending_runs(std::size_t first_run) {
    const Vec3* p = out_.positions.data() + item_vertex_begin_;
    const Triangle* tris = out_.triangles.data() + item_triangle_begin_;
    const std::size_t end = out_.triangles.size() - item_triangle_begin_;
    for (std::size_t r = first_run; r < out_.runs.size(); ++r) {
      detail::CellRun& run = out_.runs[r];
      const std::size_t next = r + 1 < out_.runs.size() ? out_.runs[r + 1].first : end;
      run.bends =
          detail::cell_bends(p, tris + run.first, next - run.first, ctx_.grid.h, ctx_.cos_feature);
    }
  }

  // The item-local vertex of a cube edge, created (with its pending crossing) on first use.
  // `cell` is the cube's corner 0 in leaf coordinates.
  std::uint32_t vertex(const std::array<int, 3>& cell, CubeEdge e, std::size_t base,
                       const std::array<std::size_t, 8>& offset, unsigned mask) {
    const int d = e.hi ^ e.lo;
    const std::array<int, 3> at = {cell[0] + (e.lo & 1), cell[1] + ((e.lo >> 1) & 1),
                                   cell[2] + ((e.lo >> 2) & 1)};
    bool on_face = false;
    for (int a = 0; a < 3; ++a) {
      on_face = on_face || (((d >> a) & 1) == 0 && (at[a] == 0 || at[a] == leaf_dims_[a] - 1));
    }
    const std::uint32_t fresh = first_vertex_ + std::uint32_t(crossings_.size());
    const Grid& g = ctx_.grid;
    const int i = leaf_.lo[0] + at[0], j = leaf_.lo[1] + at[1], k = leaf_.lo[2] + at[2];
    if (!on_face) {
      const std::size_t slot = 8 * (base + offset[e.lo]) + std::size_t(d);
      if (stamps_[slot] == stamp_) return local_ids_[slot];
      stamps_[slot] = stamp_;
      local_ids_[slot] = fresh;
    } else {
      const std::uint64_t key = (g.point_index(i, j, k) << 3) | unsigned(d);
      bool inserted = false;
      const auto id = map_.find_or_insert(key, fresh, inserted);
      if (!inserted) return id;
      // Only an edge lying in a face plane of the item can belong to another item's cells.
      for (int a = 0; a < 3; ++a) {
        const int w = a == 0 ? i : (a == 1 ? j : k);
        if (((d >> a) & 1) == 0 && (w == item_.lo[a] || w == item_.hi[a])) {
          out_.shared.push_back(fresh);
          out_.shared_keys.push_back(key);
          break;
        }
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
    if (g.on_boundary(i, j, k) ||
        g.on_boundary(i + (d & 1), j + ((d >> 1) & 1), k + ((d >> 2) & 1))) {
      c.t_max = ctx_.exit_parameter(c.a, c.b);
    }
    crossings_.push_back(c);
    return fresh;
  }

  // Moves the leaf's new crossings onto the surface along their edges: Illinois (regula falsi
  // that halves a stale end), all of them evaluated as one batch per step with the leaf's tape,
  // which is exact on the leaf's closed box; points are clamped to their edge's box so that
  // rounding never takes one outside it.
  void place_vertices(const field::Tape& tape) {
    const std::size_t n = crossings_.size();

    const std::size_t at = out_.positions.size();
    out_.positions.resize(at + n);
    if (n == 0) return;
    t_lo_.assign(n, 0.0);
    t_hi_.assign(n, 1.0);
    f_lo_.resize(n);
    f_hi_.resize(n);
    t_out_.assign(n, 0.5);
    last_.assign(n, 0);
    active_.clear();
    const Crossing* cr = crossings_.data();
    for (std::size_t q = 0; q < n; ++q) {
      f_lo_[q] = cr[q].fa;
      f_hi_[q] = cr[q].fb;
      if (cr[q].fb < 0) {
        t_out_[q] = cr[q].t_max;  // forced outside, field negative: only the cut is here
      } else if (f_hi_[q] == 0) {
        t_out_[q] = 1.0;  // the root is the outside end itself; a secant would never get there
      } else {
        active_.push_back(std::uint32_t(q));
      }
    }
    const auto estimate = [&](std::size_t q) {
      const double t = t_lo_[q] - f_lo_[q] * (t_hi_[q] - t_lo_[q]) / (f_hi_[q] - f_lo_[q]);
      // Infinite or equal ends give no secant: bisect.
      return std::isfinite(t) && t > t_lo_[q] && t < t_hi_[q] ? t : 0.5 * (t_lo_[q] + t_hi_[q]);
    };
    // Where the field has a kink on the edge (a CSG edge, a blend's end) the secant can creep
    // towards the root from one side: after three moves of the same end, bisect instead, so the
    // bracket at least halves every four steps.
    const auto next_point = [&](std::size_t q) {
      return std::abs(last_[q]) >= 3 ? 0.5 * (t_lo_[q] + t_hi_[q]) : estimate(q);
    };
    const auto on_edge = [&](std::size_t q, double t) {
      const Vec3 &a = cr[q].a, &b = cr[q].b;
      const Vec3 p = a + t * (b - a);
      return Vec3(std::clamp(p.x(), std::min(a.x(), b.x()), std::max(a.x(), b.x())),
                  std::clamp(p.y(), std::min(a.y(), b.y()), std::max(a.y(), b.y())),
                  std::clamp(p.z(), std::min(a.z(), b.z()), std::max(a.z(), b.z())));
    };
    if (!active_.empty() && leaf_.inside) be_.set_tape(tape);  // else set by the grid's eval
    for (int step = 0; step < kRefineSteps && !active_.empty(); ++step) {
      const std::size_t m = active_.size();

      xs_.resize(m);
      ys_.resize(m);
      zs_.resize(m);
      values_.resize(m);
      ts_.resize(m);
      for (std::size_t r = 0; r < m; ++r) {
        const std::size_t q = active_[r];
        ts_[r] = next_point(q);
        const Vec3 p = on_edge(q, ts_[r]);
        xs_[r] = p.x();
        ys_[r] = p.y();
        zs_[r] = p.z();
      }
      be_.eval(std::span<const double>(xs_.data(), m), std::span<const double>(ys_.data(), m),
               std::span<const double>(zs_.data(), m), std::span<double>(values_.data(), m));
      std::size_t kept = 0;
      for (std::size_t r = 0; r < m; ++r) {
        const std::size_t q = active_[r];
        const double f = values_[r];
        if (std::isnan(f)) throw_nan(Vec3(xs_[r], ys_[r], zs_[r]));
        if (f < 0) {
          t_lo_[q] = ts_[r];
          f_lo_[q] = f;
          if (last_[q] < 0) f_hi_[q] *= 0.5;
          last_[q] = last_[q] < 0 ? std::max(last_[q] - 1, -100) : -1;
        } else {
          t_hi_[q] = ts_[r];
          f_hi_[q] = f;
          if (last_[q] > 0) f_lo_[q] *= 0.5;
          last_[q] = last_[q] > 0 ? std::min(last_[q] + 1, 100) : 1;
        }
        // Done when the next secant step would move the point by less than kRefineTolerance
        // edge lengths (it is then taken without evaluating it: its error is about that
        // step squared over the curvature radius), or the bracket itself is that small.
        const double slope = (f_hi_[q] - f_lo_[q]) / (t_hi_[q] - t_lo_[q]);
        if (f == 0) {
          t_out_[q] = ts_[r];
        } else if (std::abs(f) < kRefineTolerance * slope ||
                   t_hi_[q] - t_lo_[q] < kRefineTolerance) {
          t_out_[q] = estimate(q);
        } else {
          active_[kept++] = std::uint32_t(q);
        }
      }
      active_.resize(kept);
    }
    for (std::uint32_t q : active_) t_out_[q] = estimate(q);
    Vec3* out = out_.positions.data() + at;
    for (std::size_t q = 0; q < n; ++q) {
      // Clamped away from the corners so no triangle collapses to a line.
      const double t = std::clamp(std::min(t_out_[q], cr[q].t_max), kEdgeMin, 1.0 - kEdgeMin);
      out[q] = on_edge(q, t);
    }
  }

  // Quads split along their shorter diagonal, for better-shaped triangles; either diagonal
  // lies inside its tetrahedron, so the choice never affects the topology.
  void split_quads() {
    const Vec3* p = out_.positions.data() + item_vertex_begin_;
    for (const auto& [slot, q] : quads_) {
      Triangle* t = out_.triangles.data() + slot;
      if ((p[q[0]] - p[q[2]]).squaredNorm() <= (p[q[1]] - p[q[3]]).squaredNorm()) {
        t[0] = {q[0], q[1], q[2]};
        t[1] = {q[0], q[2], q[3]};
      } else {
        t[0] = {q[1], q[2], q[3]};
        t[1] = {q[1], q[3], q[0]};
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
  unsigned id_ = 0;
  field::IntervalEvaluator ie_;
  field::BatchEvaluator be_;
  std::vector<field::Tape> tapes_;  // by depth below the item; never resized while walking
  Output out_;
  OctBox item_;
  std::size_t item_vertex_begin_ = 0;    // the item's first vertex in out_.positions
  std::size_t item_triangle_begin_ = 0;  // and its first triangle in out_.triangles
  KeyMap map_;                           // vertices on leaf faces, by edge key
  OctBox leaf_;
  std::array<int, 3> leaf_dims_{};                 // grid points of the leaf per axis
  std::uint32_t first_vertex_ = 0;                 // item-local id of the leaf's first new vertex
  std::vector<std::uint32_t> stamps_, local_ids_;  // per leaf point and edge direction
  std::uint32_t stamp_ = 0;
  std::vector<Crossing> crossings_;  // the leaf's new vertices, waiting for their positions
  // The leaf's quads, each with the slot of its two triangles in out_.triangles.
  std::vector<std::pair<std::size_t, std::array<std::uint32_t, 4>>> quads_;
  std::vector<double> xs_, ys_, zs_, values_, axis_;
  std::vector<std::uint8_t> inside_;
  // place_vertices() scratch
  std::vector<double> t_lo_, t_hi_, f_lo_, f_hi_, t_out_, ts_;
  std::vector<int> last_;  // per crossing: moves of the same end in a row, + for hi, - for lo
  std::vector<std::uint32_t> active_;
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

}  // namespace

TriMesh mesh_shape(const model::Shape& shape, const MeshOptions& options) {
  // Parametric surfaces that bound a solid are tessellated directly (parametric_mesher.hpp).
  if (options.region.is_empty() && options.threads >= 0 && prefers_direct_tessellation(shape)) {
    return mesh_parametric(
        shape,
        {.resolution = options.resolution, .progress = options.progress, .cancel = options.cancel});
  }
  Context ctx;
  ctx.grid = make_grid(shape, options, ctx.clip);
  ctx.tape = field::compile(shape);
  ctx.cancel = options.cancel;
  std::atomic<bool> stop{false};
  ctx.stop = &stop;
  ctx.margin = 1e-7 * ctx.grid.h;
  ctx.specialize = options.specialize_tapes;
  // Sharpening keys cells by 21 bits per axis.
  const bool sharpen =
      options.sharp_features && std::max({ctx.grid.n[0], ctx.grid.n[1], ctx.grid.n[2]}) < (1 << 21);
  ctx.cell_runs = sharpen;
  ctx.cos_feature = detail::feature_cosine(options.feature_angle);
  const Grid& g = ctx.grid;
  if (options.threads < 0) {
    throw_out_of_range("mesh_shape", "threads", options.threads, "threads >= 0 (0 = all cores)");
  }
  // Never backwards: items finish out of order, and the phases' estimates overlap.
  double reported = 0;
  const auto report = [&](double f) {
    reported = std::max(reported, std::clamp(f, 0.0, 1.0));
    if (options.progress) options.progress(reported);
  };
  report(0.0);

  // Breadth-first from the root. The first level with kMinItems boxes is cut into work items
  // (a fixed split, whatever the thread count, so the output is too); the level with
  // kEstimateBoxes boxes gives the memory estimate.
  unsigned threads = options.threads > 0 ? unsigned(options.threads)
                                         : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::unique_ptr<Worker>> workers;
  const std::size_t chunks = 64;  // of a large level split by several threads
  const unsigned split_threads = std::min<unsigned>(threads, chunks);
  for (unsigned t = 0; t < split_threads; ++t) workers.push_back(std::make_unique<Worker>(ctx, t));
  field::IntervalEvaluator& ie = workers[0]->interval();
  OctBox root;
  root.hi = g.n;
  root.size = kLeafCells;
  while (root.size < std::max({g.n[0], g.n[1], g.n[2]})) root.size *= 2;
  const Status root_status = ctx.classify(ie, *ctx.tape, root);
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
    if (split_threads == 1 || level.size() < 256) {
      for (const OctBox& b : level) ctx.split(ie, b, next);
    } else {
      // Large levels are split by all threads, in chunks whose children are joined in order.
      std::vector<std::vector<OctBox>> parts(chunks);
      parallel_for(
          split_threads, chunks, stop, ctx,
          [&](unsigned t, std::size_t c) {
            const std::size_t lo = level.size() * c / chunks, hi = level.size() * (c + 1) / chunks;
            for (std::size_t i = lo; i < hi; ++i)
              ctx.split(workers[t]->interval(), level[i], parts[c]);
          },
          [](std::size_t) {});
      for (const auto& part : parts) next.insert(next.end(), part.begin(), part.end());
    }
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
  while (workers.size() < threads)
    workers.push_back(std::make_unique<Worker>(ctx, unsigned(workers.size())));
  // About 7 triangles per surface cell (6 on a sphere, 7.7 on the bearing at coarse cells),
  // shared by the threads; room only costs address space until it is written.
  // Worker 0's arrays may end up holding the whole mesh.
  for (unsigned t = 0; t < threads; ++t) {
    workers[t]->reserve(std::size_t(9 * surface_cells / (t == 0 ? 1 : threads)) + 4096);
  }
  // Weld, first pass (in piece order, only vertices on item faces): a shared edge keeps the
  // number it got in the first piece that has it; the other vertices are numbered in piece
  // order. Thread 0 welds each of its pieces as soon as every earlier one is welded (with one
  // or two threads its items are 0, 1, 2, ...), the rest is welded after.
  std::vector<Piece> pieces(items.size());
  std::vector<std::size_t> vertex_base(pieces.size() + 1, 0), triangle_base(pieces.size() + 1, 0),
      run_base(pieces.size() + 1, 0);
  std::vector<std::vector<std::uint32_t>> shared_index(pieces.size());
  KeyMap weld(4096);
  std::size_t welded = 0;
  const auto weld_piece = [&](std::size_t i) {
    const Piece& p = pieces[i];
    const Output& o = workers[p.worker]->output();
    const std::uint32_t* ids = o.shared.data() + p.shared_begin;
    const std::uint64_t* keys = o.shared_keys.data() + p.shared_begin;
    std::size_t repeats = 0;
    shared_index[i].resize(p.shared_count);
    for (std::size_t j = 0; j < p.shared_count; ++j) {
      const std::size_t fresh = vertex_base[i] + ids[j] - repeats;
      bool inserted = false;
      shared_index[i][j] = weld.find_or_insert(keys[j], std::uint32_t(fresh), inserted);
      if (!inserted) ++repeats;
    }
    vertex_base[i + 1] = vertex_base[i] + p.vertex_count - repeats;
    triangle_base[i + 1] = triangle_base[i] + p.triangle_count;
    run_base[i + 1] = run_base[i] + p.run_count;
    if (vertex_base[i + 1] >= std::numeric_limits<std::uint32_t>::max()) {
      throw Error(ErrorCode::InvalidParameter, "resolution",
                  "mesh_shape: resolution " + format_number(g.h) +
                      " gives more than 2^32 vertices; use a coarser resolution");
    }
  };
  // Pieces are stored at their item's index, so the merge sees one order for any threads.
  parallel_for(
      threads, items.size(), stop, ctx,
      [&](unsigned t, std::size_t i) {
        pieces[i] = workers[t]->run(items[i]);
        if (t == 0 && i == welded) weld_piece(welded++);  // only thread 0 touches `welded`
      },
      [&](std::size_t done) { report(0.02 + 0.88 * double(done) / double(items.size())); },
      /*both_ends=*/true);
  std::size_t triangle_count = 0;
  for (const Piece& p : pieces) triangle_count += p.triangle_count;
  if (triangle_count == 0) {
    throw Error(ErrorCode::InvalidParameter, "region",
                "mesh_shape: no grid point at resolution " + format_number(g.h) +
                    " lies inside the solid: it is empty or outside the region, or thinner "
                    "than the cells everywhere (try a finer resolution)");
  }
  for (; welded < pieces.size(); ++welded) weld_piece(welded);
  report(0.92);

  // Second pass (by piece): copy positions and renumber triangles into place. When worker 0
  // holds the first pieces in item order and no others (one thread; or two, which take items
  // from both ends), those are compacted where they are (a vertex only ever moves down, a
  // triangle stays), the others' are appended, and its arrays become the mesh's: the only new
  // memory is the appended part. Otherwise every piece is copied into a new mesh.
  const std::size_t vertex_total = vertex_base.back(), triangle_total = triangle_base.back();
  std::size_t prefix = 0;
  while (prefix < pieces.size() && pieces[prefix].worker == 0) ++prefix;
  bool in_place = true;
  for (std::size_t i = prefix; i < pieces.size(); ++i) in_place = in_place && pieces[i].worker != 0;
  std::vector<std::vector<std::uint32_t>> remaps(threads);
  TriMesh mesh;
  std::vector<detail::CellRun> runs(run_base.back());
  Output& first = workers[0]->output();
  Vec3* vertices = nullptr;
  Triangle* triangles = nullptr;
  if (in_place) {
    make_room(first.positions, vertex_total - std::min(vertex_total, first.positions.size()));
    make_room(first.triangles, triangle_total - first.triangles.size());
    vertices = first.positions.data();
    triangles = first.triangles.data();
  } else {
    mesh.vertices.reserve(vertex_total);
    mesh.triangles.reserve(triangle_total);
    advise_huge_pages(mesh.vertices.data(), vertex_total * sizeof(Vec3));
    advise_huge_pages(mesh.triangles.data(), triangle_total * sizeof(Triangle));
    mesh.vertices.resize(vertex_total);
    mesh.triangles.resize(triangle_total);
    vertices = mesh.vertices.data();
    triangles = mesh.triangles.data();
  }
  const auto merge_piece = [&](unsigned t, std::size_t i) {
    const Piece& p = pieces[i];
    const Output& o = workers[p.worker]->output();
    const Vec3* positions = o.positions.data() + p.vertex_begin;
    const std::uint32_t* shared_ids = o.shared.data() + p.shared_begin;
    std::vector<std::uint32_t>& remap = remaps[t];
    remap.resize(p.vertex_count);
    std::size_t next = vertex_base[i], j = 0;
    for (std::size_t v = 0; v < p.vertex_count; ++v) {
      if (j < p.shared_count && shared_ids[j] == v) {
        remap[v] = shared_index[i][j++];
        if (remap[v] != next) continue;  // welded to an earlier piece's vertex
      } else {
        remap[v] = std::uint32_t(next);
      }
      vertices[next++] = positions[v];
    }
    const Triangle* in = o.triangles.data() + p.triangle_begin;
    Triangle* out = triangles + triangle_base[i];
    for (std::size_t k = 0; k < p.triangle_count; ++k) {
      const Triangle tri = in[k];
      out[k] = {remap[tri[0]], remap[tri[1]], remap[tri[2]]};
    }
    for (std::size_t r = 0; r < p.run_count; ++r) {
      detail::CellRun run = o.runs[p.run_begin + r];
      run.first += std::uint32_t(triangle_base[i]);
      runs[run_base[i] + r] = run;
    }
  };
  const auto tick_from = [&](std::size_t before) {
    return [&, before](std::size_t done) {
      report(0.92 + 0.08 * double(before + done) / double(pieces.size()));
    };
  };
  if (in_place) {
    // Worker 0's own pieces first, in order (each moves into room its predecessors freed),
    // while the other thread lays out the room for the rest; then the rest in parallel.
    // (The two tasks touch disjoint memory: the triangle array is only grown within its
    // capacity, past the elements the first task rewrites through a pointer.)
    parallel_for(
        std::min(threads, 2u), 2, stop, ctx,
        [&](unsigned, std::size_t task) {
          if (task == 0) {
            for (std::size_t i = 0; i < prefix; ++i) {
              ctx.poll();
              merge_piece(0, i);
            }
          } else {
            first.triangles.resize(triangle_total);
          }
        },
        [](std::size_t) {});
    first.positions.resize(vertex_total);  // Vec3 leaves new elements uninitialised
    first.triangles.resize(triangle_total);
    parallel_for(
        threads, pieces.size() - prefix, stop, ctx,
        [&](unsigned t, std::size_t i) { merge_piece(t, prefix + i); }, tick_from(prefix));
    mesh.vertices = std::move(first.positions);
    mesh.triangles = std::move(first.triangles);
  } else {
    parallel_for(threads, pieces.size(), stop, ctx, merge_piece, tick_from(0));
  }
  for (auto& w : workers) w->output() = Output{};  // the pieces are in the mesh now
  if (sharpen) {
    detail::sharpen_features(mesh, runs, ctx.tape,
                             {.origin = g.origin,
                              .h = g.h,
                              .feature_angle_deg = options.feature_angle,
                              .threads = threads});
  }
  report(1.0);
  return mesh;
}

}  // namespace frep::mesh
