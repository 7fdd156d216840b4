// SPDX-License-Identifier: MIT
// The OpenMesh half-edge mesh used by the mesh operations, and its conversion from and to
// TriMesh. Private to the mesh layer: only the .cpp files of the OpenMesh-based operations
// include it, so OpenMesh never reaches a public header.
#pragma once

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "frep/mesh/tri_mesh.hpp"

namespace frep::mesh::detail {

// Double precision, so millimetre coordinates keep the digits TriMesh has; status flags for
// the decimater, normals for smoothing and the normal-flip test.
struct OpenMeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
};

using OpenTriMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMeshTraits>;

/// Builds the half-edge mesh; vertex i and face j keep their indices. Throws
/// Error(InvalidParameter) naming `owner` and the first triangle OpenMesh cannot add (an index
/// out of range, a repeated vertex, or an edge or vertex that would become non-manifold).
OpenTriMesh to_openmesh(const TriMesh& mesh, const char* owner);

/// The live vertices and faces, renumbered densely in handle order.
TriMesh from_openmesh(const OpenTriMesh& mesh);

inline Vec3 to_vec(const OpenMesh::Vec3d& p) {
  return {p[0], p[1], p[2]};
}
inline OpenMesh::Vec3d to_om(const Vec3& p) {
  return {p.x(), p.y(), p.z()};
}

}  // namespace frep::mesh::detail
