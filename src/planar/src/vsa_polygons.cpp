// Step 3 of Section 3.4's VSA with planar faces: the polygon of every (disk) region through the
// anchors on its boundary, in the order of the boundary; neighbouring regions share the anchors
// of their common boundary, which become the shared corners (VTPI points) of their panels.
#include <algorithm>
#include <map>
#include <set>

#include "facet/core/errors.h"
#include "vsa_regions.h"

namespace facet::planar::detail {

namespace {

using HH = PolyMesh::HalfedgeHandle;

int region_of(const PolyMesh& m, const std::vector<int>& face_region, HH h) {
  const auto f = m.face_handle(h);
  return f.is_valid() ? face_region[f.idx()] : -1;
}

/// The boundary cycle of every region as mesh vertex ids (one cycle per disk region).
std::vector<std::vector<int>> boundary_cycles(const PolyMesh& m, const std::vector<int>& face_region,
                                              int regions) {
  std::vector<std::vector<int>> cycles(regions);
  std::vector<char> seen(m.n_halfedges(), 0);
  for (auto h : m.halfedges()) {
    const int r = region_of(m, face_region, h);
    if (r < 0 || seen[h.idx()] || !cycles[r].empty() ||
        region_of(m, face_region, m.opposite_halfedge_handle(h)) == r)
      continue;
    HH c = h;
    for (std::size_t guard = 0; guard <= m.n_halfedges() && !seen[c.idx()]; ++guard) {
      seen[c.idx()] = 1;
      cycles[r].push_back(m.to_vertex_handle(c).idx());
      HH n = m.next_halfedge_handle(c);
      while (region_of(m, face_region, m.opposite_halfedge_handle(n)) == r)
        n = m.next_halfedge_handle(m.opposite_halfedge_handle(n));
      c = n;
    }
  }
  return cycles;
}

/// Vertices where three sides meet: distinct regions around the vertex, the mesh boundary
/// counting as one more side.
std::vector<char> corner_vertices(const PolyMesh& m, const std::vector<int>& face_region) {
  std::vector<char> corner(m.n_vertices(), 0);
  for (auto v : m.vertices()) {
    std::set<int> sides;
    for (auto h : m.voh_range(v)) sides.insert(region_of(m, face_region, h));
    if (m.is_boundary(v)) sides.insert(-1);
    corner[v.idx()] = sides.size() >= 3;
  }
  return corner;
}

}  // namespace

RegionPolygons region_polygons(const PolyMesh& m, const std::vector<Vec3>& points,
                               const std::vector<int>& face_region, int regions,
                               const VsaPartition& partition, const std::vector<int>& forced,
                               std::vector<int>& degenerate) {
  const std::vector<std::vector<int>> cycles = boundary_cycles(m, face_region, regions);
  for (int r = 0; r < regions; ++r)
    if (cycles[r].empty())
      throw SolverError("vsa: region " + std::to_string(r) +
                        " has no boundary (a closed surface in one region); use more proxies");
  RegionPolygons out;
  std::vector<int> anchor_of(m.n_vertices(), -1);
  auto promote = [&](int v, const Vec3& p) {
    if (anchor_of[v] >= 0) return;
    anchor_of[v] = static_cast<int>(out.anchor_points.size());
    out.anchor_points.push_back(p);
    out.anchor_vertex.push_back(v);
  };
  // Corners, at CGAL's anchor position where CGAL has an anchor there; CGAL's anchors on the
  // mesh boundary (they shape the free outline).
  const std::vector<char> corner = corner_vertices(m, face_region);
  for (std::size_t a = 0; a < partition.anchor_vertices.size(); ++a) {
    const int v = partition.anchor_vertices[a];
    if (corner[v] || m.is_boundary(m.vertex_handle(v))) promote(v, partition.anchor_points[a]);
  }
  for (auto v : m.vertices())
    if (corner[v.idx()]) promote(v.idx(), points[v.idx()]);
  for (int v : forced) promote(v, points[v]);

  out.polygons.resize(regions);
  degenerate.clear();
  for (int r = 0; r < regions; ++r) {
    std::vector<int> poly;
    for (int v : cycles[r])
      if (anchor_of[v] >= 0) poly.push_back(anchor_of[v]);
    std::set<std::pair<int, int>> edges;  // two edges joining the same two corners: degenerate
    bool twice = false;
    for (std::size_t i = 0; i < poly.size(); ++i)
      twice |= !edges.insert({std::min(poly[i], poly[(i + 1) % poly.size()]),
                              std::max(poly[i], poly[(i + 1) % poly.size()])}).second;
    if (poly.size() < 3 || twice) degenerate.push_back(r);
    else out.polygons[r] = std::move(poly);
  }
  // Two corners joined by two different runs (between different pairs of regions, on coarse
  // partitions of surfaces of high genus) make one panel edge of four panels: the regions past
  // the first two along it are degenerate too, so that a split gives the runs distinct corners.
  std::map<std::pair<int, int>, int> uses;
  for (int r = 0; r < regions; ++r) {
    const std::vector<int>& poly = out.polygons[r];
    bool extra = false;
    for (std::size_t i = 0; i < poly.size(); ++i)
      extra |= ++uses[std::minmax(poly[i], poly[(i + 1) % poly.size()])] > 2;
    if (extra) degenerate.push_back(r);
  }
  return out;
}

}  // namespace facet::planar::detail
