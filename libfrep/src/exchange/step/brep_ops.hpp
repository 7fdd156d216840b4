// SPDX-License-Identifier: MIT
// Private: the general OCCT operations the BRep lowering is made of (brep_ops.cpp): booleans,
// fuses and sewing of pieces, moves and maps, and small conversions. Included only by
// src/exchange/step/*.cpp; what is particular to one kind of solid stays in its lower_*.cpp.
#pragma once

#include <GProp_GProps.hxx>
#include <TopAbs_ShapeEnum.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Wire.hxx>
#include <cstddef>
#include <gp_Pnt.hxx>
#include <gp_Trsf.hxx>
#include <string>
#include <vector>

#include "frep/geometry.hpp"
#include "frep/model/shape.hpp"

namespace frep::exchange::step {

/// π, for the angles OCCT takes in radians.
inline constexpr double kPi = 3.14159265358979323846;

/// Throws Error(Evaluation) "step: OpenCASCADE <what> failed": an OCCT operation that should
/// not fail did, and the lowering has nothing to fall back on.
[[noreturn]] void occt_failed(const std::string& what);

/// The point `v` (mm).
gp_Pnt pnt(const Vec3& v);
/// The point `p` of the plane z = 0 (mm).
gp_Pnt pnt(const Vec2& p);

/// A compound of `parts` (empty: an empty compound, the empty solid).
TopoDS_Shape compound(const std::vector<TopoDS_Shape>& parts);

/// The volume of the solids of `s` (mm³; negative for a solid oriented inward).
double volume(const TopoDS_Shape& s);

/// The number of sub-shapes of `type` in `s` (each counted as often as it is reached).
std::size_t count(const TopoDS_Shape& s, TopAbs_ShapeEnum type);

/// Every face of `s` a plane: the fixed Gauss rule then integrates exactly (polygons bounded by
/// lines), at a fraction of the adaptive rule's cost on a mesh-based body's thousands of faces.
bool all_planar(const TopoDS_Shape& s);

/// Volume (`volume`) or surface properties of `s`: adaptive within `eps` (the fixed rule is off
/// by up to 0.4 % on B-spline faces), or the fixed rule where it is exact (all_planar()).
GProp_GProps properties(const TopoDS_Shape& s, double eps, bool volume);

/// A boolean operation: the union, intersection or difference of an object and its tools.
enum class Bop { Fuse, Common, Cut };

/// How boolean() and try_boolean() run OCCT's boolean.
struct BooleanOptions {
  /// Merge faces and edges split only by the operation (two boxes' coplanar sides), so the file
  /// has the faces a designer would draw; kept only where the merged result is valid and of the
  /// same volume, and skipped on free-form faces (default true).
  bool simplify = true;
  /// OCCT's check that no operand is inside out, which classifies a point against each one (a
  /// tenth of a second for a threaded core of 160 swept faces). Off by default: the operands are
  /// solids the lowering made, oriented outward, and the writer checks every exact body against
  /// the model anyway.
  bool check_inverted = false;
};

/// One boolean of `object` with all `tools` at once (their union for Fuse and Cut; Common takes
/// several tools as their union too, so intersect one at a time). Throws Error(Evaluation) when
/// OCCT fails.
TopoDS_Shape boolean(Bop op, const TopoDS_Shape& object, const std::vector<TopoDS_Shape>& tools,
                     const BooleanOptions& options = {});
/// boolean(), or a null shape when OCCT fails (for callers with another construction to fall
/// back on).
TopoDS_Shape try_boolean(Bop op, const TopoDS_Shape& object, const std::vector<TopoDS_Shape>& tools,
                         const BooleanOptions& options = {});
/// The boolean of `piece` with `tools` (not simplified) that passes BRepCheck_Analyzer, or a
/// null shape. OCCT's result of a fuse or a common depends on which operand is the object (an
/// M24 bolt's bottom turns fused to its head are invalid one way and right the other), so for
/// those the first tool is tried as the object first, then `piece`; a cut is tried as given.
TopoDS_Shape valid_boolean(Bop op, const TopoDS_Shape& piece,
                           const std::vector<TopoDS_Shape>& tools);

/// The fuse of solids that meet only on shared faces (a sweep's turns end to end, a double
/// helical gear's halves): the glue option skips the general intersection of their faces.
/// Throws Error(Evaluation), naming `what`, when OCCT fails.
TopoDS_Shape glued_fuse(const std::vector<TopoDS_Shape>& pieces, const std::string& what);

/// How sewn_solid() orients the solid of its shell.
enum class SewnOrientation {
  /// OCCT's classification of a point (BRepLib::OrientClosedSolid), which builds a polyhedron of
  /// every face: always right, and slow on many swept faces.
  Classified,
  /// By the lowest face where that is a plane normal to z (a thread's end disc, a screw head's
  /// top): its normal must point down; classified where there is no such face. 0.08 s less for
  /// a bolt's 168 faces.
  LowestPlane,
};

/// The solid bounded by `faces` (a closed surface whose pieces meet edge to edge within
/// `tolerance` mm), sewn into one shell; a null shape when they do not close one valid solid.
/// Without `check` the solid is not run through BRepCheck_Analyzer (for callers with no other
/// construction to fall back on: the STEP writer checks every body anyway).
TopoDS_Shape sewn_solid(const std::vector<TopoDS_Face>& faces, double tolerance, bool check = true,
                        SewnOrientation orientation = SewnOrientation::Classified);

/// The solid of a sweep's pieces laid end to end along z, each ending on the planar face the
/// next one starts on: every face but those inner caps, sewn (the pipes' ends agree to 1e-6 mm).
/// Much faster than a glued fuse (0.1 s against 5.6 s for a nut's 11 turns); null when a piece
/// does not have two planar caps or the sewing does not close one valid shell.
TopoDS_Shape sewn_pieces(const std::vector<TopoDS_Shape>& pieces);

/// The sweep of `profile` (a wire in the half-plane y = 0, x > 0) by the screw motion about the
/// z axis of `pitch` mm a turn, over `turns` turns from where it lies: a pipe shell along a
/// helix of radius `radius` (mm) whose binormal is held on the z axis, so the section stays in
/// the meridian plane. A solid when `solid` (the profile closed), else the shell of the swept
/// edges; a null shape when OCCT fails.
TopoDS_Shape helical_pipe(const TopoDS_Wire& profile, double radius, double pitch, double turns,
                          bool solid);

/// `s` moved by the rigid map `t` as a location: the geometry is shared, not copied.
TopoDS_Shape transformed(const TopoDS_Shape& s, const gp_Trsf& t);

/// Applies the affine map `m` (bottom row 0 0 0 1): a similarity through gp_Trsf (faces keep
/// their type), anything else through gp_GTrsf (faces become B-splines).
TopoDS_Shape apply_affine(const TopoDS_Shape& s, const Mat4& m);

/// How disc() bounds its face.
enum class DiscEdges {
  /// One closed circle (a seam vertex at angle 0).
  Circle,
  /// Two half circles, split at angles 0 and π: to sew to cylinder faces made in halves.
  Halves,
};

/// The disc of radius `r` (mm) about the z axis in the plane z = `z`, its normal along +z.
TopoDS_Face disc(double r, double z, DiscEdges edges = DiscEdges::Circle);

/// A construction that avoids a boolean (a throated gear, a bored bevel) applied to `s`, or a
/// null shape when it does not apply or fails in OCCT: the caller then makes the boolean, as
/// before the construction existed. Cancellation passes through.
TopoDS_Shape without_boolean(TopoDS_Shape (*construct)(const model::Shape&), const model::Shape& s);

}  // namespace frep::exchange::step
