// SPDX-License-Identifier: MIT
// Crease repair (see sharpen_repair.hpp for the contract).
//
// Where the sharpening pass could not fan a crease cell (its QEF point fell in a neighbour
// already fanned with a third cell and no slide along the crease reached back), the mesher's
// chamfer stays: a triangle with corners on both faces, its middle up to half a cell inside.
// Splitting each of its edges that cross the crease at the point where the tangent planes
// around that edge meet puts a vertex on the crease; after both crossing edges are split the
// chamfer is gone, each new triangle lying on one face. A corner cut off by the triangle between
// three such points is split at the point of the three planes. The planes come from samples
// of the edge (or triangle) pushed onto the surface by Newton steps, so each face that the
// samples reach contributes its own plane; the point nearest the edge's midpoint (a QEF solve
// that leaves the directions the planes barely constrain alone) is the crease point nearest
// the edge, or the corner (then Newton steps onto the surface, for a curved face). Around
// that: an edge between two crease vertices is flipped when that is closer, a vertex off the
// surface or just beside a crease moves onto it, and one that would land on a crease vertex
// (a sliver then) is collapsed into it.
//
// Topology: an edge split replaces the two triangles on the edge by four around a new vertex,
// a face split one triangle by three, a flip two by two (only when the new edge is not there
// yet), a collapse only under the link condition (the two ends share exactly the two opposite
// corners); so the mesh stays closed and manifold. Geometry: every changed triangle is well
// shaped, faces the surface's way and is tested against every live triangle near it with the
// exact test validate() uses, as computed and rounded to float. No edit makes its triangles
// further from the surface.
#include "sharpen_repair.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "frep/field/local_gradient_eval.hpp"
#include "parallel_for.hpp"
#include "sharpen_workspace.hpp"
#include "triangle_intersection.hpp"
#include "triangle_samples.hpp"

namespace frep::mesh::detail {
namespace {

using sharpening::as_float;
using sharpening::well_shaped;

// Least altitude of a new triangle, in cells (as the sharpening pass's).
constexpr double kMinHeight = 1e-5;
// A new vertex must lie this close to the surface, as a fraction of the limit.
constexpr double kOnSurface = 0.05;
// Newton steps pushing a sample onto the surface.
constexpr int kNewtonSteps = 3;
// A vertex further from the surface than this fraction of the limit is moved onto it first.
constexpr double kOffVertex = 0.25;
// Lattice the deviation of a triangle is judged on (1/10 of its edges: finer than the
// sixths mesh_to_tolerance() measures on, and holding the fifths and halves).
constexpr int kLattice = 10;
// Samples along an edge for the planes there.
constexpr int kEdgeSamples = 8;

constexpr std::uint32_t kDead = std::numeric_limits<std::uint32_t>::max();

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return std::uint64_t(a) << 32 | b;
}

class Repairer {
 public:
  Repairer(TriMesh& mesh, const std::shared_ptr<const field::Tape>& tape,
           const CreaseRepairOptions& o)
      : m_(mesh),
        eval_(tape, field::LocalGradientEvaluator::cell_for(bounding_box(mesh))),
        o_(o),
        job_{o.cancel, "mesh_to_tolerance"},
        cell_(o.index_cell > 0 ? o.index_cell : o.h) {}

  CreaseRepairStats run(const std::vector<std::uint32_t>& bad) {
    if (bad.empty() || m_.triangles.empty()) return stats_;
    index_around(bad);
    std::vector<std::uint32_t> todo = bad;
    for (int round = 0; round < o_.rounds && !todo.empty(); ++round) {
      std::vector<std::uint32_t> next;
      for (std::size_t i = 0; i < todo.size(); ++i) {
        if ((i & 63) == 0) job_.poll();
        const std::uint32_t t = todo[i];
        if (!alive_[t] || deviation(t) <= o_.limit) continue;
        const std::size_t first_new = m_.triangles.size();
        if (!repair(t)) {
          next.push_back(t);  // its neighbourhood may change this round
          continue;
        }
        for (std::size_t n = first_new; n < m_.triangles.size(); ++n)
          if (alive_[n]) next.push_back(std::uint32_t(n));
      }
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      todo = std::move(next);
    }
    for (std::uint32_t t : todo)
      if (alive_[t] && deviation(t) > o_.limit) ++stats_.left;
    compact();
    return stats_;
  }

