// Fabrication conditions and cutting list of a space frame (issue #18, items 2 and 4), from
// the coordinates alone: nothing here calls the solver or reads its variables.
#include "facet/spaceframe/fabrication.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "facet/core/errors.h"
#include "facet/core/geometry.h"
#include "facet/core/metrics.h"
#include "facet/planar/verify_polygon.h"
#include "facet/spaceframe/spaceframe.h"
#include "facet/spaceframe/verify_layers.h"

namespace facet::spaceframe {

namespace {

constexpr double kPi = 3.14159265358979323846;

double angle_deg(const Vec3& axis, const Vec3& normal) {
  const double n = axis.norm() * normal.norm();
  if (!(n > 0)) return 0;
  return std::acos(std::clamp(axis.dot(normal) / n, -1.0, 1.0)) * 180.0 / kPi;
}

/// Unit normal of a planar polygon (Newell).
Vec3 polygon_normal(const std::vector<Vec3>& pts, const std::vector<int>& face) {
  Vec3 n = Vec3::Zero();
  for (std::size_t k = 0; k < face.size(); ++k)
    n += pts[face[k]].cross(pts[face[(k + 1) % face.size()]]);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

std::vector<Vec3> primal_points(const PolyMesh& primal) {
  std::vector<Vec3> p;
  for (auto v : primal.vertices()) p.push_back(to_eigen(primal.point(v)));
  return p;
}

}  // namespace

CuttingList cutting_list(const PolyMesh& primal, const std::vector<Vec3>& dual_points,
                         const std::vector<std::vector<int>>& dual_faces,
                         const std::vector<std::array<int, 2>>& struts, const CuttingOptions& o) {
  if (o.node_diameter < 0 || o.strut_diameter < 0 || o.length_tolerance < 0)
    throw InputError("spaceframe: node/strut diameters and the length tolerance must be >= 0");
  if (o.node_diameter > 0 && o.strut_diameter >= o.node_diameter)
    throw InputError("spaceframe: the strut diameter must be smaller than the node diameter");
  CuttingList cl;
  const double R = 0.5 * o.node_diameter, r = 0.5 * o.strut_diameter;
  cl.allowance = R > 0 ? std::sqrt(R * R - r * r) : 0.0;
  const std::vector<Vec3> p = primal_points(primal);
  const std::vector<Vec3> vn = area_weighted_vertex_normals(primal);
  std::vector<Vec3> dn(dual_points.size(), Vec3::Zero());
  for (const auto& f : dual_faces) {
    const Vec3 n = polygon_normal(dual_points, f);
    std::set<int> once(f.begin(), f.end());
    for (int j : once) dn[j] += n;
  }
  const int nv = static_cast<int>(p.size());
  std::map<long long, long> count;  // class key (multiple of the tolerance) -> struts
  std::map<std::pair<int, std::array<double, 3>>, int> first;  // (primal node, dual point) -> strut
  for (const auto& [i, j] : struts) {
    CutStrut c;
    const auto [it, fresh] = first.try_emplace({i, {dual_points[j][0], dual_points[j][1], dual_points[j][2]}},
                                               static_cast<int>(cl.struts.size()));
    if (!fresh) c.same_as = it->second;
    c.primal_node = i, c.dual_node = nv + j;
    const Vec3 axis = dual_points[j] - p[i];
    c.centre_distance = axis.norm();
    c.cut_length = c.centre_distance - 2 * cl.allowance;
    c.angle_primal = angle_deg(axis, vn[i]);
    c.angle_dual = angle_deg(-axis, -dn[j]);  // the dual layer's normal, seen from the node
    cl.struts.push_back(c);
  }
  // Classes: rounded to the tolerance (exact: to 1e-9 of the longest strut).
  double longest = 0;
  for (const auto& c : cl.struts) longest = std::max(longest, std::abs(c.cut_length));
  const double q = o.length_tolerance > 0 ? o.length_tolerance : std::max(longest, 1e-300) * 1e-9;
  std::vector<long long> key(cl.struts.size());
  for (std::size_t k = 0; k < cl.struts.size(); ++k) {
    key[k] = std::llround(cl.struts[k].cut_length / q);
    if (cl.struts[k].same_as < 0) ++count[key[k]], ++cl.distinct;
  }
  std::map<long long, int> index;
  for (const auto& [k, n] : count) {
    index[k] = static_cast<int>(cl.classes.size());
    cl.classes.push_back({static_cast<double>(k) * q, n});
  }
  for (std::size_t k = 0; k < cl.struts.size(); ++k) cl.struts[k].length_class = index[key[k]];
  return cl;
}

FabricationReport verify_space_frame(const PolyMesh& primal, const PolygonSoup& dual,
                                     const std::vector<std::array<int, 2>>& struts,
                                     const FabricationLimits& lim) {
  FabricationReport r;
  const int nv = static_cast<int>(primal.n_vertices());
  std::vector<long> bad;
  for (std::size_t f = 0; f < dual.faces.size(); ++f) {
    std::vector<Vec3> corners;
    for (int k : dual.faces[f]) corners.push_back(dual.points[k]);
    if (!(polygon_planarity(corners) <= lim.planarity_tolerance)) bad.push_back(static_cast<long>(f));
  }
  r.add("planar_dual_faces", "every dual face planar (k-gon planarity <= tolerance)", "face", bad);
  // The dual layer as a mesh (merged nodes are bitwise equal: welded) for the exact test.
  {
    PolygonSoup welded;
    std::map<std::array<double, 3>, int> weld;
    std::vector<int> id(dual.points.size());
    for (std::size_t k = 0; k < dual.points.size(); ++k) {
      const auto& q = dual.points[k];
      auto [it, fresh] = weld.emplace(std::array<double, 3>{q[0], q[1], q[2]},
                                      static_cast<int>(welded.points.size()));
      if (fresh) welded.points.push_back(q);
      id[k] = it->second;
    }
    for (const auto& f : dual.faces) {
      std::vector<int> c;
      for (int k : f)
        if (c.empty() || c.back() != id[k]) c.push_back(id[k]);
      while (c.size() > 1 && c.front() == c.back()) c.pop_back();
      welded.faces.push_back(c);
    }
    // Simple faces and face pairs: the independent tests (verify_polygon.h), not the
    // triangulation and pair test the separation rounds use. A face collapsed to fewer than 3
    // distinct nodes is no polygon: not simple, and left out of the pair test.
    std::vector<long> non_simple;
    for (std::size_t f = 0; f < welded.faces.size(); ++f)
      if (!planar::simple_polygon(welded.points, welded.faces[f]))
        non_simple.push_back(static_cast<long>(f));
    const std::vector<std::array<int, 2>> face_pairs =
        planar::intersecting_face_pairs(welded.points, welded.faces);
    r.add("simple_dual_faces", "every dual face a simple polygon in its plane (no bow-ties)", "face",
          non_simple);
    std::vector<long> pairs;
    for (const auto& [a, b] : face_pairs) pairs.push_back(a), pairs.push_back(b);
    r.add("no_dual_self_intersections", "no two dual faces intersect except where they meet",
          "face_pair", pairs, 2);
  }
  // The layers and the struts: verify_layers.cpp, not the separation rounds' test.
  std::vector<std::array<int, 3>> triangles;
  for (auto f : primal.faces()) {
    const std::vector<int> c = face_vertex_ids(primal, f);
    triangles.push_back({c[0], c[1], c[2]});
  }
  const LayerClearance lc =
      verify_layer_clearance(primal_points(primal), triangles, dual.points, dual.faces, struts);
  std::vector<long> faces;
  for (const auto& [f, t] : lc.face_triangle) faces.push_back(f), faces.push_back(t);
  std::set<long> hit_struts;
  for (const auto* v : {&lc.strut_triangle, &lc.strut_face})
    for (const auto& pr : *v) hit_struts.insert(pr[0]);
  r.add("layers_apart", "no dual face intersects a primal triangle", "dual_face_primal_triangle", faces, 2);
  r.add("struts_clear", "no strut passes through a face of either layer", "strut",
        std::vector<long>(hit_struts.begin(), hit_struts.end()));
  // Nodes: adjacent dual nodes either one node (bitwise equal) or at least the distance apart.
  std::set<std::pair<int, int>> close;
  for (const auto& f : dual.faces)
    for (std::size_t k = 0; k < f.size(); ++k) {
      const int a = f[k], b = f[(k + 1) % f.size()];
      if (a == b || dual.points[a] == dual.points[b]) continue;
      if ((dual.points[a] - dual.points[b]).norm() < lim.min_node_distance)
        close.insert({std::min(a, b), std::max(a, b)});
    }
  std::vector<long> node_pairs;
  for (const auto& [a, b] : close) node_pairs.push_back(nv + a), node_pairs.push_back(nv + b);
  r.add("distinct_nodes", "adjacent dual nodes are one node or at least the minimum distance apart",
        "node_pair", node_pairs, 2);
  const std::vector<Vec3> p = primal_points(primal);
  double mean = 0;
  for (const auto& [i, j] : struts) mean += (dual.points[j] - p[i]).norm();
  mean /= static_cast<double>(std::max<std::size_t>(1, struts.size()));
  std::vector<long> short_struts;
  for (std::size_t k = 0; k < struts.size(); ++k)
    if ((dual.points[struts[k][1]] - p[struts[k][0]]).norm() < lim.min_strut_fraction * mean)
      short_struts.push_back(static_cast<long>(k));
  r.add("strut_length", "no strut shorter than the stated fraction of the mean strut length", "strut",
        short_struts);
  return r;
}

}  // namespace facet::spaceframe
