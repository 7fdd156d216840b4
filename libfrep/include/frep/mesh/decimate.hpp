// SPDX-License-Identifier: MIT
// Error-bounded decimation of a closed mesh (for FreeCAD and STEP, where every triangle costs):
// edge collapses ordered by quadric error, each allowed only while the removed vertices stay
// within a distance bound of the new surface, so the result stays closed and 2-manifold.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>

#include "frep/geometry.hpp"
#include "frep/mesh/tri_mesh.hpp"

namespace frep::mesh {

/// Options of decimate(). Every field has a default.
struct DecimateOptions {
  /// Face budget: stop once the mesh has at most this many triangles. 0 = no budget, collapse
  /// for as long as max_error allows.
  std::size_t target_triangles = 0;
  /// Largest distance (mm, > 0) from any vertex of the input to the decimated surface; a
  /// collapse that would exceed it is refused (one-sided Hausdorff bound, checked on every
  /// vertex removed so far). Default: 0.01 mm.
  double max_error = 0.01;
  /// Largest turn of a triangle's normal in one collapse, degrees in (0, 180): refuses
  /// collapses that fold or flip triangles.
  double max_normal_deviation_deg = 45;
  /// Largest aspect ratio (longest edge over its height, >= 1) a collapse may create, unless
  /// it improves on the worst ratio around it; 0 = no aspect-ratio constraint.
  double max_aspect_ratio = 0;
  /// Optional distance from a point to the true surface (mm, >= 0), e.g. |F| / |∇F| of the
  /// shape's field. Measures DecimateStats::max_surface_error, and with bound_surface_distance
  /// also bounds the collapses.
  std::function<double(const Vec3&)> surface_distance = {};
  /// With surface_distance: refuse a collapse after which a point of a changed triangle (the
  /// lattice of its edge quarters and three inner points) lies further than max_error from the true
  /// surface, so the result keeps within max_error of the surface itself, not only of the input
  /// mesh.
  bool bound_surface_distance = false;
  /// With bound_surface_distance and no target_triangles: makes one surface distance for each
  /// worker thread (surface_distance itself need not be thread-safe). decimate() then cuts a
  /// large mesh into slabs across its longest side and decimates them at once, their seams
  /// last; the result does not depend on `threads`.
  std::function<std::function<double(const Vec3&)>()> surface_distance_per_worker = {};
  /// Worker threads for the slabs (0: every core).
  int threads = 1;
  /// Set to true from anywhere to stop; decimate() then throws Error(Cancelled) and leaves
  /// the mesh as it was.
  const std::atomic<bool>* cancel = nullptr;
};

/// What decimate() did, with the errors measured after the fact.
struct DecimateStats {
  std::size_t triangles_before = 0, triangles_after = 0;
  std::size_t vertices_before = 0, vertices_after = 0;
  /// The budget was met (always true without one).
  bool reached_target = true;
  /// Slabs decimated at once (DecimateOptions::surface_distance_per_worker); 1: the whole mesh.
  std::size_t slabs = 1;
  /// Largest distance (mm) from an input vertex to the decimated surface, measured exactly
  /// (point-to-triangle over a grid of the new triangles). Decimation keeps the positions of
  /// the vertices it keeps, so the opposite direction, new vertices to the old surface, is 0.
  double max_error = 0;
  /// Largest surface_distance at the centroid and edge midpoints of every new triangle (where
  /// a coarse triangle strays furthest from the true surface); -1 without surface_distance,
  /// or with bound_surface_distance (whose caller measures the result itself).
  double max_surface_error = -1;
};

/// Peak bytes decimate() allocates per input triangle (OpenMesh's connectivity, quadrics and
/// heap; measured 350 on a 1.8 M triangle sphere), for estimates made before meshing.
inline constexpr double kDecimateBytesPerTriangle = 400;

/// Decimates `mesh` in place by half-edge collapses (quadric error order), keeping it closed
/// and 2-manifold (collapses obey the link condition) and its orientation. No collapse makes a
/// changed triangle cross or fold over the triangles around it (exact test, at the moment of
/// the collapse), so a mesh free of self-intersections stays so unless two separate sheets
/// closer than max_error meet. The input must be a 2-manifold mesh; a closed one stays closed.
/// Throws Error(InvalidParameter) naming the option out of range, or the first triangle that makes
/// the mesh non-manifold.
DecimateStats decimate(TriMesh& mesh, const DecimateOptions& options = {});

}  // namespace frep::mesh
