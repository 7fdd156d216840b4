// SPDX-License-Identifier: MIT
// Boundary representations of model bodies on OpenCASCADE, handed out as OCCT's BREP text so
// that no OCCT type appears here: exact solids where the model is analytic (spheres, ellipsoids,
// boxes, cylinders, cones, tori, half-spaces, ellipsoid/cylinder/cone quadrics, affine maps,
// sharp booleans, arrays, helical sweeps, involute gears and racks with B-spline flanks through
// the exact involute points, and constant-radius rounds whose operands meet at right angles,
// which are rolling-ball fillets), solids of planar faces from the certified, decimated mesh
// elsewhere (other blends, formulas, parametric surfaces). The STEP writer (step_writer.hpp) and
// the FreeCAD workbench use it; FreeCAD reads the text with
// Part.Shape().importBrepFromString(text).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "frep/exchange/frep_reader.hpp"
#include "frep/geometry.hpp"
#include "frep/model/shape.hpp"

namespace frep::exchange {

/// How a body becomes a BRep.
enum class BrepMode {
  Exact,  ///< analytic lowering only; a body with a non-analytic node is refused (Unsupported)
  Mesh,   ///< every body from its mesh (planar faces)
  Auto,   ///< exact where the body (or a sharp-boolean operand of it) is analytic, else mesh
};

/// "exact", "mesh" or "auto"; throws Error(InvalidParameter) naming the valid spellings.
BrepMode parse_brep_mode(std::string_view text);
std::string_view to_string(BrepMode mode);

/// Options of to_brep() and brep_string(). Every field has a default.
struct BrepOptions {
  BrepMode mode = BrepMode::Auto;
  /// Most planar (triangle) faces the mesh-based parts of one call may have in total, > 0.
  /// Without mesh_tolerance or mesh_error, decimation meets it by a bound up to 16 times its
  /// default. A model whose meshes still do not get under it (or not within a given
  /// mesh_tolerance or mesh_error) is refused with the numbers (Error(InvalidParameter), where()
  /// "face_budget").
  std::size_t face_budget = 20000;
  /// Largest distance (mm) of the mesh-based faces from the true surface; > 0 meshes them by
  /// mesh_to_tolerance() (mesh_resolution, if set, caps its cell; mesh_error is unused).
  /// 0: a uniform mesh of mesh_resolution decimated within mesh_error, its volume balanced
  /// (mesh::balance_volume()).
  double mesh_tolerance = 0;
  /// Mesher cell size in mm; <= 0 picks 1/40 of the meshed part's largest side.
  double mesh_resolution = 0;
  /// Largest distance (mm) decimation may move the surface away from the certified mesh's
  /// vertices; <= 0 picks 1/1000 of the meshed part's largest side.
  double mesh_error = 0;
  /// Mesher threads; 0 uses every hardware thread.
  int threads = 0;
  /// Merge coplanar neighbouring triangles of mesh-based parts into one face.
  bool merge_coplanar = true;
  /// Set to true from anywhere to stop; then Error(Cancelled) is thrown.
  const std::atomic<bool>* cancel = nullptr;
  /// Receives one line per body that is (partly) mesh-based, saying why; may be empty.
  std::function<void(const std::string&)> note = {};
};

/// One body as a BRep, with what was measured on it.
struct BrepBody {
  std::string name;  ///< the body's name (a STEP product name)
  /// OCCT BREP text (BRepTools::Write) of the solid(s); empty in StepReport::bodies.
  std::string brep;
  bool exact = false;  ///< every face comes from the analytic model (no mesh part)
  /// The node kind that forced a mesh ("round_union", "implicit", ...); empty when exact.
  std::string mesh_reason;
  std::size_t solids = 0;     ///< solids in the shape (a bearing body may hold several)
  std::size_t faces = 0;      ///< faces in the shape
  std::size_t triangles = 0;  ///< planar faces that came from the mesh (before merging)
  /// Largest distance (mm) of the mesh-based faces from the model's true surface, sampled at
  /// the triangles' centroids and edge midpoints as |F| / |∇F|; 0 when exact.
  double mesh_error = 0;
  double volume = 0;  ///< mm³, of the BRep (BRepGProp)
  double area = 0;    ///< mm², of the BRep's faces (BRepGProp)
  Box3 bbox;          ///< mm, of the BRep (BRepBndLib, without the enlarging tolerance)
  std::optional<std::array<double, 3>> color;  ///< RGB in [0, 1], from the body's material
};

/// The BReps of `bodies` (one per body, in order). Each is checked with BRepCheck_Analyzer.
/// Throws frep::Error: Unsupported in exact mode for a non-analytic body (naming the body and
/// the node kind), InvalidParameter over the face budget (with the triangle counts and the
/// option that lifts it), Evaluation for an OCCT failure or an invalid result (one line), the
/// mesher's errors, Cancelled.
std::vector<BrepBody> to_brep(const std::vector<Body>& bodies, const BrepOptions& options = {});

/// BREP text of one shape (a body named "shape"); see to_brep() for the failures.
std::string brep_string(const model::Shape& shape, const BrepOptions& options = {});

/// The first node (depth first, children in order) of `shape` that has no exact lowering,
/// as its kind name ("round_union"); nullopt when the whole shape lowers exactly. Cheap (no
/// OCCT): a model-layer walk.
std::optional<std::string> first_non_exact(const model::Shape& shape);

}  // namespace frep::exchange
