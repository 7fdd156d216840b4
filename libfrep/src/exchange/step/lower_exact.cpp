// SPDX-License-Identifier: MIT
// Exact lowering of the model to an OCCT BRep: primitives (BRepPrimAPI), quadrics as maps of
// unit solids, affine maps (gp_Trsf / gp_GTrsf), sharp booleans (BRepAlgoAPI), arrays, and
// helical sweeps (a pipe shell along a helix with a fixed binormal), node by node; the general
// OCCT operations it is made of are in brep_ops.cpp.
#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Common.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Geom2d_Curve.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_MapOfShape.hxx>
#include <TopoDS.hxx>
#include <cmath>
#include <gp_Pln.hxx>
#include <memory>
#include <optional>
#include <set>

#include "brep_ops.hpp"
#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "frep/field/tape.hpp"
#include "frep/model/patterns.hpp"
#include "frep/model/transforms.hpp"
#include "occt.hpp"
#include "plan.hpp"

namespace frep::exchange::step {
namespace {

using model::NodeKind;
using model::Shape;

TopoDS_Shape half_space(const Vec3& normal, double d, const Box3& world) {
  const double len = normal.norm();
  const Vec3 n = normal / len;
  d /= len;
  const Vec3 c = world.center();
  const double radius = 0.5 * world.size().norm();
  const double dist = n.dot(c) - d;
  if (dist > radius) return compound({});  // misses the region: empty
  const double half = radius + std::abs(dist) + 1;
  // A cube with its top face on the plane, covering the region.
  const Vec3 o = c - dist * n;
  const Vec3 xd = n.unitOrthogonal(), yd = n.cross(xd);
  const Vec3 corner = o - half * (xd + yd) - 2 * half * n;
  const gp_Ax2 ax(pnt(corner), gp_Dir(n.x(), n.y(), n.z()), gp_Dir(xd.x(), xd.y(), xd.z()));
  return BRepPrimAPI_MakeBox(ax, 2 * half, 2 * half, 2 * half).Shape();
}

// A sphere about the origin whose poles lie on the coordinate axis `axis` (0 x, 1 y, 2 z).
TopoDS_Shape sphere(double r, int axis) {
  const gp_Dir d(axis == 0 ? 1 : 0, axis == 1 ? 1 : 0, axis == 2 ? 1 : 0);
  const gp_Dir x(axis == 0 ? 0 : 1, 0, axis == 0 ? 1 : 0);
  return BRepPrimAPI_MakeSphere(gp_Ax2(gp_Pnt(0, 0, 0), d, x), r).Shape();
}

TopoDS_Shape quadric(const Shape& s, const Box3& world, int sphere_axis) {
  const auto f = quadric_form(s);
  if (!f) {
    throw Error(ErrorCode::Unsupported, "quadric", "step: this quadric has no exact lowering");
  }
  Mat4 m = Mat4::Identity();
  m.topLeftCorner<3, 3>() = f->linear;
  m.topRightCorner<3, 1>() = f->centre;
  const Box3 u = transform_box(m.inverse(), world);  // the region in unit coordinates
  TopoDS_Shape unit;
  switch (f->kind) {
    case QuadricForm::Kind::Ellipsoid:
      unit = sphere(1.0, sphere_axis);
      break;
    case QuadricForm::Kind::Cylinder: {
      const double z0 = u.lo.z() - 1, z1 = u.hi.z() + 1;
      unit =
          BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, z0), gp_Dir(0, 0, 1)), 1.0, z1 - z0).Shape();
      break;
    }
    case QuadricForm::Kind::Cone: {
      // Each nappe the region reaches, apex at the origin (they touch only there).
      std::vector<TopoDS_Shape> nappes;
      if (u.hi.z() > 0) {
        const double h = u.hi.z() + 1;
        nappes.push_back(
            BRepPrimAPI_MakeCone(gp_Ax2(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), 0, h, h).Shape());
      }
      if (u.lo.z() < 0) {
        const double h = -u.lo.z() + 1;
        nappes.push_back(
            BRepPrimAPI_MakeCone(gp_Ax2(gp_Pnt(0, 0, 0), gp_Dir(0, 0, -1)), 0, h, h).Shape());
      }
      unit = nappes.size() == 1 ? nappes[0] : compound(nappes);
      break;
    }
  }
  return apply_affine(unit, m);
}

