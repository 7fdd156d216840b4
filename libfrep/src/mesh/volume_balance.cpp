// SPDX-License-Identifier: MIT
#include "volume_balance.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include <Eigen/Eigenvalues>

#include "float_rounding.hpp"
#include "frep/field/local_gradient_eval.hpp"
#include "parallel_for.hpp"
#include "triangle_intersection.hpp"
#include "triangle_samples.hpp"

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
// Lattice (1/n of the edges) of the points whose distance bounds a face's vertices' moves: the
// tolerance mesher's output measure.
constexpr int kBoundLattice = 10;
// A direction a crease vertex's faces constrain less than this share of the most constrained one
// is left alone (an ill-posed fit there would slide the vertex along the crease).
constexpr double kConstrainedShare = 0.2;
// Share of the altitude over its opposite edge a crease vertex may move towards that edge.
constexpr double kCreaseReachShare = 0.5;
// A face whose points are all this close to the surface lies on it (mm): a flat face of a
// plane, rounded to float (1e-7 of its coordinates).
constexpr double kExactFace = 1e-5;
// A sample whose field gradient is further than this (cosine) from its face's normal measures
// another surface than the face's (a cap, next to a cylinder's chord).
constexpr double kSameSurface = 0.5;
// Steps of the march along a face's normal, and bisections of the step that crosses.
constexpr int kMarchSteps = 8;
constexpr int kBisections = 20;
// Smallest move made, mm.
constexpr double kLeastMove = 1e-8;

