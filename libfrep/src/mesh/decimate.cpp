// SPDX-License-Identifier: MIT
// decimate(): greedy half-edge collapses over OpenMesh's decimation modules (quadric priorities,
// a Hausdorff bound, a normal-flip guard, an optional aspect-ratio guard) and our fold guard,
// asked when a collapse is due; the error is then measured on the result.
#include "frep/mesh/decimate.hpp"

#include <OpenMesh/Tools/Decimater/BaseDecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModHausdorffT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <queue>
#include <vector>

#include "frep/error.hpp"
#include "openmesh_bridge.hpp"
#include "triangle_grid.hpp"
#include "triangle_intersection.hpp"
#include "triangle_samples.hpp"

namespace frep::mesh {

using detail::OpenTriMesh;

constexpr unsigned kMaxValence = 16;

namespace {

// Refuses a collapse after which a changed triangle would cross or fold over another triangle
// near it (the exact rule of validate()). The normal-flip guard misses folds that keep every
// normal, such as a star winding twice around its vertex in a flat region. It costs the square
// of the valence, which grows large in flat regions, so the decimater asks it only once a
// collapse is about to happen, not for every priority.
template <class MeshT>
class FoldGuardT {
 public:
  using Mesh = MeshT;
  using CollapseInfo = OpenMesh::Decimater::CollapseInfoT<MeshT>;
  explicit FoldGuardT(const MeshT& mesh) : mesh_(mesh) {}

  bool allows(const CollapseInfo& ci) {
    const Mesh& m = mesh_;
    changed_.clear();
    around_.clear();
    auto corners = [&](typename Mesh::FaceHandle f) {
      Corners c;
      int k = 0;
      for (auto v : m.fv_range(f)) {
        const auto w = v == ci.v0 ? ci.v1 : v;
        const auto& p = m.point(w);
        c.face = f;
        c.index[k] = std::uint32_t(w.idx());
        c.points[k] = Vec3(p[0], p[1], p[2]);
        ++k;
      }
      return c;
    };
    // v0's triangles (but fl and fr) change: v0 -> v1. Each is tested against the others and
    // against what stays around them: v1's own triangles and every triangle at one of their
    // other corners (in a manifold mesh only fl and fr hold both v0 and v1).
    for (auto f : m.vf_range(ci.v0))
      if (f != ci.fl && f != ci.fr) changed_.push_back(corners(f));
    auto is_new = [&](typename Mesh::FaceHandle f) {
      if (!f.is_valid() || f == ci.fl || f == ci.fr) return false;
      for (const Corners& c : changed_)
        if (c.face == f) return false;
      for (const Corners& c : around_)
        if (c.face == f) return false;
      return true;
    };
    for (auto f : m.vf_range(ci.v1))
      if (is_new(f)) around_.push_back(corners(f));
    for (std::size_t i = 0, n = changed_.size(); i < n; ++i)
      for (auto v : m.fv_range(changed_[i].face))
        if (v != ci.v0)
          for (auto f : m.vf_range(v))
            if (is_new(f)) around_.push_back(corners(f));
    for (std::size_t i = 0; i < changed_.size(); ++i) {
      const Corners& c = changed_[i];
      for (std::size_t j = i + 1; j < changed_.size(); ++j)
        if (crossing(c, changed_[j])) return false;
      for (const Corners& d : around_)
        if (crossing(c, d)) return false;
    }
    return true;
  }

 private:
  struct Corners {
    typename Mesh::FaceHandle face;
    Triangle index;
    detail::TrianglePoints points;
  };
  static bool crossing(const Corners& a, const Corners& b) {
    return detail::triangles_intersect(a.index, a.points, b.index, b.points);
  }
  const MeshT& mesh_;
  std::vector<Corners> changed_, around_;
};

// Refuses a collapse after which a changed triangle strays from the true surface: one of its
// samples (triangle_samples.hpp) further than `limit` by the caller's distance (the removed
// vertex's triangles, with v0 moved onto v1; fl and fr vanish).
template <class MeshT>
class SurfaceGuardT {
 public:
  using CollapseInfo = OpenMesh::Decimater::CollapseInfoT<MeshT>;
  SurfaceGuardT(const MeshT& mesh, const std::function<double(const Vec3&)>& distance, double limit)
      : mesh_(mesh), distance_(distance), limit_(limit) {}