 private:
  using Points = TrianglePoints;

  Points points(const Triangle& t) const {
    return {m_.vertices[t[0]], m_.vertices[t[1]], m_.vertices[t[2]]};
  }

  // |F| / |grad F|; +inf where the gradient vanishes.
  double distance(const Vec3& p) {
    const field::ValueGradient vg = eval_.eval(p);
    const double g = vg.gradient.norm();
    const double d = g > 0 ? std::abs(vg.value) / g : (vg.value == 0 ? 0.0 : HUGE_VAL);
    return std::isnan(d) ? HUGE_VAL : d;
  }
  // On the lattice of sixths, as mesh_to_tolerance() measures: between a crease and a
  // curved face the error can peak between the quarters.
  double deviation(const Points& p) {
    double w = 0;
    for_each_triangle_sample(
        p[0], p[1], p[2], [&](const Vec3& q) { w = std::max(w, distance(q)); }, kLattice);
    return w;
  }
  double deviation(std::uint32_t t) { return deviation(points(m_.triangles[t])); }
  double edge_deviation(const Vec3& a, const Vec3& b) {
    double w = 0;
    for (int i = 1; i < kLattice; ++i)
      w = std::max(w, distance(a + (b - a) * (double(i) / kLattice)));
    return w;
  }

  // The unit gradient at p; where forward differentiation gives none (a kink met exactly, as
  // the box's sqrt of a clamped square on its surface), central differences at a small
  // fraction of a cell.
  std::optional<Vec3> normal(const Vec3& p, const field::ValueGradient& vg) {
    Vec3 g = vg.gradient;
    if (!(g.norm() > 1e-12) || !g.allFinite()) {
      const double d = 1e-4 * o_.h;
      for (int i = 0; i < 3; ++i) {
        Vec3 a = p, b = p;
        a[i] += d, b[i] -= d;
        g[i] = eval_.eval(a).value - eval_.eval(b).value;
      }
    }
    const double len = g.norm();
    if (!(len > 0) || !std::isfinite(len)) return std::nullopt;
    return Vec3(g / len);
  }

  // `p` pushed onto the surface by Newton steps, with the unit normal there.
  std::optional<std::pair<Vec3, Vec3>> onto_surface(Vec3 p) {
    for (int s = 0;; ++s) {
      const field::ValueGradient vg = eval_.eval(p);
      if (!std::isfinite(vg.value)) return std::nullopt;
      const auto n = normal(p, vg);
      if (!n) return std::nullopt;
      if (vg.value == 0 || s == kNewtonSteps) return std::pair{p, *n};
      const double g = vg.gradient.allFinite() && vg.gradient.norm() > 1e-12
                           ? vg.gradient.norm()
                           : (n->dot(vg.gradient) > 0 ? n->dot(vg.gradient) : 1.0);
      p -= *n * (vg.value / g);
    }
  }

