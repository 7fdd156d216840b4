// SPDX-License-Identifier: MIT
// Mass properties of the solid a closed triangle mesh bounds: volume, area, centroid, inertia.
#pragma once

#include "frep/geometry.hpp"
#include "frep/mesh/tri_mesh.hpp"

namespace frep::mesh {

/// Mass properties of a homogeneous solid. Lengths are millimetres; with the density in kg/m³,
/// the mass is in kg and the inertia tensors are in kg·mm² (multiply by 1e-6 for kg·m²).
struct MassProperties {
  double volume = 0;                   ///< mm³
  double area = 0;                     ///< mm², of the boundary
  Vec3 centroid = Vec3::Zero();        ///< mm, the centre of volume (= of mass)
  double density = 0;                  ///< kg/m³, as given
  double mass = 0;                     ///< kg
  Mat3 inertia = Mat3::Zero();         ///< kg·mm², about the centroid, model axes
  Mat3 inertia_origin = Mat3::Zero();  ///< kg·mm², about the model's origin
  /// kg·mm², the eigenvalues of `inertia`, ascending.
  Vec3 principal_moments = Vec3::Zero();
  /// Columns: the principal axes (unit, right-handed) matching principal_moments.
  Mat3 principal_axes = Mat3::Identity();
};

/// Integrates over the solid bounded by `mesh` exactly (the divergence theorem turns each
/// triangle into a signed tetrahedron; no sampling): exact for the polyhedron itself, so its
/// error against a curved part is the mesh's. `density_kg_m3` >= 0; 0 gives the geometry alone
/// (mass and inertia zero).
/// Preconditions: `mesh` is closed and outward-oriented (see validate()); an open mesh gives
/// numbers that depend on the origin. Throws Error(InvalidParameter) for a negative or
/// non-finite density, an index past the vertices, or an enclosed volume <= 0 (an empty or
/// inward-facing mesh).
MassProperties mass_properties(const TriMesh& mesh, double density_kg_m3 = 0);

}  // namespace frep::mesh