  bool allows(const CollapseInfo& ci) const {
    const Vec3 removed(ci.p0[0], ci.p0[1], ci.p0[2]);
    double nearest = HUGE_VAL;
    for (auto f : mesh_.vf_range(ci.v0)) {
      if (f == ci.fl || f == ci.fr) continue;
      Vec3 c[3];
      int k = 0;
      for (auto v : mesh_.fv_range(f)) {
        const auto& p = mesh_.point(v == ci.v0 ? ci.v1 : v);
        c[k++] = Vec3(p[0], p[1], p[2]);
      }
      bool near = true;
      detail::for_each_triangle_sample(
          c[0], c[1], c[2], [&](const Vec3& q) { near = near && distance_(q) <= limit_; });
      if (!near) return false;
      nearest = std::min(nearest,
                         (detail::closest_on_triangle(removed, c[0], c[1], c[2]) - removed).norm());
    }
    // The removed vertex lay on the surface: the new triangles must pass within the limit of
    // it, or a thin feature (a spike, a fin) would be cut off between the samples.
    return nearest <= limit_;
  }

 private:
  const MeshT& mesh_;
  const std::function<double(const Vec3&)>& distance_;
  double limit_;
};

// One of OpenMesh's yes/no modules (the Hausdorff bound, the normal-flip and aspect-ratio
// guards), asked only when a collapse is due (allows()) instead of for every priority. Being
// yes/no, it does not change the order; but the ~50 priorities renewed around each collapse made
// the Hausdorff test of every vertex removed so far most of a large decimation's time (a 195 k
// triangle corkscrew: 38 %). Its bookkeeping (the Hausdorff module hands the removed vertices to
// the nearest new triangle) still runs after each collapse.
template <class Module>
class AskedWhenDueT : public Module {
 public:
  using Handle = OpenMesh::Decimater::ModHandleT<AskedWhenDueT>;
  using CollapseInfo = typename Module::CollapseInfo;
  explicit AskedWhenDueT(typename Module::Mesh& mesh) : Module(mesh) {}

  float collapse_priority(const CollapseInfo&) override { return Module::LEGAL_COLLAPSE; }
  bool allows(const CollapseInfo& ci) {
    return Module::collapse_priority(ci) != float(Module::ILLEGAL_COLLAPSE);
  }
};

// Greedy decimation as in OpenMesh's DecimaterT (cheapest collapse first, priorities updated
// around each collapse), except that `recheck` judges a collapse again when it reaches the front
// of the queue. DecimaterT re-judges only the removed vertex's neighbours after a collapse, so a
// check looking further (the fold guard above tests the changed triangles' neighbours) would
// otherwise act on a stale neighbourhood.
template <class MeshT>
class LazyDecimaterT : public OpenMesh::Decimater::BaseDecimaterT<MeshT> {
 public:
  using Base = OpenMesh::Decimater::BaseDecimaterT<MeshT>;
  using CollapseInfo = typename Base::CollapseInfo;
  LazyDecimaterT(MeshT& mesh, std::function<bool(const CollapseInfo&)> recheck,
                 const std::atomic<bool>* cancel)
      : Base(mesh), mesh_(mesh), recheck_(std::move(recheck)), cancel_(cancel) {}

