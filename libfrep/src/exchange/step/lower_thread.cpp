// SPDX-License-Identifier: MIT
// A thread on a core as one sewn solid, without a boolean: the construction behind the exact
// lowering of a cylinder united with a helical sweep about its axis (lower_exact.cpp matches the
// model and hands over the profile's part outside the cylinder). Apart from it because it is
// pure OCCT geometry of one kind of solid, as lower_gear.cpp and lower_bevel.cpp are.
#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepLib.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <Geom2d_Line.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "brep_ops.hpp"
#include "occt.hpp"

namespace frep::exchange::step {
namespace {

// The booleans with the thread's end pieces are left as OCCT makes them: their swept faces would
// skip the merge anyway, and without_end() finds where a piece meets the middle turns by its
// faces there (a cap, two bands, a disc).
constexpr BooleanOptions kPlain{.simplify = false};

// One turn of a thread on a core, in the sweep's frame: the sweep of the cap's open outline (up
// the cylinder from zs, around the outside, up to zs + pitch) and what the ends are made from.
struct Turn {
  TopoDS_Shape sweep;
  TopoDS_Face cap;
  double rc = 0, pitch = 0;
  double zs = 0;              // the band between turns starts here
  double z_lo = 0, z_hi = 0;  // the cap's edge on the cylinder
};

std::optional<Turn> sweep_turn(const TopoDS_Face& cap, double rc, double pitch,
                               double spine_radius) {
  int wires = 0;
  for (TopExp_Explorer w(cap, TopAbs_WIRE); w.More(); w.Next()) ++wires;
  if (wires != 1) return std::nullopt;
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
      if (on_core >= 0) return std::nullopt;
      on_core = int(edges.size());
      z_lo = std::min(a.Z(), b.Z());
      z_hi = std::max(a.Z(), b.Z());
    }
    edges.push_back(e);
  }
  if (on_core < 0 || z_hi - z_lo > pitch - 1e-4 || z_hi - z_lo < 1e-6) return std::nullopt;
  const double zs = 0.5 * (z_lo + z_hi - pitch);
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
  if (!outline.IsDone()) return std::nullopt;

  const TopoDS_Shape sweep = helical_pipe(outline.Wire(), spine_radius, pitch, 1.0, false);
  if (sweep.IsNull()) return std::nullopt;
  return Turn{sweep, cap, rc, pitch, zs, z_lo, z_hi};
}

TopoDS_Shape lifted(const TopoDS_Shape& s, double dz) {
  gp_Trsf lift;
  lift.SetTranslation(gp_Vec(0, 0, dz));
  return s.Moved(TopLoc_Location(lift));
}

// The faces of turns k0 .. k1 - 1 (turn k starts at zs + k pitch).
void add_turns(const Turn& t, int k0, int k1, std::vector<TopoDS_Face>& faces) {
  for (int k = k0; k < k1; ++k)
    for (TopExp_Explorer f(t.sweep, TopAbs_FACE); f.More(); f.Next())
      faces.push_back(TopoDS::Face(lifted(f.Current(), k * t.pitch)));
}

// The cylinder (radius rc) in its (angle, z) parameters, where the helices are lines: the face
// inside the polygon `uv`.
TopoDS_Face band(const Turn& t, const std::vector<gp_Pnt2d>& uv) {
  Handle(Geom_CylindricalSurface) cyl = new Geom_CylindricalSurface(gp_Ax3(gp::XOY()), t.rc);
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
}

// What closes the thread below turn k (the solid's end at z = za): the cap where turn k starts,
// the cylinder below the turn's start, in halves (no seam edge; the edges at angle 0 split
// where the turn's end section meets them), and the disc at za. False when a face fails.
bool add_low_end(const Turn& t, int k, double za, std::vector<TopoDS_Face>& faces) {
  const double p = t.pitch, hp = p / 2, zs = t.zs + k * p, tw = 2 * kPi;
  const double lo = t.z_lo + k * p, hi = t.z_hi + k * p;
  const TopoDS_Face a = band(t, {{0, za}, {kPi, za}, {kPi, zs + hp}, {0, zs}});
  const TopoDS_Face b =
      band(t, {{kPi, za}, {tw, za}, {tw, zs}, {tw, lo}, {tw, hi}, {tw, zs + p}, {kPi, zs + hp}});
  if (a.IsNull() || b.IsNull()) return false;
  faces.insert(faces.end(),
               {TopoDS::Face(lifted(t.cap, k * p)), a, b, disc(t.rc, za, DiscEdges::Halves)});
  return true;
}

