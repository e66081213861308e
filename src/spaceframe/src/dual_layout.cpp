// The layers of a space frame (Chapter 5, Figure 5.1): the dual layer's combinatorics from the
// primal triangle mesh (dual_layout(), shared with the file-based verification), and the primal
// layer in the unit-box frame with its edges, 1-rings and normals for the solver.
#include <algorithm>
#include <map>

#include "facet/core/errors.h"
#include "facet/core/metrics.h"
#include "frame_steps.h"

namespace facet::spaceframe {

DualLayout dual_layout(const PolyMesh& mesh, BoundaryMode mode) {
  DualLayout d;
  d.mode = mode;
  d.triangles = static_cast<int>(mesh.n_faces());
  std::vector<std::array<int, 3>> tri;
  for (auto f : mesh.faces()) {
    const std::vector<int> ids = face_vertex_ids(mesh, f);
    if (ids.size() != 3)
      throw InputError("spaceframe: the primal layer must be a triangle mesh (face " +
                       std::to_string(f.idx()) + " has " + std::to_string(ids.size()) + " corners)");
    tri.push_back({ids[0], ids[1], ids[2]});
  }
  for (auto v : mesh.vertices()) d.boundary_vertices += mesh.is_boundary(v) ? 1 : 0;
  // Boundary edge nodes, in the order of the triangles and their edges; keyed by the directed
  // edge a -> b of its triangle.
  std::map<std::pair<int, int>, int> edge_node;
  if (mode == BoundaryMode::Closed) {
    for (int j = 0; j < d.triangles; ++j)
      for (int k = 0; k < 3; ++k) {
        const int a = tri[j][k], b = tri[j][(k + 1) % 3];
        const auto h = mesh.find_halfedge(mesh.vertex_handle(a), mesh.vertex_handle(b));
        if (!mesh.is_boundary(mesh.edge_handle(h))) continue;
        edge_node[{a, b}] = d.triangles + static_cast<int>(d.edge_nodes.size());
        d.edge_nodes.push_back({a, b, j});
      }
  }
  const int first_corner = d.triangles + static_cast<int>(d.edge_nodes.size());
  for (auto v : mesh.vertices()) {
    std::vector<int> cyc;
    if (!mesh.is_boundary(v)) {
      for (auto h : mesh.voh_ccw_range(v)) cyc.push_back(mesh.face_handle(h).idx());
    } else if (mode == BoundaryMode::Closed) {
      // As `facet dualize` (dualize.cpp): counter-clockwise from the edge after the hole,
      // [e(leaving), faces..., e(entering), corner].
      const auto h0 = mesh.halfedge_handle(v);
      if (!mesh.is_boundary(h0))
        throw TopologyError("spaceframe: boundary vertex " + std::to_string(v.idx()) +
                            " has no boundary outgoing halfedge");
      auto h = mesh.ccw_rotated_halfedge_handle(h0);
      const int leaving = edge_node.at({v.idx(), mesh.to_vertex_handle(h).idx()});
      const int t_leaving = mesh.face_handle(h).idx();
      cyc.push_back(leaving);
      int t_entering = t_leaving;
      while (h != h0) {
        if (!mesh.face_handle(h).is_valid())
          throw TopologyError("spaceframe: vertex " + std::to_string(v.idx()) +
                              " is non-manifold (several boundary gaps); use --boundary open");
        t_entering = mesh.face_handle(h).idx();
        cyc.push_back(t_entering);
        h = mesh.ccw_rotated_halfedge_handle(h);
      }
      const int entering = edge_node.at({mesh.to_vertex_handle(h0).idx(), v.idx()});
      cyc.push_back(entering);
      const int corner = first_corner + static_cast<int>(d.corner_nodes.size());
      cyc.push_back(corner);
      d.corner_nodes.push_back(v.idx());
      d.corner_triangles.push_back({t_leaving, t_entering});
      d.corner_edge_nodes.push_back({leaving, entering});
    } else {
      continue;
    }
    d.faces.push_back(std::move(cyc));
    d.face_vertex.push_back(v.idx());
  }
  for (int j = 0; j < d.triangles; ++j)
    for (int i : tri[j]) d.struts.push_back({i, j});
  for (std::size_t k = 0; k < d.edge_nodes.size(); ++k) {
    const int id = d.triangles + static_cast<int>(k);
    d.struts.push_back({d.edge_nodes[k][0], id});
    d.struts.push_back({d.edge_nodes[k][1], id});
  }
  for (std::size_t k = 0; k < d.corner_nodes.size(); ++k)
    d.struts.push_back({d.corner_nodes[k], first_corner + static_cast<int>(k)});
  std::sort(d.struts.begin(), d.struts.end());
  return d;
}

namespace internal {

Geometry build_geometry(const PolyMesh& mesh, const Normalization& norm, BoundaryMode mode) {
  Geometry g;
  g.nv = static_cast<int>(mesh.n_vertices());
  g.nf = static_cast<int>(mesh.n_faces());
  for (auto v : mesh.vertices()) g.p.push_back(norm.to_unit(to_eigen(mesh.point(v))));
  for (auto f : mesh.faces()) {
    const std::vector<int> ids = face_vertex_ids(mesh, f);
    if (ids.size() != 3)
      throw InputError("spaceframe: the primal layer must be a triangle mesh (face " +
                       std::to_string(f.idx()) + " has " + std::to_string(ids.size()) + " corners)");
    const Vec3 &a = g.p[ids[0]], &b = g.p[ids[1]], &cc = g.p[ids[2]];
    const Vec3 n = (b - a).cross(cc - a);
    if (!(n.norm() > 1e-14))
      throw InputError("spaceframe: triangle " + std::to_string(f.idx()) +
                       " is degenerate (zero area)");
    g.tri.push_back({ids[0], ids[1], ids[2]});
    g.m.push_back(n.normalized());
    g.c.push_back((a + b + cc) / 3.0);
  }
  g.vn = area_weighted_vertex_normals(mesh);
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const auto h = mesh.halfedge_handle(e, 0);
    g.edges.push_back({e.idx(), mesh.from_vertex_handle(h).idx(), mesh.to_vertex_handle(h).idx(),
                       mesh.face_handle(h).idx(),
                       mesh.face_handle(mesh.opposite_halfedge_handle(h)).idx(), false});
  }
  g.layout = dual_layout(mesh, mode);
  for (std::size_t k = 0; k < g.layout.edge_nodes.size(); ++k) {
    const auto& [a, b, t] = g.layout.edge_nodes[k];
    const auto h = mesh.find_halfedge(mesh.vertex_handle(a), mesh.vertex_handle(b));
    g.edges.push_back({mesh.edge_handle(h).idx(), a, b, t, g.nf + static_cast<int>(k), true});
  }
  g.extra = g.layout.nodes() - g.nf;
  double sum = 0;
  int ne = 0;
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    sum += (g.p[mesh.to_vertex_handle(h).idx()] - g.p[mesh.from_vertex_handle(h).idx()]).norm();
    ++ne;
  }
  g.mean_edge = sum / std::max(1, ne);
  g.ring.resize(g.nv);
  for (auto v : mesh.vertices()) {
    for (auto w : mesh.vv_range(v)) g.ring[v.idx()].push_back(w.idx());
    if (mesh.is_boundary(v)) ++g.boundary_vertices;
    else ++g.interior_vertices;
  }
  g.dual_faces = g.layout.faces;
  g.dual_face_vertex = g.layout.face_vertex;
  return g;
}

}  // namespace internal
}  // namespace facet::spaceframe
