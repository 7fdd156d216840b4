// SPDX-License-Identifier: MIT
// The grid and octree of mesh_shape() (mesher.cpp): the cubic grid and its one coordinate
// formula, octree boxes, the context every worker reads, and what a worker hands back for one
// work item. Private to the mesh layer; only the mesher includes it.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "frep/error.hpp"
#include "frep/field/interval_eval.hpp"
#include "frep/field/tape.hpp"
#include "frep/geometry.hpp"
#include "frep/mesh/tri_mesh.hpp"
#include "parallel_for.hpp"
#include "sharpen.hpp"

namespace frep::mesh::detail {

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

}  // namespace frep::mesh::detail
