// SPDX-License-Identifier: MIT
// The bodies' BReps (exact lowering, or the decimated mesh as planar faces within a face
// budget), their BREP text, and the STEP file through OCCT's XDE (named, coloured products).
#include "frep/exchange/step_writer.hpp"

#include <unistd.h>
#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Poly_Triangulation.hxx>
#include <Precision.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_Controller.hxx>
#include <ShapeFix_Shape.hxx>
#include <Standard_Failure.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_Area.hxx>
#include <XCAFDoc_Centroid.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_MaterialTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <XCAFDoc_Volume.hxx>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <system_error>

#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "frep/model/booleans.hpp"
#include "frep/model/primitives.hpp"
#include "frep/model/transforms.hpp"
#include "brep_ops.hpp"
#include "mesh_bodies.hpp"
#include "occt.hpp"
#include "plan.hpp"
#include "step_check.hpp"

namespace frep::exchange {
namespace {

std::string occt_message(const Standard_Failure& e) {
  std::string m = e.GetMessageString() ? e.GetMessageString() : "";
  if (m.empty()) m = e.DynamicType()->Name();
  std::replace(m.begin(), m.end(), '\n', ' ');
  return "step: OpenCASCADE failed: " + m;
}

std::string fmt(double v) {
  return step::four_digits(v);
}

struct Lowered {
  TopoDS_Shape shape;
  BrepBody info;
  Vec3 centroid = Vec3::Zero();  // of the solid, mm (with info.volume: measure())
};

using step::all_planar;
using step::count;
using step::properties;

// Whether every edge of `s` is a line segment.
bool all_straight(const TopoDS_Shape& s) {
  for (TopExp_Explorer e(s, TopAbs_EDGE); e.More(); e.Next())
    if (BRepAdaptor_Curve(TopoDS::Edge(e.Current())).GetType() != GeomAbs_Line) return false;
  return true;
}

// Whether the parameter range of `face` lies within that of its surface.
bool within_bounds(const TopoDS_Face& face) {
  double u0, u1, v0, v1, su0, su1, sv0, sv1;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  BRep_Tool::Surface(face)->Bounds(su0, su1, sv0, sv1);
  const double e = Precision::PConfusion();
  return u0 >= su0 - e && u1 <= su1 + e && v0 >= sv0 - e && v1 <= sv1 + e;
}

Box3 to_box3(const Bnd_Box& box) {
  double a[6];
  box.Get(a[0], a[1], a[2], a[3], a[4], a[5]);
  Box3 out;
  for (int i = 0; i < 3; ++i) {
    out.lo[i] = a[i];
    out.hi[i] = a[i + 3];
  }
  return out;
}

// The optimal box, widened to a triangulation's (within 1e-3 of the size): the optimal box
// alone misses extremes of rational B-spline faces by up to 1%. The optimal box of a face of
// a plane, cylinder, cone or sphere is cheap and exact; that of a torus or free-form face (a
// thread's swept faces, a gear's flanks, a worm wheel's throat) is costly and is taken only
// where the face may reach past the box of the others: where its rough box (which holds the
// face: its surface's box over the face's parameter range, or its poles') is not inside it.
// A solid of planar faces and straight edges (a mesh-based body) has the box of its vertices.
Box3 fine_box(const TopoDS_Shape& s, double size) {
  if (all_planar(s) && all_straight(s)) {
    Bnd_Box box;
    for (TopExp_Explorer v(s, TopAbs_VERTEX); v.More(); v.Next())
      box.Add(BRep_Tool::Pnt(TopoDS::Vertex(v.Current())));
    return to_box3(box);
  }
  BRepMesh_IncrementalMesh(s, 1e-3 * size, false, 0.5);
  Bnd_Box box;                                          // inside the shape's true box
  std::vector<std::pair<TopoDS_Face, Bnd_Box>> costly;  // with the box that holds each
  for (TopExp_Explorer f(s, TopAbs_FACE); f.More(); f.Next()) {
    const TopoDS_Face& face = TopoDS::Face(f.Current());
    const GeomAbs_SurfaceType type = BRepAdaptor_Surface(face, false).GetType();
    TopLoc_Location loc;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
    if (tri.IsNull() || type == GeomAbs_Plane || type == GeomAbs_Cylinder || type == GeomAbs_Cone ||
        type == GeomAbs_Sphere) {
      BRepBndLib::AddOptimal(face, box, false, false);
      continue;
    }
    Bnd_Box nodes;
    for (int k = 1; k <= tri->NbNodes(); ++k)
      nodes.Add(tri->Node(k).Transformed(loc.Transformation()));
    box.Add(nodes);
    // The rough box holds the face once the tolerance it is widened by (its gap) is taken off,
    // as the optimal box has none, where OCCT bounds it: a torus, or a B-spline face inside its
    // surface's parameter range (by the poles over it). Elsewhere (an extrusion, a revolution, a
    // Bezier face) its surface is only sampled, and the triangulation's box, widened by its
    // deflection, is taken with it.
    Bnd_Box rough;
    BRepBndLib::Add(face, rough, false);
    double r[6];
    rough.Get(r[0], r[1], r[2], r[3], r[4], r[5]);
    const double gap = rough.GetGap();
    Bnd_Box held;
    held.Update(r[0] + gap, r[1] + gap, r[2] + gap, r[3] - gap, r[4] - gap, r[5] - gap);
    if (type != GeomAbs_Torus && !(type == GeomAbs_BSplineSurface && within_bounds(face))) {
      nodes.Enlarge(tri->Deflection() + BRep_Tool::Tolerance(face));
      double n[6];
      nodes.Get(n[0], n[1], n[2], n[3], n[4], n[5]);
      held.Update(n[0], n[1], n[2], n[3], n[4], n[5]);
    }
    costly.emplace_back(face, held);
  }
  const auto inside = [](const Bnd_Box& a, const Bnd_Box& b) {
    double a0, a1, a2, a3, a4, a5, b0, b1, b2, b3, b4, b5;
    a.Get(a0, a1, a2, a3, a4, a5);
    b.Get(b0, b1, b2, b3, b4, b5);
    return a0 >= b0 && a1 >= b1 && a2 >= b2 && a3 <= b3 && a4 <= b4 && a5 <= b5;
  };
  Bnd_Box opt;
  for (const auto& [face, held] : costly)
    if (!inside(held, box)) BRepBndLib::AddOptimal(face, opt, false, false);
  box.Add(opt);
  return to_box3(box);
}

// Volume by adaptive integration (the fixed Gauss rule is off by up to 0.4 % on B-spline faces: the
// quadrics sample) and the fine box; the triangulation is dropped again so that the BREP text stays
// geometry only.
void measure(Lowered& l) {
  const TopoDS_Shape& s = l.shape;
  BrepBody& info = l.info;
  const GProp_GProps props = properties(s, 1e-6, true);
  info.volume = props.Mass();
  info.area = properties(s, 1e-6, false).Mass();
  const gp_Pnt c = props.CentreOfMass();
  l.centroid = Vec3(c.X(), c.Y(), c.Z());
  Bnd_Box rough;
  BRepBndLib::Add(s, rough, false);
  if (!rough.IsVoid()) {
    info.bbox = fine_box(s, std::sqrt(rough.SquareExtent()));
    BRepTools::Clean(s);
  }
  info.solids = count(s, TopAbs_SOLID);
  info.faces = count(s, TopAbs_FACE);
}

// Replaces body `i`'s BRep with the solid of its whole mesh, within `budget` planar faces;
// returns the faces used.
std::size_t mesh_whole_body(Lowered& l, const std::vector<Body>& bodies, std::size_t i,
                            const Box3& world, const BrepOptions& o, std::size_t budget,
                            const std::string& reason) {
  std::vector<step::MeshJob> late(1);
  late[0].body = i;
  late[0].part = MeshPart{bodies[i].shape, world};
  late[0].reason = reason;
  BrepOptions rest = o;
  rest.face_budget = budget;
  step::mesh_jobs(late, bodies, rest);
  l.shape = step::mesh_to_solid(late[0].mesh, o.merge_coplanar);
  l.info.exact = false;
  l.info.triangles = late[0].mesh.triangles.size();
  l.info.mesh_error = late[0].surface_error;
  l.info.mesh_reason = late[0].reason;
  return late[0].mesh.triangles.size();
}

// True when the faces of `brep`, the exact BRep of `body`, lie on the model's surface within
// three triangulation deflections of 1e-3 of its size (the deflection measure() triangulates
// with, so the triangulation is made once); else false, with where they stray in `where`.
bool on_model(const TopoDS_Shape& brep, const Body& body, std::string& where) {
  Bnd_Box box;
  BRepBndLib::Add(brep, box, false);
  if (box.IsVoid()) return true;
  const double deflection = 1e-3 * std::sqrt(box.SquareExtent());
  Vec3 at = Vec3::Zero();
  const double off = step::surface_deviation(brep, body.shape, deflection, &at);
  if (off <= 3 * deflection) return true;
  where = std::isfinite(off) ? fmt(off) + " mm off the model's surface at (" + fmt(at.x()) + ", " +
                                   fmt(at.y()) + ", " + fmt(at.z()) + ")"
                             : "not checkable against the model";
  return false;
}

std::vector<Lowered> lower_bodies(const std::vector<Body>& bodies, const BrepOptions& o) {
  if (o.face_budget == 0) {
    throw_out_of_range("step", "face_budget", 0, ">= 1");
  }
  std::vector<Box3> worlds;
  std::vector<step::MeshJob> jobs;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    worlds.push_back(body_world(bodies[i].shape, bodies[i].name, Exporter::Step));
    for (MeshPart& p : step::plan_mesh_parts(bodies[i].shape, bodies[i].name, o.mode, worlds[i])) {
      step::MeshJob j;
      j.body = i;
      j.part = p;
      j.reason = o.mode == BrepMode::Mesh ? "mesh mode" : first_non_exact(p.shape).value_or("");
      jobs.push_back(std::move(j));
    }
  }
  step::mesh_jobs(jobs, bodies, o);
  std::size_t used = 0;  // planar faces from meshes so far, against the face budget
  for (const step::MeshJob& j : jobs) used += j.mesh.triangles.size();
  std::vector<step::Substitutes> subs(bodies.size());
  std::vector<Lowered> out(bodies.size());
  for (const step::MeshJob& j : jobs) {
    subs[j.body][j.part.shape.id()] = step::mesh_to_solid(j.mesh, o.merge_coplanar);
    BrepBody& info = out[j.body].info;
    info.triangles += j.mesh.triangles.size();
    info.mesh_error = std::max(info.mesh_error, j.surface_error);
    if (info.mesh_reason.empty()) info.mesh_reason = j.reason;
  }
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (o.cancel && o.cancel->load()) throw Error(ErrorCode::Cancelled, "step", "cancelled");
    Lowered& l = out[i];
    l.info.name = bodies[i].name;
    l.info.exact = l.info.triangles == 0 && l.info.mesh_reason.empty();
    if (bodies[i].material) l.info.color = bodies[i].material->color;
    bool checked = false;  // BRepCheck-valid already (auto mode checks the exact BRep)
    try {
      l.shape = step::lower_exact(bodies[i].shape, worlds[i], subs[i]);
      // A body that is one mesh-based part is the solid mesh_to_solid() made and checked.
      const bool one_mesh = std::any_of(subs[i].begin(), subs[i].end(), [&](const auto& sub) {
        return sub.second.IsSame(l.shape);
      });
      // OCCT's booleans of helical sweeps (threads) sometimes give an invalid solid: in auto
      // mode that body is meshed too, like a node without an exact lowering.
      checked = o.mode == BrepMode::Auto || one_mesh;
      if (o.mode == BrepMode::Auto && !one_mesh && !BRepCheck_Analyzer(l.shape).IsValid()) {
        ShapeFix_Shape fix(l.shape);
        fix.Perform();
        l.shape = fix.Shape();
        if (!BRepCheck_Analyzer(l.shape).IsValid())
          throw Error(ErrorCode::Unsupported, "invalid exact BRep",
                      "step: the exact BRep of body '" + bodies[i].name + "' is invalid");
      }
      // ... or no solid at all (a boolean that silently lost its result).
      if (o.mode == BrepMode::Auto && !TopExp_Explorer(l.shape, TopAbs_SOLID).More())
        throw Error(ErrorCode::Unsupported, "empty exact BRep",
                    "step: the exact BRep of body '" + bodies[i].name + "' is empty");
      // ... or a valid solid of another shape (a swept face's intersection with a bore
      // missed): the faces of an exact body must lie on the model's surface.
      std::string where;
      if (l.info.exact && !on_model(l.shape, bodies[i], where)) {
        // OCCT's booleans miss intersections of swept faces in some layouts of their turns and
        // not in others (sweeps of one turn each are right for nuts where one pipe of all turns
        // lost the bore; one pipe is right for an M6 bolt): the other layout is tried.
        const TopoDS_Shape again = step::lower_exact(bodies[i].shape, worlds[i], subs[i], 2, true);
        if (BRepCheck_Analyzer(again).IsValid() && TopExp_Explorer(again, TopAbs_SOLID).More() &&
            on_model(again, bodies[i], where)) {
          l.shape = again;
        } else if (o.mode == BrepMode::Auto) {
          throw Error(ErrorCode::Unsupported, "exact BRep off the model",
                      "step: the exact BRep of body '" + bodies[i].name + "' is " + where);
        } else {
          throw Error(ErrorCode::Evaluation, bodies[i].name,
                      "step: the exact BRep of body '" + bodies[i].name + "' is " + where +
                          "; try --step-mode mesh");
        }
      }
    } catch (const Error& e) {
      // A node the plan took for exact turned out not to be (a round whose operands do not
      // meet at right angles), or an OCCT operation failed on it (a fuse of an M24 screw's
      // thread): in auto mode the whole body is meshed instead.
      const bool occt_failed = e.code() == ErrorCode::Evaluation;
      if ((e.code() != ErrorCode::Unsupported && !occt_failed) || o.mode != BrepMode::Auto) throw;
      checked = true;  // mesh_to_solid() checks the solid it makes
      used += mesh_whole_body(
          l, bodies, i, worlds[i], o, o.face_budget > used ? o.face_budget - used : 1,
          occt_failed ? std::string("OCCT failed on the exact BRep") : e.where());
    }
    if (!checked && !BRepCheck_Analyzer(l.shape).IsValid()) {
      ShapeFix_Shape fix(l.shape);
      fix.Perform();
      l.shape = fix.Shape();
      if (!BRepCheck_Analyzer(l.shape).IsValid()) {
        throw Error(ErrorCode::Evaluation, bodies[i].name,
                    "step: the BRep of body '" + bodies[i].name +
                        "' does not pass BRepCheck_Analyzer; try --step-mode mesh");
      }
    }
    measure(l);
    if (l.info.solids == 0) {
      throw Error(ErrorCode::Evaluation, bodies[i].name,
                  "step: body '" + bodies[i].name + "' is empty");
    }
    if (!l.info.exact && o.note) {
      o.note("step: body '" + l.info.name + "' is mesh-based (" + l.info.mesh_reason + "): " +
             std::to_string(l.info.faces) + " faces from " + std::to_string(l.info.triangles) +
             " triangles, within " + fmt(l.info.mesh_error) + " mm of the model");
    }
  }
  return out;
}

