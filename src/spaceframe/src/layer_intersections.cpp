// Independent verification of a space frame (Chapter 5) with CGAL's exact predicates: the dual
// layer against the primal layer, the struts against both layers, the dual layer against itself.
// All CGAL code of the space frame lives in this translation unit.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "facet/spaceframe/layer_intersections.h"
#include "facet/core/polygon_triangulation.h"

namespace facet::spaceframe {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P3 = K::Point_3;
using Tri = K::Triangle_3;
using Seg = K::Segment_3;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int>;

std::string at(const P3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return buf;
}

/// The dual layer against itself (CGAL's self_intersections on the welded polygon mesh of the
/// faces' triangles `face_tris`): each pair of dual faces (f < g) that intersect other than where
/// they meet, once, with a point of the first triangle pair found.
std::vector<std::tuple<int, int, P3>> dual_self_intersections(
    const std::vector<P3>& wp, const std::vector<std::vector<std::array<int, 3>>>& face_tris) {
  using SM = CGAL::Surface_mesh<P3>;
  SM sm;
  std::vector<SM::Vertex_index> vid;
  for (const auto& p : wp) vid.push_back(sm.add_vertex(p));
  std::vector<int> owner;
  for (std::size_t f = 0; f < face_tris.size(); ++f) {
    for (const auto& tr : face_tris[f]) {
      if (CGAL::collinear(wp[tr[0]], wp[tr[1]], wp[tr[2]])) continue;
      const SM::Face_index t = sm.add_face(vid[tr[0]], vid[tr[1]], vid[tr[2]]);
      if (t == SM::null_face()) continue;
      if (owner.size() <= t.idx()) owner.resize(t.idx() + 1, -1);
      owner[t.idx()] = static_cast<int>(f);
    }
  }
  std::vector<std::pair<SM::Face_index, SM::Face_index>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(sm, std::back_inserter(pairs));
  std::set<std::pair<int, int>> seen;
  std::vector<std::tuple<int, int, P3>> out;
  for (const auto& [s, t] : pairs) {
    const int a = owner[s.idx()], b = owner[t.idx()];
    if (a == b || a < 0 || b < 0) continue;
    if (seen.insert({std::min(a, b), std::max(a, b)}).second)
      out.emplace_back(a, b, sm.point(sm.target(sm.halfedge(s))));
  }
  return out;
}

}  // namespace