  /// Collapses until no legal collapse is left or at most `max_faces` triangles remain (0: no
  /// budget); returns the number of collapses.
  std::size_t decimate(std::size_t max_faces) {
    if (!this->is_initialized()) return 0;
    std::size_t faces = mesh_.n_faces(), collapses = 0;
    stamps_.assign(mesh_.n_halfedges(), 0);
    for (const auto h : mesh_.halfedges()) consider(h);
    for (std::size_t step = 0; !queue_.empty() && (max_faces == 0 || faces > max_faces); ++step) {
      if (cancel_ && (step & 255) == 0 && cancel_->load(std::memory_order_relaxed)) {
        throw Error(ErrorCode::Cancelled, "decimate", "decimate: cancelled");
      }
      const Entry e = queue_.top();
      queue_.pop();
      const typename MeshT::HalfedgeHandle h(e.halfedge);
      // Only a halfedge's latest entry counts (it was judged after the latest change near it).
      if (e.stamp != stamps_[std::size_t(e.halfedge)]) continue;
      if (mesh_.status(mesh_.edge_handle(h)).deleted()) continue;
      CollapseInfo ci(mesh_, h);
      // Refused now: a later change around it queues it again.
      if (!this->is_collapse_legal(ci) || !recheck_(ci)) continue;
      support_.clear();
      for (const auto v : mesh_.vv_range(ci.v0)) support_.push_back(v);
      this->preprocess_collapse(ci);
      faces -= mesh_.is_boundary(ci.v0v1) || mesh_.is_boundary(ci.v1v0) ? 1 : 2;
      mesh_.collapse(h);
      ++collapses;
      if (mesh_.has_face_normals())
        for (const auto f : mesh_.vf_range(ci.v1))
          if (!mesh_.status(f).deleted()) mesh_.set_normal(f, mesh_.calc_face_normal(f));
      this->postprocess_collapse(ci);
      // The collapses from v0's former neighbours (v1 among them) have new priorities.
      for (const auto v : support_)
        for (const auto g : mesh_.voh_range(v)) consider(g);
    }
    return collapses;
  }