// Signed first-order distance to the surface (negative inside); 0 for a point nearer a face of
// `region` than the surface (a cap, which is flat and exact) or where the field has no gradient.
double signed_distance(field::LocalGradientEvaluator& eval, const Box3& region, const Vec3& p) {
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

// A crease vertex's move: free only across its faces that are not exact (off the surface
// somewhere), in the directions its exact flat faces leave (a washer's rim slides along its
// top face, out across the chords of its cylinder), the least-squares fit of those faces'
// sags there. A polygon inscribed in a circular edge otherwise takes a washer's volume down by
// two thirds of its sag times the wall; directions the faces hardly constrain are left alone.
Vec3 crease_move(std::span<const std::uint32_t> faces, const std::vector<Vec3>& normal,
                 const std::vector<double>& weight, const std::vector<double>& sag,
                 const std::vector<double>& lo, const std::vector<double>& hi) {
  Mat3 exact = Mat3::Zero(), fit = Mat3::Zero();
  Vec3 rhs = Vec3::Zero();
  for (const std::uint32_t i : faces) {
    if (!(weight[i] > 0)) continue;
    const Vec3& n = normal[i];
    if (hi[i] - lo[i] < kExactFace) {
      exact += n * n.transpose();
    } else {
      fit += weight[i] * n * n.transpose();
      rhs -= weight[i] * sag[i] * n;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> fixed(exact);
  const double fixed_scale = std::max(1.0, fixed.eigenvalues().maxCoeff());
  Eigen::Matrix<double, 3, Eigen::Dynamic> free(3, 0);
  for (int k = 0; k < 3; ++k)
    if (fixed.eigenvalues()[k] < 1e-6 * fixed_scale) {
      free.conservativeResize(3, free.cols() + 1);
      free.col(free.cols() - 1) = fixed.eigenvectors().col(k);
    }
  if (free.cols() == 0) return Vec3::Zero();
  const Eigen::MatrixXd m = free.transpose() * fit * free;
  const Eigen::VectorXd r = free.transpose() * rhs;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solve(m);
  const double top = solve.eigenvalues().maxCoeff();
  if (!(top > 0)) return Vec3::Zero();
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m.rows());
  for (int k = 0; k < m.rows(); ++k)
    if (solve.eigenvalues()[k] > kConstrainedShare * top)
      y += solve.eigenvectors().col(k) *
           (solve.eigenvectors().col(k).dot(r) / solve.eigenvalues()[k]);
  return free * y;
}

// The signed distance from `p`, a point of a face with unit normal `n`, to the surface that face
// stands for, along `n` within `reach`. Where the field's gradient turns from `n` the nearest
// surface is another one: the midpoint of a cylinder's chord on its cap lies on the cap (F = 0)
// while it sags inside the cylinder, which only a march along the normal to where F changes
// sign finds. Else, or when that finds no change, the first-order distance.
double face_distance(field::LocalGradientEvaluator& eval, const Box3& region, const Vec3& p,
                     const Vec3& n, double reach) {
  const field::ValueGradient vg = eval.eval(p);
  const double g = vg.gradient.norm();
  if (!(g > 0) || !std::isfinite(vg.value) || std::abs(vg.gradient.dot(n)) >= kSameSurface * g)
    return signed_distance(eval, region, p);
  // Inside or on the surface: out along n to where F > 0; outside: in to where F <= 0.
  const bool inside = vg.value <= 0;
  const Vec3 dir = inside ? n : Vec3(-n);
  const auto crossed = [&](double u) { return (eval.eval(p + u * dir).value > 0) == inside; };
  double a = 0, b = 0;
  for (int k = 1; k <= kMarchSteps; ++k) {
    const double u = reach * k / kMarchSteps;
    if (crossed(u)) {
      b = u;
      break;
    }
    a = u;
  }
  if (b == 0) return signed_distance(eval, region, p);
  for (int k = 0; k < kBisections; ++k) {
    const double m = (a + b) / 2;
    (crossed(m) ? b : a) = m;
  }
  const double u = (a + b) / 2;
  return inside ? -u : u;
}

}  // namespace

TriMesh balance_volume(const TriMesh& mesh, const std::shared_ptr<const field::Tape>& tape,
                       const Box3& region, double limit, unsigned threads,
                       const std::atomic<bool>* cancel, bool as_float) {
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
  std::vector<field::LocalGradientEvaluator> eval;
  const double cell = field::LocalGradientEvaluator::cell_for(bounding_box(mesh));
  for (unsigned t = 0; t < threads; ++t) eval.emplace_back(tape, cell);
  const CancelFlag flag{cancel, "mesh_to_tolerance"};
  // The triangles around each vertex.
  std::vector<std::uint32_t> fan_start(nv + 1, 0), fan(3 * nt);
  for (const Triangle& t : mesh.triangles)
    for (const std::uint32_t v : t) ++fan_start[v + 1];
  for (std::size_t v = 0; v < nv; ++v) fan_start[v + 1] += fan_start[v];
  std::vector<std::uint32_t> fill(fan_start.begin(), fan_start.end() - 1);
  for (std::size_t i = 0; i < nt; ++i)
    for (const std::uint32_t v : mesh.triangles[i]) fan[fill[v]++] = std::uint32_t(i);
  TriMesh out = mesh;
  std::vector<double> sag(nt), moved(nv, 0);
  std::vector<Vec3> shifted(nv, Vec3::Zero());  // crease vertices' moves
  // Each face's furthest points inside (lo, < 0) and outside (hi) of the input, which bound
  // how far its vertices may move in (by limit + lo) and out (by limit - hi).
  std::vector<double> lo(nt, 0), hi(nt, 0), room_in(nv), room_out(nv);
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
            const Vec3& n = normal[i];
            const double ab = face_distance(eval[t], region, (a + b) / 2, n, limit),
                         be = face_distance(eval[t], region, (b + e) / 2, n, limit),
                         ea = face_distance(eval[t], region, (e + a) / 2, n, limit);
            sag[i] = (ab + be + ea) / 3;
            if (pass == 0) {
              // On the lattice the caller's measure uses: a coarser one misses the peaks.
              lo[i] = hi[i] = 0;
              for_each_triangle_sample(
                  a, b, e,
                  [&](const Vec3& p) {
                    const double s = signed_distance(eval[t], region, p);
                    lo[i] = std::min(lo[i], s);
                    hi[i] = std::max(hi[i], s);
                  },
                  kBoundLattice);
            }
          }
        },
        [](std::size_t) {});
    if (pass == 0) {
      for (std::size_t v = 0; v < nv; ++v) room_in[v] = room_out[v] = reach[v];
      for (std::size_t i = 0; i < nt; ++i)
        for (const std::uint32_t v : out.triangles[i]) {
          room_in[v] = std::min(room_in[v], std::max(0.0, limit + lo[i]));
          room_out[v] = std::min(room_out[v], std::max(0.0, limit - hi[i]));
        }
    }
    std::vector<double> moment(nv, 0);
    for (std::size_t i = 0; i < nt; ++i)
      for (const std::uint32_t v : out.triangles[i]) moment[v] += weight[i] * sag[i];
    for (std::size_t v = 0; v < nv; ++v) {
      if (crease[v]) continue;
      // A face inside the solid (negative distance) pulls its vertices out along the normal.
      const double to = std::clamp(moved[v] - moment[v] / area[v], -room_in[v], room_out[v]);
      out.vertices[v] += (to - moved[v]) * mean_normal[v];
      moved[v] = to;
    }
    for (std::size_t v = 0; v < nv; ++v) {
      if (!crease[v]) continue;
      const std::span<const std::uint32_t> around(fan.data() + fan_start[v],
                                                  fan.data() + fan_start[v + 1]);
      const Vec3 to = shifted[v] + crease_move(around, normal, weight, sag, lo, hi);
      // Scaled back until every face of its own stays within `limit`, and the vertex off the
      // opposite edge of each by at least half its altitude: moves away from an edge are free
      // (the ears of a polygon inscribed in a circle, whose altitude is the sag, grow).
      double share = 1.0;
      for (const std::uint32_t i : around) {
        const Triangle& t = mesh.triangles[i];
        const int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
        const Vec3 &p = mesh.vertices[v], &q = mesh.vertices[t[(k + 1) % 3]],
                   &r = mesh.vertices[t[(k + 2) % 3]];
        const Vec3 edge = (r - q).normalized();
        const Vec3 foot = q + edge * edge.dot(p - q);  // nearest point of the opposite line
        const double altitude = (foot - p).norm();
        if (!(altitude > 0)) continue;
        const double approach = to.dot((foot - p) / altitude);
        if (approach * share > kCreaseReachShare * altitude)
          share = kCreaseReachShare * altitude / approach;
        const double along = normal[i].dot(to);
        if (along > 0 && along * share > limit - hi[i])
          share = std::max(0.0, limit - hi[i]) / along;
        if (along < 0 && -along * share > limit + lo[i])
          share = std::max(0.0, limit + lo[i]) / -along;
      }
      out.vertices[v] += share * to - shifted[v];
      shifted[v] = share * to;
    }
  }
  // A move below any tolerance is noise (|F| / |grad F| of a rotated plane is 1e-15, not 0),
  // and would take a flat face's vertices off their common plane: taken back.
  for (std::size_t v = 0; v < nv; ++v)
    if (std::abs(moved[v]) < kLeastMove && shifted[v].norm() < kLeastMove)
      out.vertices[v] = mesh.vertices[v];
  if (as_float) detail::round_to_float(out);

  // Moves that make triangles sharing a corner cross (a fin's two sides, a fan folded by
  // unequal moves) are taken back, with every corner of the pair, until none is left; what
  // is further apart is the caller's whole-mesh check.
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
