// SPDX-License-Identifier: MIT
// Direct tessellation of parametric surfaces r(u, v) (paper eq. 3-6, 9, 10): rows of the
// parameter domain sampled to the resolution and refined where the surface curves, seams
// welded, poles collapsed to one vertex, open surfaces thickened into solids.
#pragma once

#include <atomic>
#include <functional>

#include "frep/mesh/tri_mesh.hpp"
#include "frep/model/shape.hpp"

namespace frep::mesh {

/// Options of mesh_parametric(). Every field has a default.
struct ParametricMeshOptions {
  /// Target edge length in mm (in the shape's own coordinates, after its transforms); <= 0
  /// picks 1/100 of the largest side of the surface's box, like mesh_shape().
  double resolution = 0;
  /// Largest chord error in mm: the distance, along the surface normal, between the middle of
  /// every mesh edge and the surface point of the middle parameter; edges are halved until it
  /// holds, down to resolution / 16 (so a cusp or crease of the surface stops the refinement).
  /// <= 0 picks resolution / 100.
  double tolerance = 0;
  /// Largest triangle count accepted before refusing (the message gives the estimate).
  std::size_t max_triangles = std::size_t(64) << 20;
  /// Called with the fraction done in [0, 1].
  std::function<void(double)> progress = {};
  /// Set to true from anywhere to stop; mesh_parametric() then throws Error(Cancelled).
  const std::atomic<bool>* cancel = nullptr;
};

/// True when `shape` is a parametric surface node under zero or more transforms (translate,
/// rotate, scale, shear, affine): the shapes mesh_parametric() takes.
bool is_parametric_chain(const model::Shape& shape);

/// True when mesh_shape() hands `shape` to mesh_parametric(): a parametric chain without
/// thickness that bounds a solid by itself (a closed surface, or the paper's capped cylinder
/// and cone). A shell (thickness > 0) stays with the field mesher: its distance-field shell is
/// a valid solid even where offset sheets would cross (the seashell's axis, see below).
bool prefers_direct_tessellation(const model::Shape& shape);

/// Tessellates a parametric surface directly, without a field.
///
/// How: the domain is cut into rows of constant parameter (constant v, or constant u when
/// the poles are on the u sides, so that rows shrink towards the poles). Each row gets its own
/// samples, spaced evenly along its length at about `resolution` and halved where the middle
/// of a row edge is further than `tolerance` from the surface; rows are added between two
/// rows until the edges across them (the zipper's, below) meet the same two limits. Neighbouring
/// rows are zipped into triangles in parameter order, so the mesh is conforming. A periodic
/// direction is welded at its seam, a pole side becomes one vertex with a fan of triangles (rows
/// near a pole are short, so they have few samples and the fan has no slivers). Vertices lie on the
/// surface up to rounding; triangles are counter-clockwise seen from outside (positive signed
/// volume). Transforms above the surface node are applied to the vertices.
///
/// Solids: a closed surface (sphere, ellipsoid, torus) gives a closed mesh. The paper's
/// cylinder and cone (eq. 5, 6) are capped with flat fans at their open rims, as their solids
/// are defined. With domain.thickness > 0 the surface is offset by thickness / 2 both ways
/// along its normal, the two sheets joined at open rims by a strip: a shell, closed; where the
/// surface curves tighter than thickness / 2 (near a pole of the seashell) the offset shrinks
/// to 0.45 times the local radius of curvature so the sheets do not fold. The sheets can still
/// cross where the surface meets itself or has a cusp: the paper's seashell (eq. 10) touches
/// its axis along v = π, where its cross-sections turn a cuspidal edge, so its thickened mesh
/// is closed and oriented but self-intersecting there (validate() reports it).
///
/// Throws Error(InvalidParameter) when `shape` is not such a chain, for an open surface with
/// thickness 0 (naming the thickness and the valid range), for options out of range, and when
/// the estimate exceeds max_triangles; Error(Unsupported) for poles on both parameter
/// directions; Error(Evaluation) where r(u, v) is not finite (off a pole side);
/// Error(Cancelled) on cancel.
TriMesh mesh_parametric(const model::Shape& shape, const ParametricMeshOptions& options = {});

}  // namespace frep::mesh
