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

#include "facet/vtpi/spaceframe.h"

namespace facet::vtpi {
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

/// Triangles covering a planar polygon exactly: ear clipping in the projection along the
/// dominant axis of its normal, with CGAL's exact 2D orientation predicates (dropping a
/// coordinate is exact). Returns false for polygons ear clipping cannot triangulate
/// (self-intersecting, e.g. bowtie faces); `out` then holds the fan from the first corner.
bool triangulate_polygon(const std::vector<P3>& pts, const std::vector<int>& cycle,
                         std::vector<std::array<int, 3>>& out) {
  out.clear();
  const std::size_t n = cycle.size();
  auto fan = [&] {
    out.clear();
    for (std::size_t k = 1; k + 1 < n; ++k) out.push_back({cycle[0], cycle[k], cycle[k + 1]});
  };
  if (n < 3) return true;
  // Newell normal (double precision is enough to pick the projection axis).
  double nx = 0, ny = 0, nz = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const P3 &a = pts[cycle[k]], &b = pts[cycle[(k + 1) % n]];
    nx += (a.y() - b.y()) * (a.z() + b.z());
    ny += (a.z() - b.z()) * (a.x() + b.x());
    nz += (a.x() - b.x()) * (a.y() + b.y());
  }
  const int axis = std::abs(nx) >= std::abs(ny) && std::abs(nx) >= std::abs(nz) ? 0
                   : std::abs(ny) >= std::abs(nz)                              ? 1
                                                                               : 2;
  const double sign = axis == 0 ? nx : axis == 1 ? ny : nz;
  auto proj = [&](int id) {
    const P3& p = pts[id];
    return axis == 0 ? K::Point_2(p.y(), p.z()) : axis == 1 ? K::Point_2(p.z(), p.x())
                                                            : K::Point_2(p.x(), p.y());
  };
  std::vector<int> rem(cycle.begin(), cycle.end());
  if (sign < 0) std::reverse(rem.begin(), rem.end());  // counter-clockwise in the projection
  while (rem.size() > 3) {
    const std::size_t m = rem.size();
    bool clipped = false;
    for (std::size_t i = 0; i < m && !clipped; ++i) {
      const int a = rem[(i + m - 1) % m], b = rem[i], c = rem[(i + 1) % m];
      const K::Point_2 pa = proj(a), pb = proj(b), pc = proj(c);
      const auto turn = CGAL::orientation(pa, pb, pc);
      if (turn == CGAL::RIGHT_TURN) continue;
      bool empty = true;
      if (turn == CGAL::LEFT_TURN) {
        for (std::size_t k = 0; k < m && empty; ++k) {
          const int q = rem[k];
          if (q == a || q == b || q == c) continue;
          const K::Point_2 pq = proj(q);
          if (pq == pa || pq == pb || pq == pc) continue;
          empty = !(CGAL::orientation(pa, pb, pq) != CGAL::RIGHT_TURN &&
                    CGAL::orientation(pb, pc, pq) != CGAL::RIGHT_TURN &&
                    CGAL::orientation(pc, pa, pq) != CGAL::RIGHT_TURN);
        }
      }
      if (!empty) continue;
      if (turn == CGAL::LEFT_TURN) out.push_back({a, b, c});
      rem.erase(rem.begin() + static_cast<long>(i));  // collinear corners are dropped
      clipped = true;
    }
    if (!clipped) {
      fan();
      return false;
    }
  }
  if (CGAL::orientation(proj(rem[0]), proj(rem[1]), proj(rem[2])) == CGAL::LEFT_TURN)
    out.push_back({rem[0], rem[1], rem[2]});
  return true;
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
  // Dual faces as welded cycles without repeated consecutive points, fan-triangulated.
  std::vector<std::vector<int>> cycles;
  std::vector<Tri> dtri;
  std::vector<int> dtri_face;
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
    if (!triangulate_polygon(wp, c, tris)) ++out.non_simple_dual_faces;
    face_tris.push_back(tris);
    for (const auto& t : tris) {
      const P3 &a = wp[t[0]], &b = wp[t[1]], &d = wp[t[2]];
      if (CGAL::collinear(a, b, d)) continue;
      dtri.emplace_back(a, b, d);
      dtri_face.push_back(static_cast<int>(f));
    }
    cycles.push_back(std::move(c));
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

  // 3. The dual layer against itself (CGAL's self_intersections on the welded polygon mesh).
  using SM = CGAL::Surface_mesh<P3>;
  SM sm;
  std::vector<SM::Vertex_index> vid;
  for (const auto& p : wp) vid.push_back(sm.add_vertex(p));
  std::vector<int> owner;
  for (std::size_t f = 0; f < cycles.size(); ++f) {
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
  std::set<std::pair<int, int>> self;
  for (const auto& [s, t] : pairs) {
    const int a = owner[s.idx()], b = owner[t.idx()];
    if (a == b || a < 0 || b < 0) continue;
    if (self.insert({std::min(a, b), std::max(a, b)}).second)
      example(dual_name(a) + " x " + dual_name(b) + " (dual layer self-intersection) near " +
              at(sm.point(sm.target(sm.halfedge(s)))));
  }
  out.dual_self_pairs = static_cast<long>(self.size());
  return out;
}

}  // namespace facet::vtpi
