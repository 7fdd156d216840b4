// SPDX-License-Identifier: MIT
// Contact of two solids: mesh both near each other, pick the closest (or deepest) vertex pairs,
// refine them on the exact fields by alternating closest-point projections.
#include "frep/mesh/contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <vector>

#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "frep/field/gradient_eval.hpp"
#include "frep/field/point_eval.hpp"
#include "frep/field/tape.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/mesh/tolerance.hpp"

namespace frep::mesh {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Closest points on the zero set of one field.
class Surface {
 public:
  Surface(const model::Shape& s, double scale)
      : tape_(field::compile(s)), grad_(tape_), point_(tape_), eps_(1e-10 * scale) {}

  double value(const Vec3& p) { return point_.eval(p); }

  // Newton steps along the gradient onto F = 0.
  Vec3 project(Vec3 q) {
    for (int i = 0; i < 40; ++i) {
      const field::ValueGradient vg = grad_.eval(q);
      const double g2 = vg.gradient.squaredNorm();
      if (!(g2 > 1e-30)) break;
      const Vec3 step = vg.value / g2 * vg.gradient;
      q -= step;
      if (step.norm() < eps_) break;
    }
    return q;
  }

  // The foot of `p` on the surface, searched from `start`: project, slide tangentially towards
  // p, repeat until p - q is along the normal. A slide is halved until it brings q closer to p
  // (a full one overshoots on a convex surface), and capped at `limit`.
  Vec3 foot(const Vec3& p, const Vec3& start, double limit) {
    Vec3 q = project(start);
    double current = (p - q).norm();
    for (int i = 0; i < 200; ++i) {
      const Vec3 n = normal(q);
      const Vec3 d = p - q;
      Vec3 t = d - d.dot(n) * n;
      const double tn = t.norm();
      if (tn < eps_) break;
      if (tn > limit) t *= limit / tn;
      bool moved = false;
      for (int k = 0; k < 40 && !moved; ++k, t *= 0.5) {
        const Vec3 c = project(q + t);
        const double dc = (p - c).norm();
        if (dc < current) q = c, current = dc, moved = true;
      }
      if (!moved) break;
    }
    return q;
  }

  Vec3 normal(const Vec3& q) {
    const Vec3 g = grad_.eval(q).gradient;
    const double n = g.norm();
    return n > 0 ? Vec3(g / n) : Vec3::UnitZ();
  }

  // Distance of q from the surface, to first order.
  double residual(const Vec3& q) {
    const field::ValueGradient vg = grad_.eval(q);
    const double n = vg.gradient.norm();
    return n > 0 ? std::abs(vg.value) / n : std::abs(vg.value);
  }

 private:
  std::shared_ptr<const field::Tape> tape_;
  field::GradientEvaluator grad_;
  field::PointEvaluator point_;
  double eps_;
};

// A k-d tree over the vertices of a mesh, for nearest-vertex queries.
class VertexTree {
 public:
  explicit VertexTree(const std::vector<Vec3>& v) : v_(v), index_(v.size()) {
    for (std::size_t i = 0; i < v.size(); ++i) index_[i] = i;
    build(0, index_.size(), 0);
  }

  // Index of the vertex nearest to p and its distance; distance inf when none is closer than
  // `limit` (which prunes the search).
  std::pair<std::size_t, double> nearest(const Vec3& p, double limit = kInf) const {
    std::size_t best = 0;
    double best_d2 = limit * limit;
    search(p, 0, index_.size(), 0, best, best_d2);
    if (best_d2 == limit * limit) return {0, kInf};
    return {best, std::sqrt(best_d2)};
  }

 private:
  // The median of [lo, hi) along `axis` goes to the middle; both halves recursively.
  void build(std::size_t lo, std::size_t hi, int axis) {
    if (hi - lo <= 8) return;
    const std::size_t mid = lo + (hi - lo) / 2;
    std::nth_element(index_.begin() + long(lo), index_.begin() + long(mid),
                     index_.begin() + long(hi),
                     [&](std::size_t a, std::size_t b) { return v_[a][axis] < v_[b][axis]; });
    build(lo, mid, (axis + 1) % 3);
    build(mid + 1, hi, (axis + 1) % 3);
  }