// The section of a helical sweep's profile `solid` (bounds `pb`) by the meridian half-plane
// y = 0, x > 0 (u = x, v = z), which the sweep moves by the screw motion.
TopoDS_Shape meridian_section(const TopoDS_Shape& solid, const Box3& pb) {
  const gp_Pln meridian(gp_Ax3(gp_Pnt(0, 0, 0), gp_Dir(0, -1, 0), gp_Dir(1, 0, 0)));
  const TopoDS_Face plane =
      BRepBuilderAPI_MakeFace(meridian, pb.lo.x() / 2, pb.hi.x() + 1, pb.lo.z() - 1, pb.hi.z() + 1);
  return boolean(Bop::Common, plane, {solid});
}

class Lowerer {
 public:
  Lowerer(const Substitutes& subs, int sphere_axis, bool one_pipe)
      : subs_(subs), sphere_axis_(sphere_axis), one_pipe_(one_pipe) {}

  TopoDS_Shape lower(const Shape& s, const Box3& world) {
    if (auto it = subs_.find(s.id()); it != subs_.end()) return it->second;
    const auto P = s.params();
    switch (s.kind()) {
      case NodeKind::Sphere:
        return sphere(P[0], sphere_axis_);
      case NodeKind::Ellipsoid: {
        Mat4 m = Mat4::Identity();
        m.diagonal().head<3>() = Vec3(P[0], P[1], P[2]);
        return apply_affine(sphere(1.0, sphere_axis_), m);
      }
      case NodeKind::Box:
        return BRepPrimAPI_MakeBox(gp_Pnt(-P[0] / 2, -P[1] / 2, -P[2] / 2), P[0], P[1], P[2])
            .Shape();
      case NodeKind::Cylinder:
        return BRepPrimAPI_MakeCylinder(P[0], P[1]).Shape();
      case NodeKind::Cone:
        if (P[0] == P[1]) return BRepPrimAPI_MakeCylinder(P[0], P[2]).Shape();
        return BRepPrimAPI_MakeCone(P[0], P[1], P[2]).Shape();
      case NodeKind::Torus:
        return BRepPrimAPI_MakeTorus(P[0], P[1]).Shape();
      case NodeKind::HalfSpace:
        return half_space(Vec3(P[0], P[1], P[2]), P[3], world);
      case NodeKind::Quadric:
        return quadric(s, world, sphere_axis_);
      case NodeKind::Union:
      case NodeKind::Intersection:
      case NodeKind::Difference:
      // R-functions change the field, not the solid: R∪ < 0 exactly where min < 0.
      case NodeKind::RUnion:
      case NodeKind::RIntersection:
      case NodeKind::RDifference:
        if (const TopoDS_Shape p = lower_prism_boolean(s); !p.IsNull()) return p;
        if (subs_.empty())
          if (const TopoDS_Shape p = without_boolean(lower_throated_gear, s); !p.IsNull()) return p;
        if (subs_.empty())
          if (const TopoDS_Shape p = without_boolean(lower_bored_bevel_gear, s); !p.IsNull())
            return p;
        return sharp_boolean(s, world);
      case NodeKind::Translate:
      case NodeKind::Rotate:
      case NodeKind::Scale:
      case NodeKind::Shear:
      case NodeKind::Affine:
        return apply_affine(lower(s.child(0), child_world(s, 0, world)),
                            model::transform_matrix(s));
      case NodeKind::PolarArray:
      case NodeKind::LinearArray:
        return array(s, world);
      case NodeKind::HelicalSweep:
        return helical_sweep(s);
      case NodeKind::RoundUnion:
      case NodeKind::RoundIntersection:
      case NodeKind::RoundDifference:
        return round_boolean(s, world);
      case NodeKind::InvoluteGear:
        return lower_gear(s);
      case NodeKind::Rack:
        return lower_rack(s);
      case NodeKind::BevelGear:
        return lower_bevel_gear(s);
      default:
        break;
    }
    throw Error(ErrorCode::Unsupported, std::string(s.kind_name()),
                "step: node kind '" + std::string(s.kind_name()) + "' has no exact lowering");
  }

