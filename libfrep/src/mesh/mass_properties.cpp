// SPDX-License-Identifier: MIT
// Exact polyhedral mass properties: every triangle closes a signed tetrahedron with a
// reference point, and the tetrahedra's closed-form integrals are summed.
#include "frep/mesh/mass_properties.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "frep/error.hpp"

namespace frep::mesh {

MassProperties mass_properties(const TriMesh& mesh, double density_kg_m3) {
  require(std::isfinite(density_kg_m3) && density_kg_m3 >= 0, "mass_properties", "density",
          density_kg_m3, "a finite value >= 0 in kg/m3");
  const std::size_t nv = mesh.vertices.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (std::uint32_t v : mesh.triangles[f]) {
      if (v >= nv) {
        throw Error(ErrorCode::InvalidParameter, "mesh",
                    "mass_properties: triangle " + std::to_string(f) + " has vertex index " +
                        std::to_string(v) + "; valid: below the " + std::to_string(nv) +
                        " vertices");
      }
    }
  }

  // The box centre as the tetrahedra's apex: the sums then stay of the part's size, not of
  // its distance from the origin, and keep their digits.
  const Box3 box = bounding_box(mesh);
  const Vec3 o = box.is_empty() ? Vec3::Zero() : box.center();
  // With d = a · (b × c), six times the tetrahedron's signed volume:
  //   ∫ 1 dV = d / 6,   ∫ x dV = d / 24 (a + b + c),
  //   ∫ x xᵀ dV = d / 120 (a aᵀ + b bᵀ + c cᵀ + s sᵀ),  s = a + b + c
  // (the apex at 0 adds nothing); oriented triangles make the signs cancel outside the solid.
  double six_volume = 0, twice_area = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  for (const Triangle& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - o;
    const Vec3 b = mesh.vertices[t[1]] - o;
    const Vec3 c = mesh.vertices[t[2]] - o;
    const double d = a.dot(b.cross(c));
    const Vec3 s = a + b + c;
    six_volume += d;
    first += d * s;
    second += d * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    twice_area += (b - a).cross(c - a).norm();
  }
  MassProperties p;
  p.volume = six_volume / 6;
  p.area = twice_area / 2;
  if (!(p.volume > 0)) {
    throw Error(ErrorCode::InvalidParameter, "mesh",
                "mass_properties: the mesh encloses a volume of " + format_number(p.volume) +
                    " mm3; valid: > 0 (a closed, outward-oriented mesh)");
  }
  const Vec3 g = first / 24 / p.volume;  // centroid relative to o
  p.centroid = o + g;
  // ∫ (x - centroid)(x - centroid)ᵀ dV, then moved to the origin by the parallel-axis rule.
  const Mat3 spread = second / 120 - p.volume * g * g.transpose();
  const Mat3 spread_origin = spread + p.volume * p.centroid * p.centroid.transpose();
  p.density = density_kg_m3;
  const double kg_per_mm3 = density_kg_m3 * 1e-9;
  p.mass = kg_per_mm3 * p.volume;
  const auto inertia_of = [&](const Mat3& c) {
    const Mat3 i = kg_per_mm3 * (c.trace() * Mat3::Identity() - c);
    return Mat3(0.5 * (i + i.transpose()));  // exactly symmetric
  };
  p.inertia = inertia_of(spread);
  p.inertia_origin = inertia_of(spread_origin);
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(p.inertia);
  p.principal_moments = eigen.eigenvalues();
  p.principal_axes = eigen.eigenvectors();
  if (p.principal_axes.determinant() < 0) p.principal_axes.col(2) *= -1;
  return p;
}

}  // namespace frep::mesh
