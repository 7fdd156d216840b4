// SPDX-License-Identifier: MIT
// The meshing of the STEP writer's mesh-based bodies: each subtree meshed (to a tolerance, or
// uniformly and decimated on its field), the face budget met by a coarser decimation, the volume
// balanced. The OCCT solids are made of these meshes elsewhere (mesh_solid.cpp).
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "frep/exchange/brep.hpp"
#include "frep/exchange/native_plan.hpp"
#include "frep/mesh/tri_mesh.hpp"
#include "frep/model/primitives.hpp"

namespace frep::exchange::step {

/// Four significant digits, for messages.
inline std::string four_digits(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

/// One meshed subtree on its way to a solid.
struct MeshJob {
  std::size_t body = 0;
  MeshPart part{model::sphere(1), Box3::empty()};
  mesh::TriMesh mesh;
  std::size_t triangles = 0;  // from the mesher
  double max_error = 0;       // decimation bound used, mm
  double surface_error = 0;   // measured, mm
  std::string reason;
};

/// Meshes every job's part (of bodies[job.body]) by the options' tolerance, or uniformly and
/// decimated, within the face budget; throws Error(InvalidParameter, "face_budget") when the
/// meshes cannot be brought under it.
void mesh_jobs(std::vector<MeshJob>& jobs, const std::vector<Body>& bodies, const BrepOptions& o);

}  // namespace frep::exchange::step