  // The point nearest `centre` that best fits the tangent planes at `samples` pushed onto the
  // surface; nothing when no sample reaches it or the point is off the surface or too far.
  std::optional<Vec3> feature_point(const std::vector<Vec3>& samples, const Vec3& centre,
                                    double reach, int min_rank = 1, const Vec3* edge_a = nullptr,
                                    const Vec3* edge_b = nullptr) {
    Mat3 ata = Mat3::Zero();
    Vec3 atb = Vec3::Zero();
    int used = 0;
    for (const Vec3& s : samples) {
      const auto pn = onto_surface(s);
      if (!pn || (pn->first - s).norm() > o_.h) continue;
      const auto& [q, n] = *pn;
      ata += n * n.transpose();
      atb += n * n.dot(q - centre);
      ++used;
    }
    if (used < 2) return std::nullopt;
    const Eigen::SelfAdjointEigenSolver<Mat3> es(ata);
    const double top = es.eigenvalues().maxCoeff();
    Vec3 x = centre;
    int rank = 0;
    Vec3 free_dir = Vec3::Zero();
    // Eigenvalues ascend: along an edge the least constrained direction stays free (a
    // curved crease's spread of normals is no corner).
    for (int i = 0; i < 3; ++i) {
      const double lambda = es.eigenvalues()(i);
      const Vec3 e = es.eigenvectors().col(i);
      if (lambda > 0.01 * top && !(edge_a && i == 0)) {
        x += e * (e.dot(atb) / lambda);
        ++rank;
      } else {
        free_dir = e;
      }
    }
    if (rank < min_rank) return std::nullopt;
    if (rank == 2 && edge_a) {
      // On a crease, the point of it right over the edge (the closest point of the crease
      // line to the edge's line), not the one nearest the midpoint: an edge oblique to the
      // crease would put that one beside its triangles and fold them.
      const Vec3 e = *edge_b - *edge_a, w = x - *edge_a;
      const double ee = e.dot(e), ed = e.dot(free_dir), dd = free_dir.dot(free_dir);
      const double den = ee * dd - ed * ed;
      if (den > 1e-12 * ee * dd) {
        const double t = std::clamp((dd * e.dot(w) - ed * free_dir.dot(w)) / den, 0.05, 0.95);
        // The crease point nearest the edge point at t.
        const Vec3 q = *edge_a + t * e;
        x += free_dir * (free_dir.dot(q - x) / dd);
      }
    }
    if (!x.allFinite()) return std::nullopt;
    // Tangent planes of a curved face meet off it (outside a convex rim by about the sagitta
    // of the samples' spread): Newton steps bring the point onto the surface, along the
    // crease's normal where the face that is further dominates.
    if (distance(x) > kOnSurface * o_.limit) {
      const auto on = onto_surface(x);
      if (!on) return std::nullopt;
      x = on->first;
    }
    if ((x - centre).norm() > reach || distance(x) > kOnSurface * o_.limit) return std::nullopt;
    return x;
  }

  bool repair(std::uint32_t t) {
    const Triangle tri = m_.triangles[t];
    // A corner off the surface (a sharpening apex within its own bound, coarser than the
    // tolerance) moves onto it first: no split can bring its triangles closer than it is.
    for (int c = 0; c < 3; ++c)
      if (distance(m_.vertices[tri[c]]) > kOffVertex * o_.limit && move_vertex(t, tri[c], 1))
        return true;
    // The worst edge first: a chamfer's crossing edges are worse than its inner points.
    std::array<std::pair<double, int>, 3> edges;
    for (int e = 0; e < 3; ++e)
      edges[e] = {edge_deviation(m_.vertices[tri[e]], m_.vertices[tri[(e + 1) % 3]]), e};
    std::sort(edges.begin(), edges.end(), std::greater<>());
    for (const auto& [dev, e] : edges) {
      if (dev <= o_.limit) break;
      if (flip_edge(t, tri[e], tri[(e + 1) % 3]) || split_edge(t, tri[e], tri[(e + 1) % 3]))
        return true;
    }
    if (split_face(t, 3)) return true;
    // An edge within the limit on one face, beside a curved crease the triangle strays from
    // inside (the chord of a rim): split at the crease over it.
    for (const auto& [dev, e] : edges)
      if (dev <= o_.limit && split_edge(t, tri[e], tri[(e + 1) % 3], true)) return true;
    // A corner next to the crease makes splits slivers: it moves onto the crease instead.
    for (int c = 0; c < 3; ++c)
      if (move_vertex(t, tri[c], 2)) return true;
    // A corner that would land on a crease vertex (a sliver then) joins it.
    for (int c = 0; c < 3; ++c)
      if (collapse_vertex(t, tri[c], false)) return true;
    // Or two vertices next to a corner of it join first (crease vertices a sliver apart, which
    // the corner cannot join without a degenerate triangle): no worse is enough then.
    for (int c = 0; c < 3; ++c) {
      const std::vector<std::uint32_t> around = ring(t, tri[c]);
      for (std::uint32_t w : neighbours(around, tri[c])) {
        if ((m_.vertices[w] - m_.vertices[tri[c]]).norm() > 0.25 * o_.h) continue;
        const auto it = owner_.find(edge_key(tri[c], w));
        if (it != owner_.end() && alive_[it->second] && collapse_vertex(it->second, w, true))
          return true;
      }
    }
    // Last, a split at the crease point nearest its middle: a triangle from a curved crease
    // to a face whose error peaks inside, between crease and face.
    return split_face(t, 2);
  }