 private:
  // Legality (the link condition, OpenMesh's costliest test) is checked when an entry is due,
  // not for each of the ~50 halfedges re-queued around every collapse.
  void consider(typename MeshT::HalfedgeHandle h) {
    const std::uint32_t stamp = ++stamps_[std::size_t(h.idx())];
    if (mesh_.status(mesh_.edge_handle(h)).deleted()) return;
    CollapseInfo ci(mesh_, h);
    const float p = this->collapse_priority(ci);
    if (p >= 0) queue_.push({p, h.idx(), stamp});
  }
  struct Entry {
    float priority;
    int halfedge;
    std::uint32_t stamp;
    bool operator>(const Entry& o) const { return priority > o.priority; }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue_;
  std::vector<std::uint32_t> stamps_;  // per halfedge: the stamp of its latest entry
  MeshT& mesh_;
  std::function<bool(const CollapseInfo&)> recheck_;
  const std::atomic<bool>* cancel_;
  std::vector<typename MeshT::VertexHandle> support_;
};

}  // namespace

DecimateStats decimate(TriMesh& mesh, const DecimateOptions& o) {
  require(std::isfinite(o.max_error) && o.max_error > 0, "decimate", "max_error", o.max_error,
          "max_error > 0 mm");
  require(std::isfinite(o.max_normal_deviation_deg) && o.max_normal_deviation_deg > 0 &&
              o.max_normal_deviation_deg < 180,
          "decimate", "max_normal_deviation_deg", o.max_normal_deviation_deg,
          "0 < max_normal_deviation_deg < 180");
  require(o.max_aspect_ratio == 0 || (std::isfinite(o.max_aspect_ratio) && o.max_aspect_ratio >= 1),
          "decimate", "max_aspect_ratio", o.max_aspect_ratio, "0 (off) or >= 1");

  DecimateStats st;
  st.triangles_before = mesh.triangles.size();
  st.vertices_before = mesh.vertices.size();
  const std::vector<Vec3> before = mesh.vertices;

  const bool bounded = o.bound_surface_distance && bool(o.surface_distance);
  OpenTriMesh om = detail::to_openmesh(mesh, "decimate");
  om.update_face_normals();
  {
    using Decimater = LazyDecimaterT<OpenTriMesh>;
    FoldGuardT<OpenTriMesh> guard(om);
    const SurfaceGuardT<OpenTriMesh> surface(om, o.surface_distance, o.max_error);
    // The cheaper surface or Hausdorff test first: most refusals in curved regions are theirs.
    // Bounded by the surface, a collapse may not make a vertex of more than kMaxValence
    // triangles: on flat faces the fans would grow to slivers, and the fold guard's cost grows
    // with the square of the valence.
    const auto valence_ok = [&](const Decimater::CollapseInfo& ci) {
      return !bounded || om.valence(ci.v0) + om.valence(ci.v1) <= kMaxValence + 4;
    };
    using Hausdorff = AskedWhenDueT<OpenMesh::Decimater::ModHausdorffT<OpenTriMesh>>;
    using NormalFlipping = AskedWhenDueT<OpenMesh::Decimater::ModNormalFlippingT<OpenTriMesh>>;
    using AspectRatio = AskedWhenDueT<OpenMesh::Decimater::ModAspectRatioT<OpenTriMesh>>;
    // The modules, once added below.
    Hausdorff* hausdorff_bound = nullptr;
    NormalFlipping* flip_guard = nullptr;
    AspectRatio* aspect_guard = nullptr;
    Decimater dec(
        om,
        [&](const Decimater::CollapseInfo& ci) {
          return valence_ok(ci) && flip_guard->allows(ci) &&
                 (!aspect_guard || aspect_guard->allows(ci)) &&
                 (bounded ? surface.allows(ci) : hausdorff_bound->allows(ci)) &&
                 guard.allows(ci);
        },
        o.cancel);
    // Quadrics order the collapses (cheapest first) and choose nothing else: the bound in mm
    // comes from the Hausdorff module, since an area-weighted quadric is not a distance.
    OpenMesh::Decimater::ModQuadricT<OpenTriMesh>::Handle quadric;
    dec.add(quadric);
    dec.module(quadric).unset_max_err();
    // Bounded by the surface, the removed vertex is checked against the new triangles at once
    // (SurfaceGuardT): the Hausdorff module's bookkeeping of every removed vertex costs more
    // than the rest of the decimation.
    Hausdorff::Handle hausdorff;
    if (!bounded) {
      dec.add(hausdorff);
      hausdorff_bound = &dec.module(hausdorff);
      hausdorff_bound->set_tolerance(o.max_error);
    }
    NormalFlipping::Handle flipping;
    dec.add(flipping);
    flip_guard = &dec.module(flipping);
    flip_guard->set_max_normal_deviation(o.max_normal_deviation_deg);
    AspectRatio::Handle aspect;
    if (o.max_aspect_ratio > 0) {
      dec.add(aspect);
      aspect_guard = &dec.module(aspect);
      aspect_guard->set_aspect_ratio(float(o.max_aspect_ratio));
    }
    if (!dec.initialize()) {
      throw Error(ErrorCode::Unsupported, "decimate", "decimate: the decimater did not start");
    }
    dec.decimate(o.target_triangles);
  }
  om.garbage_collection();
  mesh = detail::from_openmesh(om);
  st.triangles_after = mesh.triangles.size();
  st.vertices_after = mesh.vertices.size();
  st.reached_target = o.target_triangles == 0 || st.triangles_after <= o.target_triangles;

  // Bounded by the surface itself, the caller measures on the surface: the grid over the new
  // triangles would cost as much as the decimation.
  if (st.triangles_after < st.triangles_before && !bounded) {
    const detail::TriangleGrid grid(mesh);
    for (const Vec3& p : before) st.max_error = std::max(st.max_error, grid.distance(p));
  }
  if (o.surface_distance && !bounded) {
    st.max_surface_error = 0;
    for (const Triangle& t : mesh.triangles) {
      const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
      for (const Vec3& q :
           {Vec3((a + b + c) / 3), Vec3((a + b) / 2), Vec3((b + c) / 2), Vec3((c + a) / 2)}) {
        st.max_surface_error = std::max(st.max_surface_error, std::abs(o.surface_distance(q)));
      }
    }
  }
  return st;
}

}  // namespace frep::mesh
