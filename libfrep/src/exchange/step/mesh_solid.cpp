// SPDX-License-Identifier: MIT
// A closed triangle mesh as an OCCT solid: one planar face per triangle, built directly on
// shared vertices and edges (no sewing pass), coplanar neighbours merged, then checked.
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRep_Builder.hxx>
#include <ShapeFix_Shape.hxx>
#include <ShapeUpgrade_UnifySameDomain.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>
#include <algorithm>
#include <gp_Pln.hxx>
#include <unordered_map>

#include "frep/error.hpp"
#include "occt.hpp"

namespace frep::exchange::step {
namespace {

double twice_area(const mesh::TriMesh& m, const mesh::Triangle& t) {
  return (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
}

bool degenerate(const mesh::TriMesh& m, const mesh::Triangle& t) {
  double longest = 0;
  for (int i = 0; i < 3; ++i)
    longest = std::max(longest, (m.vertices[t[(i + 1) % 3]] - m.vertices[t[i]]).squaredNorm());
  return twice_area(m, t) <= 1e-12 * longest;
}

// Decimation can leave a triangle whose three vertices are collinear (a, b and c between
// them), which no planar face can hold. Such a triangle is removed and its neighbour across
// the long edge (b, a, d) is split at c into (b, c, d) and (c, a, d): the mesh stays closed,
// oriented and geometrically the same. Throws when a degenerate triangle has no such fix.
void split_degenerate(mesh::TriMesh& m) {
  for (int round = 0; round < 1000; ++round) {
    std::size_t bad = m.triangles.size();
    for (std::size_t i = 0; i < m.triangles.size() && bad == m.triangles.size(); ++i)
      if (degenerate(m, m.triangles[i])) bad = i;
    if (bad == m.triangles.size()) return;
    const mesh::Triangle t = m.triangles[bad];
    int k = 0;  // t[k] -> t[k+1] is the long edge, t[k+2] lies on it
    double longest = -1;
    for (int i = 0; i < 3; ++i) {
      const double l = (m.vertices[t[(i + 1) % 3]] - m.vertices[t[i]]).squaredNorm();
      if (l > longest) longest = l, k = i;
    }
    const std::uint32_t a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
    std::size_t nb = m.triangles.size();
    int j = 0;
    for (std::size_t i = 0; i < m.triangles.size() && nb == m.triangles.size(); ++i) {
      for (int e = 0; e < 3; ++e) {
        if (m.triangles[i][e] == b && m.triangles[i][(e + 1) % 3] == a) nb = i, j = e;
      }
    }
    if (nb == m.triangles.size() || (m.vertices[c] - m.vertices[a]).norm() == 0 ||
        (m.vertices[c] - m.vertices[b]).norm() == 0) {
      throw Error(ErrorCode::Evaluation, "step",
                  "step: the mesh has a degenerate triangle that cannot be split");
    }
    const std::uint32_t d = m.triangles[nb][(j + 2) % 3];
    m.triangles[nb] = {b, c, d};
    m.triangles[bad] = {c, a, d};
  }
  throw Error(ErrorCode::Evaluation, "step", "step: too many degenerate mesh triangles");
}

}  // namespace

TopoDS_Shape mesh_to_solid(const mesh::TriMesh& input, bool merge_coplanar) {
  mesh::TriMesh m = input;
  split_degenerate(m);
  const auto check = mesh::check_topology(m);
  if (!check.closed() || !check.oriented()) {
    throw Error(ErrorCode::Evaluation, "step",
                "step: the mesh is not closed and oriented (" +
                    std::to_string(check.boundary_edges + check.nonmanifold_edges +
                                   check.misoriented_edges) +
                    " bad edges); no solid can be made of it");
  }
  BRep_Builder b;
  std::vector<TopoDS_Vertex> verts(m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Vec3& p = m.vertices[i];
    b.MakeVertex(verts[i], gp_Pnt(p.x(), p.y(), p.z()), 1e-7);
  }
  // Each undirected edge once, running from its lower to its higher vertex index.
  std::unordered_map<std::uint64_t, TopoDS_Edge> edges;
  edges.reserve(m.triangles.size() * 2);
  auto edge = [&](std::uint32_t a, std::uint32_t c) {
    const std::uint32_t lo = std::min(a, c), hi = std::max(a, c);
    const std::uint64_t key = (std::uint64_t(lo) << 32) | hi;
    auto it = edges.find(key);
    if (it == edges.end()) {
      BRepBuilderAPI_MakeEdge me(verts[lo], verts[hi]);
      if (!me.IsDone()) {
        throw Error(ErrorCode::Evaluation, "step",
                    "step: the mesh has a zero-length edge at vertex " + std::to_string(lo));
      }
      it = edges.emplace(key, me.Edge()).first;
    }
    return a == lo ? it->second : TopoDS::Edge(it->second.Reversed());
  };
  TopoDS_Shell shell;
  b.MakeShell(shell);
  for (const auto& t : m.triangles) {
    const Vec3 &p0 = m.vertices[t[0]], &p1 = m.vertices[t[1]], &p2 = m.vertices[t[2]];
    const Vec3 n = (p1 - p0).cross(p2 - p0);
    TopoDS_Wire w;
    b.MakeWire(w);
    b.Add(w, edge(t[0], t[1]));
    b.Add(w, edge(t[1], t[2]));
    b.Add(w, edge(t[2], t[0]));
    const gp_Pln plane(gp_Pnt(p0.x(), p0.y(), p0.z()), gp_Dir(n.x(), n.y(), n.z()));
    BRepBuilderAPI_MakeFace mf(plane, w, true);
    if (!mf.IsDone()) throw Error(ErrorCode::Evaluation, "step", "step: a mesh face failed");
    b.Add(shell, mf.Face());
  }
  shell.Closed(true);
  TopoDS_Solid solid;
  b.MakeSolid(solid);
  b.Add(solid, shell);
  TopoDS_Shape out = solid;
  if (merge_coplanar) {
    ShapeUpgrade_UnifySameDomain unify(out, true, true, false);
    unify.SetLinearTolerance(1e-6);
    unify.SetAngularTolerance(1e-8);
    unify.Build();
    out = unify.Shape();
  }
  if (!BRepCheck_Analyzer(out).IsValid()) {
    ShapeFix_Shape fix(out);
    fix.Perform();
    out = fix.Shape();
    if (!BRepCheck_Analyzer(out).IsValid()) {
      throw Error(ErrorCode::Evaluation, "step",
                  "step: the solid made of the mesh does not pass BRepCheck_Analyzer");
    }
  }
  return out;
}

}  // namespace frep::exchange::step