  // The other corners of the triangles `around` a vertex v, sorted.
  std::vector<std::uint32_t> neighbours(const std::vector<std::uint32_t>& around,
                                        std::uint32_t v) const {
    std::vector<std::uint32_t> out;
    for (std::uint32_t f : around)
      for (std::uint32_t w : m_.triangles[f])
        if (w != v) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // Collapses vertex v of triangle t onto a near neighbour when that brings its triangles
  // closer to the surface; the edge's two triangles vanish, the others take the neighbour.
  bool collapse_vertex(std::uint32_t t, std::uint32_t v, bool no_worse) {
    const std::vector<std::uint32_t> around = ring(t, v);
    if (around.size() < 3) return false;
    const std::vector<std::uint32_t> near_v = neighbours(around, v);
    double before = 0;
    for (std::uint32_t f : around) before = std::max(before, deviation(f));
    std::vector<std::pair<double, std::uint32_t>> order;
    for (std::uint32_t w : near_v) {
      const double d = (m_.vertices[w] - m_.vertices[v]).norm();
      if (d < 0.25 * o_.h) order.push_back({d, w});
    }
    std::sort(order.begin(), order.end());
    for (const auto& [dist, w] : order) {
      // The edge's triangles, and the link condition: v and w share exactly their two
      // third corners, else the collapse would pinch the surface.
      const auto vw = owner_.find(edge_key(v, w)), wv = owner_.find(edge_key(w, v));
      if (vw == owner_.end() || wv == owner_.end()) continue;
      const std::vector<std::uint32_t> around_w = ring(vw->second, w);
      if (around_w.size() < 3) continue;
      const std::vector<std::uint32_t> near_w = neighbours(around_w, w);
      std::vector<std::uint32_t> common;
      std::set_intersection(near_v.begin(), near_v.end(), near_w.begin(), near_w.end(),
                            std::back_inserter(common));
      if (common.size() != 2) continue;
      std::vector<Triangle> changed;
      std::vector<Points> corners;
      std::vector<std::uint32_t> from;
      bool ok = true;
      double after = 0;
      for (std::uint32_t f : around) {
        if (f == vw->second || f == wv->second) continue;
        Triangle tri = m_.triangles[f];
        for (std::uint32_t& c : tri)
          if (c == v) c = w;
        const Points p = points(tri);
        const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
        const auto at = onto_surface((p[0] + p[1] + p[2]) / 3);
        ok = well_shaped(p, kMinHeight * o_.h) && at && n.dot(at->second) > 0.01 * n.norm() &&
             inside_index(p);
        if (!ok) break;
        after = std::max(after, deviation(p));
        changed.push_back(tri);
        corners.push_back(p);
        from.push_back(f);
      }
      if (!ok || !(after < before || (no_worse && after <= before)) ||
          !fits(changed, corners, around))
        continue;
      for (std::uint32_t f : around) kill(f);
      for (const Triangle& f : changed) add(f);
      ++stats_.collapses;
      return true;
    }
    return false;
  }

  // The triangles around vertex v, starting at t, in order; empty when the ring is not closed
  // among the indexed triangles.
  std::vector<std::uint32_t> ring(std::uint32_t t, std::uint32_t v) const {
    std::vector<std::uint32_t> out;
    std::uint32_t at = t;
    for (int step = 0; step < 64; ++step) {
      out.push_back(at);
      const Triangle& tri = m_.triangles[at];
      int k = 0;
      while (k < 3 && tri[k] != v) ++k;
      if (k == 3) return {};
      // The triangle across the edge from v to its next corner holds v -> that corner reversed.
      const auto it = owner_.find(edge_key(tri[(k + 1) % 3], v));
      if (it == owner_.end() || !alive_[it->second]) return {};
      at = it->second;
      if (at == t) return out;
    }
    return {};
  }

  // Moves vertex v of triangle t onto the feature its triangles' planes meet in (at least
  // `min_rank` planes: 1 is onto the surface, 2 onto a crease), by at most a quarter of a cell.
  bool move_vertex(std::uint32_t t, std::uint32_t v, int min_rank) {
    const std::vector<std::uint32_t> around = ring(t, v);
    if (around.size() < 3) return false;
    const Vec3 was = m_.vertices[v];
    std::vector<Vec3> samples{was};
    for (std::uint32_t f : around) {
      const Points p = points(m_.triangles[f]);
      const Vec3 mid = (p[0] + p[1] + p[2]) / 3;
      samples.push_back(was + (mid - was) * 0.5);
    }
    const auto x = feature_point(samples, was, 0.25 * o_.h, min_rank);
    if (!x || (*x - was).norm() < 1e-9 * o_.h) return false;
    double before = 0;
    for (std::uint32_t f : around) before = std::max(before, deviation(f));
    m_.vertices[v] = *x;
    bool ok = true;
    double after = 0;
    std::vector<Triangle> changed;
    std::vector<Points> corners;
    for (std::uint32_t f : around) {
      const Points p = points(m_.triangles[f]);
      const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
      const auto at = onto_surface((p[0] + p[1] + p[2]) / 3);
      ok = ok && well_shaped(p, kMinHeight * o_.h) && at && n.dot(at->second) > 0.01 * n.norm() &&
           inside_index(p);
      if (!ok) break;
      after = std::max(after, deviation(p));
      changed.push_back(m_.triangles[f]);
      corners.push_back(p);
    }
    if (ok && after < before && fits(changed, corners, around)) {
      for (std::uint32_t f : around) reindex(f);
      ++stats_.vertex_moves;
      return true;
    }
    m_.vertices[v] = was;
    return false;
  }

  // Flips edge a -> b of triangle t when the two new triangles are closer to the surface than
  // the old ones (a chamfer between vertices already on the crease).
  bool flip_edge(std::uint32_t t, std::uint32_t a, std::uint32_t b) {
    const auto twin_it = owner_.find(edge_key(b, a));
    if (twin_it == owner_.end() || !alive_[twin_it->second]) return false;
    const std::uint32_t u = twin_it->second;
    const std::uint32_t c = third(m_.triangles[t], a, b), d = third(m_.triangles[u], b, a);
    if (c == kDead || d == kDead || c == d) return false;
    // The new edge must not exist already (the mesh would stop being manifold).
    if (owner_.count(edge_key(c, d)) || owner_.count(edge_key(d, c))) return false;
    const std::vector<Triangle> fresh{{a, d, c}, {d, b, c}};
    const std::vector<std::uint32_t> from{t, u};
    std::vector<Points> corners;
    double before = std::max(deviation(t), deviation(u)), after = 0;
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      const Points p = points(fresh[i]);
      const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
      const auto at = onto_surface((p[0] + p[1] + p[2]) / 3);
      if (!well_shaped(p, kMinHeight * o_.h) || !at || !(n.dot(at->second) > 0.01 * n.norm()))
        return false;
      after = std::max(after, deviation(p));
      corners.push_back(p);
    }
    if (!(after < before) || !fits(fresh, corners, from)) return false;
    kill(t);
    kill(u);
    for (const Triangle& f : fresh) add(f);
    ++stats_.flips;
    return true;
  }

