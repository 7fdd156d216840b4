// SPDX-License-Identifier: MIT
// Meshing to a stated tolerance: the one budget policy of every front end (export, info,
// render, contact, OpenSCAD polyhedra, STEP mesh-based bodies, Python, FreeCAD).
#pragma once

#include <cstddef>

#include "frep/geometry.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/mesh/tri_mesh.hpp"
#include "frep/model/shape.hpp"

namespace frep::mesh {

/// The tolerance used when the user gives none: 1/2000 of the largest side of `bounds`.
double default_tolerance(const Box3& bounds);

/// Checks a user's tolerance against a model's bounds: finite, > 0 and at most the largest
/// side. Throws Error(InvalidParameter) naming `tolerance`, its value and the valid range.
void check_tolerance(double tolerance, const Box3& bounds, const char* owner);

/// What mesh_to_tolerance() did, with the deviation measured on the shape's own field.
struct ToleranceStats {
  double tolerance = 0;               ///< asked, mm
  double cell = 0;                    ///< cell size of the certified mesh that was coarsened
  int passes = 0;                     ///< uniform meshes made to find that cell
  std::size_t uniform_triangles = 0;  ///< triangles of that mesh
  std::size_t triangles = 0;          ///< triangles of the output
  /// Largest |F| / |grad F| (or distance to the region's faces, for a clipped mesh) at the
  /// vertices and the points of the lattice of tenths of every output triangle.
  double max_deviation = 0;
  /// max_deviation <= tolerance. False only when even the finest cell tried did not get
  /// within it (a field whose |F| / |grad F| is not a distance near its creases).
  bool met = true;
  /// The vertices were moved off the surface by their faces' mean sag, so the volume is the
  /// solid's to first order (not less on convex faces); false when that moved the mesh further
  /// than the tolerance or made it invalid, and the mesh keeps its vertices on the surface.
  bool volume_balanced = false;
};

/// Meshes the surface F = 0 of `shape` within `tolerance` mm: a certified uniform mesh at a
/// cell refined until its deviation on the field is at most half the tolerance, then edge
/// collapses (decimate()) each allowed only while the changed triangles stay within the
/// tolerance of the field, and the removed vertices within it of the new surface. Flat faces
/// end as few large triangles, creases keep their vertices (a collapse off a crease cuts it).
/// `options` as for mesh_shape(); options.resolution > 0 caps the cell size. The result is
/// valid like mesh_shape()'s (closed, 2-manifold, outward, free of self-intersections, also
/// with its coordinates rounded to float): checked whole after decimation, which is redone
/// within half the bound when it is not, the certified mesh kept as the last resort. Last, the
/// vertices move by their faces' mean sag (ToleranceStats::volume_balanced; crease vertices
/// only across their curved faces), so the volume is not biased low on convex faces. Throws as mesh_shape() does, and
/// Error(InvalidParameter, "tolerance") for a tolerance out of range or one whose mesh would
/// not fit options.memory_limit (the message names the finest tolerance that fits).
TriMesh mesh_to_tolerance(const model::Shape& shape, double tolerance,
                          const MeshOptions& options = {}, ToleranceStats* stats = nullptr);

/// Moves the vertices of `mesh` (a closed mesh of `shape` whose vertices lie on its surface)
/// by the mean signed distance of their faces from the surface, along their normal (a crease
/// vertex within its flat faces, across its curved ones), no face further than `limit`, so the faces' sag no longer takes volume away on convex faces (nor adds it on
/// concave ones): what mesh_to_tolerance() does last, for meshes made otherwise (STEP's
/// decimated uniform meshes). The moves are kept only when the mesh stays valid and its
/// deviation (as max_deviation()) is at most `limit` mm or what it was before; returns whether
/// they were. Coordinates are not rounded (mesh_to_tolerance() rounds its own to float first).
/// options.region, threads and cancel apply.
bool balance_volume(const model::Shape& shape, TriMesh& mesh, double limit,
                    const MeshOptions& options = {});

/// The deviation measure of ToleranceStats::max_deviation, for tests and front ends: the
/// largest |F| / |grad F| at the vertices and the lattice of tenths of `mesh`'s triangles
/// (points outside `region`, when it is not empty, count by their distance to its faces).
double max_deviation(const model::Shape& shape, const TriMesh& mesh,
                     const Box3& region = Box3::empty(), int threads = 0);

}  // namespace frep::mesh
