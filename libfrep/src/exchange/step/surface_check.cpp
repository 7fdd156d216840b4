// SPDX-License-Identifier: MIT
// The check of an exact BRep against its model: OCCT's booleans can return a valid solid of the
// wrong shape (a bore lost from a nut's hole), which only the model's field tells. Apart from the
// lowering, which it checks.
#include <BRepAdaptor_Surface.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Tool.hxx>
#include <Poly_Triangulation.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "frep/field/gradient_eval.hpp"
#include "frep/field/tape.hpp"
#include "occt.hpp"

namespace frep::exchange::step {

double surface_deviation(const TopoDS_Shape& brep, const model::Shape& model, double deflection,
                         Vec3* worst) {
  BRepMesh_IncrementalMesh(brep, deflection, false, 0.5);
  field::GradientEvaluator field(field::compile(model));
  // The faces' triangulations and areas: the samples are shared out by area, at least
  // kFewest on each face, so that a small face is checked as well as a large one and a body of
  // many faces costs no more than one of few.
  constexpr double kSamples = 20000, kFewest = 40;
  std::vector<std::pair<TopoDS_Face, Handle(Poly_Triangulation)>> faces;
  std::vector<double> areas;
  double total = 0;
  for (TopExp_Explorer f(brep, TopAbs_FACE); f.More(); f.Next()) {
    const TopoDS_Face& face = TopoDS::Face(f.Current());
    TopLoc_Location loc;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
    if (tri.IsNull() || !tri->HasUVNodes()) return HUGE_VAL;  // not checked: not known right
    double area = 0;
    for (int i = 1; i <= tri->NbTriangles(); ++i) {
      int a, b, c;
      tri->Triangle(i).Get(a, b, c);
      const gp_XYZ pa = tri->Node(a).XYZ();
      area += 0.5 * (tri->Node(b).XYZ() - pa).Crossed(tri->Node(c).XYZ() - pa).Modulus();
    }
    faces.emplace_back(face, tri);
    areas.push_back(area);
    total += area;
  }
  const double step = 1.5 * deflection;
  double most = 0;
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const TopoDS_Face& face = faces[k].first;
    const Handle(Poly_Triangulation)& tri = faces[k].second;
    const BRepAdaptor_Surface surface(face);
    const bool reversed = face.Orientation() == TopAbs_REVERSED;
    const int triangles = tri->NbTriangles();
    const double share = total > 0 ? kSamples * areas[k] / total : 0;
    const int samples = int(std::max(kFewest, std::ceil(share)));
    for (int i = 1; i <= triangles; i += std::max(1, triangles / samples)) {
      // The point of the face at the triangle's centre in (u, v): on the face itself, inside it.
      int a, b, c;
      tri->Triangle(i).Get(a, b, c);
      const gp_XY uv = (tri->UVNode(a).XY() + tri->UVNode(b).XY() + tri->UVNode(c).XY()) / 3;
      gp_Pnt p;
      gp_Vec du, dv;
      surface.D1(uv.X(), uv.Y(), p, du, dv);
      const Vec3 at(p.X(), p.Y(), p.Z());
      const field::ValueGradient vg = field.eval(at);
      const double g = vg.gradient.norm();
      double d = g > 0 ? std::abs(vg.value) / g : (vg.value == 0 ? 0 : HUGE_VAL);
      if (d <= most) continue;
      // The estimate fails where the field jumps (a sweep's end caps) or is flat: a point with
      // the model's inside a step behind it and its outside a step ahead lies on its surface.
      const gp_Vec normal = du.Crossed(dv);
      if (normal.Magnitude() > 0) {
        const gp_Vec nd = normal.Normalized() * (reversed ? -1.0 : 1.0);
        const Vec3 n(nd.X(), nd.Y(), nd.Z());
        if (field.eval(at + step * n).value > 0 && field.eval(at - step * n).value < 0) d = 0;
      }
      if (d > most) {
        most = d;
        if (worst) *worst = at;
      }
    }
  }
  return most;
}

}  // namespace frep::exchange::step
