// SPDX-License-Identifier: MIT
// The general OCCT operations of the BRep lowering (brep_ops.hpp): booleans and their options,
// glued fuses, sewing, moves and affine maps.
#include "brep_ops.hpp"

#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Common.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_GTransform.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeSolid.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepLib.hxx>
#include <BRepOffsetAPI_MakePipeShell.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <Geom2d_Line.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <cmath>
#include <gp_Circ.hxx>
#include <gp_Pln.hxx>
#include <memory>
#include <optional>

#include "frep/error.hpp"

namespace frep::exchange::step {
namespace {

// OCCT's boolean; nothing when it fails (a result may be an empty compound, never nothing).
std::optional<TopoDS_Shape> run_boolean(Bop op, const TopoDS_Shape& object,
                                        const std::vector<TopoDS_Shape>& tools,
                                        const BooleanOptions& options) {
  TopTools_ListOfShape args, tls;
  args.Append(object);
  for (const auto& t : tools) tls.Append(t);
  std::unique_ptr<BRepAlgoAPI_BooleanOperation> alg;
  switch (op) {
    case Bop::Fuse:
      alg = std::make_unique<BRepAlgoAPI_Fuse>();
      break;
    case Bop::Common:
      alg = std::make_unique<BRepAlgoAPI_Common>();
      break;
    case Bop::Cut:
      alg = std::make_unique<BRepAlgoAPI_Cut>();
      break;
  }
  alg->SetArguments(args);
  alg->SetTools(tls);
  alg->SetRunParallel(false);
  if (!options.check_inverted) alg->SetCheckInverted(false);
  alg->Build();
  if (!alg->IsDone() || alg->HasErrors()) return std::nullopt;
  const TopoDS_Shape plain = alg->Shape();
  if (!options.simplify) return plain;
  // OCCT 7.6's merge breaks some curved results (two spheres' lens; a torus groove in a ring),
  // so it is kept only when it checks out; and it is skipped on swept (free-form) faces, where
  // it can run for minutes (a bolt's thread).
  for (TopExp_Explorer f(plain, TopAbs_FACE); f.More(); f.Next()) {
    const GeomAbs_SurfaceType type = BRepAdaptor_Surface(TopoDS::Face(f.Current())).GetType();
    if (type != GeomAbs_Plane && type != GeomAbs_Cylinder && type != GeomAbs_Cone &&
        type != GeomAbs_Sphere && type != GeomAbs_Torus)
      return plain;
  }
  try {
    alg->SimplifyResult();
    const TopoDS_Shape merged = alg->Shape();
    if (BRepCheck_Analyzer(merged).IsValid() &&
        std::abs(volume(merged) - volume(plain)) <= 1e-9 * std::abs(volume(plain)))
      return merged;
  } catch (const Standard_Failure&) {
  }
  return plain;
}

// Whether the closed `shell` bounds its solid as it is oriented, told by its lowest face when
// that is a plane normal to z: its normal must point down. Nothing when there is no such face.
std::optional<bool> outward_by_lowest_plane(const TopoDS_Shell& shell) {
  Bnd_Box box;
  BRepBndLib::Add(shell, box, false);
  if (box.IsVoid()) return std::nullopt;
  double x0, y0, z_min, x1, y1, z1;
  box.Get(x0, y0, z_min, x1, y1, z1);
  const double z0 = z_min + box.GetGap();  // the box is widened by the tolerances
  const double near = 1e-6 * std::sqrt(box.SquareExtent()) + 1e-6;
  for (TopExp_Explorer f(shell, TopAbs_FACE); f.More(); f.Next()) {
    const TopoDS_Face face = TopoDS::Face(f.Current());
    const BRepAdaptor_Surface surface(face, false);
    if (surface.GetType() != GeomAbs_Plane) continue;
    const gp_Pln plane = surface.Plane();
    gp_Dir normal = plane.Axis().Direction();
    if (std::abs(std::abs(normal.Z()) - 1) > 1e-9) continue;
    if (std::abs(plane.Location().Z() - z0) > near) continue;
    if (!plane.Position().Direct()) normal.Reverse();  // the normal of the surface's (u, v)
    if (face.Orientation() == TopAbs_REVERSED) normal.Reverse();
    return normal.Z() < 0;
  }
  return std::nullopt;
}

}  // namespace

void occt_failed(const std::string& what) {
  throw Error(ErrorCode::Evaluation, "step", "step: OpenCASCADE " + what + " failed");
}

gp_Pnt pnt(const Vec3& v) {
  return gp_Pnt(v.x(), v.y(), v.z());
}

gp_Pnt pnt(const Vec2& p) {
  return gp_Pnt(p.x(), p.y(), 0);
}

TopoDS_Shape compound(const std::vector<TopoDS_Shape>& parts) {
  TopoDS_Compound c;
  BRep_Builder b;
  b.MakeCompound(c);
  for (const auto& p : parts) b.Add(c, p);
  return c;
}

double volume(const TopoDS_Shape& s) {
  GProp_GProps props;
  BRepGProp::VolumeProperties(s, props);
  return props.Mass();
}

TopoDS_Shape boolean(Bop op, const TopoDS_Shape& object, const std::vector<TopoDS_Shape>& tools,
                     const BooleanOptions& options) {
  const std::optional<TopoDS_Shape> r = run_boolean(op, object, tools, options);
  constexpr const char* kNames[] = {"fuse", "common", "cut"};  // in the order of Bop
  if (!r) occt_failed(std::string("boolean ") + kNames[int(op)]);
  return *r;
}

TopoDS_Shape try_boolean(Bop op, const TopoDS_Shape& object, const std::vector<TopoDS_Shape>& tools,
                         const BooleanOptions& options) {
  return run_boolean(op, object, tools, options).value_or(TopoDS_Shape());
}

TopoDS_Shape valid_boolean(Bop op, const TopoDS_Shape& piece,
                           const std::vector<TopoDS_Shape>& tools) {
  std::vector<TopoDS_Shape> others(tools.begin() + 1, tools.end());
  others.push_back(piece);
  const BooleanOptions plain{.simplify = false};
  for (int order = op == Bop::Cut ? 1 : 0; order < 2; ++order) {
    const TopoDS_Shape r = order == 0 ? try_boolean(op, tools[0], others, plain)
                                      : try_boolean(op, piece, tools, plain);
    if (!r.IsNull() && BRepCheck_Analyzer(r).IsValid()) return r;
  }
  return {};
}

TopoDS_Shape glued_fuse(const std::vector<TopoDS_Shape>& pieces, const std::string& what) {
  TopTools_ListOfShape args, tools;
  args.Append(pieces[0]);
  for (std::size_t i = 1; i < pieces.size(); ++i) tools.Append(pieces[i]);
  BRepAlgoAPI_Fuse fuse;
  fuse.SetArguments(args);
  fuse.SetTools(tools);
  fuse.SetGlue(BOPAlgo_GlueShift);
  fuse.SetRunParallel(false);
  fuse.Build();
  if (!fuse.IsDone() || fuse.HasErrors()) occt_failed(what);
  return fuse.Shape();
}

TopoDS_Shape sewn_solid(const std::vector<TopoDS_Face>& faces, double tolerance, bool check,
                        SewnOrientation orientation) {
  BRepBuilderAPI_Sewing sew(tolerance);
  for (const TopoDS_Face& f : faces) sew.Add(f);
  sew.Perform();
  const TopoDS_Shape sewn = sew.SewedShape();
  TopExp_Explorer shells(sewn, TopAbs_SHELL);
  if (!shells.More()) return {};
  TopoDS_Shell shell = TopoDS::Shell(shells.Current());
  shells.Next();
  if (shells.More() || !BRep_Tool::IsClosed(shell) || sew.NbFreeEdges() > 0) return {};
  std::optional<bool> outward;
  if (orientation == SewnOrientation::LowestPlane) outward = outward_by_lowest_plane(shell);
  if (outward && !*outward) shell.Reverse();
  BRepBuilderAPI_MakeSolid make(shell);
  if (!make.IsDone()) return {};
  TopoDS_Solid solid = make.Solid();
  if (!outward) BRepLib::OrientClosedSolid(solid);
  if (check && !BRepCheck_Analyzer(solid).IsValid()) return {};
  return solid;
}

TopoDS_Shape sewn_pieces(const std::vector<TopoDS_Shape>& pieces) {
  std::vector<TopoDS_Face> faces;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    // The two planar faces of a piece are its caps; the lower one (in the middle of its box) is
    // where it starts.
    std::vector<std::pair<double, TopoDS_Face>> caps;
    for (TopExp_Explorer f(pieces[k], TopAbs_FACE); f.More(); f.Next()) {
      const TopoDS_Face face = TopoDS::Face(f.Current());
      if (BRepAdaptor_Surface(face).GetType() == GeomAbs_Plane) {
        Bnd_Box b;
        BRepBndLib::Add(face, b);
        double x0, y0, z0, x1, y1, z1;
        b.Get(x0, y0, z0, x1, y1, z1);
        caps.emplace_back(0.5 * (z0 + z1), face);
      } else {
        faces.push_back(face);
      }
    }
    if (caps.size() != 2) return {};
    if (caps[0].first > caps[1].first) std::swap(caps[0], caps[1]);
    if (k == 0) faces.push_back(caps[0].second);
    if (k + 1 == pieces.size()) faces.push_back(caps[1].second);
  }
  return sewn_solid(faces, 1e-5);
}