std::string brep_text(const TopoDS_Shape& s) {
  std::ostringstream os;
  os.precision(17);  // the stream's precision is the text's: 6 digits would move the faces
  BRepTools::Write(s, os);
  return os.str();
}

// Takes OCCT's console printers away while alive (the STEP writer's statistics go to them).
class QuietMessenger {
 public:
  QuietMessenger() {
    Handle(Message_Messenger) m = Message::DefaultMessenger();
    Message_SequenceOfPrinters& ps = m->ChangePrinters();
    for (int i = ps.Length(); i >= 1; --i) {
      if (ps.Value(i)->IsKind(STANDARD_TYPE(Message_PrinterOStream))) {
        removed_.push_back(ps.Value(i));
        ps.Remove(i);
      }
    }
  }
  ~QuietMessenger() {
    for (auto& p : removed_) Message::DefaultMessenger()->AddPrinter(p);
  }
  QuietMessenger(const QuietMessenger&) = delete;
  QuietMessenger& operator=(const QuietMessenger&) = delete;

 private:
  std::vector<Handle(Message_Printer)> removed_;
};

// The rigid moves (translations, rotations) at the root of `s`, outermost first, as one gp_Trsf;
// the identity when its root is anything else.
gp_Trsf rigid_placement(model::Shape s) {
  Mat4 m = Mat4::Identity();
  while (s.kind() == model::NodeKind::Translate || s.kind() == model::NodeKind::Rotate) {
    m = m * model::transform_matrix(s);
    s = s.child(0);
  }
  gp_Trsf t;
  if ((m - Mat4::Identity()).norm() == 0) return t;
  t.SetValues(m(0, 0), m(0, 1), m(0, 2), m(0, 3), m(1, 0), m(1, 1), m(1, 2), m(1, 3), m(2, 0),
              m(2, 1), m(2, 2), m(2, 3));
  return t;
}