LayerIntersections check_layer_intersections(const PolyMesh& primal, const PolygonSoup& dual,
                                             const std::vector<int>& dual_face_vertex,
                                             const std::vector<std::array<int, 2>>& struts) {
  LayerIntersections out;
  const auto example = [&](const std::string& s) {
    if (out.examples.size() < 8) out.examples.push_back(s);
  };

  // Dual points welded by exact coordinates (merged nodes are bitwise equal).
  std::map<std::array<double, 3>, int> weld;
  std::vector<int> wid(dual.points.size());
  std::vector<P3> wp;
  for (std::size_t k = 0; k < dual.points.size(); ++k) {
    const auto& q = dual.points[k];
    auto [it, inserted] = weld.emplace(std::array<double, 3>{q[0], q[1], q[2]},
                                       static_cast<int>(wp.size()));
    if (inserted) wp.emplace_back(q[0], q[1], q[2]);
    wid[k] = it->second;
  }
  // Dual faces as welded cycles without repeated consecutive points, triangulated.
  std::vector<Tri> dtri;
  std::vector<int> dtri_face;
  std::vector<Vec3> wp_vec;  // the same points for the shared triangulation
  for (const auto& p : wp) wp_vec.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::set<int>> faces_at_point(wp.size());
  std::vector<std::vector<std::array<int, 3>>> face_tris;
  for (std::size_t f = 0; f < dual.faces.size(); ++f) {
    std::vector<int> c;
    for (int k : dual.faces[f]) {
      const int w = wid[k];
      if (c.empty() || c.back() != w) c.push_back(w);
    }
    while (c.size() > 1 && c.front() == c.back()) c.pop_back();
    for (int w : c) faces_at_point[w].insert(static_cast<int>(f));
    std::vector<std::array<int, 3>> tris;
    if (!triangulate_planar_polygon(wp_vec, c, tris)) {
      ++out.non_simple_dual_faces;
      out.non_simple.push_back(static_cast<int>(f));
    }
    face_tris.push_back(tris);
    for (const auto& t : tris) {
      const P3 &a = wp[t[0]], &b = wp[t[1]], &d = wp[t[2]];
      if (CGAL::collinear(a, b, d)) continue;
      dtri.emplace_back(a, b, d);
      dtri_face.push_back(static_cast<int>(f));
    }
  }
  std::vector<P3> pv;
  for (auto v : primal.vertices()) {
    const auto& q = primal.point(v);
    pv.emplace_back(q[0], q[1], q[2]);
  }
  std::vector<Tri> ptri;
  std::vector<std::array<int, 3>> ptri_v;
  for (auto f : primal.faces()) {
    const std::vector<int> ids = face_vertex_ids(primal, f);
    ptri.emplace_back(pv[ids[0]], pv[ids[1]], pv[ids[2]]);
    ptri_v.push_back({ids[0], ids[1], ids[2]});
  }
  auto strut_name = [&](int k) {
    return "strut " + std::to_string(k) + " (primal vertex " + std::to_string(struts[k][0]) +
           " to dual node " + std::to_string(struts[k][1]) + ")";
  };
  auto dual_name = [&](int f) {
    return "dual face of vertex " + std::to_string(dual_face_vertex.at(f));
  };

  // 1. Dual triangles x primal triangles.
  std::vector<Box> dboxes, pboxes, sboxes;
  for (std::size_t t = 0; t < dtri.size(); ++t) dboxes.emplace_back(dtri[t].bbox(), static_cast<int>(t));
  for (std::size_t t = 0; t < ptri.size(); ++t) pboxes.emplace_back(ptri[t].bbox(), static_cast<int>(t));
  std::set<std::pair<int, int>> face_pairs;
  CGAL::box_intersection_d(dboxes.begin(), dboxes.end(), pboxes.begin(), pboxes.end(),
                           [&](const Box& a, const Box& b) {
                             const Tri& s = dtri[a.info()];
                             const Tri& t = ptri[b.info()];
                             if (!CGAL::do_intersect(s, t)) return;
                             if (!face_pairs.insert({dtri_face[a.info()], b.info()}).second) return;
                             out.pairs.push_back({LayerIntersections::Pair::DualFacePrimalTriangle,
                                                  dtri_face[a.info()], b.info()});
                             example(dual_name(dtri_face[a.info()]) + " x primal triangle " +
                                       std::to_string(b.info()) + " near " + at(t.vertex(0)));
                           });
  out.face_pairs = static_cast<long>(face_pairs.size());

  // 2. Struts x triangles of both layers they do not end on.
  std::vector<Seg> segs;
  for (const auto& s : struts) segs.emplace_back(pv[s[0]], wp[wid[s[1]]]);
  for (std::size_t k = 0; k < segs.size(); ++k) sboxes.emplace_back(segs[k].bbox(), static_cast<int>(k));
  std::set<std::pair<int, int>> strut_pairs;  // (strut, face id: primal t or -1-dual f)
  CGAL::box_intersection_d(sboxes.begin(), sboxes.end(), pboxes.begin(), pboxes.end(),
                           [&](const Box& a, const Box& b) {
                             const int v = struts[a.info()][0];
                             const auto& tv = ptri_v[b.info()];
                             if (tv[0] == v || tv[1] == v || tv[2] == v) return;
                             if (!CGAL::do_intersect(segs[a.info()], ptri[b.info()])) return;
                             if (!strut_pairs.insert({a.info(), b.info()}).second) return;
                             out.pairs.push_back({LayerIntersections::Pair::StrutPrimalTriangle, a.info(), b.info()});
                             example(strut_name(a.info()) + " x primal triangle " +
                                       std::to_string(b.info()) + " near " + at(ptri[b.info()].vertex(0)));
                           });
  CGAL::box_intersection_d(sboxes.begin(), sboxes.end(), dboxes.begin(), dboxes.end(),
                           [&](const Box& a, const Box& b) {
                             const int node = wid[struts[a.info()][1]];
                             const int f = dtri_face[b.info()];
                             if (faces_at_point[node].count(f)) return;
                             if (!CGAL::do_intersect(segs[a.info()], dtri[b.info()])) return;
                             if (!strut_pairs.insert({a.info(), -1 - f}).second) return;
                             out.pairs.push_back({LayerIntersections::Pair::StrutDualFace, a.info(), f});
                             example(strut_name(a.info()) + " x " + dual_name(f) +
                                       " near " + at(dtri[b.info()].vertex(0)));
                           });
  out.strut_hits = static_cast<long>(strut_pairs.size());
  std::sort(out.pairs.begin(), out.pairs.end(), [](const auto& p, const auto& q) {
    return std::tie(p.kind, p.a, p.b) < std::tie(q.kind, q.a, q.b);
  });

  // 3. The dual layer against itself.
  const auto self = dual_self_intersections(wp, face_tris);
  for (const auto& [f, g, point] : self) {
    example(dual_name(f) + " x " + dual_name(g) + " (dual layer self-intersection) near " + at(point));
    out.self_pairs.push_back({std::min(f, g), std::max(f, g)});
  }
  std::sort(out.self_pairs.begin(), out.self_pairs.end());
  out.dual_self_pairs = static_cast<long>(self.size());
  return out;
}

}  // namespace facet::spaceframe