  // Splits edge a -> b of triangle t (and its twin) at the crease point nearest it; `wide`
  // takes the planes a little into both triangles too (an edge lying on one face of a crease).
  bool split_edge(std::uint32_t t, std::uint32_t a, std::uint32_t b, bool wide = false) {
    const auto twin_it = owner_.find(edge_key(b, a));
    if (twin_it == owner_.end() || !alive_[twin_it->second]) return false;
    const std::uint32_t u = twin_it->second;
    const std::uint32_t c = third(m_.triangles[t], a, b), d = third(m_.triangles[u], b, a);
    if (c == kDead || d == kDead) return false;
    const Vec3 &pa = m_.vertices[a], &pb = m_.vertices[b];
    std::vector<Vec3> samples;
    for (int i = 0; i < kEdgeSamples; ++i) {
      const Vec3 s = pa + (pb - pa) * ((i + 0.5) / kEdgeSamples);
      samples.push_back(s);
      if (wide) {
        samples.push_back(s + (m_.vertices[c] - s) * 0.1);
        samples.push_back(s + (m_.vertices[d] - s) * 0.1);
      }
    }
    const double len = (pb - pa).norm();
    const auto x = feature_point(samples, (pa + pb) / 2, std::min(len, o_.h), 1, &pa, &pb);
    if (!x) return false;
    const auto p = std::uint32_t(m_.vertices.size());
    const std::vector<Triangle> fresh{{a, p, c}, {p, b, c}, {b, p, d}, {p, a, d}};
    const std::vector<std::uint32_t> from{t, t, u, u};
    if (!try_edit(*x, fresh, from)) return false;
    ++stats_.edge_splits;
    return true;
  }