 private:
  TopoDS_Shape sharp_boolean(const Shape& s, const Box3& world) {
    std::vector<TopoDS_Shape> parts;
    std::vector<Shape> children(s.children().begin(), s.children().end());
    // A threaded core's union with solids at its ends, its intersection with one more and a
    // difference of that, as the booleans of its end turns alone.
    if (has_thread(s))
      if (const TopoDS_Shape t = threaded_union(s, world, {}, {}); !t.IsNull()) return t;
    const auto is_intersection = [](const Shape& x) {
      return (x.kind() == NodeKind::Intersection || x.kind() == NodeKind::RIntersection) &&
             x.children().size() == 2 && has_thread(x.child(0));
    };
    if (is_intersection(s)) {
      const TopoDS_Shape tool = lower(children[1], world);
      if (const TopoDS_Shape t = threaded_union(children[0], world, tool, {}); !t.IsNull())
        return t;
    }
    if ((s.kind() == NodeKind::Difference || s.kind() == NodeKind::RDifference) &&
        children.size() >= 2 && (is_intersection(children[0]) || has_thread(children[0]))) {
      std::vector<TopoDS_Shape> cut;
      for (std::size_t k = 1; k < children.size(); ++k) cut.push_back(lower(children[k], world));
      const Shape& x = children[0];
      const TopoDS_Shape t = is_intersection(x)
                                 ? threaded_union(x.child(0), world, lower(x.child(1), world), cut)
                                 : threaded_union(x, world, {}, cut);
      if (!t.IsNull()) return t;
    }
    if (s.kind() == NodeKind::Union || s.kind() == NodeKind::RUnion) {
      // A thread's core and its ridge (a cylinder and a helical sweep about one axis) are built
      // as one solid: the fuse would intersect the cylinder with every turn's faces.
      for (std::size_t i = 0; i < children.size() && parts.empty(); ++i) {
        for (std::size_t j = 0; j < children.size() && parts.empty(); ++j) {
          if (i == j) continue;
          TopoDS_Shape both;
          try {
            both = threaded_core(children[i], children[j]);
          } catch (const Standard_Failure&) {  // not built: fused as before
          }
          if (both.IsNull()) continue;
          parts.push_back(both);
          std::vector<Shape> rest;
          for (std::size_t k = 0; k < children.size(); ++k)
            if (k != i && k != j) rest.push_back(children[k]);
          children = rest;
        }
      }
    }
    for (const Shape& c : children) parts.push_back(lower(c, world));
    if (parts.size() == 1) return parts[0];
    const std::vector<TopoDS_Shape> rest(parts.begin() + 1, parts.end());
    switch (s.kind()) {
      case NodeKind::Union:
      case NodeKind::RUnion:
        return boolean(Bop::Fuse, parts[0], rest);
      case NodeKind::Difference:
      case NodeKind::RDifference:
        return boolean(Bop::Cut, parts[0], rest);
      default: {
        // Common treats several tools as their union, so intersect one at a time.
        TopoDS_Shape r = parts[0];
        for (const auto& t : rest) r = boolean(Bop::Common, r, {t});
        return r;
      }
    }
  }

