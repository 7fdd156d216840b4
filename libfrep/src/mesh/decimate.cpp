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
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <thread>
#include <vector>

#include "frep/error.hpp"
#include "openmesh_bridge.hpp"
#include "parallel_for.hpp"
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
      c.lo = c.points[0].cwiseMin(c.points[1]).cwiseMin(c.points[2]);
      c.hi = c.points[0].cwiseMax(c.points[1]).cwiseMax(c.points[2]);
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
    Vec3 lo, hi;  // bounding box
  };
  // Triangles whose boxes are apart cannot meet: most pairs of a changed triangle with one at
  // another's corner, and the comparison is exact. (Every changed triangle also meets its
  // neighbours across its edges, whose boxes touch it, so the exact test still sees each one
  // and refuses a degenerate one.)
  static bool crossing(const Corners& a, const Corners& b) {
    if ((a.hi.array() < b.lo.array()).any() || (b.hi.array() < a.lo.array()).any()) return false;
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

  bool allows(const CollapseInfo& ci) {
    const Vec3 removed(ci.p0[0], ci.p0[1], ci.p0[2]);
    changed_.clear();
    double nearest = HUGE_VAL;
    for (auto f : mesh_.vf_range(ci.v0)) {
      if (f == ci.fl || f == ci.fr) continue;
      std::array<Vec3, 3> c;
      int k = 0;
      for (auto v : mesh_.fv_range(f)) {
        const auto& p = mesh_.point(v == ci.v0 ? ci.v1 : v);
        c[k++] = Vec3(p[0], p[1], p[2]);
      }
      changed_.push_back(c);
      nearest = std::min(nearest,
                         (detail::closest_on_triangle(removed, c[0], c[1], c[2]) - removed).norm());
    }
    // The removed vertex lay on the surface: the new triangles must pass within the limit of
    // it, or a thin feature (a spike, a fin) would be cut off between the samples.
    if (nearest > limit_) return false;
    // The inner samples of every triangle first: where a refused collapse is most often seen.
    for (const auto which : {detail::TriangleSamples::inner, detail::TriangleSamples::on_edges})
      for (const auto& c : changed_) {
        bool near = true;
        detail::for_each_triangle_sample(
            c[0], c[1], c[2], [&](const Vec3& q) { near = near && distance_(q) <= limit_; }, 4,
            which);
        if (!near) return false;
      }
    return true;
  }

 private:
  const MeshT& mesh_;
  const std::function<double(const Vec3&)>& distance_;
  double limit_;
  std::vector<std::array<Vec3, 3>> changed_;  // the changed triangles' corners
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
  /// budget); returns the number of collapses. With `seeds`, only the collapses of those
  /// vertices are queued at first; the others enter as collapses change their neighbourhood.
  std::size_t decimate(std::size_t max_faces,
                       const std::vector<typename MeshT::VertexHandle>* seeds = nullptr) {
    if (!this->is_initialized()) return 0;
    std::size_t faces = mesh_.n_faces(), collapses = 0;
    stamps_.assign(mesh_.n_halfedges(), 0);
    queued_.assign(mesh_.n_halfedges(), false);
    live_ = 0;
    if (seeds) {
      for (const auto v : *seeds)
        for (const auto h : mesh_.voh_range(v)) consider(h);
    } else {
      for (const auto h : mesh_.halfedges()) consider(h);
    }
    for (std::size_t step = 0; !queue_.empty() && (max_faces == 0 || faces > max_faces); ++step) {
      if (cancel_ && (step & 255) == 0 && cancel_->load(std::memory_order_relaxed)) {
        throw Error(ErrorCode::Cancelled, "decimate", "decimate: cancelled");
      }
      std::pop_heap(queue_.begin(), queue_.end(), std::greater<>());
      const Entry e = queue_.back();
      queue_.pop_back();
      const typename MeshT::HalfedgeHandle h(e.halfedge);
      // Only a halfedge's latest entry counts (it was judged after the latest change near it).
      if (!current(e)) continue;
      queued_[std::size_t(e.halfedge)] = false;
      --live_;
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
    const std::size_t i = std::size_t(h.idx());
    const std::uint32_t stamp = ++stamps_[i];
    float p = -1;
    if (!mesh_.status(mesh_.edge_handle(h)).deleted()) {
      CollapseInfo ci(mesh_, h);
      p = this->collapse_priority(ci);
    }
    live_ += std::ptrdiff_t(p >= 0) - std::ptrdiff_t(queued_[i]);
    queued_[i] = p >= 0;
    if (p < 0) return;
    queue_.push_back({p, h.idx(), stamp});
    std::push_heap(queue_.begin(), queue_.end(), std::greater<>());
    // Each renewal leaves the halfedge's former entry behind, stale: ~50 a collapse. They are
    // dropped at once whenever they outnumber the live ones three to one; popped one by one,
    // sifting a heap of millions (cache misses) was the decimation's largest own cost.
    if (queue_.size() > 4 * std::size_t(live_) + 1024) {
      std::erase_if(queue_, [&](const Entry& x) { return !current(x); });
      std::make_heap(queue_.begin(), queue_.end(), std::greater<>());
    }
  }
  struct Entry {
    float priority;
    int halfedge;
    std::uint32_t stamp;
    bool operator>(const Entry& o) const { return priority > o.priority; }
  };
  bool current(const Entry& e) const { return e.stamp == stamps_[std::size_t(e.halfedge)]; }
  std::vector<Entry> queue_;           // a min-heap on priority
  std::vector<std::uint32_t> stamps_;  // per halfedge: the stamp of its latest entry
  std::vector<bool> queued_;           // per halfedge: its latest entry is in the queue
  std::ptrdiff_t live_ = 0;            // entries that are some halfedge's latest
  MeshT& mesh_;
  std::function<bool(const CollapseInfo&)> recheck_;
  const std::atomic<bool>* cancel_;
  std::vector<typename MeshT::VertexHandle> support_;
};

}  // namespace

