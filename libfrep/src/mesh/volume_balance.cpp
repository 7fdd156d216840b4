// SPDX-License-Identifier: MIT
#include "volume_balance.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "float_rounding.hpp"
#include "frep/field/gradient_eval.hpp"
#include "parallel_for.hpp"
#include "triangle_intersection.hpp"

namespace frep::mesh::detail {

namespace {

// Triangles per chunk of the parallel pass.
constexpr std::size_t kChunk = 2048;
// cos 35 degrees: a vertex whose triangles turn further from their mean normal is on a crease.
constexpr double kSmoothCos = 0.819;
// Share of a vertex's least altitude it may move.
constexpr double kReachShare = 0.1;
// Passes of measuring the sag and moving the vertices.
constexpr int kPasses = 2;
// Rounds of taking back moves that made neighbouring triangles cross.
constexpr int kUndoRounds = 4;
// Smallest move made, mm.
constexpr double kLeastMove = 1e-8;

// Signed first-order distance to the surface (negative inside); 0 for a point nearer a face of
// `region` than the surface (a cap, which is flat and exact) or where the field has no gradient.
double signed_distance(field::GradientEvaluator& eval, const Box3& region, const Vec3& p) {
  const field::ValueGradient vg = eval.eval(p);
  const double g = vg.gradient.norm();
  if (!(g > 0) || !std::isfinite(vg.value)) return 0;
  const double s = vg.value / g;
  if (!region.is_empty()) {
    for (int i = 0; i < 3; ++i)
      if (std::min(std::abs(p[i] - region.lo[i]), std::abs(region.hi[i] - p[i])) < std::abs(s))
        return 0;
  }
  return s;
}

}  // namespace

TriMesh balance_volume(const TriMesh& mesh, const std::shared_ptr<const field::Tape>& tape,
                       const Box3& region, unsigned threads, const std::atomic<bool>* cancel,
                       bool as_float) {
  const std::size_t nt = mesh.triangles.size(), nv = mesh.vertices.size();
  // Each triangle's twice-area and unit normal, and each vertex's mean normal, from the input.
  std::vector<double> weight(nt), area(nv, 0);
  std::vector<Vec3> normal(nt), mean_normal(nv, Vec3::Zero());
  for (std::size_t i = 0; i < nt; ++i) {
    const Triangle& t = mesh.triangles[i];
    const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                       .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    weight[i] = n.norm();
    normal[i] = weight[i] > 0 ? Vec3(n / weight[i]) : Vec3::Zero();
    for (const std::uint32_t v : t) {
      mean_normal[v] += n;
      area[v] += weight[i];
    }
  }
  // Each vertex's least distance to the line of its triangles' opposite edges: a move of a
  // tenth of it cannot fold a triangle, however thin decimation left it.
  std::vector<double> reach(nv, HUGE_VAL);
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const Vec3 &p = mesh.vertices[t[k]], &q = mesh.vertices[t[(k + 1) % 3]],
                 &r = mesh.vertices[t[(k + 2) % 3]];
      const double base = (r - q).norm();
      const double altitude = base > 0 ? (q - p).cross(r - p).norm() / base : 0;
      reach[t[k]] = std::min(reach[t[k]], kReachShare * altitude);
    }
  std::vector<bool> crease(nv, false);
  for (std::size_t v = 0; v < nv; ++v) {
    const double l = mean_normal[v].norm();
    if (l > 0) mean_normal[v] /= l;
    crease[v] = !(l > 0) || !(area[v] > 0);
  }
  for (std::size_t i = 0; i < nt; ++i)
    for (const std::uint32_t v : mesh.triangles[i])
      if (weight[i] > 0 && normal[i].dot(mean_normal[v]) < kSmoothCos) crease[v] = true;