  void search(const Vec3& p, std::size_t lo, std::size_t hi, int axis, std::size_t& best,
              double& best_d2) const {
    if (hi - lo <= 8) {
      for (std::size_t i = lo; i < hi; ++i) {
        const double d2 = (v_[index_[i]] - p).squaredNorm();
        if (d2 < best_d2) best_d2 = d2, best = index_[i];
      }
      return;
    }
    const std::size_t mid = lo + (hi - lo) / 2;
    const Vec3& m = v_[index_[mid]];
    const double d2 = (m - p).squaredNorm();
    if (d2 < best_d2) best_d2 = d2, best = index_[mid];
    const double delta = p[axis] - m[axis];
    const int next = (axis + 1) % 3;
    if (delta < 0) {
      search(p, lo, mid, next, best, best_d2);
      if (delta * delta < best_d2) search(p, mid + 1, hi, next, best, best_d2);
    } else {
      search(p, mid + 1, hi, next, best, best_d2);
      if (delta * delta < best_d2) search(p, lo, mid, next, best, best_d2);
    }
  }

  const std::vector<Vec3>& v_;
  std::vector<std::size_t> index_;
};

double largest_side(const Box3& b) {
  return b.size().maxCoeff();
}

// Distance between two boxes (0 when they overlap).
double box_gap(const Box3& a, const Box3& b) {
  const Vec3 d = (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(Vec3::Zero());
  return d.norm();
}

// Meshes `s` inside `region` (when not empty), else whole; a region without surface falls back
// to the whole shape.
TriMesh mesh_near(const model::Shape& s, const Box3& region, const ContactOptions& o, double h) {
  MeshOptions m;
  m.resolution = h;
  m.threads = o.threads;
  m.cancel = o.cancel;
  // The distance queries' CGAL mesh and AABB tree (an estimate from their element sizes, not
  // a measurement), in the mesher's estimate.
  m.extra_bytes_per_triangle = 300;
  const auto mesh = [&] {
    return o.tolerance > 0 ? mesh_to_tolerance(s, o.tolerance, m) : mesh_shape(s, m);
  };
  if (!region.is_empty()) {
    m.region = region;
    try {
      TriMesh t = mesh();
      if (!t.empty()) return t;
    } catch (const Error& e) {
      if (e.code() == ErrorCode::Cancelled) throw;
    }
  }
  m.region = Box3::empty();
  return mesh();
}

struct Pair {
  Vec3 a, b;
  double d;
};

// Newton steps on the distance from a point of a's surface to b's surface, over a's tangent
// plane (second differences for the Hessian). Alternating projections alone converge at a rate
// of about 1 - gap (1/ρa + 1/ρb) per round, so barely at all across a gap of microns between
// nearly conformal surfaces (a bearing's ball in its groove); the distance itself is a smooth
// function with curvature of about 1/ρa + 1/ρb there, which Newton's method minimises in a few
// steps.
void polish(Surface& sa, Surface& sb, Vec3& pa, Vec3& pb, double h, double scale) {
  const auto distance = [&](const Vec3& p, Vec3& foot) {
    foot = sb.foot(p, foot, h);
    return (p - foot).norm();
  };
  double d0 = (pa - pb).norm();
  for (int it = 0; it < 30; ++it) {
    const Vec3 n = sa.normal(pa);
    const Vec3 u = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
    const Vec3 v = n.cross(u);
    const double delta = 0.02 * h;
    // D at pa + delta (i u + j v), projected onto a, for i, j in {-1, 0, 1}.
    double D[3][3];
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j) {
        if (i == 0 && j == 0) {
          D[1][1] = d0;
          continue;
        }
        Vec3 foot = pb;
        D[i + 1][j + 1] = distance(sa.project(pa + delta * (i * u + j * v)), foot);
      }
    const double gu = (D[2][1] - D[0][1]) / (2 * delta), gv = (D[1][2] - D[1][0]) / (2 * delta);
    const double huu = (D[2][1] - 2 * d0 + D[0][1]) / (delta * delta);
    const double hvv = (D[1][2] - 2 * d0 + D[1][0]) / (delta * delta);
    const double huv = (D[2][2] - D[2][0] - D[0][2] + D[0][0]) / (4 * delta * delta);
    const double det = huu * hvv - huv * huv;
    Vec3 step;
    if (huu > 0 && det > 0) {
      step = -((hvv * gu - huv * gv) / det) * u - ((huu * gv - huv * gu) / det) * v;
    } else {
      step = -delta * (gu * u + gv * v).normalized();  // not convex here: a small descent
    }
    if (step.norm() > h) step *= h / step.norm();
    // Halve the step until the distance drops (or the step is negligible).
    bool moved = false;
    for (int k = 0; k < 30 && !moved; ++k, step *= 0.5) {
      const Vec3 qa = sa.project(pa + step);
      Vec3 qb = pb;
      const double d = distance(qa, qb);
      if (d < d0) pa = qa, pb = qb, d0 = d, moved = true;
    }
    if (!moved || step.norm() < 1e-9 * scale) break;
  }
}

}  // namespace

