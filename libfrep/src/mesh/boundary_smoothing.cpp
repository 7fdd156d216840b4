// SPDX-License-Identifier: MIT
// Boundary smoothing of intersection curves (paper eq. 7-8): chains of edges found on the
// OpenMesh half-edge structure, straightened by tangent-plane Laplacian steps.
#include "frep/mesh/boundary_smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "frep/error.hpp"
#include "frep/field/batch_eval.hpp"
#include "frep/field/gradient_eval.hpp"
#include "frep/field/tape.hpp"
#include "frep/model/transforms.hpp"
#include "openmesh_bridge.hpp"
#include "triangle_grid.hpp"
#include "triangle_intersection.hpp"

namespace frep::mesh {

namespace {

using detail::OpenTriMesh;

constexpr double kDegree = std::numbers::pi / 180;

// Links the marked edges into chains: from every end (a vertex with other than two marked
// edges) walk until the next end; what is left are closed loops through degree-2 vertices.
std::vector<FeatureChain> link_chains(const OpenTriMesh& om, const std::vector<char>& marked) {
  std::vector<int> degree(om.n_vertices(), 0);
  for (const auto eh : om.edges()) {
    if (!marked[eh.idx()]) continue;
    ++degree[om.to_vertex_handle(om.halfedge_handle(eh, 0)).idx()];
    ++degree[om.to_vertex_handle(om.halfedge_handle(eh, 1)).idx()];
  }
  std::vector<char> used(om.n_edges(), 0);
  std::vector<FeatureChain> chains;
  // Follows marked, unused edges from `start` along `first`; stops at an end or back at start.
  const auto walk = [&](OpenTriMesh::VertexHandle start, OpenTriMesh::HalfedgeHandle first) {
    FeatureChain c;
    c.vertices.push_back(std::uint32_t(start.idx()));
    OpenTriMesh::HalfedgeHandle h = first;
    for (;;) {
      used[om.edge_handle(h).idx()] = 1;
      const auto v = om.to_vertex_handle(h);
      if (v == start) {
        c.closed = true;
        break;
      }
      c.vertices.push_back(std::uint32_t(v.idx()));
      if (degree[v.idx()] != 2) break;
      OpenTriMesh::HalfedgeHandle next;
      for (const auto oh : om.voh_range(v)) {
        const int e = om.edge_handle(oh).idx();
        if (marked[e] && !used[e]) next = oh;
      }
      if (!next.is_valid()) break;
      h = next;
    }
    chains.push_back(std::move(c));
  };
  for (const auto vh : om.vertices()) {
    if (degree[vh.idx()] == 0 || degree[vh.idx()] == 2) continue;
    for (const auto oh : om.voh_range(vh)) {
      const int e = om.edge_handle(oh).idx();
      if (marked[e] && !used[e]) walk(vh, oh);
    }
  }
  for (const auto eh : om.edges()) {
    if (!marked[eh.idx()] || used[eh.idx()]) continue;
    const auto h = om.halfedge_handle(eh, 0);
    walk(om.from_vertex_handle(h), h);
  }
  return chains;
}

Vec3 face_cross(const TriMesh& m, const std::vector<Vec3>& p, std::size_t f) {
  const Triangle& t = m.triangles[f];
  return (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
}

void check_range(bool ok, const char* param, double value, const std::string& range) {
  require(ok, "smooth_boundaries", param, value, range);
}

// The curve angle test of eq. 8 at p with neighbours a, b and unit normal n.
bool settled(const Vec3& a, const Vec3& p, const Vec3& b, const Vec3& n, double cos_theta) {
  const Vec3 tm = n.cross(a - p), tp = n.cross(b - p);
  const double den = tm.norm() * tp.norm();
  if (!(den > 0)) return true;  // an edge along n: no direction to straighten
  return tm.dot(tp) / den <= cos_theta;
}

// The iteration of smooth_boundaries(), with its per-run state.
class Smoother {
 public:
  Smoother(TriMesh& mesh, std::span<const FeatureChain> chains, const BoundarySmoothingOptions& o)
      : mesh_(mesh), p_(mesh.vertices), o_(o), start_(mesh.vertices) {
    st_.chains = chains.size();
    const std::size_t nv = p_.size();
    // role: 0 off the chains, 1 movable on one chain, 2 fixed (a chain end, on two chains, or
    // on a chain too short to have a direction).
    role_.assign(nv, 0);
    std::size_t edges = 0;
    for (const FeatureChain& c : chains) {
      const std::size_t n = c.vertices.size();
      for (std::size_t k = 0; k < n; ++k) {
        const std::uint32_t v = c.vertices[k];
        check_range(v < nv, "chain vertex", double(v), "an index below " + std::to_string(nv));
        const bool end = !c.closed && (k == 0 || k + 1 == n);
        role_[v] = (end || role_[v] != 0 || n < 3) ? 2 : 1;
      }
      st_.length_before += chain_length(mesh, c);
      edges += c.closed ? n : n - std::min<std::size_t>(n, 1);
    }
    st_.length_after = st_.length_before;
    const double mean_edge = edges > 0 ? st_.length_before / double(edges) : 0.0;
    limit_ = o.max_displacement > 0 ? o.max_displacement : mean_edge;
    st_.max_displacement_limit = limit_;
    tiny_edge_ = 0.05 * mean_edge;
    for (const FeatureChain& c : chains) {
      const std::size_t n = c.vertices.size();
      for (std::size_t k = 0; k < n; ++k)
        if (role_[c.vertices[k]] == 1)
          slots_.push_back({c.vertices[(k + n - 1) % n], c.vertices[k], c.vertices[(k + 1) % n]});
    }
    st_.chain_vertices = slots_.size();
    chains_.assign(chains.begin(), chains.end());
  }

  BoundarySmoothingStats run() {
    if (slots_.empty()) return st_;
    om_ = detail::to_openmesh(mesh_, "smooth_boundaries");
    find_rings();
    cos_theta_ = std::cos(o_.stop_angle_deg * kDegree);
    cos_turn_ = std::cos(o_.max_face_turn_deg * kDegree);
    start_dihedral_.resize(om_.n_edges());
    for (const auto e : om_.edges()) start_dihedral_[e.idx()] = dihedral_cos(start_, e);
    // No vertex gets further than limit_ from its start, so boxes grown by it stay valid.
    const detail::TriangleGrid grid(mesh_, limit_);
    grid_ = &grid;
    vn_.assign(p_.size(), Vec3::Zero());
    move_.assign(p_.size(), Vec3::Zero());
    moving_.assign(p_.size(), 0);
    std::vector<char> touched(p_.size(), 0);
    for (int it = 0; it < o_.max_iterations; ++it) {
      if (!step(touched)) break;
      ++st_.iterations;
    }
    grid_ = nullptr;
    update_normals();
    for (const Slot& s : slots_)
      if (settled(p_[s.prev], p_[s.self], p_[s.next], frame_at(s.self).normal, cos_theta_))
        ++st_.settled;
    for (std::size_t v = 0; v < p_.size(); ++v) {
      if (!touched[v]) continue;
      ++st_.moved;
      st_.max_displacement = std::max(st_.max_displacement, (p_[v] - start_[v]).norm());
    }
    st_.length_after = 0;
    for (const FeatureChain& c : chains_) st_.length_after += chain_length(mesh_, c);
    return st_;
  }

 private:
  struct Slot {
    std::uint32_t prev, self, next;  // a movable chain vertex and its chain neighbours
  };
  // How a vertex may move: the unit normal eq. 8 looks along, and the step's restriction (the
  // tangent plane of `normal`, the crease line `line`, or none at a corner).
  struct Frame {
    Vec3 normal = Vec3::Zero();
    Vec3 line = Vec3::Zero();
    enum { Plane, Line, Fixed } kind = Plane;
  };

  // Rings of the falloff by breadth-first search from the chains (ring 0).
  void find_rings() {
    ring_.assign(p_.size(), -1);
    rings_.assign(std::size_t(o_.falloff_rings) + 1, {});
    for (std::uint32_t v = 0; v < p_.size(); ++v)
      if (role_[v] != 0) ring_[v] = 0, rings_[0].push_back(v);
    for (int r = 1; r <= o_.falloff_rings; ++r) {
      for (const std::uint32_t v : rings_[std::size_t(r - 1)]) {
        for (const auto w : om_.vv_range(om_.vertex_handle(int(v)))) {
          if (ring_[w.idx()] >= 0) continue;
          ring_[w.idx()] = r;
          rings_[std::size_t(r)].push_back(std::uint32_t(w.idx()));
        }
      }
    }
  }

  void update_normals() {
    std::fill(vn_.begin(), vn_.end(), Vec3::Zero());
    for (std::size_t f = 0; f < mesh_.triangles.size(); ++f) {
      const Vec3 c = face_cross(mesh_, p_, f);  // twice the area long: area weighting
      for (const std::uint32_t v : mesh_.triangles[f]) vn_[v] += c;
    }
  }

  Frame frame_at(std::uint32_t v) const {
    Frame fr;
    const double len = vn_[v].norm();
    const Vec3 m = len > 0 ? Vec3(vn_[v] / len) : Vec3::Zero();
    fr.normal = m;
    if (o_.surface_normals) {
      std::vector<Vec3> ns;
      for (Vec3 g : o_.surface_normals(p_[v])) {
        const double gl = g.norm();
        if (!(std::isfinite(gl) && gl > 0)) continue;
        g /= gl;
        ns.push_back(g.dot(m) < 0 ? Vec3(-g) : g);  // agree with the mesh on the side
      }
      if (ns.empty()) return fr;
      Vec3 sum = Vec3::Zero();
      for (const Vec3& g : ns) sum += g;
      fr.normal = sum.norm() > 0 ? Vec3(sum.normalized()) : ns[0];
      // The pair of normals furthest from parallel spans the crease; another normal with a
      // part along the crease line makes a corner.
      double best = 0;
      for (std::size_t a = 0; a < ns.size(); ++a)
        for (std::size_t b = a + 1; b < ns.size(); ++b) {
          const Vec3 t = ns[a].cross(ns[b]);
          if (t.norm() > best) best = t.norm(), fr.line = t / t.norm();
        }
      if (best < 0.1) {  // surfaces within ~6° of tangent: treat as one plane
        fr.normal = ns[0];
        return fr;
      }
      fr.kind = Frame::Line;
      for (const Vec3& g : ns)
        if (std::abs(g.dot(fr.line)) > 0.1) fr.kind = Frame::Fixed;
      return fr;
    }
    if (o_.normal) {
      const Vec3 g = o_.normal(p_[v]);
      const double gl = g.norm();
      if (std::isfinite(gl) && gl > 0) fr.normal = g / gl;
    }
    return fr;
  }

  static Vec3 restrict_move(const Vec3& d, const Frame& fr) {
    switch (fr.kind) {
      case Frame::Line:
        return d.dot(fr.line) * fr.line;
      case Frame::Fixed:
        return Vec3::Zero();
      default:
        return d - d.dot(fr.normal) * fr.normal;
    }
  }

  Vec3 unit_normal(const std::vector<Vec3>& q, int f) const {
    const Vec3 c = face_cross(mesh_, q, std::size_t(f));
    const double len = c.norm();
    return len > 0 ? Vec3(c / len) : Vec3::Zero();
  }
  double dihedral_cos(const std::vector<Vec3>& q, OpenTriMesh::EdgeHandle e) const {
    const auto f0 = om_.face_handle(om_.halfedge_handle(e, 0));
    const auto f1 = om_.face_handle(om_.halfedge_handle(e, 1));
    if (!f0.is_valid() || !f1.is_valid()) return 1.0;
    return unit_normal(q, f0.idx()).dot(unit_normal(q, f1.idx()));
  }
  detail::TrianglePoints points_of(const std::vector<Vec3>& q, std::size_t f) const {
    const Triangle& t = mesh_.triangles[f];
    return {q[t[0]], q[t[1]], q[t[2]]};
  }

  // A triangle stays valid when, against its start, it keeps 1% of its area and turns by at
  // most max_face_turn_deg; no edge of it gets sharper than both its start and 90° (a fold);
  // and it crosses no triangle it did not cross before the step (`prev`).
  bool face_ok(OpenTriMesh::FaceHandle fh, const std::vector<Vec3>& prev) const {
    const std::size_t f = std::size_t(fh.idx());
    const Vec3 c0 = face_cross(mesh_, start_, f), c1 = face_cross(mesh_, p_, f);
    const double l0 = c0.norm(), l1 = c1.norm();
    if (!(l1 > 0.01 * l0) || c0.dot(c1) < cos_turn_ * l0 * l1) return false;
    for (const auto h : om_.fh_range(fh)) {
      const auto e = om_.edge_handle(h);
      if (dihedral_cos(p_, e) < std::min(start_dihedral_[e.idx()], 0.0)) return false;
    }
    const detail::TrianglePoints now = points_of(p_, f), was = points_of(prev, f);
    Box3 box = Box3::from_corners(now[0], now[1]);
    box.lo = box.lo.cwiseMin(now[2]);
    box.hi = box.hi.cwiseMax(now[2]);
    bool ok = true;
    grid_->for_each_near(box, [&](std::uint32_t g) {
      const Triangle &tf = mesh_.triangles[f], &tg = mesh_.triangles[g];
      if (ok && g != f && detail::triangles_intersect(tf, now, tg, points_of(p_, g)) &&
          !detail::triangles_intersect(tf, was, tg, points_of(prev, g)))
        ok = false;
    });
    return ok;
  }

  // One iteration; false when every chain vertex is settled (or cannot move).
  bool step(std::vector<char>& touched) {
    update_normals();
    std::vector<std::uint32_t> changed;
    // Eq. 7 and the tangent-plane step, from the previous iteration's positions.
    for (const Slot& s : slots_) {
      const Frame fr = frame_at(s.self);
      if (settled(p_[s.prev], p_[s.self], p_[s.next], fr.normal, cos_theta_)) continue;
      const Vec3 pp = 0.25 * p_[s.prev] + 0.5 * p_[s.self] + 0.25 * p_[s.next];
      move_[s.self] = restrict_move(pp - p_[s.self], fr);
      if (move_[s.self].squaredNorm() == 0) continue;
      moving_[s.self] = 1;
      changed.push_back(s.self);
    }
    if (changed.empty()) return false;
    // The rings follow: ring r moves by `falloff` times the mean move of its neighbours in
    // ring r - 1 (settled ones count as zero), restricted like a chain vertex.
    for (int r = 1; r <= o_.falloff_rings; ++r) {
      for (const std::uint32_t v : rings_[std::size_t(r)]) {
        Vec3 sum = Vec3::Zero(), close = Vec3::Zero();
        int count = 0;
        bool tied = false;
        for (const auto w : om_.vv_range(om_.vertex_handle(int(v)))) {
          const std::size_t wi = std::size_t(w.idx());
          if (ring_[wi] != r - 1) continue;
          ++count;
          if (!moving_[wi]) continue;
          sum += move_[wi];
          // A vertex a tiny edge away follows fully, so a tiny triangle moves as a whole
          // instead of being swung round by its big neighbour's move.
          if ((p_[v] - p_[wi]).norm() < tiny_edge_) tied = true, close = move_[wi];
        }
        if (count == 0 || sum.squaredNorm() == 0) continue;
        move_[v] = restrict_move(tied ? close : Vec3(o_.falloff * sum / count), frame_at(v));
        if (move_[v].squaredNorm() == 0) continue;
        moving_[v] = 1;
        changed.push_back(v);
      }
    }
    // Apply, cut to the displacement bound.
    const std::vector<Vec3> prev = p_;
    for (const std::uint32_t v : changed) {
      Vec3 q = p_[v] + move_[v];
      const Vec3 total = q - start_[v];
      if (total.norm() > limit_) {
        q = start_[v] + total * (limit_ / total.norm());
        ++st_.clamped;
      }
      p_[v] = q;
    }
    // Undo the moves that break a triangle (face_ok). Repeated, since a triangle with two
    // moved vertices may still be bad after one of them is undone; undoing only restores
    // earlier triangles, so this ends.
    for (bool any = true; any;) {
      any = false;
      for (const std::uint32_t v : changed) {
        if (!moving_[v]) continue;
        bool ok = true;
        for (const auto fh : om_.vf_range(om_.vertex_handle(int(v)))) ok = ok && face_ok(fh, prev);
        if (ok) continue;
        p_[v] = prev[v];
        moving_[v] = 0;
        ++st_.rejected;
        any = true;
      }
    }
    bool any_moved = false;
    for (const std::uint32_t v : changed) {
      if (moving_[v]) touched[v] = 1, any_moved = true;
      moving_[v] = 0;
      move_[v] = Vec3::Zero();
    }
    return any_moved;
  }

  TriMesh& mesh_;
  std::vector<Vec3>& p_;
  const BoundarySmoothingOptions& o_;
  const std::vector<Vec3> start_;
  std::vector<FeatureChain> chains_;
  BoundarySmoothingStats st_;
  std::vector<std::uint8_t> role_;
  std::vector<Slot> slots_;
  double limit_ = 0, tiny_edge_ = 0, cos_theta_ = 0, cos_turn_ = 0;
  OpenTriMesh om_;
  std::vector<int> ring_;
  std::vector<std::vector<std::uint32_t>> rings_;
  std::vector<double> start_dihedral_;
  const detail::TriangleGrid* grid_ = nullptr;
  std::vector<Vec3> vn_, move_;
  std::vector<char> moving_;
};

}  // namespace

double chain_length(const TriMesh& mesh, const FeatureChain& chain) {
  const auto& v = chain.vertices;
  double len = 0;
  for (std::size_t i = 0; i + 1 < v.size(); ++i)
    len += (mesh.vertices.at(v[i + 1]) - mesh.vertices.at(v[i])).norm();
  if (chain.closed && v.size() > 1)
    len += (mesh.vertices.at(v.front()) - mesh.vertices.at(v.back())).norm();
  return len;
}

std::vector<FeatureChain> feature_chains(const TriMesh& mesh, double angle_deg) {
  require(std::isfinite(angle_deg) && angle_deg > 0 && angle_deg < 180, "feature_chains",
          "angle_deg", angle_deg, "0 < angle_deg < 180");
  const OpenTriMesh om = detail::to_openmesh(mesh, "feature_chains");
  const double cos_limit = std::cos(angle_deg * kDegree);
  std::vector<char> marked(om.n_edges(), 0);
  for (const auto eh : om.edges()) {
    const auto f0 = om.face_handle(om.halfedge_handle(eh, 0));
    const auto f1 = om.face_handle(om.halfedge_handle(eh, 1));
    if (!f0.is_valid() || !f1.is_valid()) continue;  // a border edge has no dihedral angle
    const Vec3 n0 = face_cross(mesh, mesh.vertices, std::size_t(f0.idx())).normalized();
    const Vec3 n1 = face_cross(mesh, mesh.vertices, std::size_t(f1.idx())).normalized();
    marked[eh.idx()] = n0.dot(n1) < cos_limit;
  }
  return link_chains(om, marked);
}

std::vector<FeatureChain> label_chains(const TriMesh& mesh, std::span<const int> face_labels) {
  require(face_labels.size() == mesh.triangles.size(), "label_chains", "face_labels",
          double(face_labels.size()),
          "one label per triangle (" + std::to_string(mesh.triangles.size()) + ")");
  const OpenTriMesh om = detail::to_openmesh(mesh, "label_chains");
  std::vector<char> marked(om.n_edges(), 0);
  for (const auto eh : om.edges()) {
    const auto f0 = om.face_handle(om.halfedge_handle(eh, 0));
    const auto f1 = om.face_handle(om.halfedge_handle(eh, 1));
    if (!f0.is_valid() || !f1.is_valid()) continue;
    marked[eh.idx()] = face_labels[std::size_t(f0.idx())] != face_labels[std::size_t(f1.idx())];
  }
  return link_chains(om, marked);
}

std::vector<model::Shape> csg_operands(const model::Shape& shape) {
  using model::NodeKind;
  Mat4 m = Mat4::Identity();
  model::Shape node = shape;
  while (model::is_transform(node.kind())) {
    m = m * model::transform_matrix(node);
    node = node.child(0);
  }
  const int id = static_cast<int>(node.kind());
  if (!(id >= 30 && id <= 46) || node.children().size() < 2) {
    throw Error(ErrorCode::InvalidParameter, "shape",
                "csg_operands: " + std::string(node.kind_name()) +
                    " is not a boolean or blend; valid: union, intersection, difference, their "
                    "R-function forms and the blends");
  }
  std::vector<model::Shape> out;
  // Flattens nested nodes of the same kind: their operands meet on curves of this node too.
  const auto collect = [&](const auto& self, const model::Shape& s) -> void {
    for (const model::Shape& c : s.children()) {
      if (c.kind() == node.kind() && c.children().size() >= 2) {
        self(self, c);
      } else {
        out.push_back(m.isIdentity() ? c : model::affine(c, m));
      }
    }
  };
  collect(collect, node);
  return out;
}

std::vector<int> operand_labels(const TriMesh& mesh, std::span<const model::Shape> operands) {
  require(!operands.empty(), "operand_labels", "operands", 0.0, "at least one operand");
  const std::size_t n = mesh.triangles.size();
  std::vector<double> x(n), y(n), z(n), value(n);
  const std::size_t nv = mesh.vertices.size();
  for (std::size_t f = 0; f < n; ++f) {
    const Triangle& t = mesh.triangles[f];
    require(t[0] < nv && t[1] < nv && t[2] < nv, "operand_labels", "triangle", double(f),
            "indices below the vertex count " + std::to_string(nv));
    const Vec3 c = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
    x[f] = c.x(), y[f] = c.y(), z[f] = c.z();
  }
  std::vector<int> labels(n, 0);
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < operands.size(); ++k) {
    field::BatchEvaluator ev(field::compile(operands[k]));
    ev.eval(x, y, z, value);
    for (std::size_t f = 0; f < n; ++f) {
      const double a = std::abs(value[f]);
      if (a < best[f]) best[f] = a, labels[f] = int(k);
    }
  }
  if (operands.size() < 2) return labels;
  // Near a crease both |F| are small and a centroid can fall on the wrong side, leaving
  // islands of one or two triangles. A triangle takes the label two of its three
  // neighbours agree on, until nothing changes (a few passes).
  const detail::OpenTriMesh om = detail::to_openmesh(mesh, "operand_labels");
  for (int pass = 0; pass < 10; ++pass) {
    bool changed = false;
    for (const auto fh : om.faces()) {
      int nb[3], count = 0;
      for (const auto g : om.ff_range(fh)) nb[count++] = labels[std::size_t(g.idx())];
      if (count != 3) continue;
      const int own = labels[std::size_t(fh.idx())];
      const int major = nb[0] == nb[1] || nb[0] == nb[2] ? nb[0] : (nb[1] == nb[2] ? nb[1] : own);
      if (major != own) labels[std::size_t(fh.idx())] = major, changed = true;
    }
    if (!changed) break;
  }
  return labels;
}

std::vector<FeatureChain> operand_chains(const TriMesh& mesh, const model::Shape& shape) {
  const std::vector<model::Shape> ops = csg_operands(shape);
  return label_chains(mesh, operand_labels(mesh, ops));
}

std::function<Vec3(const Vec3&)> field_normal(const model::Shape& shape) {
  auto ev = std::make_shared<field::GradientEvaluator>(field::compile(shape));
  return [ev](const Vec3& p) { return ev->eval(p).gradient; };
}

std::function<std::vector<Vec3>(const Vec3&)> operand_normals(
    std::span<const model::Shape> operands, double tolerance) {
  require(!operands.empty(), "operand_normals", "operands", 0.0, "at least one operand");
  require(std::isfinite(tolerance) && tolerance > 0, "operand_normals", "tolerance", tolerance,
          "tolerance > 0 mm");
  auto evs = std::make_shared<std::vector<field::GradientEvaluator>>();
  for (const model::Shape& s : operands) evs->emplace_back(field::compile(s));
  return [evs, tolerance](const Vec3& p) {
    std::vector<Vec3> out;
    for (field::GradientEvaluator& ev : *evs) {
      const field::ValueGradient vg = ev.eval(p);
      if (std::abs(vg.value) <= tolerance) out.push_back(vg.gradient);
    }
    return out;
  };
}

BoundarySmoothingStats smooth_boundaries(TriMesh& mesh, std::span<const FeatureChain> chains,
                                         const BoundarySmoothingOptions& o) {
  check_range(std::isfinite(o.stop_angle_deg) && o.stop_angle_deg > 90 && o.stop_angle_deg < 180,
              "stop_angle_deg", o.stop_angle_deg, "90 < stop_angle_deg < 180");
  check_range(o.max_iterations >= 0, "max_iterations", o.max_iterations, "max_iterations >= 0");
  check_range(o.falloff_rings >= 0, "falloff_rings", o.falloff_rings, "falloff_rings >= 0");
  check_range(std::isfinite(o.falloff) && o.falloff > 0 && o.falloff <= 1, "falloff", o.falloff,
              "0 < falloff <= 1");
  check_range(!std::isnan(o.max_displacement), "max_displacement", o.max_displacement,
              "a number of mm (<= 0 picks the mean chain edge)");
  check_range(
      std::isfinite(o.max_face_turn_deg) && o.max_face_turn_deg > 0 && o.max_face_turn_deg <= 90,
      "max_face_turn_deg", o.max_face_turn_deg, "0 < max_face_turn_deg <= 90");
  Smoother smoother(mesh, chains, o);
  return smoother.run();
}

BoundarySmoothingStats smooth_intersection_curves(TriMesh& mesh, const model::Shape& shape,
                                                  const BoundarySmoothingOptions& options) {
  const std::vector<model::Shape> ops = csg_operands(shape);
  const std::vector<FeatureChain> chains = label_chains(mesh, operand_labels(mesh, ops));
  if (options.normal || options.surface_normals) return smooth_boundaries(mesh, chains, options);
  double length = 0;
  std::size_t edges = 0;
  for (const FeatureChain& c : chains) {
    length += chain_length(mesh, c);
    edges += c.closed ? c.vertices.size()
                      : c.vertices.size() - std::min<std::size_t>(1, c.vertices.size());
  }
  if (edges == 0) return smooth_boundaries(mesh, chains, options);
  BoundarySmoothingOptions o = options;
  o.surface_normals = operand_normals(ops, 0.02 * length / double(edges));
  return smooth_boundaries(mesh, chains, o);
}

}  // namespace frep::mesh
