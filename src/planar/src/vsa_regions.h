#pragma once
// Steps 2 and 3 of `vsa_planar` (Section 3.4): the clusters of the VSA partition split into
// regions that are topological disks, and one polygon per region through its corners. Internal
// to the planar module; no CGAL.
#include <vector>

#include "vsa_steps.h"

namespace facet::planar::detail {

/// Step 2: regions that are topological disks. Every cluster's connected components (across
/// edges) are regions; a region that is not a disk (boundary cycles != 1, V - E + F != 1, or a
/// vertex where the region touches itself) is split in two by growing both halves at once from
/// two mutually far faces (breadth first over the faces), until every region is a disk.
struct DiskRegions {
  std::vector<int> face_region;
  std::vector<int> region_cluster;
  int components_split = 0;  ///< clusters that were not connected
  int disk_splits = 0;       ///< splits of non-disk regions
  int corner_splits = 0;     ///< rounds of splits of regions with fewer than 3 corners
};
DiskRegions split_into_disks(const PolyMesh& mesh, const std::vector<int>& face_cluster, int clusters);
/// Splits region r in two (both halves grown at once from two mutually far faces); false if r
/// has fewer than two faces.
bool split_region(const PolyMesh& mesh, DiskRegions& regions, int r);
/// Splits non-disk regions until every region is a disk.
void make_disks(const PolyMesh& mesh, DiskRegions& regions);

/// Per region of `face_region` (0..n-1): genus and boundary cycles of its faces as a surface,
/// and whether it is a disk (one component assumed).
struct RegionTopology {
  int genus = 0, boundaries = 0;
  bool pinched = false;  ///< a vertex where the region's faces form two fans or more
  bool disk() const { return genus == 0 && boundaries == 1 && !pinched; }
};
std::vector<RegionTopology> region_topology(const PolyMesh& mesh, const std::vector<int>& face_region,
                                            int regions);

/// Step 3: one polygon per disk region through its corners: every vertex where three sides meet
/// (regions or the mesh boundary), and CGAL's anchors on the mesh boundary. (CGAL's anchors
/// inside a run between two regions are left out: on the two planes' intersection line they add
/// no shape, only a 180-degree corner that the solve can fold over its neighbour.)
struct RegionPolygons {
  std::vector<std::vector<int>> polygons;  ///< per region: anchor ids, along its boundary
  std::vector<Vec3> anchor_points;         ///< preferred positions (E_pos)
  std::vector<int> anchor_vertex;          ///< mesh vertex of each anchor
};
/// Regions that cannot give a proper panel (fewer than 3 corners, or two edges joining the same
/// two corners, or an edge that more than two panels would share) are listed in `degenerate`
/// (the caller splits them and calls again); the polygons of the first two kinds are left
/// empty. `forced`: mesh vertices made corners too (the vertices of a
/// one-triangle region that cannot be split). Throws SolverError naming the region if a region
/// has no boundary.
RegionPolygons region_polygons(const PolyMesh& mesh, const std::vector<Vec3>& points,
                               const std::vector<int>& face_region, int regions,
                               const VsaPartition& partition, const std::vector<int>& forced,
                               std::vector<int>& degenerate);

}  // namespace facet::planar::detail
