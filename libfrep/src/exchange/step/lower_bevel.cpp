// SPDX-License-Identifier: MIT
// Exact straight bevel gears (gear_bevel.hpp): every tooth surface is a cone through the apex, so
// a face between the heel (on the back cone) and the toe (on the toe cone, the back cone scaled
// about the apex by R_i / R_e) is ruled exactly between a heel curve and its scaled copy. The
// solid is sewn from those faces, the teeth's heel and toe faces on the two cones and the flat
// back and toe discs inside the root circles: no boolean.
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepFill.hxx>
#include <BRepLib.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRep_Builder.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <GeomProjLib.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_Circle.hxx>
#include <Geom_ConicalSurface.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <cmath>
#include <gp_Circ.hxx>
#include <gp_Pln.hxx>
#include <optional>

#include "brep_ops.hpp"
#include "frep/error.hpp"
#include "frep/model/gear_bevel.hpp"
#include "occt.hpp"
#include "plan.hpp"

namespace frep::exchange::step {
namespace {

constexpr int kFlankSamples = 48;
// The heel curves' B-splines (3D, fitted to exact points): the ruled faces take their poles.
// A tenth of the 1e-3 mm the outline is held to: at 1e-5 a fillet took 23 poles of degree 7,
// and the pair's faces cost a fifth more to write, read back and integrate.
constexpr double kCurveTolerance = 1e-4;  // mm

// A direction from the apex: γ from the axis (pointing from the apex towards the back), θ the
// azimuth.
struct Direction {
  double polar = 0, azimuth = 0;
};

// The tooth outline of tooth 0's upper side (θ >= 0) as directions from the apex, from the root
// foot up the fillet and the flank to the tip, and the tip's and the root foot's azimuths.
struct HalfTooth {
  std::vector<Direction> fillet, flank;
  double root_polar = 0, tip_polar = 0;
  double foot_azimuth = 0, tip_azimuth = 0;
};

class Bevel {
 public:
  explicit Bevel(const model::Shape& s)
      : spec_(model::bevel_gear_spec(s)),
        d_(model::bevel_gear_dimensions(spec_)),
        v_(model::virtual_gear_dimensions(d_.virtual_profile, d_.virtual_teeth)) {}

  // The outline of the field's zero set (field/lower_gear.cpp's bevel_gear): a point of the
  // virtual spur gear's outline at radius r_v and polar angle φ is the direction at
  // γ = δ + atan((r_v − R_e tan δ) / R_e) and θ = (φ − turn) / cos δ. Nullopt when the outline
  // does not stay within its half pitch (the fold of the field would then cut it).
  std::optional<HalfTooth> half_tooth() const {
    const double rb = v_.base_radius, ra = v_.tip_radius, rf = v_.root_radius;
    const double rho = v_.fillet_radius;
    const int n = kFlankSamples, n_fillet = std::max(4, n / 2);
    HalfTooth h;
    const double hc = rf + rho - v_.pitch_radius;
    const double gamma_end = hc < 0 ? std::atan(v_.trochoid_end / hc) : 0;
    for (int i = 0; i < n_fillet; ++i) {
      const double f = double(i) / (n_fillet - 1);
      const double s = hc < 0 ? hc * std::tan(gamma_end * f) : v_.trochoid_end * f;
      const Vec2 p = model::generated_root_point(v_, s);
      h.fillet.push_back(direction(p.x(), p.y()));
    }
    const double t0 = std::sqrt(std::max(v_.form_radius * v_.form_radius / (rb * rb) - 1, 0.0));
    const double t1 = std::sqrt(ra * ra / (rb * rb) - 1);
    for (int i = 0; i < n; ++i) {
      const double t = t0 + (t1 - t0) * i / (n - 1);
      const double r = rb * std::sqrt(1 + t * t);
      h.flank.push_back(direction(r, model::flank_half_angle(v_, r)));
    }
    h.fillet.front() = direction(rf, v_.root_foot_angle);
    h.fillet.back() = h.flank.front();
    h.root_polar = h.fillet.front().polar;
    h.tip_polar = h.flank.back().polar;
    h.foot_azimuth = h.fillet.front().azimuth;
    h.tip_azimuth = h.flank.back().azimuth;
    const double half_pitch = kPi / spec_.teeth;
    for (const auto* part : {&h.fillet, &h.flank})
      for (const Direction& p : *part)
        if (!(p.azimuth >= 0 && p.azimuth < half_pitch)) return std::nullopt;
    if (!(h.foot_azimuth < half_pitch * (1 - 1e-9)) || !(h.tip_azimuth > 0)) return std::nullopt;
    // The tip cone must stay on the apex side of the plane through the apex (the sections
    // below meet the back cone at a finite distance).
    if (!(h.tip_polar < kPi / 2 - 1e-3)) return std::nullopt;
    return h;
  }

