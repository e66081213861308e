// The VTPI problem of a space frame (Chapter 5): the dual nodes and planes of Section 3.1, the
// preferred positions offset by H from the primal layer, the Section 3.2 energies, C_int and
// C_norm, the Section 5.1 inter-layer inequalities and the separation rows of the outer loop.
#include <algorithm>
#include <map>
#include <numeric>

#include "facet/planar/dualize_star.h"
#include "facet/vtpi/terms.h"
#include "frame_steps.h"

namespace facet::spaceframe::internal {

using namespace facet::vtpi;

namespace {

/// What the steps of one assembly share: the frame, the node classes, the problem being built.
struct Assembly {
  const Geometry& g;
  const std::vector<int>& cls;
  int npts;
  Layout l;
  Assembled& a;
  int pt(int j) const { return g.point_of(cls, npts, j); }
};


/// Preferred position of node id j: its triangle's centroid offset by H along the triangle
/// normal; a boundary edge node: the edge midpoint + H x the edge normal (the mean of the two
/// vertex normals); a corner node: its vertex + H x the vertex normal.
Vec3 preferred_node(const Geometry& g, double H, int j) {
  if (j < g.nf) return g.c[j] + H * g.m[j];
  if (j < g.layout.corner_id(0)) {
    const auto& e = g.layout.edge_nodes[j - g.nf];
    return 0.5 * (g.p[e[0]] + g.p[e[1]]) + H * (g.vn[e[0]] + g.vn[e[1]]).normalized();
  }
  const int v = g.layout.corner_nodes[j - g.layout.corner_id(0)];
  return g.p[v] + H * g.vn[v];
}

/// Star-shape rows (planar::detail::StarFaceConstraints) of the faces in sep->star: for each
/// pair of consecutive nodes on distinct points, the fan triangle from the mean c of the face's
/// preferred node positions positively oriented along the vertex normal, at least the face's
/// margin times its value at the preferred positions. The projection along the vertex normal
/// is one-to-one on the face's plane (its normal stays near the vertex normal), so a face whose
/// fan triangles are all positive and wind once around c is a simple polygon.
void add_star_rows(const Assembly& s, double H, const Separation* sep) {
  if (!sep || sep->star.empty()) return;
  const Geometry& g = s.g;
  std::vector<planar::detail::StarFaceRow> rows;
  for (const auto& [f, margin] : sep->star) {
    const auto& cyc = g.dual_faces[f];
    const Vec3 d = g.vn[g.dual_face_vertex[f]];
    Vec3 c = Vec3::Zero();
    for (int j : cyc) c += preferred_node(g, H, j);
    c /= static_cast<double>(cyc.size());
    for (std::size_t k = 0; k < cyc.size(); ++k) {
      const int ja = cyc[k], jb = cyc[(k + 1) % cyc.size()];
      if (s.pt(ja) == s.pt(jb)) continue;  // merged: no edge
      const Vec3 qa = preferred_node(g, H, ja) - c, qb = preferred_node(g, H, jb) - c;
      rows.push_back({s.pt(ja), s.pt(jb), arr(c), arr(d), margin * std::max(0.0, d.dot(qa.cross(qb)))});
      s.a.row_keys.push_back({7, f, static_cast<long long>(k)});
    }
  }
  s.a.star = std::make_shared<planar::detail::StarFaceConstraints>(s.l, std::move(rows));
  s.a.prob.add_constraint(s.a.star);
}

/// The start point: the last solution `start` (node classes `prev_cls`, averaged per new class)
/// or the preferred positions, the vertex normals and the offset H.
void set_start(const Assembly& s, const std::vector<Vec3>& pref, const std::vector<int>& count,
               double H, const std::vector<double>* start, const std::vector<int>* prev_cls) {
  const Geometry& g = s.g;
  const Layout& l = s.l;
  Problem& prob = s.a.prob;
  auto pt = [&s](int j) { return s.pt(j); };
  const int total = l.points, n_nodes = g.nf + g.extra;
  if (start) {
    const int prev_npts = *std::max_element(prev_cls->begin(), prev_cls->end()) + 1;
    const Layout pl{prev_npts + g.extra, g.nv, 0};
    std::vector<Vec3> acc(total, Vec3::Zero());
    for (int j = 0; j < n_nodes; ++j)
      acc[pt(j)] += vec(start->data() + pl.point(g.point_of(*prev_cls, prev_npts, j)));
    for (int k = 0; k < total; ++k)
      for (int d = 0; d < 3; ++d) prob.start[l.point(k) + d] = acc[k][d] / std::max(1, count[k]);
    for (int i = 0; i < g.nv; ++i) {
      for (int d = 0; d < 3; ++d) prob.start[l.normal(i) + d] = (*start)[pl.normal(i) + d];
      prob.start[l.offset(i)] = (*start)[pl.offset(i)];
    }
  } else {
    for (int k = 0; k < total; ++k)
      for (int d = 0; d < 3; ++d) prob.start[l.point(k) + d] = pref[k][d];
    for (int i = 0; i < g.nv; ++i) {
      for (int d = 0; d < 3; ++d) prob.start[l.normal(i) + d] = g.vn[i][d];
      prob.start[l.offset(i)] = H;
    }
  }

}

/// The Section 5.1 inequalities: vertex, face and edge families (the edge rows in `edge_mask`).
void add_interlayer_rows(const Assembly& s, const SpaceFrameOptions& o, double clearance,
                         const std::vector<char>* edge_mask) {
  const Geometry& g = s.g;
  const Layout& l = s.l;
  Assembled& a = s.a;
  Problem& prob = a.prob;
  auto pt = [&s](int j) { return s.pt(j); };
  if (o.vertex_constraints) {
    // Each node in front of the plane of its triangle; a boundary edge node in front of its
    // edge's triangle; a corner node in front of the triangles of its two boundary edges (so
    // that the border dual edges corner - edge node, convex combinations, are in front too).
    std::vector<VertexIntersectionConstraints::Row> rows;
    auto row = [&](int j, int t) {
      rows.push_back({pt(j), arr(g.m[t]), arr(g.p[g.tri[t][0]])});
      a.vertex_rows.push_back({j, t});
      a.row_keys.push_back({2, j, t});
    };
    for (int j = 0; j < g.nf; ++j) row(j, j);
    for (std::size_t k = 0; k < g.layout.edge_nodes.size(); ++k)
      row(g.nf + static_cast<int>(k), g.layout.edge_nodes[k][2]);
    for (std::size_t k = 0; k < g.layout.corner_nodes.size(); ++k) {
      const auto& ts = g.layout.corner_triangles[k];
      row(g.layout.corner_id(static_cast<int>(k)), ts[0]);
      if (ts[1] != ts[0]) row(g.layout.corner_id(static_cast<int>(k)), ts[1]);
    }
    a.vertex = std::make_shared<VertexIntersectionConstraints>(l, std::move(rows), clearance);
    prob.add_constraint(a.vertex);
  }
  if (o.face_constraints) {
    std::vector<int> planes(g.nv);
    std::iota(planes.begin(), planes.end(), 0);
    for (int i = 0; i < g.nv; ++i) a.row_keys.push_back({3, i, 0});
    a.face = std::make_shared<FaceIntersectionConstraints>(l, std::move(planes), clearance);
    prob.add_constraint(a.face);
  }
  if (o.edge_constraints) {
    // Interior edges, and boundary edges with the edge node as the "right" node (where the
    // missing triangle would be).
    std::vector<EdgeIntersectionConstraints::Row> rows;
    for (std::size_t k = 0; k < g.edges.size(); ++k) {
      const auto& e = g.edges[k];
      if (edge_mask && !(*edge_mask)[k]) continue;
      if (pt(e.left) == pt(e.right)) continue;  // merged: the dual edge has length 0
      const double len = (g.p[e.b] - g.p[e.a]).norm();
      rows.push_back({pt(e.right), pt(e.left), arr(g.p[e.a]), arr(g.p[e.b]),
                      1.0 / (len * g.mean_edge * g.mean_edge)});
      a.edge_ids.push_back(e.id);
      a.row_keys.push_back({4, static_cast<long long>(k), 0});
    }
    a.edge = std::make_shared<EdgeIntersectionConstraints>(l, std::move(rows));
    prob.add_constraint(a.edge);
  }

}

/// The outer loop's separation rows: plane sides and prism walls.
void add_separation_rows(const Assembly& s, const SpaceFrameOptions& o, double H, const Separation* sep) {
  const Geometry& g = s.g;
  const Layout& l = s.l;
  Assembled& a = s.a;
  Problem& prob = a.prob;
  const std::vector<int>& cls = s.cls;
  auto pt = [&s](int j) { return s.pt(j); };
  if (sep && sep->rows() > 0) {
    const double margin = o.separation_margin * H;
    std::vector<PlaneSideConstraints::Row> side;
    for (const auto& r : sep->side) {
      a.row_keys.push_back({5, r.plane, (r.node >= 0 ? 2LL * r.node : -2LL * (r.vertex + 1)) * 2 +
                                            (r.sign > 0 ? 1 : 0)});
      side.push_back({r.plane, r.node >= 0 ? pt(r.node) : -1,
                      r.node >= 0 ? std::array<double, 3>{0, 0, 0} : arr(g.p[r.vertex]),
                      arr(g.p[r.plane]), r.sign});
    }
    a.separation = std::make_shared<PlaneSideConstraints>(l, std::move(side), margin);
    prob.add_constraint(a.separation);
    // Prism walls: the plane through edge (u, w) of triangle j spanned by the edge and m_j;
    // m_j x (w - u) points into the triangle (corners counter-clockwise about m_j).
    std::vector<VertexIntersectionConstraints::Row> prism;
    for (int j : sep->prism)
      for (int k = 0; k < 3; ++k) {
        const Vec3& u = g.p[g.tri[j][k]];
        const Vec3& w = g.p[g.tri[j][(k + 1) % 3]];
        prism.push_back({cls[j], arr(g.m[j].cross(w - u).normalized()), arr(u)});
        a.row_keys.push_back({6, j, k});
      }
    // A small margin only: the walls of a narrow triangle are close together.
    a.front = std::make_shared<VertexIntersectionConstraints>(l, std::move(prism), 1e-3 * H);
    prob.add_constraint(a.front);
  }

}

/// The Section 3.2 energies with the options' weights, and the repair's local E_fair on the
/// nodes in sep->fair (the same rows, each with its node's weight).
void add_terms(const Assembly& s, const SpaceFrameOptions& o, double H,
               const std::vector<std::array<double, 3>>& pref_arr,
               const std::vector<std::array<double, 3>>& normals, const Separation* sep) {
  const Geometry& g = s.g;
  const Layout& l = s.l;
  Problem& prob = s.a.prob;
  auto pt = [&s](int j) { return s.pt(j); };
  const int total = l.points;
  prob.add_term(make_position_term(l, pref_arr), o.weights.pos);
  if (o.weights.norm != 0) prob.add_term(std::make_shared<NormalTerm>(l, normals), o.weights.norm);
  if (o.weights.off != 0) prob.add_term(std::make_shared<OffsetTerm>(l, std::vector<double>(g.nv, H)), o.weights.off);
  const bool local = sep && !sep->fair.empty();
  if (o.weights.fair != 0 || local) {
    // Dual edges: across every primal edge (incl. boundary edge node - its triangle's node) and,
    // closed, the border edges corner node - boundary edge node.
    std::set<std::pair<int, int>> de;
    auto add = [&](int u, int w) {
      if (u != w) de.insert({std::min(u, w), std::max(u, w)});
    };
    for (const auto& e : g.edges) add(pt(e.left), pt(e.right));
    for (std::size_t k = 0; k < g.layout.corner_nodes.size(); ++k)
      for (int en : g.layout.corner_edge_nodes[k])
        add(pt(g.layout.corner_id(static_cast<int>(k))), pt(en));
    std::vector<std::vector<int>> nb(total);
    for (const auto& [u, w] : de) nb[u].push_back(w), nb[w].push_back(u);
    if (o.weights.fair != 0) prob.add_term(make_fairness_term(l, nb), o.weights.fair);
    if (local) {
      std::map<int, double> weight;  // point -> local weight (the largest of its nodes')
      for (const auto& [j, w] : sep->fair) weight[pt(j)] = std::max(weight[pt(j)], w);
      std::vector<PointLeastSquares::Row> rows;
      for (const auto& [k, w] : weight) {
        if (nb[k].empty()) continue;
        PointLeastSquares::Row r;
        r.coeffs.push_back({k, 1.0});
        for (int q : nb[k]) r.coeffs.push_back({q, -1.0 / static_cast<double>(nb[k].size())});
        r.weight = w;
        rows.push_back(std::move(r));
      }
      prob.add_term(std::make_shared<PointLeastSquares>("local_fairness", l, std::move(rows)), 1.0);
    }
  }
  if (o.weights.smo != 0) prob.add_term(std::make_shared<SmoothnessTerm>(l, g.ring), o.weights.smo);
}

}  // namespace

Assembled assemble(const Geometry& g, const std::vector<int>& cls, int npts,
                   const SpaceFrameOptions& o, double H, double clearance,
                   const std::vector<double>* start, const std::vector<int>* prev_cls,
                   const std::vector<char>* edge_mask, const Separation* sep) {
  Assembled a;
  const int total = npts + g.extra;
  const Layout l{total, g.nv, 0};
  Problem& prob = a.prob;
  prob.allocate(l);
  const int n_nodes = g.nf + g.extra;
  const Assembly step{g, cls, npts, l, a};
  auto pt = [&step](int j) { return step.pt(j); };
  // Preferred node positions (preferred_node), averaged per class.
  std::vector<Vec3> pref(total, Vec3::Zero());
  std::vector<int> count(total, 0);
  std::set<std::pair<int, int>> inc_set;
  for (int j = 0; j < n_nodes; ++j) {
    pref[pt(j)] += preferred_node(g, H, j);
    ++count[pt(j)];
    for (int i : g.planes_of(j)) inc_set.insert({i, pt(j)});
  }
  for (int k = 0; k < total; ++k) pref[k] /= std::max(1, count[k]);
  std::vector<Incidence> inc;
  for (const auto& [i, k] : inc_set) inc.push_back({i, k}), a.row_keys.push_back({0, i, k});
  for (int i = 0; i < g.nv; ++i) a.row_keys.push_back({1, i, 0});
  std::vector<std::array<double, 3>> anchors(g.nv), normals(g.nv), pref_arr(total);
  for (int i = 0; i < g.nv; ++i) anchors[i] = arr(g.p[i]), normals[i] = arr(g.vn[i]);
  for (int k = 0; k < total; ++k) pref_arr[k] = arr(pref[k]);

  set_start(step, pref, count, H, start, prev_cls);
  prob.add_constraint(std::make_shared<IntersectionConstraints>(l, std::move(inc), anchors));
  prob.add_constraint(std::make_shared<UnitNormalConstraints>(l));
  add_interlayer_rows(step, o, clearance, edge_mask);
  add_separation_rows(step, o, H, sep);
  add_star_rows(step, H, sep);
  add_terms(step, o, H, pref_arr, normals, sep);
  return a;
}

SolverOptions with_defaults(const SolverOptions& s) {
  SolverOptions r = s;
  // Ipopt relaxes inequality bounds by 1e-8 by default; the Section 5.1 inequalities must hold
  // as stated, so no relaxation unless the user asks for it.
  r.default_ipopt_option("bound_relax_factor", "0");
  // MUMPS ordering: PORD. Most of the time is MUMPS's factorization of the KKT system; on the
  // space-frame benchmark PORD took the time per iteration down by 1.2-1.8x from the default
  // (automatic choice) with the same iterations where those are stable (docs/spaceframe.md).
  r.default_ipopt_option("mumps_pivot_order", "4");
  return r;
}

}  // namespace facet::spaceframe::internal