  const std::size_t chunks = (nt + kChunk - 1) / kChunk;
  threads = unsigned(std::clamp<std::size_t>(chunks, 1, threads));
  std::vector<field::GradientEvaluator> eval;
  for (unsigned t = 0; t < threads; ++t) eval.emplace_back(tape);
  const CancelFlag flag{cancel, "mesh_to_tolerance"};
  TriMesh out = mesh;
  std::vector<double> sag(nt), moved(nv, 0);
  // The second pass takes up what the first left (the sag is not quite quadratic).
  for (int pass = 0; pass < kPasses; ++pass) {
    std::atomic<bool> stop{false};
    parallel_for(
        threads, chunks, stop, flag,
        [&](unsigned t, std::size_t c) {
          const std::size_t end = std::min(nt, (c + 1) * kChunk);
          for (std::size_t i = c * kChunk; i < end; ++i) {
            const Triangle& tri = out.triangles[i];
            const Vec3 &a = out.vertices[tri[0]], &b = out.vertices[tri[1]],
                       &e = out.vertices[tri[2]];
            // The mean over the triangle by the edge-midpoint rule, exact for the quadratic
            // sag of a chord (a lattice of samples would weigh the corners' zeros too much).
            sag[i] = (signed_distance(eval[t], region, (a + b) / 2) +
                      signed_distance(eval[t], region, (b + e) / 2) +
                      signed_distance(eval[t], region, (e + a) / 2)) /
                     3;
          }
        },
        [](std::size_t) {});
    std::vector<double> moment(nv, 0);
    for (std::size_t i = 0; i < nt; ++i)
      for (const std::uint32_t v : out.triangles[i]) moment[v] += weight[i] * sag[i];
    for (std::size_t v = 0; v < nv; ++v) {
      if (crease[v]) continue;
      // A face inside the solid (negative distance) pulls its vertices out along the normal.
      const double to = std::clamp(moved[v] - moment[v] / area[v], -reach[v], reach[v]);
      out.vertices[v] += (to - moved[v]) * mean_normal[v];
      moved[v] = to;
    }
  }
  // A move below any tolerance is noise (|F| / |grad F| of a rotated plane is 1e-15, not 0),
  // and would take a flat face's vertices off their common plane: taken back.
  for (std::size_t v = 0; v < nv; ++v)
    if (std::abs(moved[v]) < kLeastMove) out.vertices[v] = mesh.vertices[v];
  if (as_float) detail::round_to_float(out);

  // Moves that make triangles sharing a corner cross (a fin's two sides, a fan folded by
  // unequal moves) are taken back, with every corner of the pair, until none is left; what
  // is further apart is the caller's whole-mesh check.
  std::vector<std::uint32_t> fan_start(nv + 1, 0), fan(3 * nt);
  for (const Triangle& t : mesh.triangles)
    for (const std::uint32_t v : t) ++fan_start[v + 1];
  for (std::size_t v = 0; v < nv; ++v) fan_start[v + 1] += fan_start[v];
  std::vector<std::uint32_t> fill(fan_start.begin(), fan_start.end() - 1);
  for (std::size_t i = 0; i < nt; ++i)
    for (const std::uint32_t v : mesh.triangles[i]) fan[fill[v]++] = std::uint32_t(i);
  const auto points = [&](const Triangle& t) {
    return TrianglePoints{out.vertices[t[0]], out.vertices[t[1]], out.vertices[t[2]]};
  };
  for (int round = 0; round < kUndoRounds; ++round) {
    std::vector<std::uint32_t> undo;
    for (std::size_t i = 0; i < nt; ++i) {
      const Triangle& t = out.triangles[i];
      for (const std::uint32_t v : t)
        for (std::uint32_t k = fan_start[v]; k < fan_start[v + 1]; ++k) {
          const Triangle& u = out.triangles[fan[k]];
          if (fan[k] <= i || !triangles_intersect(t, points(t), u, points(u))) continue;
          undo.insert(undo.end(), t.begin(), t.end());
          undo.insert(undo.end(), u.begin(), u.end());
        }
    }
    if (undo.empty()) break;
    for (const std::uint32_t v : undo) out.vertices[v] = mesh.vertices[v];
  }
  return out;
}

}  // namespace frep::mesh::detail