  double height() const { return d_.height; }

  // The radius of the flat disc at the toe (inside its root circle); 0 without a lowering.
  double toe_disc_radius() const {
    const std::optional<HalfTooth> h = half_tooth();
    if (!h) return 0;
    const double Re = d_.cone_distance, k = d_.inner_cone_distance / Re;
    return k * Re / std::cos(h->root_polar - d_.pitch_angle) * std::sin(h->root_polar);
  }

  // The solid, less a bore of radius `bore` (0: none) along its axis, inside the toe disc.
  TopoDS_Shape solid(double bore = 0) const {
    const std::optional<HalfTooth> half = half_tooth();
    if (!half)
      throw Error(ErrorCode::Unsupported, "bevel_gear",
                  "step: bevel_gear's teeth (teeth " + std::to_string(spec_.teeth) +
                      ") have no exact lowering: the tooth outline leaves its half pitch");
    const HalfTooth& h = *half;
    const int z = spec_.teeth;
    const double pitch = 2 * kPi / z;
    const double apex = d_.apex_height, Re = d_.cone_distance, delta = d_.pitch_angle;
    const double k = d_.inner_cone_distance / Re;

    // The back cone about z: apex on the axis R_e / cos δ below the pitch cone's, its lines at
    // right angles to the pitch cone's. Its x direction points away from tooth 0 so that the
    // tooth's face lies inside one period of u; u = θ + π, v = ρ / cos δ.
    const gp_Ax3 frame(gp_Pnt(0, 0, apex - Re / std::cos(delta)), gp_Dir(0, 0, 1),
                       gp_Dir(-1, 0, 0));
    Handle(Geom_ConicalSurface) back = new Geom_ConicalSurface(frame, kPi / 2 - delta, 0);
    // The point of the back cone in direction p (its azimuth times `sign`) from the apex.
    auto heel_point = [&](const Direction& p, double sign) {
      const double t = Re / std::cos(p.polar - delta), r = t * std::sin(p.polar);
      const double a = sign * p.azimuth;
      return gp_Pnt(r * std::cos(a), r * std::sin(a), apex - t * std::cos(p.polar));
    };
    BRep_Builder builder;
    // The heel curves: B-splines within kCurveTolerance of exact points on the back cone, their
    // curves on it projected (within about as much; the edge's tolerance covers it).
    auto on_back = [&](TopoDS_Edge e, const Handle(Geom_Curve) & c, double first, double last) {
      double tol = kCurveTolerance;
      const Handle(Geom2d_Curve) p = GeomProjLib::Curve2d(c, first, last, back, tol);
      if (p.IsNull()) occt_failed("curve of a bevel gear's heel on its back cone");
      builder.UpdateEdge(e, p, back, TopLoc_Location(), std::max(tol, 1e-7));
      return e;
    };
    auto curve_edge = [&](const std::vector<Direction>& pts, double sign, bool reverse) {
      TColgp_Array1OfPnt arr(1, int(pts.size()));
      for (std::size_t i = 0; i < pts.size(); ++i)
        arr.SetValue(int(i) + 1, heel_point(pts[reverse ? pts.size() - 1 - i : i], sign));
      GeomAPI_PointsToBSpline fit(arr, 3, 8, GeomAbs_C2, kCurveTolerance);
      if (!fit.IsDone()) occt_failed("B-spline fit of a bevel gear flank");
      const Handle(Geom_BSplineCurve) c = fit.Curve();
      const TopoDS_Edge e = BRepBuilderAPI_MakeEdge(c, arr.Value(1), arr.Value(arr.Upper()));
      return on_back(e, c, c->FirstParameter(), c->LastParameter());
    };
    // An arc of the circle at the polar angle `polar` from u = a to u = b (the circle's
    // parameter is the cone's u; reversed when b < a).
    auto arc_edge = [&](double polar, double a, double b) {
      const double t = Re / std::cos(polar - delta);
      const gp_Ax2 ax(gp_Pnt(0, 0, apex - t * std::cos(polar)), gp_Dir(0, 0, 1), gp_Dir(-1, 0, 0));
      Handle(Geom_Circle) c = new Geom_Circle(ax, t * std::sin(polar));
      const double lo = std::min(a, b), hi = std::max(a, b);
      TopoDS_Edge e = on_back(BRepBuilderAPI_MakeEdge(c, lo, hi), c, lo, hi);
      if (b < a) e.Reverse();
      return e;
    };
    // Tooth 0's heel outline, counter-clockwise in (u, v) (u = θ + π): up the lower side (θ < 0),
    // across the tip, down the upper side, back under the tooth along the root circle.
    const std::vector<TopoDS_Edge> heel = {
        curve_edge(h.fillet, -1, false),
        curve_edge(h.flank, -1, false),
        arc_edge(h.tip_polar, kPi - h.tip_azimuth, kPi + h.tip_azimuth),
        curve_edge(h.flank, +1, true),
        curve_edge(h.fillet, +1, true),
        arc_edge(h.root_polar, kPi + h.foot_azimuth, kPi - h.foot_azimuth)};
    BRepBuilderAPI_MakeWire wire;
    for (const TopoDS_Edge& e : heel) wire.Add(e);
    if (!wire.IsDone()) occt_failed("wire of a bevel gear's heel");
    BRepBuilderAPI_MakeFace heel_face(back, wire.Wire(), true);
    if (!heel_face.IsDone()) occt_failed("heel face of a bevel gear");

    gp_Trsf to_toe;
    to_toe.SetScale(gp_Pnt(0, 0, apex), k);
    auto scaled = [&](const TopoDS_Shape& s) -> TopoDS_Shape {
      return BRepBuilderAPI_Transform(s, to_toe, true).Shape();
    };
    auto ruled = [&](const TopoDS_Edge& e) {
      const TopoDS_Shape toe = scaled(e);
      return BRepFill::Face(e, TopoDS::Edge(toe));
    };

    // One tooth's faces and the root face to the next tooth's, turned round for the others.
    const TopoDS_Shape toe_face = scaled(heel_face.Face());
    std::vector<TopoDS_Face> tooth = {heel_face.Face(), TopoDS::Face(toe_face)};
    for (std::size_t i = 0; i + 1 < heel.size(); ++i) tooth.push_back(ruled(heel[i]));
    const double heel_root = Re / std::cos(h.root_polar - delta) * std::sin(h.root_polar);
    const gp_Circ root_circle(gp_Ax2(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), heel_root);
    Handle(Geom_Circle) root = new Geom_Circle(root_circle);
    const TopoDS_Edge space = BRepBuilderAPI_MakeEdge(root, h.foot_azimuth, pitch - h.foot_azimuth);
    tooth.push_back(ruled(space));

    std::vector<TopoDS_Face> faces;
    BRepBuilderAPI_MakeWire disc_wire;
    for (int j = 0; j < z; ++j) {
      gp_Trsf turn;
      turn.SetRotation(gp::OZ(), j * pitch);
      for (const TopoDS_Face& f : tooth) {
        const TopoDS_Shape turned = BRepBuilderAPI_Transform(f, turn, true).Shape();
        faces.push_back(TopoDS::Face(turned));
      }
      disc_wire.Add(
          BRepBuilderAPI_MakeEdge(root, j * pitch - h.foot_azimuth, j * pitch + h.foot_azimuth));
      disc_wire.Add(BRepBuilderAPI_MakeEdge(root, j * pitch + h.foot_azimuth,
                                            (j + 1) * pitch - h.foot_azimuth));
    }
    if (!disc_wire.IsDone()) occt_failed("wire of a bevel gear's back");
    BRepBuilderAPI_MakeFace disc(gp_Pln(gp::XOY()), disc_wire.Wire(), true);
    if (!disc.IsDone()) occt_failed("back face of a bevel gear");
    // The bore: a hole in both discs and the cylinder between them.
    const double toe_z = apex * (1 - k);
    auto bored = [&](const TopoDS_Face& f, double z) -> TopoDS_Face {
      if (bore <= 0) return f;
      TopoDS_Wire hole = BRepBuilderAPI_MakeWire(
          BRepBuilderAPI_MakeEdge(gp_Circ(gp_Ax2(gp_Pnt(0, 0, z), gp_Dir(0, 0, 1)), bore)));
      hole.Reverse();
      BRepBuilderAPI_MakeFace with_hole(f);
      with_hole.Add(hole);
      if (!with_hole.IsDone()) occt_failed("bore of a bevel gear");
      return with_hole.Face();
    };
    faces.push_back(bored(disc.Face(), 0));
    const TopoDS_Shape toe_disc = scaled(disc.Face());
    faces.push_back(bored(TopoDS::Face(toe_disc), toe_z));
    if (bore > 0) {
      if (!(bore < k * heel_root * (1 - 1e-9))) occt_failed("bore of a bevel gear");
      faces.push_back(BRepPrimAPI_MakeCylinder(bore, toe_z).Face());
    }
    // A plain bevel is not checked here: there is no other construction to try, and the writer
    // checks it. A bored one is: a failure falls back to the boolean cut of the bore.
    TopoDS_Shape sewn = sewn_solid(faces, 1e-5, bore > 0);
    if (sewn.IsNull()) occt_failed("sewing of a bevel gear");
    return sewn;
  }