// What closes the thread above turn k - 1 (the solid's end at z = zb): the cap where turn k
// would start, the cylinder above the end of turn k - 1, in halves, and the disc at zb.
bool add_high_end(const Turn& t, int k, double zb, std::vector<TopoDS_Face>& faces) {
  const double p = t.pitch, hp = p / 2, zt = t.zs + k * p, tw = 2 * kPi;
  const double lo = t.z_lo + k * p, hi = t.z_hi + k * p;
  const TopoDS_Face a =
      band(t, {{0, zt}, {kPi, zt + hp}, {kPi, zb}, {0, zb}, {0, zt + p}, {0, hi}, {0, lo}});
  const TopoDS_Face b = band(t, {{kPi, zt + hp}, {tw, zt + p}, {tw, zb}, {kPi, zb}});
  if (a.IsNull() || b.IsNull()) return false;
  faces.insert(faces.end(),
               {TopoDS::Face(lifted(t.cap, k * p)), a, b, disc(t.rc, zb, DiscEdges::Halves)});
  return true;
}

Bnd_Box box_of(const TopoDS_Shape& s) {
  Bnd_Box b;
  BRepBndLib::Add(s, b, false);
  return b;
}

double z_min(const Bnd_Box& b) {
  double x0, y0, z0, x1, y1, z1;
  b.Get(x0, y0, z0, x1, y1, z1);
  return z0;
}

// The solid of turns k0 .. k1 - 1 on the core from za to zb, in the sweep's frame.
TopoDS_Shape turns_solid(const Turn& t, int k0, int k1, double za, double zb) {
  std::vector<TopoDS_Face> faces;
  add_turns(t, k0, k1, faces);
  if (!add_low_end(t, k0, za, faces) || !add_high_end(t, k1, zb, faces)) return {};
  return sewn_solid(faces, 1e-5, true, SewnOrientation::LowestPlane);
}

double z_max(const Bnd_Box& b) {
  double x0, y0, z0, x1, y1, z1;
  b.Get(x0, y0, z0, x1, y1, z1);
  return z1;
}

// The faces of `piece` but its end where it meets the middle turns: the planes and cylinders
// (a cap, two bands, a disc) that lie above z = above (when `high`) or below z = below; null
// unless exactly those four are found and `piece` is one solid.
std::optional<std::vector<TopoDS_Face>> without_end(const TopoDS_Shape& piece, bool high,
                                                    double z) {
  int solids = 0;
  for (TopExp_Explorer e(piece, TopAbs_SOLID); e.More(); e.Next()) ++solids;
  if (solids != 1) return std::nullopt;
  std::vector<TopoDS_Face> kept;
  int dropped = 0;
  for (TopExp_Explorer f(piece, TopAbs_FACE); f.More(); f.Next()) {
    const TopoDS_Face face = TopoDS::Face(f.Current());
    const GeomAbs_SurfaceType type = BRepAdaptor_Surface(face, false).GetType();
    const Bnd_Box b = box_of(face);
    const bool end = (type == GeomAbs_Plane || type == GeomAbs_Cylinder) &&
                     (high ? z_min(b) >= z - 1e-4 : z_max(b) <= z + 1e-4);
    if (end)
      ++dropped;
    else
      kept.push_back(face);
  }
  if (dropped != 4) return std::nullopt;
  return kept;
}

}  // namespace

TopoDS_Shape thread_on_core(const TopoDS_Face& cap, double rc, double za, double zb, double pitch,
                            int n, double spine_radius) {
  const std::optional<Turn> t = sweep_turn(cap, rc, pitch, spine_radius);
  if (!t || za > t->zs - 1e-3 || zb < t->zs + (n + 1) * pitch + 1e-3) return {};
  return turns_solid(*t, 0, n, za, zb);
}

