// SPDX-License-Identifier: MIT
// Private: the OCCT side of the BRep lowering (included only by src/exchange/step/*.cpp).
#pragma once

#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <map>
#include <string>
#include <vector>

#include "frep/geometry.hpp"
#include "frep/mesh/tri_mesh.hpp"
#include "frep/model/shape.hpp"

namespace frep::exchange::step {

/// Solids already made for some nodes (the mesh-based parts of a body), by node identity.
using Substitutes = std::map<const model::Node*, TopoDS_Shape>;

/// The exact BRep of `s` inside `world` (outside it the result may differ from the model:
/// unbounded operands are clipped to it). Nodes in `substitutes` are taken from there.
/// Throws Error(Unsupported) for a node without an exact lowering, Error(Evaluation) when an
/// OCCT operation fails. Spheres are made with their poles on the coordinate axis
/// `sphere_axis` (0 x, 1 y, 2 z): the same solid, with other faces and seams. A helical sweep
/// is one turn's pipe and translated copies of it, sewn; with `one_pipe_sweeps`, one pipe of
/// all its turns (the same solid with longer faces, which OCCT's booleans get right in other
/// cases).
TopoDS_Shape lower_exact(const model::Shape& s, const Box3& world, const Substitutes& substitutes,
                         int sphere_axis = 2, bool one_pipe_sweeps = false);

/// An InvoluteGear node as a solid: prism (spur) or twisted pipe shell (helical, double
/// helical) of the exact outline (lower_gear.cpp).
TopoDS_Shape lower_gear(const model::Shape& gear);
/// A Rack node as a prism of its outline (lower_gear.cpp).
TopoDS_Shape lower_rack(const model::Shape& rack);
/// A boolean of prisms along z (cylinders, spur gears, racks, moved and turned about z), at
/// least one of them a gear or a rack, over ranges that make it one (a ring gear's tooth spaces
/// cut from its rim, a gear's bore) as the prism of the boolean of their sections: one planar
/// boolean instead of a 3D one (lower_gear.cpp). A null shape for anything else, and when the
/// section is not one face.
TopoDS_Shape lower_prism_boolean(const model::Shape& s);
/// A gear (spur or helical, InvoluteGear) less a torus about its axis that reaches into its
/// teeth only, and less a bore through it (a throated worm wheel: difference(difference(gear,
/// bore), torus) or the same without the bore), built without a boolean of the whole gear: one
/// tooth cut by the torus, its faces and the root face between teeth turned round to every tooth,
/// sewn to the end faces (cut in their plane) and the bore (lower_gear.cpp). A null shape for
/// anything else, and when the pieces do not sew into one valid solid; throws Error(Evaluation)
/// when OCCT fails on a piece.
TopoDS_Shape lower_throated_gear(const model::Shape& s);
/// A BevelGear node as a solid sewn from its cones' faces (lower_bevel.cpp). Throws
/// Error(Unsupported) where bevel_gear_lowers() is false.
TopoDS_Shape lower_bevel_gear(const model::Shape& gear);
/// A BevelGear node less a bore (a cylinder about its axis, moved along it, through both of
/// its flat discs) as one sewn solid, the bore's holes in the discs and its cylinder among the
/// faces: no boolean (lower_bevel.cpp). A null shape for anything else and when the sewn solid
/// is not valid; throws Error(Evaluation) when OCCT fails on a piece.
TopoDS_Shape lower_bored_bevel_gear(const model::Shape& s);

/// A cylinder about the z axis (radius `rc`, from z = `za` to `zb`) united with a helical sweep
/// about it of `n` whole turns of `pitch` along a helix of radius `spine_radius`, sewn without a
/// boolean (lower_thread.cpp): every turn's sweep of `cap` (the sweep's profile outside the
/// cylinder, in the half-plane y = 0, x > 0; one face, one wire, one edge on the cylinder),
/// closed by the cylinder's bands between the turns, `cap` at both ends and the cylinder beyond
/// the helix. A null shape where that does not apply.
TopoDS_Shape thread_on_core(const TopoDS_Face& cap, double rc, double za, double zb, double pitch,
                            int n, double spine_radius);
/// The thread on a core of thread_on_core(), moved by `place` (a rigid map that keeps the z
/// axis and its direction), fused with the solids `fuse`, intersected with `common` (when not
/// null) and the solids `cut` cut from it, where the fused and cut solids meet only the thread's
/// first turns and the common's boundary only its last turns: the booleans are
/// made with those turns alone (a few faces each instead of all the turns', which OCCT's
/// booleans classify one by one), and the middle turns are sewn in between. A null shape where
/// that does not apply (the solids reach the middle turns, the common does not hold the
/// thread's section below its boundary) or an operation fails.
TopoDS_Shape thread_on_core_with_ends(const TopoDS_Face& cap, double rc, double za, double zb,
                                      double pitch, int n, double spine_radius, const Mat4& place,
                                      const std::vector<TopoDS_Shape>& fuse,
                                      const TopoDS_Shape& common,
                                      const std::vector<TopoDS_Shape>& cut);

/// A closed solid of one planar face per triangle of `mesh` (closed, outward oriented, shared
/// vertices), with coplanar neighbours merged when `merge_coplanar`. Throws Error(Evaluation)
/// when the result does not pass BRepCheck_Analyzer.
TopoDS_Shape mesh_to_solid(const mesh::TriMesh& mesh, bool merge_coplanar);

/// How far the faces of `brep` stray from the surface of `model` (surface_check.cpp), sampled on
/// each face at the (u, v) centres of triangles of the faces' triangulations with `deflection`
/// (mm; made when missing, left on the shape), about 20000 in all shared out by face area and at
/// least 40 on each face (all of a face's triangles when it has fewer): the largest
/// distance estimate |F| / |∇F| of the model's field, where the field does not change sign
/// across the face within 1.5 deflections. A wrong boolean result (a bore lost from a nut's
/// hole) has faces far off the model; an exact BRep of it is within its approximations (1e-4
/// mm and less). `worst`, when given, receives the point that strays most. Infinite when a face
/// has no triangulation.
double surface_deviation(const TopoDS_Shape& brep, const model::Shape& model, double deflection,
                         Vec3* worst = nullptr);

}  // namespace frep::exchange::step
