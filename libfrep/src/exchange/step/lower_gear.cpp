// SPDX-License-Identifier: MIT
// Exact gears and racks: the outline of gear_geometry.hpp as edges (B-splines interpolating the
// exact involute and fillet points, circular tip and root arcs, straight flanks), a planar face,
// and a prism (spur, rack) or a pipe shell whose section turns with a helix (helical gears).
// Booleans of such prisms (a ring gear's tooth spaces, a gear's bore) are made in the plane of
// their sections and extruded once.
#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Common.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepLib.hxx>
#include <BRepOffsetAPI_MakePipeShell.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <GC_MakeArcOfCircle.hxx>
#include <Geom2d_Line.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <Geom_Curve.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <ShapeUpgrade_UnifySameDomain.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <cmath>
#include <gp_Circ.hxx>
#include <iterator>
#include <memory>
#include <optional>

#include "frep/error.hpp"
#include "frep/model/gear.hpp"
#include "occt.hpp"

namespace frep::exchange::step {
namespace {

using model::ProfileSegment;
using model::ProfileSegmentKind;

constexpr double kPi = 3.14159265358979323846;

// Flanks and fillets are sampled at kFlankSamples exact points and approximated by a B-spline
// within kFlankTolerance of them (GeomAPI_PointsToBSpline picks the fewest poles, degree 3 to
// 5): an involute needs about 5 poles, a fillet's trochoid about 8, where an interpolation of
// 32 points held 34 and made a spur gear's file 1.35 MB.
constexpr double kFlankTolerance = 5e-4;  // mm, half the 1e-3 mm the outline is held to
constexpr int kFlankSamples = 64;

[[noreturn]] void failed(const std::string& what) {
  throw Error(ErrorCode::Evaluation, "step", "step: OpenCASCADE " + what + " failed");
}

gp_Pnt pnt(const Vec2& p) {
  return gp_Pnt(p.x(), p.y(), 0);
}

TopoDS_Edge spline_edge(const std::vector<Vec2>& pts) {
  if (pts.size() == 2) return BRepBuilderAPI_MakeEdge(pnt(pts[0]), pnt(pts[1]));
  Handle(TColgp_HArray1OfPnt) arr = new TColgp_HArray1OfPnt(1, int(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) arr->SetValue(int(i) + 1, pnt(pts[i]));
  GeomAPI_Interpolate interp(arr, false, 1e-9);
  interp.Perform();
  if (!interp.IsDone()) failed("B-spline interpolation of a gear flank");
  return BRepBuilderAPI_MakeEdge(interp.Curve());
}

// A B-spline within kFlankTolerance of the points, through both ends, with as few poles as
// that allows.
TopoDS_Edge approximated_edge(const std::vector<Vec2>& pts) {
  if (pts.size() <= 3) return spline_edge(pts);
  TColgp_Array1OfPnt arr(1, int(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) arr.SetValue(int(i) + 1, pnt(pts[i]));
  GeomAPI_PointsToBSpline fit(arr, 3, 5, GeomAbs_C2, kFlankTolerance);
  if (!fit.IsDone()) return spline_edge(pts);
  return BRepBuilderAPI_MakeEdge(fit.Curve(), pnt(pts.front()), pnt(pts.back()));
}

TopoDS_Edge arc_edge(const ProfileSegment& s) {
  const gp_Circ circle(gp_Ax2(gp_Pnt(s.center.x(), s.center.y(), 0), gp_Dir(0, 0, 1)), s.radius);
  GC_MakeArcOfCircle arc(circle, pnt(s.points.front()), pnt(s.points.back()), true);
  if (!arc.IsDone()) failed("arc of a gear outline");
  return BRepBuilderAPI_MakeEdge(arc.Value());
}

TopoDS_Face outline_face(const std::vector<ProfileSegment>& segments, bool gear) {
  BRepBuilderAPI_MakeWire wire;
  for (const ProfileSegment& s : segments) {
    TopoDS_Edge e;
    switch (s.kind) {
      case ProfileSegmentKind::Involute:
      case ProfileSegmentKind::Fillet:
        e = approximated_edge(s.points);
        break;
      case ProfileSegmentKind::Root:
      case ProfileSegmentKind::Tip:
        e = gear
                ? arc_edge(s)
                : TopoDS_Edge(BRepBuilderAPI_MakeEdge(pnt(s.points.front()), pnt(s.points.back())));
        break;
      case ProfileSegmentKind::Radial:
      case ProfileSegmentKind::Line:
        e = BRepBuilderAPI_MakeEdge(pnt(s.points.front()), pnt(s.points.back()));
        break;
    }
    wire.Add(e);
    if (!wire.IsDone()) failed("wire of a gear outline");
  }
  BRepBuilderAPI_MakeFace face(wire.Wire(), true);
  if (!face.IsDone()) failed("face of a gear outline");
  return face.Face();
}

TopoDS_Shape prism(const TopoDS_Face& f, double height) {
  BRepPrimAPI_MakePrism p(f, gp_Vec(0, 0, height));
  if (!p.IsDone()) failed("prism");
  return p.Shape();
}

// The section turned by k·z radians at height z, from z = 0 to `height`: a pipe along the axis
// whose normal points at a helix of the same twist (the auxiliary spine).
TopoDS_Shape twisted(const TopoDS_Face& f, double height, double k, double radius) {
  const TopoDS_Wire spine =
      BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(gp_Pnt(0, 0, 0), gp_Pnt(0, 0, height)));
  Handle(Geom_CylindricalSurface) cyl = new Geom_CylindricalSurface(gp_Ax3(gp::XOY()), radius);
  Handle(Geom2d_Line) line = new Geom2d_Line(gp_Pnt2d(0, 0), gp_Dir2d(k, 1));
  TopoDS_Edge helix = BRepBuilderAPI_MakeEdge(line, cyl, 0.0, height * std::hypot(k, 1.0));
  BRepLib::BuildCurves3d(helix, 1e-7, GeomAbs_C2, 14, 100);
  BRepOffsetAPI_MakePipeShell pipe(spine);
  pipe.SetMode(BRepBuilderAPI_MakeWire(helix).Wire(), false, BRepFill_NoContact);
  pipe.SetTolerance(1e-6, 1e-6, 1e-4);
  pipe.Add(BRepTools::OuterWire(f), false, false);
  pipe.Build();
  if (!pipe.IsDone() || !pipe.MakeSolid()) failed("helical gear sweep");
  return pipe.Shape();
}

// A solid that is a section at z = 0 (planar faces) swept along z from z0 to z1.
struct ZPrism {
  TopoDS_Shape section;
  double z0 = 0, z1 = 0;
};

// The z-range of `s` when it is a prism along z that z_prism() can make: a cylinder, a spur
// gear, a rack, those moved or turned about z, and booleans of prisms whose ranges allow it
// (a union's or an intersection's operands over one range, a difference's tools over at least
// its first operand's).
std::optional<std::pair<double, double>> z_range(const model::Shape& s) {
  using model::NodeKind;
  switch (s.kind()) {
    case NodeKind::Cylinder:
      return std::pair{0.0, s.param("h")};
    case NodeKind::InvoluteGear:
      if (s.param("helix_angle") != 0) return std::nullopt;
      return std::pair{0.0, s.param("thickness")};
    case NodeKind::Rack:
      return std::pair{0.0, s.param("thickness")};
    case NodeKind::Translate: {
      const auto r = z_range(s.child(0));
      if (!r) return std::nullopt;
      return std::pair{r->first + s.param("z"), r->second + s.param("z")};
    }
    case NodeKind::Rotate:
      if (s.param("ax") != 0 || s.param("ay") != 0) return std::nullopt;
      return z_range(s.child(0));
    case NodeKind::Union:
    case NodeKind::RUnion:
    case NodeKind::Intersection:
    case NodeKind::RIntersection:
    case NodeKind::Difference:
    case NodeKind::RDifference: {
      const bool difference = s.kind() == NodeKind::Difference || s.kind() == NodeKind::RDifference;
      const auto first = z_range(s.child(0));
      if (!first) return std::nullopt;
      for (std::size_t i = 1; i < s.children().size(); ++i) {
        const auto r = z_range(s.child(i));
        if (!r) return std::nullopt;
        const double tol = 1e-12 * (1 + std::abs(first->first) + std::abs(first->second));
        const bool same =
            std::abs(r->first - first->first) <= tol && std::abs(r->second - first->second) <= tol;
        const bool covers = r->first <= first->first + tol && r->second >= first->second - tol;
        if (difference ? !covers : !same) return std::nullopt;
      }
      return first;
    }
    default:
      return std::nullopt;
  }
}

TopoDS_Shape section_boolean(model::NodeKind kind, const TopoDS_Shape& object,
                             const std::vector<TopoDS_Shape>& tools) {
  using model::NodeKind;
  TopTools_ListOfShape args, tls;
  args.Append(object);
  for (const TopoDS_Shape& t : tools) tls.Append(t);
  std::unique_ptr<BRepAlgoAPI_BooleanOperation> op;
  if (kind == NodeKind::Union || kind == NodeKind::RUnion)
    op = std::make_unique<BRepAlgoAPI_Fuse>();
  else if (kind == NodeKind::Difference || kind == NodeKind::RDifference)
    op = std::make_unique<BRepAlgoAPI_Cut>();
  else
    op = std::make_unique<BRepAlgoAPI_Common>();
  op->SetArguments(args);
  op->SetTools(tls);
  op->SetRunParallel(false);
  op->Build();
  if (!op->IsDone() || op->HasErrors()) failed("boolean of gear sections");
  return op->Shape();
}

// The section of a shape z_range() accepts, in the plane z = 0, and its range.
ZPrism z_prism(const model::Shape& s) {
  using model::NodeKind;
  switch (s.kind()) {
    case NodeKind::Cylinder: {
      const gp_Circ c(gp::XOY(), s.param("r"));
      const TopoDS_Wire w = BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(c));
      return {BRepBuilderAPI_MakeFace(gp_Pln(gp::XOY()), w, true).Face(), 0, s.param("h")};
    }
    case NodeKind::InvoluteGear:
      return {
          outline_face(model::gear_profile_segments(model::gear_profile(s), kFlankSamples), true),
          0, s.param("thickness")};
    case NodeKind::Rack:
      return {
          outline_face(model::rack_profile_segments(model::rack_profile(s), kFlankSamples), false),
          0, s.param("thickness")};
    case NodeKind::Translate:
    case NodeKind::Rotate: {
      ZPrism p = z_prism(s.child(0));
      gp_Trsf t;
      if (s.kind() == NodeKind::Translate) {
        t.SetTranslation(gp_Vec(s.param("x"), s.param("y"), 0));
        p.z0 += s.param("z");
        p.z1 += s.param("z");
      } else {
        const double sign = s.param("az") > 0 ? 1 : -1;
        t.SetRotation(gp::OZ(), sign * s.param("angle") * kPi / 180);
      }
      p.section = BRepBuilderAPI_Transform(p.section, t, true).Shape();
      return p;
    }
    default: {
      ZPrism first = z_prism(s.child(0));
      std::vector<TopoDS_Shape> tools;
      for (std::size_t i = 1; i < s.children().size(); ++i)
        tools.push_back(z_prism(s.child(i)).section);
      if (!tools.empty()) first.section = section_boolean(s.kind(), first.section, tools);
      return first;
    }
  }
}

// True when a gear's or a rack's outline is among the sections of `s`.
bool has_gear(const model::Shape& s) {
  if (s.kind() == model::NodeKind::InvoluteGear || s.kind() == model::NodeKind::Rack) return true;
  return std::any_of(s.children().begin(), s.children().end(),
                     [](const model::Shape& c) { return has_gear(c); });
}

}  // namespace

TopoDS_Shape lower_prism_boolean(const model::Shape& s) {
  // Only where a gear's outline is cut: other prisms' 3D booleans are cheap, and their faces
  // (seams, splits) are the ones the booleans after them were tried with (the fuse of an M24
  // bolt's thread to its shank fails on the planar cut's under-head ring).
  if (s.children().size() < 2 || !has_gear(s) || !z_range(s)) return {};
  const ZPrism p = z_prism(s);
  // The boolean's pieces of one plane back into as few faces as their outline allows.
  ShapeUpgrade_UnifySameDomain unify(p.section, true, true, false);
  unify.Build();
  const TopoDS_Shape section = unify.Shape();
  std::vector<TopoDS_Solid> solids;
  gp_Trsf up;
  up.SetTranslation(gp_Vec(0, 0, p.z0));
  for (TopExp_Explorer f(section, TopAbs_FACE); f.More(); f.Next()) {
    const TopoDS_Shape face = BRepBuilderAPI_Transform(f.Current(), up, true).Shape();
    const TopoDS_Shape solid = prism(TopoDS::Face(face), p.z1 - p.z0);
    if (solid.ShapeType() != TopAbs_SOLID) return {};
    solids.push_back(TopoDS::Solid(solid));
  }
  if (solids.size() != 1) return {};
  return solids[0];
}

TopoDS_Shape lower_gear(const model::Shape& s) {
  const model::GearProfile g = model::gear_profile(s);
  const double t = s.param("thickness");
  const double k = std::tan(s.param("helix_angle") * kPi / 180) / (g.module * g.teeth / 2);
  const TopoDS_Face face = outline_face(model::gear_profile_segments(g, kFlankSamples), true);
  if (k == 0) return prism(face, t);
  const double radius = g.module * g.teeth / 2;
  if (s.param("herringbone") == 0) return twisted(face, t, k, radius);
  // Double helical: the upper half twists from the middle up, the lower half is its mirror.
  gp_Trsf up;
  up.SetTranslation(gp_Vec(0, 0, t / 2));
  const TopoDS_Shape upper = BRepBuilderAPI_Transform(twisted(face, t / 2, k, radius), up, true);
  gp_Trsf mirror;
  mirror.SetMirror(gp_Ax2(gp_Pnt(0, 0, t / 2), gp_Dir(0, 0, 1)));
  const TopoDS_Shape lower = BRepBuilderAPI_Transform(upper, mirror, true);
  // The halves meet on one face, the same outline (mirrored onto itself): their other faces,
  // sewn, bound the gear (0.1 s; a glued fuse took 2-6 s, the general fuse 30 s and more).
  std::vector<TopoDS_Face> faces;
  for (const TopoDS_Shape& half : {upper, lower}) {
    for (TopExp_Explorer f(half, TopAbs_FACE); f.More(); f.Next()) {
      const TopoDS_Face face = TopoDS::Face(f.Current());
      const BRepAdaptor_Surface surface(face);
      if (surface.GetType() == GeomAbs_Plane &&
          std::abs(surface.Plane().Axis().Direction().Z()) > 1 - 1e-12 &&
          std::abs(surface.Plane().Location().Z() - t / 2) < 1e-9 * (1 + t))
        continue;
      faces.push_back(face);
    }
  }
  const TopoDS_Shape sewn = sewn_solid(faces, 1e-5);
  if (!sewn.IsNull()) return sewn;
  // Failing that, a glued fuse, which skips the general intersection of their swept faces.
  BRepAlgoAPI_Fuse fuse;
  TopTools_ListOfShape a, b;
  a.Append(upper);
  b.Append(lower);
  fuse.SetArguments(a);
  fuse.SetTools(b);
  fuse.SetGlue(BOPAlgo_GlueShift);
  fuse.SetRunParallel(false);
  fuse.Build();
  if (!fuse.IsDone() || fuse.HasErrors()) failed("fuse of a double helical gear");
  return fuse.Shape();
}

TopoDS_Shape lower_rack(const model::Shape& s) {
  const model::RackProfile r = model::rack_profile(s);
  return prism(outline_face(model::rack_profile_segments(r, kFlankSamples), false),
               s.param("thickness"));
}

}  // namespace frep::exchange::step
