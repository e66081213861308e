// Fabrication conditions of a planar dual mesh (issue #18, item 2; Section 3.4 names
// non-self-intersecting duals an open problem): computed from the coordinates alone with core's
// planarity measure and the independent simple-polygon and face-pair tests (verify_polygon.h;
// not the triangulation and pair test of core that the repair uses), nothing of the VTPI solve.
#include <vector>

#include "facet/core/metrics.h"
#include "facet/planar/dualize.h"
#include "facet/planar/verify_polygon.h"

namespace facet::planar {

FabricationReport verify_dual(const PolyMesh& dual, double planarity_tolerance, std::size_t max_listed) {
  FabricationReport r;
  std::vector<long> non_planar;
  const std::vector<double> pl = face_polygon_planarity(dual);
  for (std::size_t f = 0; f < pl.size(); ++f)
    if (!(pl[f] <= planarity_tolerance)) non_planar.push_back(static_cast<long>(f));
  r.add("planar_faces", "every face planar (k-gon planarity <= tolerance)", "face", non_planar, 1,
        max_listed);
  std::vector<Vec3> pts;
  for (auto v : dual.vertices()) pts.push_back(to_eigen(dual.point(v)));
  std::vector<long> non_simple;
  std::vector<std::vector<int>> faces;
  for (auto f : dual.faces()) {
    std::vector<int>& cycle = faces.emplace_back();
    for (auto v : dual.fv_range(f)) cycle.push_back(v.idx());
    if (!simple_polygon(pts, cycle)) non_simple.push_back(f.idx());
  }
  r.add("simple_faces", "every face a simple polygon in its plane (no bow-ties)", "face", non_simple, 1,
        max_listed);
  std::vector<long> pairs;
  for (const auto& [a, b] : intersecting_face_pairs(pts, faces)) pairs.push_back(a), pairs.push_back(b);
  r.add("no_self_intersections", "no two faces intersect except along shared edges/vertices",
        "face_pair", pairs, 2, max_listed);
  return r;
}

}  // namespace facet::planar