 private:
  // The spherical flank's turn of the developed angle (field/lower_gear.cpp's
  // spherical_flank_turn) at the polar angle `polar` and the virtual radius rv; 0 for Tredgold.
  double flank_turn(double polar, double rv) const {
    if (spec_.flank == model::BevelFlank::Tredgold) return 0;
    const double delta = d_.pitch_angle, Re = d_.cone_distance, rb = v_.base_radius;
    const double rv_pitch = Re * std::tan(delta);
    const double r_lo = v_.undercut ? rb : v_.form_radius, r_hi = v_.tip_radius;
    const double r = std::clamp(rv, r_lo, r_hi);
    const double theta = std::clamp(polar, delta + std::atan((r_lo - rv_pitch) / Re),
                                    delta + std::atan((r_hi - rv_pitch) / Re));
    const double roll = std::sqrt(std::max((r - rb) * (r + rb), 0.0)) / rb;
    const double psi_v = v_.base_half_angle - (roll - std::atan(roll));
    return psi_v - std::cos(delta) * model::spherical_flank_half_angle(d_, theta);
  }

  Direction direction(double rv, double phi) const {
    const double delta = d_.pitch_angle, Re = d_.cone_distance;
    const double polar = delta + std::atan((rv - Re * std::tan(delta)) / Re);
    return {polar, (phi - flank_turn(polar, rv)) / std::cos(delta)};
  }

