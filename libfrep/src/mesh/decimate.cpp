// SPDX-License-Identifier: MIT
// decimate(): OpenMesh's decimater with quadric priorities, a Hausdorff bound, a normal-flip
// guard and an optional aspect-ratio guard; the error is then measured on the result.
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

namespace frep::mesh {

using detail::OpenTriMesh;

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