  // Splits triangle t at the feature point of its samples (a corner it cuts off).
  bool split_face(std::uint32_t t, int min_rank) {
    const Triangle tri = m_.triangles[t];
    const Points q = points(tri);
    std::vector<Vec3> samples;
    for_each_triangle_sample(q[0], q[1], q[2], [&](const Vec3& s) { samples.push_back(s); });
    const double longest =
        std::max({(q[1] - q[0]).norm(), (q[2] - q[1]).norm(), (q[0] - q[2]).norm()});
    const auto x =
        feature_point(samples, (q[0] + q[1] + q[2]) / 3, std::min(longest, o_.h), min_rank);
    if (!x) return false;
    const auto p = std::uint32_t(m_.vertices.size());
    const std::vector<Triangle> fresh{
        {tri[0], tri[1], p}, {tri[1], tri[2], p}, {tri[2], tri[0], p}};
    if (!try_edit(*x, fresh, {t, t, t})) return false;
    ++stats_.face_splits;
    return true;
  }

  static std::uint32_t third(const Triangle& t, std::uint32_t a, std::uint32_t b) {
    for (int e = 0; e < 3; ++e)
      if (t[e] == a && t[(e + 1) % 3] == b) return t[(e + 2) % 3];
    return kDead;
  }

  // Adds vertex x (as index vertices.size()) and `fresh` in place of the triangles `from`
  // (fresh[i] replaces from[i]) when every check passes.
  bool try_edit(const Vec3& x, const std::vector<Triangle>& fresh,
                const std::vector<std::uint32_t>& from) {
    m_.vertices.push_back(x);
    std::vector<Points> corners;
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      const Points p = points(fresh[i]);
      // Facing the surface's way where it is nearest the triangle's middle: a triangle lying on
      // a face has that face's normal, a chamfer one between its faces'.
      const auto at = onto_surface((p[0] + p[1] + p[2]) / 3);
      const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
      const Points old = points(m_.triangles[from[i]]);
      const Vec3 n_old = (old[1] - old[0]).cross(old[2] - old[0]).normalized();
      const bool facing =
          (at && n.dot(at->second) > 0.01 * n.norm()) || n.dot(n_old) > 0.01 * n.norm();
      if (!well_shaped(p, kMinHeight * o_.h) || !facing || !inside_index(p)) {
        m_.vertices.pop_back();
        return false;
      }
      corners.push_back(p);
    }
    // No further from the surface than before: a chamfer's first split may leave its worst
    // point on the other crossing edge, which the second split mends.
    double before = 0, after = 0;
    for (std::uint32_t f : from) before = std::max(before, deviation(f));
    for (const Points& p : corners) after = std::max(after, deviation(p));
    if (!(after <= before) || !fits(fresh, corners, from)) {
      m_.vertices.pop_back();
      return false;
    }
    for (std::uint32_t f : from) kill(f);
    for (const Triangle& f : fresh) add(f);
    return true;
  }