  model::BevelGear spec_;
  model::BevelGearDimensions d_;
  model::GearDimensions v_;
};

}  // namespace

bool bevel_gear_lowers(const model::Shape& s) {
  try {
    return Bevel(s).half_tooth().has_value();
  } catch (const Error&) {
    return false;
  }
}

TopoDS_Shape lower_bevel_gear(const model::Shape& s) {
  return Bevel(s).solid();
}

TopoDS_Shape lower_bored_bevel_gear(const model::Shape& s) {
  using model::NodeKind;
  if ((s.kind() != NodeKind::Difference && s.kind() != NodeKind::RDifference) ||
      s.children().size() != 2 || s.child(0).kind() != NodeKind::BevelGear)
    return {};
  // The bore: a cylinder about the axis, moved along it, through both discs.
  model::Shape c = s.child(1);
  double dz = 0;
  while (c.kind() == NodeKind::Translate) {
    if (c.param("x") != 0 || c.param("y") != 0) return {};
    dz += c.param("z");
    c = c.child(0);
  }
  if (c.kind() != NodeKind::Cylinder || !bevel_gear_lowers(s.child(0))) return {};
  const Bevel bevel(s.child(0));
  const double bore = c.param("r");
  if (!(dz < 0 && dz + c.param("h") > bevel.height()) || !(bore < bevel.toe_disc_radius()))
    return {};
  return bevel.solid(bore);
}

}  // namespace frep::exchange::step
