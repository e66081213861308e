// The Section 5.1 families recomputed from plain coordinates (evaluate_inequalities()): the
// verification's own arithmetic, independent of the solver's constraint blocks.
#include <Eigen/Dense>
#include <limits>

#include "facet/core/errors.h"
#include "facet/core/geometry.h"
#include "facet/core/metrics.h"
#include "facet/spaceframe/detail/interlayer.h"
#include "facet/spaceframe/spaceframe.h"

namespace facet::spaceframe {

std::vector<InequalityMinimum> evaluate_inequalities(const PolyMesh& primal,
                                                     const std::vector<Vec3>& x, double tolerance) {
  const Normalization norm = Normalization::of(primal);
  const double L = norm.scale;
  const int nv = static_cast<int>(primal.n_vertices());
  const int nf = static_cast<int>(primal.n_faces());
  DualLayout d;
  d.triangles = nf;
  if (static_cast<int>(x.size()) != nf) {
    d = dual_layout(primal, BoundaryMode::Closed);
    if (static_cast<int>(x.size()) != d.nodes())
      throw InputError("space frame check: the dual layer has " + std::to_string(x.size()) +
                       " nodes; the primal layer has " + std::to_string(nf) +
                       " triangles (open layer) or needs " + std::to_string(d.nodes()) +
                       " nodes (closed layer)");
  }
  std::vector<Vec3> p(nv);
  for (auto v : primal.vertices()) p[v.idx()] = to_eigen(primal.point(v));
  const std::vector<Vec3> vn = area_weighted_vertex_normals(primal);
  std::vector<InequalityMinimum> out(3);
  out[0].family = "vertex_intersection";
  out[1].family = "face_intersection";
  out[2].family = "edge_intersection";
  for (auto& m : out) m.min_value = std::numeric_limits<double>::infinity();
  auto take = [](InequalityMinimum& m, double v, long id, const std::string& where) {
    ++m.rows;
    if (v < m.min_value) m.min_value = v, m.argmin = id, m.where = where;
  };
  std::vector<std::vector<int>> nodes_of(nv);
  std::vector<std::array<int, 3>> tri(nf);
  std::vector<Vec3> tn(nf);
  for (auto f : primal.faces()) {
    const std::vector<int> ids = face_vertex_ids(primal, f);
    const int j = f.idx();
    tri[j] = {ids[0], ids[1], ids[2]};
    tn[j] = (p[ids[1]] - p[ids[0]]).cross(p[ids[2]] - p[ids[0]]).normalized();
    take(out[0], tn[j].dot(x[j] - p[ids[0]]), j, "triangle " + std::to_string(j));
    for (int i : ids) nodes_of[i].push_back(j);
  }
  // Closed layer: boundary edge nodes in front of their triangle, corner nodes in front of the
  // triangles of their two boundary edges.
  for (std::size_t k = 0; k < d.edge_nodes.size(); ++k) {
    const auto& [a, b, t] = d.edge_nodes[k];
    const int id = nf + static_cast<int>(k);
    take(out[0], tn[t].dot(x[id] - p[tri[t][0]]), t,
         "boundary edge node " + std::to_string(id) + " (edge " + std::to_string(a) + "-" +
             std::to_string(b) + ") in front of triangle " + std::to_string(t));
    nodes_of[a].push_back(id), nodes_of[b].push_back(id);
  }
  for (std::size_t k = 0; k < d.corner_nodes.size(); ++k) {
    const int id = d.corner_id(static_cast<int>(k));
    for (int t : d.corner_triangles[k])
      take(out[0], tn[t].dot(x[id] - p[tri[t][0]]), t,
           "corner node " + std::to_string(id) + " (vertex " + std::to_string(d.corner_nodes[k]) +
               ") in front of triangle " + std::to_string(t));
    nodes_of[d.corner_nodes[k]].push_back(id);
  }
  for (int i = 0; i < nv; ++i) {
    std::vector<Vec3> q;
    for (int j : nodes_of[i]) q.push_back(x[j]);
    if (q.size() < 3) continue;
    Vec3 c = Vec3::Zero();
    for (const auto& v : q) c += v;
    c /= static_cast<double>(q.size());
    Eigen::MatrixXd A(q.size(), 3);
    for (std::size_t k = 0; k < q.size(); ++k) A.row(k) = (q[k] - c).transpose();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinV);
    const auto& sv = svd.singularValues();
    if (!(sv[1] > 1e-12 * L)) continue;  // nodes collinear: no plane to measure
    Vec3 n = svd.matrixV().col(2);
    if (n.dot(vn[i]) < 0) n = -n;
    take(out[1], n.dot(c - p[i]), i, "vertex " + std::to_string(i));
  }
  for (auto e : primal.edges()) {
    if (primal.is_boundary(e)) continue;
    const auto h = primal.halfedge_handle(e, 0);
    const int a = primal.from_vertex_handle(h).idx(), b = primal.to_vertex_handle(h).idx();
    const int left = primal.face_handle(h).idx();
    const int right = primal.face_handle(primal.opposite_halfedge_handle(h)).idx();
    if (x[left] == x[right]) continue;  // merged nodes: no dual edge
    take(out[2], -edge_intersection_value(arr(p[a]), arr(p[b]), arr(x[right]), arr(x[left])),
         e.idx(), "edge " + std::to_string(e.idx()));
  }
  // Closed layer: the dual edge (edge node, triangle node) of each boundary edge, the edge node
  // on the outer ("right") side.
  for (std::size_t k = 0; k < d.edge_nodes.size(); ++k) {
    const auto& [a, b, t] = d.edge_nodes[k];
    const int id = nf + static_cast<int>(k);
    const long eid =
        primal.edge_handle(primal.find_halfedge(primal.vertex_handle(a), primal.vertex_handle(b))).idx();
    take(out[2], -edge_intersection_value(arr(p[a]), arr(p[b]), arr(x[id]), arr(x[t])), eid,
         "boundary edge " + std::to_string(a) + "-" + std::to_string(b) + " (node " +
             std::to_string(id) + ")");
  }
  const double tol[3] = {tolerance * L, tolerance * L, tolerance * L * L * L};
  for (int k = 0; k < 3; ++k) {
    if (out[k].rows == 0) out[k].min_value = 0;
    out[k].satisfied = !(out[k].min_value < -tol[k]);
  }
  return out;
}

}  // namespace facet::spaceframe