// Writes the XDE document of `lowered` to `file`: named, coloured parts (an assembly of them
// when there are several) with their validation properties and, in AP242, their materials.
void write_file(const std::filesystem::path& file, const std::vector<Lowered>& lowered,
                const std::vector<Body>& bodies, const StepOptions& options,
                const std::string& top_name) {
  Handle(TDocStd_Document) doc;
  XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
  Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  Handle(XCAFDoc_ColorTool) colors = XCAFDoc_DocumentTool::ColorTool(doc->Main());
  const std::string top = top_name;
  TDF_Label assembly;
  if (lowered.size() > 1) {
    assembly = shapes->NewShape();
    TDataStd_Name::Set(assembly, TCollection_ExtendedString(top.c_str(), true));
  }
  Handle(XCAFDoc_MaterialTool) materials = XCAFDoc_DocumentTool::MaterialTool(doc->Main());
  const bool ap242 = options.schema == StepSchema::Ap242;
  for (std::size_t i = 0; i < lowered.size(); ++i) {
    const Lowered& l = lowered[i];
    // In an AP242 assembly a body that is a rigid move of a shape (a bearing's ball) is that
    // shape in its own frame, placed by the component: the file carries the placement.
    gp_Trsf place;
    if (ap242 && !assembly.IsNull()) place = rigid_placement(bodies[i].shape);
    const TopoDS_Shape local =
        place.Form() == gp_Identity
            ? l.shape
            : BRepBuilderAPI_Transform(l.shape, place.Inverted(), true).Shape();
    const TDF_Label part = shapes->AddShape(local, false);
    TDataStd_Name::Set(part, TCollection_ExtendedString(l.info.name.c_str(), true));
    // CAx-IF geometric validation properties, so that a receiving system can check what it
    // read: volume, surface area and centroid of each part.
    // (The volume and centroid are measure()'s, moved into the part's frame.)
    XCAFDoc_Volume::Set(part, l.info.volume);
    XCAFDoc_Area::Set(part, l.info.area);  // a placement keeps the area
    XCAFDoc_Centroid::Set(
        part, gp_Pnt(l.centroid.x(), l.centroid.y(), l.centroid.z()).Transformed(place.Inverted()));
    if (ap242 && bodies[i].material) {
      // The material as a product property (MATERIAL_DESIGNATION with its density in g/cm3).
      const parts::Material& m = *bodies[i].material;
      materials->SetMaterial(part, new TCollection_HAsciiString(m.name.c_str()),
                             new TCollection_HAsciiString(m.description.c_str()), m.density / 1000,
                             new TCollection_HAsciiString("density"),
                             new TCollection_HAsciiString("POSITIVE_RATIO_MEASURE"));
    }
    if (l.info.color) {
      const auto& c = *l.info.color;
      // Material colours are display (sRGB) values, which is what STEP files hold.
      const Quantity_Color qc(c[0], c[1], c[2], Quantity_TOC_sRGB);
      colors->SetColor(part, qc, XCAFDoc_ColorGen);
      colors->SetColor(part, qc, XCAFDoc_ColorSurf);
    }
    if (!assembly.IsNull()) shapes->AddComponent(assembly, part, TopLoc_Location(place));
  }
  shapes->UpdateAssemblies();

  // The statics exist once the STEP controller is initialised, and the writer's model takes
  // its schema from them when it is made: set them in between.
  STEPControl_Controller::Init();
  Interface_Static::SetCVal("write.step.schema",
                            options.schema == StepSchema::Ap242 ? "AP242DIS" : "AP214IS");
  Interface_Static::SetCVal("write.step.unit", "MM");
  // No 2D parameter curves beside the 3D edges: readers rebuild them, and they are half the
  // file of a gear (a B-spline flank's pcurve on the planar end faces holds all its poles).
  Interface_Static::SetIVal("write.surfacecurve.mode", 0);
  Interface_Static::SetCVal("write.step.product.name", top.c_str());
  STEPCAFControl_Writer writer;
  writer.SetColorMode(true);
  writer.SetNameMode(true);
  writer.SetPropsMode(true);
  writer.SetMaterialMode(ap242);
  if (!writer.Transfer(doc, STEPControl_AsIs)) {
    throw Error(ErrorCode::Evaluation, "step", "step: OpenCASCADE could not transfer the shapes");
  }
  if (writer.Write(file.string().c_str()) != IFSelect_RetDone) {
    XCAFApp_Application::GetApplication()->Close(doc);
    throw Error(ErrorCode::Io, file.string(), "cannot write '" + file.string() + "'");
  }
  XCAFApp_Application::GetApplication()->Close(doc);
}

}  // namespace