namespace {

// The collapses of decimate() on `om`, with `distance` as the surface distance; with `seeds`,
// only those vertices' collapses are queued at first.
void collapse(OpenTriMesh& om, const DecimateOptions& o,
              const std::function<double(const Vec3&)>& distance,
              const std::vector<OpenTriMesh::VertexHandle>* seeds = nullptr) {
  const bool bounded = o.bound_surface_distance && bool(distance);
  om.update_face_normals();
  {
    using Decimater = LazyDecimaterT<OpenTriMesh>;
    FoldGuardT<OpenTriMesh> guard(om);
    SurfaceGuardT<OpenTriMesh> surface(om, distance, o.max_error);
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
                 (bounded ? surface.allows(ci) : hausdorff_bound->allows(ci)) && guard.allows(ci);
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
    dec.decimate(o.target_triangles, seeds);
  }
}

// Meshes of at least twice this many triangles are decimated in slabs of about this many.
constexpr std::size_t kSlabTriangles = 20000;
constexpr std::size_t kMaxSlabs = 8;

// A piece of the mesh to decimate, its vertices numbered anew.
struct Slab {
  TriMesh mesh;
  std::vector<std::uint32_t> input_index;  // of each vertex
};

// Cuts `m` across its longest side into slabs of about kSlabTriangles triangles (by their
// centroids). `band` marks the vertices a slab shares with another and their neighbours: they
// stay where they are in the slabs, so that a collapse inside a slab meets only triangles of it
// (its guards see what they would see in the whole mesh: a collapse changes the removed vertex's
// triangles and is checked against those at their corners). The number of slabs follows the mesh,
// not the threads, so the result is the same on any machine.
std::vector<Slab> cut_into_slabs(const TriMesh& m, std::vector<bool>& band) {
  const std::size_t count =
      std::clamp<std::size_t>(m.triangles.size() / kSlabTriangles, 1, kMaxSlabs);
  const Box3 box = bounding_box(m);
  int axis = 0;
  box.size().maxCoeff(&axis);
  std::vector<double> centre(m.triangles.size());
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const Triangle& t = m.triangles[i];
    centre[i] = m.vertices[t[0]][axis] + m.vertices[t[1]][axis] + m.vertices[t[2]][axis];
  }
  std::vector<double> sorted = centre, cuts;
  for (std::size_t k = 1; k < count; ++k) {
    const auto at = sorted.begin() + std::ptrdiff_t(k * sorted.size() / count);
    std::nth_element(sorted.begin(), at, sorted.end());
    cuts.push_back(*at);
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<std::uint8_t> slab_of(m.triangles.size());
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
    slab_of[i] = std::uint8_t(std::upper_bound(cuts.begin(), cuts.end(), centre[i]) - cuts.begin());
  // A vertex in two slabs' triangles is on a seam; every corner of a triangle at a seam vertex
  // is in the band.
  std::vector<std::int16_t> first_slab(m.vertices.size(), -1);
  std::vector<bool> seam(m.vertices.size(), false);
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
    for (const std::uint32_t v : m.triangles[i]) {
      if (first_slab[v] < 0) first_slab[v] = slab_of[i];
      if (first_slab[v] != slab_of[i]) seam[v] = true;
    }
  band.assign(m.vertices.size(), false);
  for (const Triangle& t : m.triangles)
    if (seam[t[0]] || seam[t[1]] || seam[t[2]]) band[t[0]] = band[t[1]] = band[t[2]] = true;
  std::vector<Slab> slabs(count);
  std::vector<std::uint32_t> local(m.vertices.size());
  // One slab after the other, so that a vertex gets one number in each slab it is in.
  std::vector<std::uint32_t> stamp(m.vertices.size(), std::uint32_t(-1));
  for (std::uint32_t k = 0; k < count; ++k) {
    Slab& s = slabs[k];
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
      if (slab_of[i] != k) continue;
      Triangle t;
      for (int c = 0; c < 3; ++c) {
        const std::uint32_t v = m.triangles[i][c];
        if (stamp[v] != k) {
          stamp[v] = k;
          local[v] = std::uint32_t(s.mesh.vertices.size());
          s.mesh.vertices.push_back(m.vertices[v]);
          s.input_index.push_back(v);
        }
        t[c] = local[v];
      }
      s.mesh.triangles.push_back(t);
    }
  }
  return slabs;
}