TopoDS_Shape thread_on_core_with_ends(const TopoDS_Face& cap, double rc, double za, double zb,
                                      double pitch, int n, double spine_radius, const Mat4& place,
                                      const std::vector<TopoDS_Shape>& fuse,
                                      const TopoDS_Shape& common,
                                      const std::vector<TopoDS_Shape>& cut) {
  const std::optional<Turn> t = sweep_turn(cap, rc, pitch, spine_radius);
  if (!t || za > t->zs - 1e-3 || zb < t->zs + (n + 1) * pitch + 1e-3) return {};
  const double dz = place(2, 3);  // world z = the sweep frame's z + dz (place keeps the z axis)
  const double margin = 0.05 * pitch, zs = t->zs;
  // The bottom piece: the turns that the fused and cut solids reach (their boxes).
  int m = 0;
  if (!fuse.empty() || !cut.empty()) {
    double top = -HUGE_VAL;
    for (const auto* tools : {&fuse, &cut})
      for (const TopoDS_Shape& f : *tools) top = std::max(top, z_max(box_of(f)) - dz);
    m = std::max(1, int(std::ceil((top + margin - zs) / pitch)));
  }
  // The top piece: the turns from a pitch below where the common's boundary comes within the
  // thread's outer radius (below it the tool holds the thread's whole section).
  int k1 = n;
  if (!common.IsNull()) {
    Bnd_Box cap_box;
    BRepBndLib::Add(cap, cap_box, false);
    double x0, y0, z0, x1, y1, z1;
    cap_box.Get(x0, y0, z0, x1, y1, z1);
    const double r_out = x1 + 0.1 * pitch, wa = za + dz - 1, wb = zb + dz + 1;
    const TopoDS_Shape cyl =
        BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, wa), gp_Dir(0, 0, 1)), r_out, wb - wa).Shape();
    const TopoDS_Shape within = try_boolean(Bop::Common, common, {cyl}, kPlain);
    if (within.IsNull()) return {};
    double low = HUGE_VAL;  // the lowest of the common's boundary inside the cylinder
    for (TopExp_Explorer f(within, TopAbs_FACE); f.More(); f.Next()) {
      const TopoDS_Face face = TopoDS::Face(f.Current());
      const BRepAdaptor_Surface surface(face, false);
      const Bnd_Box b = box_of(face);
      if (surface.GetType() == GeomAbs_Cylinder &&
          std::abs(surface.Cylinder().Radius() - r_out) < 1e-9)
        continue;
      if (surface.GetType() == GeomAbs_Plane &&
          (std::abs(z_max(b) - wa) < 1e-6 || std::abs(z_min(b) - wb) < 1e-6))
        continue;
      low = std::min(low, z_min(b));
    }
    if (!(low < HUGE_VAL)) return {};
    // Below `low` the cylinder is all inside the tool or all outside: inside, or no shortcut.
    BRepClass3d_SolidClassifier inside(common, gp_Pnt(0, 0, wa + 0.5), 1e-7);
    if (inside.State() != TopAbs_IN) return {};
    k1 = std::min(n, int(std::floor((low - dz - margin - zs) / pitch)) - 1);
    // The fused solids are not intersected: the common must hold them (a screw's head).
    for (const TopoDS_Shape& f : fuse) {
      const TopoDS_Shape in = try_boolean(Bop::Common, f, {common}, kPlain);
      if (in.IsNull() || std::abs(volume(in) - volume(f)) > 1e-9 * std::abs(volume(f))) return {};
    }
  }
  if (m == 0 && k1 == n) return {};
  if (m > k1 || k1 < 0) return {};

  const auto to_world = [&](const TopoDS_Shape& s) { return apply_affine(s, place); };
  std::vector<TopoDS_Face> faces;
  std::vector<TopoDS_Face> local;  // in the sweep's frame, moved to the world's below
  if (m > 0) {
    const double z_end = zs + (m + 1) * pitch + 0.01 * pitch;
    const TopoDS_Shape piece = turns_solid(*t, 0, m, za, z_end);
    if (piece.IsNull()) return {};
    TopoDS_Shape fused = to_world(piece);
    if (!fuse.empty()) fused = valid_boolean(Bop::Fuse, fused, fuse);
    if (!fused.IsNull() && !cut.empty()) fused = valid_boolean(Bop::Cut, fused, cut);
    if (fused.IsNull()) return {};
    const auto kept = without_end(fused, true, zs + m * pitch + dz);
    if (!kept) return {};
    faces.insert(faces.end(), kept->begin(), kept->end());
  } else if (!add_low_end(*t, 0, za, local)) {
    return {};
  }
  if (k1 < n) {
    const double z_start = zs + k1 * pitch - 0.01 * pitch;
    const TopoDS_Shape piece = turns_solid(*t, k1, n, z_start, zb);
    if (piece.IsNull()) return {};
    const TopoDS_Shape trimmed = valid_boolean(Bop::Common, to_world(piece), {common});
    if (trimmed.IsNull()) return {};
    const auto kept = without_end(trimmed, false, zs + (k1 + 1) * pitch + dz);
    if (!kept) return {};
    faces.insert(faces.end(), kept->begin(), kept->end());
  } else if (!add_high_end(*t, n, zb, local)) {
    return {};
  }
  add_turns(*t, m, k1, local);
  const TopoDS_Shape c = compound(std::vector<TopoDS_Shape>(local.begin(), local.end()));
  for (TopExp_Explorer f(to_world(c), TopAbs_FACE); f.More(); f.Next())
    faces.push_back(TopoDS::Face(f.Current()));
  return sewn_solid(faces, 1e-5, true, SewnOrientation::LowestPlane);
}

}  // namespace frep::exchange::step