TopoDS_Shape helical_pipe(const TopoDS_Wire& profile, double radius, double pitch, double turns,
                          bool solid) {
  Handle(Geom_CylindricalSurface) cyl = new Geom_CylindricalSurface(gp_Ax3(gp::XOY()), radius);
  Handle(Geom2d_Line) line = new Geom2d_Line(gp_Pnt2d(0, 0), gp_Dir2d(2 * kPi, pitch));
  TopoDS_Edge helix = BRepBuilderAPI_MakeEdge(line, cyl, 0.0, turns * std::hypot(2 * kPi, pitch));
  BRepLib::BuildCurves3d(helix, 1e-7, GeomAbs_C2, 14, 110);
  BRepOffsetAPI_MakePipeShell pipe(BRepBuilderAPI_MakeWire(helix).Wire());
  pipe.SetMode(gp_Dir(0, 0, 1));
  pipe.SetTolerance(1e-6, 1e-6, 1e-4);
  pipe.Add(profile, false, false);
  pipe.Build();
  if (!pipe.IsDone() || (solid && !pipe.MakeSolid())) return {};
  return pipe.Shape();
}

TopoDS_Shape transformed(const TopoDS_Shape& s, const gp_Trsf& t) {
  BRepBuilderAPI_Transform tr(s, t, false);  // a location: the geometry is shared
  if (!tr.IsDone()) occt_failed("transform");
  return tr.Shape();
}

