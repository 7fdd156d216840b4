// SPDX-License-Identifier: MIT
// Meshing of the STEP writer's mesh-based bodies (mesh_bodies.hpp).
#include "mesh_bodies.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "frep/field/gradient_eval.hpp"
#include "frep/field/tape.hpp"
#include "frep/mesh/decimate.hpp"
#include "frep/mesh/mass_properties.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/mesh/tolerance.hpp"

namespace frep::exchange::step {
namespace {

// Decimates job `j`'s mesh (of `s`) within j.max_error of its vertices, and to at most
// `target` triangles (0: no target), measuring its distance from the field.
void decimate_on_field(MeshJob& j, const model::Shape& s, std::size_t target) {
  auto grad = std::make_shared<field::GradientEvaluator>(field::compile(s));
  mesh::DecimateOptions d;
  d.max_error = j.max_error;
  d.target_triangles = target;
  d.surface_distance = [grad](const Vec3& p) {
    const auto vg = grad->eval(p);
    const double g = vg.gradient.norm();
    return g > 0 ? std::abs(vg.value) / g : 0.0;
  };
  const mesh::DecimateStats st = mesh::decimate(j.mesh, d);
  j.surface_error = std::max(st.max_surface_error, 0.0);
}

// Without a tolerance: a uniform mesh decimated within mesh_error of its own vertices. Cells of
// mesh_resolution, or 1/40 of the side checked against 1/80: kept when both have as many shells
// and volumes within 0.6 % (the error falls with the square of the cell); else the 1/80 mesh, or,
// when their numbers of shells differ (a thin blade that a coarse mesh breaks into pieces), the
// 1/160 one. mesh_jobs() balances its volume once the face budget is met (the chords' sag, all
// on one side of a convex face, took 0.6-1 % of a handle's or a gear wheel's volume).
void decimated_uniform_mesh(MeshJob& j, const model::Shape& s, mesh::MeshOptions mo,
                            const BrepOptions& o) {
  const Box3 b = field::bounds(s);
  // Decimation holds the whole mesh in OpenMesh (connectivity, quadrics, a heap): refused by
  // the mesher's estimate before any of it is allocated.
  mo.extra_bytes_per_triangle = mesh::kDecimateBytesPerTriangle;
  if (o.mesh_resolution > 0) {
    mo.resolution = o.mesh_resolution;
    j.mesh = mesh::mesh_shape(s, mo);
  } else {
    mo.resolution = b.size().maxCoeff() / 40;
    mesh::TriMesh coarse = mesh::mesh_shape(s, mo);
    mo.resolution /= 2;
    j.mesh = mesh::mesh_shape(s, mo);
    const std::size_t shells = mesh::connected_pieces(j.mesh);
    const double v0 = mesh::mass_properties(coarse).volume;
    const double v1 = mesh::mass_properties(j.mesh).volume;
    if (mesh::connected_pieces(coarse) == shells && std::abs(v1 - v0) <= 6e-3 * std::abs(v1)) {
      j.mesh = std::move(coarse);
    } else if (mesh::connected_pieces(coarse) != shells) {
      mo.resolution /= 2;
      j.mesh = mesh::mesh_shape(s, mo);
    }
  }
  j.triangles = j.mesh.triangles.size();
  j.max_error = o.mesh_error > 0 ? o.mesh_error : b.size().maxCoeff() / 1000;
  decimate_on_field(j, s, 0);
}

// How far the default decimation bound may grow to meet the face budget.
constexpr double kBudgetErrorGrowth = 16;

std::size_t total_triangles(const std::vector<MeshJob>& jobs) {
  std::size_t total = 0;
  for (const MeshJob& j : jobs) total += j.mesh.triangles.size();
  return total;
}

}  // namespace

void mesh_jobs(std::vector<MeshJob>& jobs, const std::vector<Body>& bodies, const BrepOptions& o) {
  std::vector<model::Shape> shapes;
  for (MeshJob& j : jobs) {
    shapes.push_back(clipped(j.part));
    const model::Shape& s = shapes.back();
    mesh::MeshOptions mo;
    mo.threads = o.threads;
    mo.cancel = o.cancel;
    if (o.mesh_tolerance > 0) {
      mo.resolution = o.mesh_resolution;
      mesh::ToleranceStats st;
      j.mesh = mesh::mesh_to_tolerance(s, o.mesh_tolerance, mo, &st);
      j.triangles = st.uniform_triangles;
      j.max_error = o.mesh_tolerance;
      j.surface_error = st.max_deviation;
    } else {
      decimated_uniform_mesh(j, s, mo, o);
    }
  }
  std::size_t total = total_triangles(jobs);
  // The face budget is met by a coarser decimation, never by dropping a body: each decimated
  // mesh gets its share of the budget, and its bound may grow up to kBudgetErrorGrowth times
  // the default (a user's mesh_error or tolerance is kept as given).
  if (total > o.face_budget && o.mesh_tolerance <= 0 && o.mesh_error <= 0) {
    const std::size_t before = total;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      MeshJob& j = jobs[i];
      const std::size_t share = std::max<std::size_t>(
          4, std::size_t(double(o.face_budget) * double(j.mesh.triangles.size()) / double(before)));
      if (j.mesh.triangles.size() <= share) continue;
      j.max_error *= kBudgetErrorGrowth;
      decimate_on_field(j, shapes[i], share);
    }
    total = total_triangles(jobs);
  }
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (o.mesh_tolerance <= 0) {
      mesh::MeshOptions mo;
      mo.threads = o.threads;
      mo.cancel = o.cancel;
      mesh::balance_volume(shapes[i], jobs[i].mesh, jobs[i].surface_error, mo);
    }
  if (total > o.face_budget) {
    std::string detail;
    for (const MeshJob& j : jobs) {
      if (!detail.empty()) detail += "; ";
      detail += "body '" + bodies[j.body].name + "': " + std::to_string(j.triangles) +
                " triangles from the mesher, " + std::to_string(j.mesh.triangles.size()) +
                " after decimation within " + four_digits(j.max_error) + " mm";
    }
    throw Error(
        ErrorCode::InvalidParameter, "face_budget",
        "step: the mesh-based parts need " + std::to_string(total) +
            " planar faces, over the face budget of " + std::to_string(o.face_budget) + " (" +
            detail + "); raise it with --face-budget " + std::to_string(total) +
            (o.mesh_tolerance > 0 ? " or give a larger --tolerance" : " or allow a coarser mesh"));
  }
}

}  // namespace frep::exchange::step