  // True when none of `fresh` meets a live indexed triangle other than `replaced`, or another
  // of `fresh`, as computed or rounded to float.
  bool fits(const std::vector<Triangle>& fresh, const std::vector<Points>& corners,
            const std::vector<std::uint32_t>& replaced) {
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      const Box3 exact = box_of(corners[k]);
      const double reach = exact.lo.cwiseAbs().cwiseMax(exact.hi.cwiseAbs()).maxCoeff();
      const Box3 box = exact.expanded(reach * 0x1p-23);
      std::vector<std::uint32_t> near;
      for_cells(box, [&](std::uint64_t cell) {
        const auto it = grid_.find(cell);
        if (it != grid_.end()) near.insert(near.end(), it->second.begin(), it->second.end());
      });
      std::sort(near.begin(), near.end());
      near.erase(std::unique(near.begin(), near.end()), near.end());
      for (std::uint32_t t : near) {
        if (!alive_[t] || std::find(replaced.begin(), replaced.end(), t) != replaced.end())
          continue;
        const Points q = points(m_.triangles[t]);
        const Box3 other = box_of(q);
        if ((other.lo.array() > box.hi.array()).any() || (other.hi.array() < box.lo.array()).any())
          continue;
        if (meet(fresh[k], corners[k], m_.triangles[t], q)) return false;
      }
      for (std::size_t j = k + 1; j < fresh.size(); ++j)
        if (meet(fresh[k], corners[k], fresh[j], corners[j])) return false;
    }
    return true;
  }
  static bool meet(const Triangle& s, const Points& ps, const Triangle& t, const Points& pt) {
    return triangles_intersect(s, ps, t, pt) ||
           triangles_intersect(s, as_float(ps), t, as_float(pt));
  }
  static Box3 box_of(const Points& p) {
    return {p[0].cwiseMin(p[1]).cwiseMin(p[2]), p[0].cwiseMax(p[1]).cwiseMax(p[2])};
  }

  // Cells of the index: side h from the mesh's lowest corner, 21 bits per axis.
  std::array<std::int64_t, 3> cell_of(const Vec3& p) const {
    const Vec3 q = (p - origin_) / cell_;
    std::array<std::int64_t, 3> c;
    for (int i = 0; i < 3; ++i) c[i] = std::int64_t(std::clamp(std::floor(q[i]), 0.0, 2097151.0));
    return c;
  }
  static std::uint64_t pack(std::int64_t i, std::int64_t j, std::int64_t k) {
    return std::uint64_t(i) | std::uint64_t(j) << 21 | std::uint64_t(k) << 42;
  }
  template <class F>
  void for_cells(const Box3& b, F f) const {
    const auto lo = cell_of(b.lo), hi = cell_of(b.hi);
    for (auto k = lo[2]; k <= hi[2]; ++k)
      for (auto j = lo[1]; j <= hi[1]; ++j)
        for (auto i = lo[0]; i <= hi[0]; ++i) f(pack(i, j, k));
  }
  // Edits stay within the active cells, where every triangle is indexed.
  bool inside_index(const Points& p) const {
    bool in = true;
    for_cells(box_of(p).expanded(1e-6 * cell_),
              [&](std::uint64_t c) { in = in && active_.count(c); });
    return in;
  }

  // Indexes every triangle that meets the cells within two of a bad triangle: by cell for the
  // overlap checks and by directed edge for the twins.
  void index_around(const std::vector<std::uint32_t>& bad) {
    Box3 all = Box3::empty();
    for (const Vec3& v : m_.vertices) all = all.united({v, v});
    origin_ = all.lo - Vec3::Constant(3 * cell_);
    for (std::uint32_t t : bad)
      for_cells(box_of(points(m_.triangles[t])).expanded(2 * cell_),
                [&](std::uint64_t c) { active_.insert(c); });
    alive_.assign(m_.triangles.size(), true);
    for (std::size_t t = 0; t < m_.triangles.size(); ++t) {
      const Box3 b = box_of(points(m_.triangles[t]));
      bool near = false;
      for_cells(b, [&](std::uint64_t c) { near = near || active_.count(c); });
      if (near) index(std::uint32_t(t));
    }
  }
  void index(std::uint32_t t) {
    const Triangle& tri = m_.triangles[t];
    for (int e = 0; e < 3; ++e) owner_[edge_key(tri[e], tri[(e + 1) % 3])] = t;
    for_cells(box_of(points(tri)), [&](std::uint64_t c) { grid_[c].push_back(t); });
  }
  // Registers t again after its corners moved (its box may reach new cells).
  void reindex(std::uint32_t t) {
    for_cells(box_of(points(m_.triangles[t])), [&](std::uint64_t c) {
      std::vector<std::uint32_t>& list = grid_[c];
      if (std::find(list.begin(), list.end(), t) == list.end()) list.push_back(t);
    });
  }
  void kill(std::uint32_t t) {
    alive_[t] = false;
    const Triangle& tri = m_.triangles[t];
    for (int e = 0; e < 3; ++e) {
      const auto it = owner_.find(edge_key(tri[e], tri[(e + 1) % 3]));
      if (it != owner_.end() && it->second == t) owner_.erase(it);
    }
  }
  void add(const Triangle& t) {
    const auto id = std::uint32_t(m_.triangles.size());
    m_.triangles.push_back(t);
    alive_.push_back(true);
    index(id);
  }
  // Drops dead triangles, and the vertices collapses left unused (the others keep their order).
  void compact() {
    std::size_t out = 0;
    for (std::size_t t = 0; t < m_.triangles.size(); ++t)
      if (alive_[t]) m_.triangles[out++] = m_.triangles[t];
    m_.triangles.resize(out);
    if (stats_.collapses == 0) return;
    std::vector<std::uint32_t> remap(m_.vertices.size(), kDead);
    for (const Triangle& t : m_.triangles)
      for (std::uint32_t v : t) remap[v] = 0;
    std::uint32_t next = 0;
    for (std::size_t v = 0; v < m_.vertices.size(); ++v) {
      if (remap[v] == kDead) continue;
      m_.vertices[next] = m_.vertices[v];
      remap[v] = next++;
    }
    m_.vertices.resize(next);
    for (Triangle& t : m_.triangles)
      for (std::uint32_t& v : t) v = remap[v];
  }

  TriMesh& m_;
  field::LocalGradientEvaluator eval_;
  const CreaseRepairOptions& o_;
  const CancelFlag job_;
  CreaseRepairStats stats_;
  const double cell_;  // side of the index's cells
  Vec3 origin_ = Vec3::Zero();
  std::vector<bool> alive_;
  std::unordered_set<std::uint64_t> active_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid_;
  std::unordered_map<std::uint64_t, std::uint32_t> owner_;
};

}  // namespace

CreaseRepairStats repair_creases(TriMesh& mesh, const std::vector<std::uint32_t>& bad,
                                 const std::shared_ptr<const field::Tape>& tape,
                                 const CreaseRepairOptions& options) {
  return Repairer(mesh, tape, options).run(bad);
}

}  // namespace frep::mesh::detail
