// SPDX-License-Identifier: MIT
// A thread on a core as one sewn solid, without a boolean: the construction behind the exact
// lowering of a cylinder united with a helical sweep about its axis (lower_exact.cpp matches the
// model and hands over the profile's part outside the cylinder). Apart from it because it is
// pure OCCT geometry of one kind of solid, as lower_gear.cpp and lower_bevel.cpp are.
#include <BRepAdaptor_Curve.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepLib.hxx>
#include <BRepOffsetAPI_MakePipeShell.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Tool.hxx>
#include <Geom2d_Line.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <cmath>
#include <gp_Circ.hxx>
#include <vector>

#include "occt.hpp"

namespace frep::exchange::step {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

TopoDS_Shape thread_on_core(const TopoDS_Face& cap, double rc, double za, double zb, double pitch,
                            int n, double spine_radius) {
  int wires = 0;
  for (TopExp_Explorer w(cap, TopAbs_WIRE); w.More(); w.Next()) ++wires;
  if (wires != 1) return {};
  // The cap's outline in order; exactly one of its edges lies on the cylinder (x = rc).
  std::vector<TopoDS_Edge> edges;
  int on_core = -1;
  double z_lo = 0, z_hi = 0;
  for (BRepTools_WireExplorer we(BRepTools::OuterWire(cap)); we.More(); we.Next()) {
    const TopoDS_Edge e = we.Current();
    const gp_Pnt a = BRep_Tool::Pnt(TopExp::FirstVertex(e, true));
    const gp_Pnt b = BRep_Tool::Pnt(TopExp::LastVertex(e, true));
    const gp_Pnt mid = BRepAdaptor_Curve(e).Value(
        0.5 * (BRepAdaptor_Curve(e).FirstParameter() + BRepAdaptor_Curve(e).LastParameter()));
    if (std::abs(a.X() - rc) < 1e-6 && std::abs(b.X() - rc) < 1e-6 &&
        std::abs(mid.X() - rc) < 1e-6) {
      if (on_core >= 0) return {};
      on_core = int(edges.size());
      z_lo = std::min(a.Z(), b.Z());
      z_hi = std::max(a.Z(), b.Z());
    }
    edges.push_back(e);
  }
  if (on_core < 0 || z_hi - z_lo > pitch - 1e-4 || z_hi - z_lo < 1e-6) return {};
  const double zs = 0.5 * (z_lo + z_hi - pitch);  // the band between turns starts here
  if (za > zs - 1e-3 || zb < zs + (n + 1) * pitch + 1e-3) return {};
  // The open outline: up the cylinder from zs, around the outside, up to zs + pitch.
  BRepBuilderAPI_MakeWire outline;
  const std::size_t ne = edges.size();
  std::vector<TopoDS_Edge> rest;  // from the core edge's end around to its start
  for (std::size_t k = 1; k < ne; ++k) rest.push_back(edges[(on_core + k) % ne]);
  // The bands between the turns, from the outline's own end vertices along the cylinder.
  const TopoDS_Vertex v0 = TopExp::FirstVertex(rest.front(), true);
  const TopoDS_Vertex v1 = TopExp::LastVertex(rest.back(), true);
  const bool up = BRep_Tool::Pnt(v0).Z() < 0.5 * (z_lo + z_hi);
  const TopoDS_Vertex w0 = BRepBuilderAPI_MakeVertex(gp_Pnt(rc, 0, up ? zs : zs + pitch));
  const TopoDS_Vertex w1 = BRepBuilderAPI_MakeVertex(gp_Pnt(rc, 0, up ? zs + pitch : zs));
  outline.Add(BRepBuilderAPI_MakeEdge(w0, v0).Edge());
  for (const auto& e : rest) outline.Add(e);
  outline.Add(BRepBuilderAPI_MakeEdge(v1, w1).Edge());
  if (!outline.IsDone()) return {};

  Handle(Geom_CylindricalSurface) spine_cyl =
      new Geom_CylindricalSurface(gp_Ax3(gp::XOY()), spine_radius);
  Handle(Geom2d_Line) line = new Geom2d_Line(gp_Pnt2d(0, 0), gp_Dir2d(2 * kPi, pitch));
  TopoDS_Edge helix = BRepBuilderAPI_MakeEdge(line, spine_cyl, 0.0, std::hypot(2 * kPi, pitch));
  BRepLib::BuildCurves3d(helix, 1e-7, GeomAbs_C2, 14, 110);
  BRepOffsetAPI_MakePipeShell pipe(BRepBuilderAPI_MakeWire(helix).Wire());
  pipe.SetMode(gp_Dir(0, 0, 1));
  pipe.SetTolerance(1e-6, 1e-6, 1e-4);
  pipe.Add(outline.Wire(), false, false);
  pipe.Build();
  if (!pipe.IsDone()) return {};

  std::vector<TopoDS_Face> faces;
  const TopoDS_Shape turn = pipe.Shape();
  for (int k = 0; k < n; ++k) {
    gp_Trsf lift;
    lift.SetTranslation(gp_Vec(0, 0, k * pitch));
    for (TopExp_Explorer f(turn, TopAbs_FACE); f.More(); f.Next())
      faces.push_back(TopoDS::Face(f.Current().Moved(TopLoc_Location(lift))));
  }
  gp_Trsf top;
  top.SetTranslation(gp_Vec(0, 0, n * pitch));
  faces.push_back(cap);
  faces.push_back(TopoDS::Face(cap.Moved(TopLoc_Location(top))));
  // The cylinder below the first turn and above the last, in halves (no seam edge), in its
  // (angle, z) parameters where the helices are lines; the edges at angle 0 split where the
  // turns' end sections meet them.
  Handle(Geom_CylindricalSurface) cyl = new Geom_CylindricalSurface(gp_Ax3(gp::XOY()), rc);
  const auto face_of = [&](const std::vector<gp_Pnt2d>& uv) {
    BRepBuilderAPI_MakeWire w;
    for (std::size_t k = 0; k < uv.size(); ++k) {
      const gp_Pnt2d& a = uv[k];
      const gp_Pnt2d& b = uv[(k + 1) % uv.size()];
      Handle(Geom2d_Line) seg = new Geom2d_Line(a, gp_Dir2d(gp_Vec2d(a, b)));
      TopoDS_Edge e = BRepBuilderAPI_MakeEdge(seg, cyl, 0.0, a.Distance(b));
      BRepLib::BuildCurves3d(e, 1e-7, GeomAbs_C2, 14, 110);
      w.Add(e);
    }
    BRepBuilderAPI_MakeFace f(cyl, w.Wire(), true);
    return f.IsDone() ? f.Face() : TopoDS_Face();
  };
  const double t = 2 * kPi, hp = pitch / 2, zt = zs + n * pitch;
  const std::vector<std::vector<gp_Pnt2d>> bands = {
      {{0, za}, {kPi, za}, {kPi, zs + hp}, {0, zs}},
      {{kPi, za}, {t, za}, {t, zs}, {t, z_lo}, {t, z_hi}, {t, zs + pitch}, {kPi, zs + hp}},
      {{0, zt},
       {kPi, zt + hp},
       {kPi, zb},
       {0, zb},
       {0, zt + pitch},
       {0, z_hi + n * pitch},
       {0, z_lo + n * pitch}},
      {{kPi, zt + hp}, {t, zt + pitch}, {t, zb}, {kPi, zb}}};
  for (const auto& uv : bands) {
    const TopoDS_Face f = face_of(uv);
    if (f.IsNull()) return {};
    faces.push_back(f);
  }
  for (const double z : {za, zb}) {
    const gp_Circ circle(gp_Ax2(gp_Pnt(0, 0, z), gp_Dir(0, 0, 1)), rc);
    BRepBuilderAPI_MakeWire w(BRepBuilderAPI_MakeEdge(circle, 0, kPi).Edge(),
                              BRepBuilderAPI_MakeEdge(circle, kPi, t).Edge());
    faces.push_back(BRepBuilderAPI_MakeFace(w.Wire(), true).Face());
  }
  return sewn_solid(faces, 1e-5);
}

}  // namespace frep::exchange::step
