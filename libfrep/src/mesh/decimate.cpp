// SPDX-License-Identifier: MIT
// decimate(): OpenMesh's decimater with quadric priorities, a Hausdorff bound, a normal-flip
// guard, our guard against folded stars and an optional aspect-ratio guard; the error is then
// measured on the result.
#include "frep/mesh/decimate.hpp"

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModHausdorffT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <algorithm>
#include <cmath>
#include <limits>

#include "frep/error.hpp"
#include "openmesh_bridge.hpp"
#include "triangle_grid.hpp"
#include "triangle_intersection.hpp"

namespace frep::mesh {

using detail::OpenTriMesh;

namespace {

// Refuses a collapse after which a changed triangle would cross or fold over another triangle
// near it (the exact rule of validate()). The normal-flip guard misses folds that keep every
// normal, such as a star winding twice around its vertex in a flat region.
template <class MeshT>
class ModSimpleStarT : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModSimpleStarT, MeshT, SimpleStar);
  explicit ModSimpleStarT(MeshT& mesh) : Base(mesh, true) {}

  float collapse_priority(const CollapseInfo& ci) override {
    const Mesh& m = Base::mesh();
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
    // against what stays around them: v1's own triangles and the neighbours across their edges
    // away from v0 (in a manifold mesh only fl and fr hold both v0 and v1).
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
    for (std::size_t i = 0, n = changed_.size(); i < n; ++i) {
      for (auto h : m.fh_range(changed_[i].face)) {
        if (m.from_vertex_handle(h) == ci.v0 || m.to_vertex_handle(h) == ci.v0) continue;
        const auto f = m.opposite_face_handle(h);
        if (is_new(f)) around_.push_back(corners(f));
      }
    }
    for (std::size_t i = 0; i < changed_.size(); ++i) {
      const Corners& c = changed_[i];
      for (std::size_t j = i + 1; j < changed_.size(); ++j)
        if (crossing(c, changed_[j])) return float(Base::ILLEGAL_COLLAPSE);
      for (const Corners& d : around_)
        if (crossing(c, d)) return float(Base::ILLEGAL_COLLAPSE);
    }
    return float(Base::LEGAL_COLLAPSE);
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
  std::vector<Corners> changed_, around_;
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

  OpenTriMesh om = detail::to_openmesh(mesh, "decimate");
  om.update_face_normals();
  {
    using Decimater = OpenMesh::Decimater::DecimaterT<OpenTriMesh>;
    Decimater dec(om);
    // Quadrics order the collapses (cheapest first) and choose nothing else: the bound in mm
    // comes from the Hausdorff module, since an area-weighted quadric is not a distance.
    OpenMesh::Decimater::ModQuadricT<OpenTriMesh>::Handle quadric;
    dec.add(quadric);
    dec.module(quadric).unset_max_err();
    OpenMesh::Decimater::ModHausdorffT<OpenTriMesh>::Handle hausdorff;
    dec.add(hausdorff);
    dec.module(hausdorff).set_tolerance(o.max_error);
    OpenMesh::Decimater::ModNormalFlippingT<OpenTriMesh>::Handle flipping;
    dec.add(flipping);
    dec.module(flipping).set_max_normal_deviation(o.max_normal_deviation_deg);
    ModSimpleStarT<OpenTriMesh>::Handle simple_star;
    dec.add(simple_star);
    OpenMesh::Decimater::ModAspectRatioT<OpenTriMesh>::Handle aspect;
    if (o.max_aspect_ratio > 0) {
      dec.add(aspect);
      dec.module(aspect).set_aspect_ratio(float(o.max_aspect_ratio));
    }
    if (!dec.initialize()) {
      throw Error(ErrorCode::Unsupported, "decimate", "decimate: the decimater did not start");
    }
    if (o.target_triangles > 0) {
      dec.decimate_to_faces(0, o.target_triangles);
    } else {
      dec.decimate();
    }
  }
  om.garbage_collection();
  mesh = detail::from_openmesh(om);
  st.triangles_after = mesh.triangles.size();
  st.vertices_after = mesh.vertices.size();
  st.reached_target = o.target_triangles == 0 || st.triangles_after <= o.target_triangles;

  if (st.triangles_after < st.triangles_before) {
    const detail::TriangleGrid grid(mesh);
    for (const Vec3& p : before) st.max_error = std::max(st.max_error, grid.distance(p));
  }
  if (o.surface_distance) {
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
