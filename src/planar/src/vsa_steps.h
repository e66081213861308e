#pragma once
// The steps of `vsa_planar` (Section 3.4, "Variational Shape Approximation with Planar Faces"),
// internal to the planar module: (1) the CGAL VSA partition (L2,1) and (5) non-convex panels split
// into convex ones; steps (2) and (3) in vsa_regions.h; step (4), the VTPI solve, in vsa.cpp.
// All CGAL VSA code is in vsa_partition.cpp.
#include <vector>

#include "facet/core/geometry.h"
#include "facet/core/mesh.h"
#include "facet/planar/vsa.h"

namespace facet::planar::detail {

/// Step 1: the VSA partition of `mesh` (coordinates as given). Face and vertex ids are the mesh's.
struct VsaPartition {
  std::vector<int> face_cluster;
  std::vector<Vec3> proxy_normals;  ///< unit, per cluster
  std::vector<int> anchor_vertices;  ///< CGAL's anchors (mesh vertex ids)
  std::vector<Vec3> anchor_points;   ///< their positions (CGAL's averaged projections)
};
/// Throws SolverError if CGAL gives another number of clusters than options.proxies (> 0).
VsaPartition vsa_partition(const PolyMesh& mesh, const VsaOptions& options);

/// Step 5: a simple planar polygon (corners `pts`, plane normal `normal`) split into convex
/// pieces (CGAL's optimal convex partition, no new corners); returns indices into `pts`. A
/// convex polygon is returned as it is. Empty if the polygon is not simple in its plane.
std::vector<std::vector<int>> convex_pieces(const std::vector<Vec3>& pts, const Vec3& normal);
/// The polygon `pts`, projected along `normal`, is simple (CGAL, exact predicates) and has no
/// repeated corner.
bool simple_in_plane(const std::vector<Vec3>& pts, const Vec3& normal);
/// simple_in_plane() with a margin: in addition every edge longer than, and every two
/// non-adjacent edges farther apart than, `margin` x the polygon's largest corner distance to
/// its centroid (projected). The repair's test, stricter than the fabrication check's 1e-9
/// (panel_check.h), so that a panel it accepts passes that check.
bool simple_with_margin(const std::vector<Vec3>& pts, const Vec3& normal, double margin);

}  // namespace facet::planar::detail
