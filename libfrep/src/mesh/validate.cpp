// SPDX-License-Identifier: MIT
// validate(): the combinatorial checks (edges, vertex fans) here, the exact geometric ones in
// validate_cgal.cpp.
#include "frep/mesh/validate.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

#include "frep/error.hpp"
#include "validate_cgal.hpp"

namespace frep::mesh {

namespace {

struct Topology {
  std::size_t boundary_edges = 0;
  std::size_t non_manifold_edges = 0;
  std::size_t misoriented_edges = 0;
  std::size_t non_manifold_vertices = 0;
  std::size_t repeated_index_faces = 0;
  bool unique_directed_edges = true;  // no directed edge used twice
};

bool repeated_index(const Triangle& t) {
  return t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
}

// Union-find over the few neighbours of one vertex.
std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Everything is counted around vertices: each undirected edge once at its smaller end, and
// each vertex's link (the edges opposite it in its triangles) must be one path or one cycle.
// Local sorts keep this near-linear even around a vertex of very high valence.
Topology topology(const TriMesh& m) {
  Topology r;
  const std::size_t nv = m.vertices.size();
  // Vertex -> incident triangles (compressed rows); faces with a repeated index are left out:
  // they are degenerate and have no well-defined fan.
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (const Triangle& t : m.triangles) {
    if (repeated_index(t)) {
      ++r.repeated_index_faces;
      continue;
    }
    for (std::uint32_t v : t) ++start[v + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> incident(start[nv]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t f = 0; f < m.triangles.size(); ++f) {
      const Triangle& t = m.triangles[f];
      if (repeated_index(t)) continue;
      for (std::uint32_t v : t) incident[fill[v]++] = f;
    }
  }

  struct Use {
    std::uint32_t other;
    bool outgoing;  // v -> other in the triangle's winding
  };
  std::vector<Use> uses;
  std::vector<std::uint32_t> nodes, degree, parent;
  for (std::uint32_t v = 0; v < nv; ++v) {
    const std::uint32_t* begin = incident.data() + start[v];
    const std::uint32_t* end = incident.data() + start[v + 1];
    if (begin == end) continue;
    uses.clear();
    nodes.clear();
    for (const std::uint32_t* f = begin; f != end; ++f) {
      const Triangle& t = m.triangles[*f];
      const int i = t[0] == v ? 0 : t[1] == v ? 1 : 2;
      const std::uint32_t next = t[(i + 1) % 3], prev = t[(i + 2) % 3];
      if (next > v) uses.push_back({next, true});
      if (prev > v) uses.push_back({prev, false});
      nodes.push_back(next);
      nodes.push_back(prev);
    }
    // Edges {v, w} with w > v: their uses, grouped by w.
    std::sort(uses.begin(), uses.end(),
              [](const Use& a, const Use& b) { return a.other < b.other; });
    for (std::size_t i = 0; i < uses.size();) {
      std::size_t j = i, out = 0;
      while (j < uses.size() && uses[j].other == uses[i].other) out += uses[j++].outgoing;
      const std::size_t count = j - i;
      if (count == 1) ++r.boundary_edges;
      if (count > 2) ++r.non_manifold_edges;
      if (2 * out != count) ++r.misoriented_edges;
      if (out > 1 || count - out > 1) r.unique_directed_edges = false;
      i = j;
    }
    // The link: one node per neighbour; an edge (next, prev) per triangle. One fan means the
    // link is connected and no node has more than two link edges.
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    degree.assign(nodes.size(), 0);
    parent.resize(nodes.size());
    std::iota(parent.begin(), parent.end(), 0u);
    const auto node = [&](std::uint32_t w) {
      return std::uint32_t(std::lower_bound(nodes.begin(), nodes.end(), w) - nodes.begin());
    };
    std::size_t components = nodes.size();
    bool fan = true;
    for (const std::uint32_t* f = begin; f != end; ++f) {
      const Triangle& t = m.triangles[*f];
      const int i = t[0] == v ? 0 : t[1] == v ? 1 : 2;
      const std::uint32_t a = node(t[(i + 1) % 3]), b = node(t[(i + 2) % 3]);
      if (++degree[a] > 2 || ++degree[b] > 2) fan = false;
      const std::uint32_t ra = find_root(parent, a), rb = find_root(parent, b);
      if (ra != rb) {
        parent[ra] = rb;
        --components;
      }
    }
    if (!fan || components != 1) ++r.non_manifold_vertices;
  }
  return r;
}

void append(std::string& s, std::size_t count, const char* what) {
  if (count == 0) return;
  s += s.empty() ? "" : ", ";
  s += std::to_string(count) + " " + what;
}

}  // namespace

std::string MeshValidity::summary() const {
  if (triangles == 0) return "empty mesh";
  if (valid()) return "valid";
  std::string s;
  append(s, boundary_edges, "boundary edges");
  append(s, non_manifold_edges, "non-manifold edges");
  append(s, non_manifold_vertices, "non-manifold vertices");
  append(s, misoriented_edges, "misoriented edges");
  if (consistently_oriented && !outward_oriented)
    s += s.empty() ? "inward-facing" : ", inward-facing";
  append(s, degenerate_faces, "degenerate faces");
  if (self_intersecting) {
    s += s.empty() ? "" : ", ";
    s += std::to_string(self_intersection_pairs) + (self_intersection_pairs_capped ? "+" : "") +
         " intersecting face pairs";
  }
  return "not valid: " + s;
}

MeshValidity validate(const TriMesh& mesh, const ValidateOptions& options) {
  require(options.max_intersection_pairs >= 1, "validate", "max_intersection_pairs",
          double(options.max_intersection_pairs), ">= 1");
  const std::size_t nv = mesh.vertices.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (std::uint32_t v : mesh.triangles[f]) {
      if (v >= nv) {
        throw Error(ErrorCode::InvalidParameter, "mesh",
                    "validate: triangle " + std::to_string(f) + " has vertex index " +
                        std::to_string(v) + "; valid: below the " + std::to_string(nv) +
                        " vertices");
      }
    }
  }
  MeshValidity r;
  r.triangles = mesh.triangles.size();
  const Topology t = topology(mesh);
  r.boundary_edges = t.boundary_edges;
  r.non_manifold_edges = t.non_manifold_edges;
  r.non_manifold_vertices = t.non_manifold_vertices;
  r.misoriented_edges = t.misoriented_edges;
  r.closed = t.boundary_edges == 0;
  r.edge_manifold = t.non_manifold_edges == 0;
  r.vertex_manifold = t.non_manifold_vertices == 0;
  r.manifold = r.edge_manifold && r.vertex_manifold;
  r.consistently_oriented = t.misoriented_edges == 0;

  // Exactly the conditions of PMP::is_polygon_soup_a_polygon_mesh, already known here.
  const bool polygon_mesh =
      t.repeated_index_faces == 0 && t.unique_directed_edges && r.vertex_manifold;
  const detail::GeometricChecks g =
      detail::geometric_checks(mesh, polygon_mesh, options.max_intersection_pairs);
  r.degenerate_faces = g.degenerate_faces;
  r.has_degenerate_faces = g.degenerate_faces > 0;
  r.self_intersection_pairs = g.intersecting_pairs;
  r.self_intersection_pairs_capped = g.pairs_capped;
  r.self_intersecting = g.intersecting_pairs > 0;
  if (polygon_mesh) r.closed = r.closed && g.closed;  // agrees with the edge count anyway
  if (polygon_mesh && r.closed) {
    r.outward_oriented = g.outward;
  } else {
    // No closed halfedge mesh: consistent winding with a positive volume is what is left.
    r.outward_oriented = r.consistently_oriented && signed_volume(mesh) > 0;
  }
  if (r.triangles == 0) r.outward_oriented = false;
  return r;
}

}  // namespace frep::mesh