// decimate() of a large mesh bounded by the surface, without a budget: its slabs at once on
// up to options.threads threads, each with its own surface distance, the vertices of their seams
// fixed, then the seams on one thread; returns the number of slabs. 0 (the mesh untouched) when
// the mesh is too small or a slab does not make an OpenMesh mesh (a seam vertex whose triangles
// in one slab are two fans): decimated whole then.
std::size_t decimate_in_slabs(TriMesh& mesh, const DecimateOptions& o) {
  if (mesh.triangles.size() < 2 * kSlabTriangles) return 0;
  std::vector<bool> band;
  std::vector<Slab> slabs = cut_into_slabs(mesh, band);
  std::vector<OpenTriMesh> pieces;
  OpenMesh::VPropHandleT<std::uint32_t> input_index;
  try {
    for (const Slab& s : slabs) {
      pieces.push_back(detail::to_openmesh(s.mesh, "decimate"));
      OpenTriMesh& om = pieces.back();
      om.add_property(input_index);
      for (std::size_t i = 0; i < s.input_index.size(); ++i) {
        const auto v = om.vertex_handle(int(i));
        om.property(input_index, v) = s.input_index[i];
        om.status(v).set_locked(band[s.input_index[i]]);
      }
    }
  } catch (const Error&) {
    return 0;
  }
  const unsigned threads = std::min<unsigned>(
      unsigned(slabs.size()),
      o.threads > 0 ? unsigned(o.threads) : std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::function<double(const Vec3&)>> distance;
  for (unsigned t = 0; t < threads; ++t) distance.push_back(o.surface_distance_per_worker());
  std::atomic<bool> stop{false};
  detail::parallel_for(
      threads, pieces.size(), stop, detail::CancelFlag{o.cancel, "decimate"},
      [&](unsigned t, std::size_t k) {
        collapse(pieces[k], o, distance[t]);
        pieces[k].garbage_collection();
      },
      [](std::size_t) {});
  // The slabs joined again at their band vertices (the same in every slab they are in).
  TriMesh joined;
  std::vector<std::uint32_t> joined_index(mesh.vertices.size(), std::uint32_t(-1));
  std::vector<OpenTriMesh::VertexHandle> seeds;
  for (OpenTriMesh& om : pieces) {
    std::vector<std::uint32_t> index(om.n_vertices());
    for (const auto v : om.vertices()) {
      const std::uint32_t in = om.property(input_index, v);
      std::uint32_t& j = joined_index[in];
      if (!band[in] || j == std::uint32_t(-1)) {
        j = std::uint32_t(joined.vertices.size());
        joined.vertices.push_back(detail::to_vec(om.point(v)));
        if (band[in]) seeds.push_back(OpenTriMesh::VertexHandle(int(j)));
      }
      index[std::size_t(v.idx())] = j;
    }
    for (const auto f : om.faces()) {
      Triangle t;
      int c = 0;
      for (const auto v : om.fv_range(f)) t[c++] = index[std::size_t(v.idx())];
      joined.triangles.push_back(t);
    }
  }
  pieces.clear();
  OpenTriMesh om = detail::to_openmesh(joined, "decimate");
  collapse(om, o, distance[0], &seeds);  // a warm cache of specialised tapes, if it has one
  om.garbage_collection();
  mesh = detail::from_openmesh(om);
  return slabs.size();
}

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
  if (bounded && o.target_triangles == 0 && o.surface_distance_per_worker)
    st.slabs = std::max<std::size_t>(1, decimate_in_slabs(mesh, o));
  if (st.slabs == 1) {
    OpenTriMesh om = detail::to_openmesh(mesh, "decimate");
    collapse(om, o, o.surface_distance);
    om.garbage_collection();
    mesh = detail::from_openmesh(om);
  }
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