TopoDS_Shape apply_affine(const TopoDS_Shape& s, const Mat4& m) {
  const Mat3 l = m.topLeftCorner<3, 3>();
  const Vec3 t = m.topRightCorner<3, 1>();
  const double det = l.determinant();
  const double k = std::cbrt(det);  // negative for a mirror: a point reflection times a rotation
  const Mat3 r = l / k;
  if ((r.transpose() * r - Mat3::Identity()).norm() < 1e-9) {
    gp_Trsf rot, sc, tr;
    rot.SetValues(r(0, 0), r(0, 1), r(0, 2), 0, r(1, 0), r(1, 1), r(1, 2), 0, r(2, 0), r(2, 1),
                  r(2, 2), 0);
    sc.SetScale(gp_Pnt(0, 0, 0), k);
    tr.SetTranslation(gp_Vec(t.x(), t.y(), t.z()));
    const gp_Trsf all = tr * sc * rot;
    BRepBuilderAPI_Transform op(s, all, true);
    if (!op.IsDone()) occt_failed("transform");
    return op.Shape();
  }
  gp_GTrsf g;
  g.SetVectorialPart(
      gp_Mat(l(0, 0), l(0, 1), l(0, 2), l(1, 0), l(1, 1), l(1, 2), l(2, 0), l(2, 1), l(2, 2)));
  g.SetTranslationPart(gp_XYZ(t.x(), t.y(), t.z()));
  BRepBuilderAPI_GTransform op(s, g, true);
  if (!op.IsDone()) occt_failed("general affine transform");
  return op.Shape();
}

TopoDS_Face disc(double r, double z, DiscEdges edges) {
  const gp_Circ c(gp_Ax2(gp_Pnt(0, 0, z), gp_Dir(0, 0, 1)), r);
  const TopoDS_Wire w =
      edges == DiscEdges::Circle
          ? BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(c)).Wire()
          : BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(c, 0, kPi).Edge(),
                                    BRepBuilderAPI_MakeEdge(c, kPi, 2 * kPi).Edge())
                .Wire();
  return BRepBuilderAPI_MakeFace(gp_Pln(gp_Pnt(0, 0, z), gp_Dir(0, 0, 1)), w, true).Face();
}

TopoDS_Shape without_boolean(TopoDS_Shape (*construct)(const model::Shape&),
                             const model::Shape& s) {
  try {
    return construct(s);
  } catch (const Error& e) {
    if (e.code() == ErrorCode::Cancelled) throw;
  } catch (const Standard_Failure&) {
  }
  return {};
}

std::size_t count(const TopoDS_Shape& s, TopAbs_ShapeEnum type) {
  std::size_t n = 0;
  for (TopExp_Explorer e(s, type); e.More(); e.Next()) ++n;
  return n;
}

bool all_planar(const TopoDS_Shape& s) {
  for (TopExp_Explorer f(s, TopAbs_FACE); f.More(); f.Next())
    if (BRepAdaptor_Surface(TopoDS::Face(f.Current()), false).GetType() != GeomAbs_Plane)
      return false;
  return true;
}

GProp_GProps properties(const TopoDS_Shape& s, double eps, bool volume) {
  GProp_GProps props;
  const bool fixed = all_planar(s);
  if (volume && fixed)
    BRepGProp::VolumeProperties(s, props);
  else if (volume)
    BRepGProp::VolumeProperties(s, props, eps);
  else if (fixed)
    BRepGProp::SurfaceProperties(s, props);
  else
    BRepGProp::SurfaceProperties(s, props, eps);
  return props;
}

}  // namespace frep::exchange::step