  // A constant-radius round of two distance fields that meet at right angles is the rolling
  // ball fillet of the seam (its cross-section is the quarter circle tangent to both faces), so
  // it lowers to the sharp boolean with every seam edge filleted. Seams at other angles have a
  // different blend in the field; those are refused (auto mode then meshes the body).
  TopoDS_Shape round_boolean(const Shape& s, const Box3& world) {
    const TopoDS_Shape a = lower(s.child(0), world), b = lower(s.child(1), world);
    const double r = s.param("r");
    std::unique_ptr<BRepAlgoAPI_BooleanOperation> op;
    if (s.kind() == NodeKind::RoundUnion) {
      op = std::make_unique<BRepAlgoAPI_Fuse>(a, b);
    } else if (s.kind() == NodeKind::RoundIntersection) {
      op = std::make_unique<BRepAlgoAPI_Common>(a, b);
    } else {
      op = std::make_unique<BRepAlgoAPI_Cut>(a, b);
    }
    if (!op->IsDone() || op->HasErrors()) occt_failed("boolean of a round");
    const TopoDS_Shape sharp = op->Shape();
    // The seam: edges of the result between a face that comes from `a` and one from `b`.
    TopTools_MapOfShape from_a, from_b;
    const auto collect = [&op](const TopoDS_Shape& src, TopTools_MapOfShape& out) {
      for (TopExp_Explorer e(src, TopAbs_FACE); e.More(); e.Next()) {
        out.Add(e.Current());
        for (TopTools_ListIteratorOfListOfShape it(op->Modified(e.Current())); it.More(); it.Next())
          out.Add(it.Value());
      }
    };
    collect(a, from_a);
    collect(b, from_b);
    TopTools_IndexedDataMapOfShapeListOfShape faces_of;
    TopExp::MapShapesAndAncestors(sharp, TopAbs_EDGE, TopAbs_FACE, faces_of);
    BRepFilletAPI_MakeFillet fillet(sharp);
    int edges = 0;
    for (int k = 1; k <= faces_of.Extent(); ++k) {
      const TopTools_ListOfShape& fl = faces_of.FindFromIndex(k);
      if (fl.Extent() != 2 || fl.First().IsSame(fl.Last())) continue;
      const TopoDS_Face f1 = TopoDS::Face(fl.First()), f2 = TopoDS::Face(fl.Last());
      const bool a1 = from_a.Contains(f1) && !from_b.Contains(f1);
      const bool b1 = from_b.Contains(f1) && !from_a.Contains(f1);
      const bool a2 = from_a.Contains(f2) && !from_b.Contains(f2);
      const bool b2 = from_b.Contains(f2) && !from_a.Contains(f2);
      if (!((a1 && b2) || (b1 && a2))) continue;
      const TopoDS_Edge e = TopoDS::Edge(faces_of.FindKey(k));
      if (!perpendicular(e, f1, f2))
        throw Error(ErrorCode::Unsupported, std::string(s.kind_name()),
                    "step: " + std::string(s.kind_name()) +
                        " of operands that do not meet at right angles has no exact lowering");
      fillet.Add(r, e);
      ++edges;
    }
    if (edges == 0)  // disjoint, or touching only where OCCT keeps no seam: not a fillet
      throw Error(ErrorCode::Unsupported, std::string(s.kind_name()),
                  "step: no seam to fillet for " + std::string(s.kind_name()));
    fillet.Build();
    if (!fillet.IsDone())
      throw Error(ErrorCode::Unsupported, std::string(s.kind_name()),
                  "step: OpenCASCADE could not fillet the " + std::string(s.kind_name()));
    return fillet.Shape();
  }