StepSchema parse_step_schema(std::string_view text) {
  std::string t(text);
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char ch) { return std::tolower(ch); });
  if (t == "ap214") return StepSchema::Ap214;
  if (t == "ap242") return StepSchema::Ap242;
  throw Error(ErrorCode::InvalidParameter, "step_schema",
              "step schema '" + std::string(text) + "' is not known; valid: ap214, ap242");
}

std::string_view to_string(StepSchema schema) {
  return schema == StepSchema::Ap242 ? "ap242" : "ap214";
}

std::vector<BrepBody> to_brep(const std::vector<Body>& bodies, const BrepOptions& options) {
  try {
    QuietMessenger quiet;
    std::vector<BrepBody> out;
    for (Lowered& l : lower_bodies(bodies, options)) {
      l.info.brep = brep_text(l.shape);
      out.push_back(std::move(l.info));
    }
    return out;
  } catch (const Standard_Failure& e) {
    throw Error(ErrorCode::Evaluation, "step", occt_message(e));
  }
}

std::string brep_string(const model::Shape& shape, const BrepOptions& options) {
  return to_brep({Body{"shape", shape, std::nullopt, ""}}, options).at(0).brep;
}

std::vector<std::string> check_step(const std::filesystem::path& path,
                                    const std::vector<BrepBody>& bodies, StepReadBack how) {
  try {
    QuietMessenger quiet;
    std::vector<const BrepBody*> expected;
    for (const BrepBody& b : bodies) expected.push_back(&b);
    std::vector<std::string> out;
    for (auto& [i, what] : step::verify_step(path, expected, how)) out.push_back(std::move(what));
    return out;
  } catch (const Standard_Failure& e) {
    throw Error(ErrorCode::Evaluation, "step", occt_message(e));
  }
}