Contact contact(const model::Shape& a, const model::Shape& b, const ContactOptions& options) {
  const Box3 ba = field::bounds(a), bb = field::bounds(b);
  if (!ba.is_bounded() || !bb.is_bounded())
    throw Error(ErrorCode::InvalidParameter, "shape",
                "contact: both shapes must be bounded (a box of each is needed to mesh it)");
  require(std::isfinite(options.resolution), "contact", "resolution", options.resolution,
          "finite; <= 0 for the default");
  require(std::isfinite(options.tolerance) && options.tolerance >= 0, "contact", "tolerance",
          options.tolerance, ">= 0 (0: uniform meshes)");
  require(options.candidates >= 1, "contact", "candidates", options.candidates, ">= 1");
  const double small = std::min(largest_side(ba), largest_side(bb));
  const double scale = std::max(largest_side(ba), largest_side(bb));
  const double gap = box_gap(ba, bb);
  const double h = options.resolution > 0 ? options.resolution : small / 60;
  // Near each other, both are meshed at h around the other's box; far apart, each is meshed
  // whole, no finer than 1/60 of its own size (the refinement on the fields restores the
  // accuracy).
  const double margin = std::max(4 * h, 0.1 * small);
  const bool near = gap <= margin;
  const auto own = [&](const Box3& box) { return std::max(h, largest_side(box) / 60); };
  const TriMesh ma = near
                         ? mesh_near(a, ba.intersected(bb.expanded(margin)).expanded(h), options, h)
                         : mesh_near(a, Box3::empty(), options, own(ba));
  const TriMesh mb = near
                         ? mesh_near(b, bb.intersected(ba.expanded(margin)).expanded(h), options, h)
                         : mesh_near(b, Box3::empty(), options, own(bb));

  Surface sa(a, scale), sb(b, scale);
  Contact out;
  out.resolution = h;

  // Interference: vertices of one surface inside the other solid.
  std::vector<std::pair<double, std::size_t>> a_in_b, b_in_a, a_by_value;
  for (std::size_t i = 0; i < ma.vertices.size(); ++i) {
    const double f = sb.value(ma.vertices[i]);
    a_by_value.push_back({f, i});
    if (f < 0) a_in_b.push_back({f, i});
  }
  for (std::size_t i = 0; i < mb.vertices.size(); ++i) {
    const double f = sa.value(mb.vertices[i]);
    if (f < 0) b_in_a.push_back({f, i});
  }
  const auto cancelled = [&] { return options.cancel && options.cancel->load(); };
  const std::size_t k = std::size_t(options.candidates);
  if (!a_in_b.empty() || !b_in_a.empty()) {
    double depth = -1;
    const auto deepest = [&](std::vector<std::pair<double, std::size_t>>& in, const TriMesh& m,
                             Surface& own, Surface& other, bool a_side) {
      std::sort(in.begin(), in.end());
      for (std::size_t c = 0; c < std::min(k, in.size()); ++c) {
        const Vec3 p = own.project(m.vertices[in[c].second]);
        if (other.value(p) >= 0) continue;
        const Vec3 q = other.foot(p, p, h);
        const double d = (p - q).norm();
        if (d > depth) {
          depth = d;
          out.point_a = a_side ? p : q;
          out.point_b = a_side ? q : p;
        }
      }
    };
    deepest(a_in_b, ma, sa, sb, true);
    deepest(b_in_a, mb, sb, sa, false);
    if (cancelled()) throw Error(ErrorCode::Cancelled, "contact", "contact: cancelled");
    if (depth > 0) {
      out.clearance = -depth;
      out.normal = (out.point_a - out.point_b).normalized();
      out.accuracy = h;
      out.plane_offset = out.normal.dot(0.5 * (out.point_a + out.point_b));
      return out;
    }
  }

  // Clearance: the nearest vertex of b to each vertex of a, searched only within `reach` of
  // the best distance so far (the pairs that can be candidates), vertices where F_b is least
  // first so the reach shrinks early.
  if (ma.vertices.empty() || mb.vertices.empty())
    throw Error(ErrorCode::Evaluation, "contact", "contact: a mesh has no vertex");
  const VertexTree tree(mb.vertices);
  const Box3 box_b = bounding_box(mb);
  std::sort(a_by_value.begin(), a_by_value.end());
  const double reach = 8 * h;
  double best_so_far = kInf;
  std::vector<Pair> pairs;
  for (const auto& [f, i] : a_by_value) {
    const Vec3& v = ma.vertices[i];
    const double limit = best_so_far + reach;
    if (box_gap(Box3{v, v}, box_b) > limit) continue;
    const auto [j, d] = tree.nearest(v, limit);
    if (d == kInf) continue;
    pairs.push_back({v, mb.vertices[j], d});
    best_so_far = std::min(best_so_far, d);
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.d < y.d; });
  std::vector<Pair> picked;
  for (const Pair& p : pairs) {
    bool apart = true;
    for (const Pair& q : picked) apart &= (q.a - p.a).norm() > 4 * h;
    if (apart) picked.push_back(p);
    if (picked.size() >= k) break;
  }
  double best = kInf;
  for (const Pair& p : picked) {
    if (cancelled()) throw Error(ErrorCode::Cancelled, "contact", "contact: cancelled");
    Vec3 pa = sa.project(p.a), pb = sb.foot(pa, p.b, h);
    for (int it = 0; it < 60; ++it) {
      const Vec3 na = sa.foot(pb, pa, h);
      const Vec3 nb = sb.foot(na, pb, h);
      const double moved = (na - pa).norm() + (nb - pb).norm();
      pa = na, pb = nb;
      if (moved < 1e-10 * scale) break;
    }
    polish(sa, sb, pa, pb, h, scale);
    const double d = (pa - pb).norm();
    if (d < best) {
      best = d;
      out.point_a = pa;
      out.point_b = pb;
    }
  }
  out.clearance = best;
  const Vec3 seg = out.point_b - out.point_a;
  out.normal = best > 0 ? Vec3(seg / best) : sa.normal(out.point_a);
  // Residual: distance of each point from its surface, plus how far the segment is from the
  // normals (a tangential offset t changes the distance by about t² / 2d, bounded by t).
  const Vec3 n_a = sa.normal(out.point_a), n_b = sb.normal(out.point_b);
  const double tangential = (seg - seg.dot(n_a) * n_a).norm() + (seg - seg.dot(n_b) * n_b).norm();
  out.accuracy = sa.residual(out.point_a) + sb.residual(out.point_b) + tangential;
  out.plane_offset = out.normal.dot(0.5 * (out.point_a + out.point_b));
  return out;
}

}  // namespace frep::mesh