  static bool perpendicular(const TopoDS_Edge& e, const TopoDS_Face& f1, const TopoDS_Face& f2) {
    double first = 0, last = 0;
    if (BRep_Tool::Curve(e, first, last).IsNull()) return false;
    for (int i = 1; i <= 5; ++i) {
      const double t = first + (last - first) * i / 6.0;
      gp_Dir n[2];
      const TopoDS_Face faces[2] = {f1, f2};
      for (int k = 0; k < 2; ++k) {
        double pf = 0, pl = 0;
        const Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(e, faces[k], pf, pl);
        if (pc.IsNull()) return false;
        const gp_Pnt2d uv = pc->Value(t);
        BRepLProp_SLProps props(BRepAdaptor_Surface(faces[k]), uv.X(), uv.Y(), 1, 1e-9);
        if (!props.IsNormalDefined()) return false;
        n[k] = props.Normal();
      }
      if (std::abs(n[0].Dot(n[1])) > 1e-6) return false;
    }
    return true;
  }

  TopoDS_Shape array(const Shape& s, const Box3& world) {
    const TopoDS_Shape child = lower(s.child(0), child_world(s, 0, world));
    const int n = int(s.param("n"));
    if (n == 1) return child;
    std::vector<TopoDS_Shape> copies;
    for (int k = 1; k < n; ++k) {
      gp_Trsf t;
      if (s.kind() == NodeKind::PolarArray) {
        t.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)),
                      k * model::polar_step_deg(s) * kPi / 180);
      } else {
        t.SetTranslation(gp_Vec(k * s.param("dx"), k * s.param("dy"), k * s.param("dz")));
      }
      copies.push_back(transformed(child, t));
    }
    return boolean(Bop::Fuse, child, copies);
  }

  // The profile is the child's section by the half-plane y = 0, x > 0; each of its points moves
  // by the screw motion (angle φ, lift φ·pitch/2π), which is what a pipe shell along a helix
  // does when its binormal is held on the z axis: the section stays in the meridian plane.
  // After a whole turn the screw motion is a translation by the pitch, so one turn is swept and
  // the others are its translated copies, glued on their common end faces: faces of one turn
  // each, which OCCT's booleans intersect reliably (a face of 11 turns crossing a nut's bore
  // was missed altogether), and one pipe of a turn instead of one of all of them.
  TopoDS_Shape helical_sweep(const Shape& s) {
    const double pitch = s.param("pitch"), turns = s.param("turns");
    const Shape& profile = s.child(0);
    const Box3 pb = field::bounds(profile);
    const TopoDS_Shape section =
        meridian_section(lower(profile, child_world(s, 0, Box3::infinite())), pb);

    const double radius = 0.5 * (pb.lo.x() + pb.hi.x());
    const int whole = int(std::floor(turns + 1e-9));
    const double part = turns - whole;  // the last turn's fraction, swept on its own
    const auto sweep = [&](const TopoDS_Face& face, double fraction) {
      const TopoDS_Shape pipe =
          helical_pipe(BRepTools::OuterWire(face), radius, pitch, fraction, true);
      if (pipe.IsNull()) occt_failed("helical pipe sweep");
      return pipe;
    };
    std::vector<TopoDS_Shape> sweeps;
    for (TopExp_Explorer e(section, TopAbs_FACE); e.More(); e.Next()) {
      const TopoDS_Face face = TopoDS::Face(e.Current());
      int wires = 0;
      for (TopExp_Explorer w(face, TopAbs_WIRE); w.More(); w.Next()) ++wires;
      if (wires != 1) {
        throw Error(ErrorCode::Unsupported, "helical_sweep",
                    "step: helical_sweep of a profile with holes has no exact lowering");
      }
      std::vector<TopoDS_Shape> pieces;
      if (one_pipe_) {
        sweeps.push_back(sweep(face, turns));
        continue;
      }
      if (whole > 0) {
        const TopoDS_Shape turn = sweep(face, 1.0);
        for (int k = 0; k < whole; ++k) {
          gp_Trsf up;
          up.SetTranslation(gp_Vec(0, 0, k * pitch));
          pieces.push_back(k == 0 ? turn : transformed(turn, up));
        }
      }
      if (part > 1e-9) {
        gp_Trsf up;
        up.SetTranslation(gp_Vec(0, 0, whole * pitch));
        pieces.push_back(transformed(sweep(face, part), up));
      }
      TopoDS_Shape joined = pieces.size() == 1 ? pieces[0] : sewn_pieces(pieces);
      if (joined.IsNull()) joined = glued_fuse(pieces, "fuse of a sweep's turns");
      sweeps.push_back(joined);
    }
    if (sweeps.empty()) {
      throw Error(ErrorCode::Unsupported, "helical_sweep",
                  "step: the helical_sweep profile does not meet the half-plane y = 0, x > 0");
    }
    if (sweeps.size() == 1) return sweeps[0];
    return boolean(Bop::Fuse, sweeps[0], {sweeps.begin() + 1, sweeps.end()});
  }

  // A thread on a core matched in the model: what thread_on_core() takes, in the sweep's frame,
  // and the rigid map `place` from it to the model's frame.
  struct ThreadMatch {
    TopoDS_Face cap;
    double rc, za, zb, pitch, spine_radius;
    int n;
    Mat4 place;
  };

  // `core`, a cylinder about the z axis, and `thread`, a helical sweep about it (under rotations
  // about it, moves along it and the mirror y -> -y) of whole turns whose profile crosses the
  // cylinder's radius once; nothing where that does not apply.
  std::optional<ThreadMatch> match_thread(const Shape& core, const Shape& thread) {
    if (!subs_.empty() || one_pipe_) return std::nullopt;
    // The core: moves along z of a cylinder.
    Shape c = core;
    double cz = 0;
    while (c.kind() == NodeKind::Translate) {
      const Mat4 m = model::transform_matrix(c);
      if (std::abs(m(0, 3)) > 1e-12 || std::abs(m(1, 3)) > 1e-12) return std::nullopt;
      cz += m(2, 3);
      c = c.child(0);
    }
    if (c.kind() != NodeKind::Cylinder || subs_.count(c.id())) return std::nullopt;
    // The thread: rigid maps that keep the z axis and its direction, over a helical sweep.
    Shape h = thread;
    Mat4 m = Mat4::Identity();
    while (h.kind() == NodeKind::Translate || h.kind() == NodeKind::Rotate ||
           h.kind() == NodeKind::Scale) {
      m = m * model::transform_matrix(h);
      h = h.child(0);
    }
    if (h.kind() != NodeKind::HelicalSweep) return std::nullopt;
    const Mat3 l = m.topLeftCorner<3, 3>();
    if (std::abs(l(2, 2) - 1) > 1e-12 || std::abs(l(0, 2)) > 1e-12 || std::abs(l(1, 2)) > 1e-12 ||
        std::abs(l(2, 0)) > 1e-12 || std::abs(l(2, 1)) > 1e-12 || std::abs(m(0, 3)) > 1e-12 ||
        std::abs(m(1, 3)) > 1e-12 || (l.transpose() * l - Mat3::Identity()).norm() > 1e-9)
      return std::nullopt;
    const double pitch = h.param("pitch"), turns = h.param("turns");
    const int n = int(std::lround(turns));
    if (n < 1 || std::abs(turns - n) > 1e-9) return std::nullopt;
    // The core in the sweep's frame.
    const double rc = c.param("r"), za = cz - m(2, 3), zb = za + c.param("h");

    const Shape& profile = h.child(0);
    const Box3 pb = field::bounds(profile);
    if (!(pb.lo.x() < rc && rc < pb.hi.x())) return std::nullopt;
    const TopoDS_Shape section =
        meridian_section(lower(profile, child_world(h, 0, Box3::infinite())), pb);
    const TopoDS_Shape outside =
        BRepPrimAPI_MakeBox(gp_Pnt(rc, -1, pb.lo.z() - 2), gp_Pnt(pb.hi.x() + 2, 1, pb.hi.z() + 2))
            .Shape();
    const TopoDS_Shape cut = boolean(Bop::Common, section, {outside});
    TopExp_Explorer fe(cut, TopAbs_FACE);
    if (!fe.More()) return std::nullopt;
    const TopoDS_Face cap = TopoDS::Face(fe.Current());
    fe.Next();
    if (fe.More()) return std::nullopt;
    return ThreadMatch{cap, rc, za, zb, pitch, 0.5 * (pb.lo.x() + pb.hi.x()), n, m};
  }

  // The union of `core` and `thread` of match_thread(): thread_on_core() without a boolean.
  // Null where that does not apply (the caller fuses the two instead).
  TopoDS_Shape threaded_core(const Shape& core, const Shape& thread) {
    const std::optional<ThreadMatch> t = match_thread(core, thread);
    if (!t) return {};
    const TopoDS_Shape joined =
        thread_on_core(t->cap, t->rc, t->za, t->zb, t->pitch, t->n, t->spine_radius);
    if (joined.IsNull()) return {};
    return apply_affine(joined, t->place);
  }

  // Whether `u` is a union with a cylinder and a helical sweep among its children (under moves),
  // which threaded_union() may build: a cheap test before its operands are lowered.
  static bool has_thread(const Shape& u) {
    if (u.kind() != NodeKind::Union && u.kind() != NodeKind::RUnion) return false;
    bool cylinder = false, sweep = false;
    for (Shape c : u.children()) {
      while (c.kind() == NodeKind::Translate || c.kind() == NodeKind::Rotate ||
             c.kind() == NodeKind::Scale)
        c = c.child(0);
      cylinder = cylinder || c.kind() == NodeKind::Cylinder;
      sweep = sweep || c.kind() == NodeKind::HelicalSweep;
    }
    return cylinder && sweep;
  }

  // A union `u` of a thread on a core (match_thread()) and other solids that meet only its first
  // turns, intersected with `common` (when not null) whose boundary meets only its last turns,
  // less the solids `cut` that meet only its first turns (a screw's head and run-out, its end
  // chamfer, a socket in its head): thread_on_core_with_ends(), whose booleans take those turns
  // alone. Null where that does not apply.
  TopoDS_Shape threaded_union(const Shape& u, const Box3& world, const TopoDS_Shape& common,
                              const std::vector<TopoDS_Shape>& cut) {
    if ((u.kind() != NodeKind::Union && u.kind() != NodeKind::RUnion) || no_ends_.count(u.id()))
      return {};
    const std::vector<Shape> children(u.children().begin(), u.children().end());
    for (std::size_t i = 0; i < children.size(); ++i) {
      for (std::size_t j = 0; j < children.size(); ++j) {
        if (i == j) continue;
        std::optional<ThreadMatch> t;
        try {
          t = match_thread(children[i], children[j]);
        } catch (const Standard_Failure&) {
        }
        if (!t) continue;
        std::vector<TopoDS_Shape> rest;
        for (std::size_t k = 0; k < children.size(); ++k)
          if (k != i && k != j) rest.push_back(lower(children[k], world));
        if (rest.empty() && common.IsNull() && cut.empty()) return {};
        TopoDS_Shape r;
        try {
          r = thread_on_core_with_ends(t->cap, t->rc, t->za, t->zb, t->pitch, t->n, t->spine_radius,
                                       t->place, rest, common, cut);
        } catch (const Standard_Failure&) {  // not built: lowered as before
        }
        // Not tried again for the union alone (what fails is mostly its first turns' fuse).
        if (r.IsNull()) no_ends_.insert(u.id());
        return r;
      }
    }
    return {};
  }

  const Substitutes& subs_;
  int sphere_axis_;
  bool one_pipe_;                         // each helical sweep one pipe of all its turns
  std::set<const model::Node*> no_ends_;  // unions threaded_union() did not build
};

}  // namespace

TopoDS_Shape lower_exact(const Shape& s, const Box3& world, const Substitutes& substitutes,
                         int sphere_axis, bool one_pipe_sweeps) {
  Lowerer l(substitutes, sphere_axis, one_pipe_sweeps);
  return l.lower(s, world);
}

}  // namespace frep::exchange::step