StepReport write_step(const std::filesystem::path& path, const std::vector<Body>& bodies,
                      const StepOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (bodies.empty()) {
    throw Error(ErrorCode::InvalidParameter, "bodies", "step: no bodies to write");
  }
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(dir)) {
    throw Error(ErrorCode::Io, path.string(),
                "cannot write '" + path.string() + "': no folder '" + dir.string() + "'");
  }
  const std::filesystem::path tmp =
      dir / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  StepReport report;
  try {
    QuietMessenger quiet;
    std::vector<Lowered> lowered = lower_bodies(bodies, options.brep);

    const std::string top = options.name.empty() ? path.stem().string() : options.name;
    // OCCT's STEP translation of some valid solids reads back broken (a sphere face holding
    // both poles, cut by two cylinders, comes back inside out): an exact body that fails is
    // made again with its spheres' poles on x, then on y; failing that, in auto mode, it is
    // meshed, and otherwise refused.
    std::vector<int> tries(lowered.size(), 0);
    for (;;) {
      write_file(tmp, lowered, bodies, options, top);
      std::vector<const BrepBody*> written;
      for (const Lowered& l : lowered) written.push_back(&l.info);
      const std::vector<std::pair<std::size_t, std::string>> bad =
          step::verify_step(tmp, written, StepReadBack::Fast);
      if (bad.empty()) break;
      for (const auto& [i, what] : bad) {
        Lowered& l = lowered[i];
        const int attempt = ++tries[i];
        const bool relower = l.info.exact && attempt <= 2;
        const bool remesh = !relower && options.brep.mode == BrepMode::Auto && l.info.exact;
        if (!relower && !remesh) {
          std::string problems;
          for (const auto& p : bad) problems += (problems.empty() ? "" : "; ") + p.second;
          throw Error(ErrorCode::Evaluation, l.info.name,
                      "step: not written, the file would not read back valid: " + problems);
        }
        const Box3 world = body_world(bodies[i].shape, bodies[i].name, Exporter::Step);
        if (relower) {
          const TopoDS_Shape again = step::lower_exact(bodies[i].shape, world, {}, attempt - 1);
          if (BRepCheck_Analyzer(again).IsValid()) l.shape = again;
        } else {
          mesh_whole_body(l, bodies, i, world, options.brep, options.brep.face_budget,
                          "its exact BRep does not survive STEP");
        }
        measure(l);
      }
    }
    for (Lowered& l : lowered) report.bodies.push_back(std::move(l.info));
  } catch (const Standard_Failure& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw Error(ErrorCode::Evaluation, "step", occt_message(e));
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Error(ErrorCode::Io, path.string(), "cannot write '" + path.string() + "'");
  }
  report.bytes = std::filesystem::file_size(path);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace frep::exchange
