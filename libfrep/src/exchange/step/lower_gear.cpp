// SPDX-License-Identifier: MIT
// Exact gears and racks: the outline of gear_geometry.hpp as edges (B-splines interpolating the
// exact involute and fillet points, circular tip and root arcs, straight flanks), a planar face,
// and a prism (spur, rack) or a pipe shell whose section turns with a helix (helical gears).
// Booleans of such prisms (a ring gear's tooth spaces, a gear's bore) are made in the plane of
// their sections and extruded once; a gear less a torus about its axis (a worm wheel's throat)
// is one tooth cut by the torus, turned round and sewn.
#include <BRepAdaptor_Surface.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepLib.hxx>
#include <BRepOffsetAPI_MakePipeShell.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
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
#include <TopoDS.hxx>
#include <algorithm>
#include <cmath>
#include <gp_Circ.hxx>
#include <gp_Pln.hxx>
#include <iterator>
#include <optional>

#include "brep_ops.hpp"
#include "frep/error.hpp"
#include "frep/model/gear.hpp"
#include "occt.hpp"

namespace frep::exchange::step {
namespace {

using model::ProfileSegment;
using model::ProfileSegmentKind;

// Flanks and fillets are sampled at kFlankSamples exact points and approximated by a B-spline
// within kFlankTolerance of them (GeomAPI_PointsToBSpline picks the fewest poles, degree 3 to
// 5): an involute needs about 5 poles, a fillet's trochoid about 8, where an interpolation of
// 32 points held 34 and made a spur gear's file 1.35 MB.
constexpr double kFlankTolerance = 5e-4;  // mm, half the 1e-3 mm the outline is held to
constexpr int kFlankSamples = 64;

TopoDS_Edge spline_edge(const std::vector<Vec2>& pts) {
  if (pts.size() == 2) return BRepBuilderAPI_MakeEdge(pnt(pts[0]), pnt(pts[1]));
  Handle(TColgp_HArray1OfPnt) arr = new TColgp_HArray1OfPnt(1, int(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) arr->SetValue(int(i) + 1, pnt(pts[i]));
  GeomAPI_Interpolate interp(arr, false, 1e-9);
  interp.Perform();
  if (!interp.IsDone()) occt_failed("B-spline interpolation of a gear flank");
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
  if (!arc.IsDone()) occt_failed("arc of a gear outline");
  return BRepBuilderAPI_MakeEdge(arc.Value());
}

TopoDS_Edge segment_edge(const ProfileSegment& s, bool gear) {
  switch (s.kind) {
    case ProfileSegmentKind::Involute:
    case ProfileSegmentKind::Fillet:
      return approximated_edge(s.points);
    case ProfileSegmentKind::Root:
    case ProfileSegmentKind::Tip:
      if (gear) return arc_edge(s);
      break;
    case ProfileSegmentKind::Radial:
    case ProfileSegmentKind::Line:
      break;
  }
  return BRepBuilderAPI_MakeEdge(pnt(s.points.front()), pnt(s.points.back()));
}

TopoDS_Face outline_face(const std::vector<ProfileSegment>& segments, bool gear) {
  BRepBuilderAPI_MakeWire wire;
  for (const ProfileSegment& s : segments) {
    wire.Add(segment_edge(s, gear));
    if (!wire.IsDone()) occt_failed("wire of a gear outline");
  }
  BRepBuilderAPI_MakeFace face(wire.Wire(), true);
  if (!face.IsDone()) occt_failed("face of a gear outline");
  return face.Face();
}

TopoDS_Shape prism(const TopoDS_Face& f, double height) {
  BRepPrimAPI_MakePrism p(f, gp_Vec(0, 0, height));
  if (!p.IsDone()) occt_failed("prism");
  return p.Shape();
}

// The wire `w` in the plane z = 0 turned by k·z radians at height z, from z = 0 to `height`: a
// pipe along the axis whose normal points at a helix of the same twist (the auxiliary spine). A
// solid for a closed wire (`solid`), else the shell of the swept edges.
TopoDS_Shape twisted(const TopoDS_Wire& w, double height, double k, double radius, bool solid) {
  const TopoDS_Wire spine =
      BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(gp_Pnt(0, 0, 0), gp_Pnt(0, 0, height)));
  Handle(Geom_CylindricalSurface) cyl = new Geom_CylindricalSurface(gp_Ax3(gp::XOY()), radius);
  Handle(Geom2d_Line) line = new Geom2d_Line(gp_Pnt2d(0, 0), gp_Dir2d(k, 1));
  TopoDS_Edge helix = BRepBuilderAPI_MakeEdge(line, cyl, 0.0, height * std::hypot(k, 1.0));
  BRepLib::BuildCurves3d(helix, 1e-7, GeomAbs_C2, 14, 100);
  BRepOffsetAPI_MakePipeShell pipe(spine);
  pipe.SetMode(BRepBuilderAPI_MakeWire(helix).Wire(), false, BRepFill_NoContact);
  pipe.SetTolerance(1e-6, 1e-6, 1e-4);
  pipe.Add(w, false, false);
  pipe.Build();
  if (!pipe.IsDone() || (solid && !pipe.MakeSolid())) occt_failed("helical gear sweep");
  return pipe.Shape();
}

// The section turned by k·z radians at height z, from z = 0 to `height` (a solid).
TopoDS_Shape twisted(const TopoDS_Face& f, double height, double k, double radius) {
  return twisted(BRepTools::OuterWire(f), height, k, radius, true);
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

// The boolean of the node kind `kind` of sections (and of a tooth with a torus): not simplified
// (lower_prism_boolean() unifies a section's pieces itself), with OCCT's default check that no
// operand is inside out (these operands have few faces).
TopoDS_Shape section_boolean(model::NodeKind kind, const TopoDS_Shape& object,
                             const std::vector<TopoDS_Shape>& tools) {
  using model::NodeKind;
  const Bop op = kind == NodeKind::Union || kind == NodeKind::RUnion             ? Bop::Fuse
                 : kind == NodeKind::Difference || kind == NodeKind::RDifference ? Bop::Cut
                                                                                 : Bop::Common;
  const TopoDS_Shape r =
      try_boolean(op, object, tools, {.simplify = false, .check_inverted = true});
  if (r.IsNull()) occt_failed("boolean of gear sections");
  return r;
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

// --- throated gears (a worm wheel) ----------------------------------------------------------

bool is_difference(const model::Shape& s) {
  return s.kind() == model::NodeKind::Difference || s.kind() == model::NodeKind::RDifference;
}

// `s` as moves along z of another node: that node and the lift; nullopt for other maps.
std::optional<std::pair<model::Shape, double>> lifted(const model::Shape& s) {
  model::Shape c = s;
  double dz = 0;
  while (c.kind() == model::NodeKind::Translate) {
    if (c.param("x") != 0 || c.param("y") != 0) return std::nullopt;
    dz += c.param("z");
    c = c.child(0);
  }
  return std::pair{c, dz};
}

// A gear cut by a torus about its axis, and by a bore through it: what lower_throated_gear()
// builds from a difference of those.
struct Throated {
  model::Shape gear;
  double bore = 0;                        // radius (0: none)
  double major = 0, minor = 0, lift = 0;  // the torus and its centre's height
};

std::optional<Throated> throated(const model::Shape& s) {
  if (!is_difference(s)) return std::nullopt;
  std::vector<model::Shape> tools(s.children().begin() + 1, s.children().end());
  model::Shape base = s.child(0);
  if (is_difference(base)) {
    tools.insert(tools.end(), base.children().begin() + 1, base.children().end());
    base = base.child(0);
  }
  if (base.kind() != model::NodeKind::InvoluteGear || base.param("herringbone") != 0)
    return std::nullopt;
  const double t = base.param("thickness"), tol = 1e-9 * (1 + t);
  Throated out{base};
  bool torus = false;
  for (const model::Shape& tool : tools) {
    const auto l = lifted(tool);
    if (!l) return std::nullopt;
    const auto& [c, dz] = *l;
    if (c.kind() == model::NodeKind::Torus && !torus) {
      torus = true;
      out.major = c.param("R");
      out.minor = c.param("r");
      out.lift = dz;
    } else if (c.kind() == model::NodeKind::Cylinder && out.bore == 0 && dz <= tol &&
               dz + c.param("h") >= t - tol) {
      out.bore = c.param("r");
    } else {
      return std::nullopt;
    }
  }
  if (!torus) return std::nullopt;
  return out;
}

// The faces of `s` (copies) turned by `angle` about z.
void add_turned(std::vector<TopoDS_Face>& out, const std::vector<TopoDS_Face>& faces,
                double angle) {
  gp_Trsf turn;
  turn.SetRotation(gp::OZ(), angle);
  for (const TopoDS_Face& f : faces)
    out.push_back(TopoDS::Face(BRepBuilderAPI_Transform(f, turn, true).Shape()));
}

bool is_cap(const TopoDS_Face& f) {
  const BRepAdaptor_Surface surface(f);
  return surface.GetType() == GeomAbs_Plane &&
         std::abs(surface.Plane().Axis().Direction().Z()) > 1 - 1e-12;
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
  return glued_fuse({upper, lower}, "fuse of a double helical gear");
}

TopoDS_Shape lower_throated_gear(const model::Shape& s) {
  const std::optional<Throated> th = throated(s);
  if (!th) return {};
  const model::GearProfile g = model::gear_profile(th->gear);
  const model::GearDimensions d = model::gear_dimensions(g);
  const double t = th->gear.param("thickness");
  const double radius = g.module * g.teeth / 2;
  const double k = std::tan(th->gear.param("helix_angle") * kPi / 180) / radius;
  const double rf = d.root_radius, ra = d.tip_radius, R = th->major, r = th->minor;
  // The torus must reach into the teeth only (above the root circle, its centre circle beyond
  // the tips), and the bore stay inside the root circle.
  if (!(R - r > rf * (1 + 1e-6) && R > ra && th->bore < rf)) return {};
  const std::vector<ProfileSegment> segments = model::gear_profile_segments(g, kFlankSamples);
  // Per tooth: Fillet, Involute, Tip, Involute, Fillet and, unless the fillets meet, Root.
  const ProfileSegmentKind period[] = {ProfileSegmentKind::Fillet, ProfileSegmentKind::Involute,
                                       ProfileSegmentKind::Tip,    ProfileSegmentKind::Involute,
                                       ProfileSegmentKind::Fillet, ProfileSegmentKind::Root};
  const std::size_t per = segments.size() / std::size_t(g.teeth);
  if ((per != 5 && per != 6) || segments.size() != per * std::size_t(g.teeth)) return {};
  for (std::size_t i = 0; i < per; ++i)
    if (segments[i].kind != period[i]) return {};

  // Tooth 0, closed under its foot by the root circle, and the root face from it to tooth 1.
  BRepBuilderAPI_MakeWire wire;
  for (int i = 0; i < 5; ++i) wire.Add(segment_edge(segments[i], true));
  const gp_Circ root_circle(gp::XOY(), rf);
  GC_MakeArcOfCircle under(root_circle, pnt(segments[0].points.front()),
                           pnt(segments[4].points.back()), true);
  if (!under.IsDone()) occt_failed("arc under a gear tooth");
  wire.Add(BRepBuilderAPI_MakeEdge(under.Value()));
  if (!wire.IsDone()) occt_failed("wire of a gear tooth");
  const TopoDS_Face tooth_face = BRepBuilderAPI_MakeFace(wire.Wire(), true).Face();
  const TopoDS_Shape tooth = k == 0 ? prism(tooth_face, t) : twisted(tooth_face, t, k, radius);
  std::vector<TopoDS_Face> period_faces;
  if (per == 6) {
    const TopoDS_Edge root_edge = segment_edge(segments[5], true);
    const TopoDS_Shape root_sweep =
        k == 0 ? BRepPrimAPI_MakePrism(root_edge, gp_Vec(0, 0, t)).Shape()
               : twisted(BRepBuilderAPI_MakeWire(root_edge).Wire(), t, k, radius, false);
    TopExp_Explorer root_faces(root_sweep, TopAbs_FACE);
    if (!root_faces.More()) occt_failed("sweep of a gear's root");
    period_faces.push_back(TopoDS::Face(root_faces.Current()));
  }

  // The tooth cut by the part of the torus over it: a segment wide enough that its end faces
  // stay off the tooth (which turns by k·t from end to end), a cut of a few faces.
  const double margin = 0.1;  // rad, beyond the tooth's feet (its fillets stay inside them)
  const double lo = -d.root_foot_angle + std::min(0.0, k * t) - margin;
  const double hi = d.root_foot_angle + std::max(0.0, k * t) + margin;
  const gp_Ax2 axes(gp_Pnt(0, 0, th->lift), gp_Dir(0, 0, 1), gp_Dir(std::cos(lo), std::sin(lo), 0));
  const TopoDS_Shape torus = hi - lo < 1.9 * kPi
                                 ? BRepPrimAPI_MakeTorus(axes, R, r, hi - lo).Shape()
                                 : BRepPrimAPI_MakeTorus(axes, R, r).Shape();
  const TopoDS_Shape cut = section_boolean(model::NodeKind::Difference, tooth, {torus});
  int solids = 0;
  for (TopExp_Explorer e(cut, TopAbs_SOLID); e.More(); e.Next()) ++solids;
  if (solids != 1) return {};
  // Its faces but the caps and the arc under it (every vertex on the root circle).
  for (TopExp_Explorer f(cut, TopAbs_FACE); f.More(); f.Next()) {
    const TopoDS_Face face = TopoDS::Face(f.Current());
    if (is_cap(face)) continue;
    bool on_root = true;
    for (TopExp_Explorer v(face, TopAbs_VERTEX); v.More() && on_root; v.Next()) {
      const gp_Pnt p = BRep_Tool::Pnt(TopoDS::Vertex(v.Current()));
      on_root = std::abs(std::hypot(p.X(), p.Y()) - rf) < 1e-6 * (1 + rf);
    }
    if (!on_root) period_faces.push_back(face);
  }

  std::vector<TopoDS_Face> faces;
  for (int j = 0; j < g.teeth; ++j) add_turned(faces, period_faces, j * d.pitch_angle);
  // The end faces: the outline, inside the torus's circle in their plane and outside the bore.
  const TopoDS_Face outline = outline_face(segments, true);
  gp_Trsf top;
  top.SetRotation(gp::OZ(), k * t);
  top.SetTranslationPart(gp_Vec(0, 0, t));
  for (const double z : {0.0, t}) {
    TopoDS_Shape cap =
        z == 0 ? TopoDS_Shape(outline) : BRepBuilderAPI_Transform(outline, top, true).Shape();
    const double dz = z - th->lift;
    if (std::abs(dz) < r) {
      const double w = std::sqrt(r * r - dz * dz);
      if (R - w < ra) cap = section_boolean(model::NodeKind::Intersection, cap, {disc(R - w, z)});
    }
    if (th->bore > 0) cap = section_boolean(model::NodeKind::Difference, cap, {disc(th->bore, z)});
    for (TopExp_Explorer f(cap, TopAbs_FACE); f.More(); f.Next())
      faces.push_back(TopoDS::Face(f.Current()));
  }
  if (th->bore > 0) {
    TopoDS_Face bore = BRepPrimAPI_MakeCylinder(th->bore, t).Face();
    faces.push_back(bore);
  }
  return sewn_solid(faces, 1e-5);
}

TopoDS_Shape lower_rack(const model::Shape& s) {
  const model::RackProfile r = model::rack_profile(s);
  return prism(outline_face(model::rack_profile_segments(r, kFlankSamples), false),
               s.param("thickness"));
}

}  // namespace frep::exchange::step
