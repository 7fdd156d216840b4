// SPDX-License-Identifier: MIT
// Conversion between TriMesh and the OpenMesh half-edge mesh.
#include "openmesh_bridge.hpp"

#include <string>
#include <vector>

#include "frep/error.hpp"

namespace frep::mesh::detail {

OpenTriMesh to_openmesh(const TriMesh& mesh, const char* owner) {
  OpenTriMesh om;
  om.reserve(mesh.vertices.size(), 3 * mesh.triangles.size() / 2, mesh.triangles.size());
  for (const Vec3& p : mesh.vertices) om.add_vertex(to_om(p));
  const std::size_t n = mesh.vertices.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const bool in_range = t[0] < n && t[1] < n && t[2] < n;
    OpenTriMesh::FaceHandle fh;
    if (in_range && t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) {
      fh = om.add_face(om.vertex_handle(t[0]), om.vertex_handle(t[1]), om.vertex_handle(t[2]));
    }
    if (!fh.is_valid()) {
      throw Error(ErrorCode::InvalidParameter, "mesh",
                  std::string(owner) + ": triangle " + std::to_string(f) + " (" +
                      std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
                      std::to_string(t[2]) +
                      ") has a bad index or makes the mesh non-manifold; valid: a closed, "
                      "oriented 2-manifold mesh");
    }
  }
  return om;
}

TriMesh from_openmesh(const OpenTriMesh& om) {
  TriMesh out;
  std::vector<std::uint32_t> index(om.n_vertices(), 0);
  out.vertices.reserve(om.n_vertices());
  for (const auto vh : om.vertices()) {  // skips deleted vertices
    index[vh.idx()] = std::uint32_t(out.vertices.size());
    out.vertices.push_back(to_vec(om.point(vh)));
  }
  out.triangles.reserve(om.n_faces());
  for (const auto fh : om.faces()) {
    Triangle t{};
    int i = 0;
    for (const auto vh : om.fv_range(fh)) t[i++] = index[vh.idx()];
    out.triangles.push_back(t);
  }
  return out;
}

}  // namespace frep::mesh::detail
