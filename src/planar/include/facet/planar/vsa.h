#pragma once
// Variational Shape Approximation with planar faces (Section 3.4, Figure 3.7): CGAL's VSA
// (Surface_mesh_approximation, L2,1 metric) partitions a triangle mesh into clusters of similarly
// oriented faces; the polygon of each region through its corners (in general not planar)
// is made exactly planar by VTPI, with one plane per region (preferred normal: the region's
// L2,1 proxy normal) and one point per anchor (preferred position: the anchor).
//
// Every panel a simple polygon (ours; the dissertation's examples are disks): a panel can only
// be a simple polygon if its region is a topological disk, so a cluster that is not (several
// components, an annulus, handles, or touching itself at a vertex) is split into disk regions
// before the solve (steps in src/planar/src/vsa_steps.h); a panel that comes out of the solve
// not simple in its plane has its region split and the problem solved again (`repair_rounds`).
// A region with fewer than 3 corners (vertices where three regions, or two and the mesh boundary,
// meet) is split too. With `convex`, non-convex panels are then split along diagonals between their own corners
// (no new corners, the pieces stay in the panel's plane). The panels are checked independently
// by facet/planar/panel_check.h.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "facet/core/mesh.h"
#include "facet/core/progress.h"
#include "facet/vtpi/engine.h"
#include "facet/vtpi/weights.h"

namespace facet::planar {

struct VsaOptions {
  /// Number of clusters; 0: chosen by `error_drop`. Panels: clusters + splits (see VsaResult).
  int proxies = 0;
  /// With proxies == 0: seeding stops when the fitting error dropped to this fraction (CGAL's
  /// min_error_drop, in (0, 1)).
  double error_drop = 0.1;
  int iterations = 30;      ///< Lloyd iterations after seeding
  int relaxations = 5;      ///< CGAL's number_of_relaxations while seeding
  double subdivision_ratio = 5.0;  ///< CGAL's chord subdivision ratio for the anchors
  std::uint64_t seed = 1;   ///< CGAL's seeding uses std::rand; seeded here
  /// E_pos towards the anchors (> 0), E_norm towards the proxy normals; the others unused.
  vtpi::EnergyWeights weights{.pos = 1.0, .norm = 1.0};
  double planarity_tolerance = 1e-9;
  /// Panels not simple in their plane after a solve: their regions are split in two and the
  /// problem solved again, at most this many times (0: off).
  int repair_rounds = 20;
  /// The repair also stops when the fewest non-simple panels of any round (the best round so
  /// far) has not fallen for this many rounds (see repair_stalled); 0: off.
  int repair_patience = 12;
  /// The repair's first remedy (ours): the triangles of a non-simple panel's region and its
  /// neighbours' (triangulated at the start) keep their orientation along the start normal, with
  /// at least this fraction of their start area; a region still not simple is then split.
  /// Negative: no guarding, every non-simple panel's region is split at once.
  double repair_margin = 0.1;
  /// The repair's remedy before guarding (ours): a non-simple panel whose shortest edge is below
  /// this fraction of its median edge has that edge's two corners merged into one (corners that
  /// came together or close: four regions want to meet there). 0.2 against 0.02: closed animals
  /// defect-free in 9 of 12 (K = 20 / 60 / 200) against 6 (docs/planar.md). 0: never.
  double repair_collapse = 0.2;
  /// Iteration cap of each repair re-solve (the first solve has the solver's own). A guarded
  /// re-solve that fails is given up: guarding stops and the regions it was for are split.
  int repair_max_iterations = 100;
  /// Split non-convex panels into convex ones (CGAL's optimal convex partition).
  bool convex = false;
  vtpi::SolverOptions solver;
};

/// The repair's patience rule (ours): true when `patience` > 0 and `round` is at least `patience`
/// rounds after `best_round`, the last round that lowered the fewest non-simple panels.
bool repair_stalled(int round, int best_round, int patience);

struct VsaResult {
  bool success = false;
  std::string status;
  PolyMesh mesh;                       ///< the planar panels (see panel_region)
  PolyMesh unplanar;                   ///< the region polygons through the anchors (before VTPI)
  std::vector<int> face_cluster;       ///< per input face: its VSA cluster
  std::vector<int> face_region;        ///< per input face: its region (panel before --convex)
  std::vector<int> region_cluster;     ///< per region: its cluster
  std::vector<int> panel_region;       ///< per output panel: its region
  int clusters = 0;
  int regions = 0;
  int anchors = 0;
  /// Clusters that were not disks (counted on CGAL's partition), and what was done about it.
  int non_disk_clusters = 0;
  int components_split = 0;            ///< clusters of several components
  int disk_splits = 0;                 ///< splits of non-disk regions (before the solve)
  int corner_splits = 0;               ///< rounds of splits of regions with < 3 corners
  int repair_splits = 0;               ///< splits of regions whose panel was not simple
  int repair_merges = 0;               ///< collapsed panel edges whose corners are merged (final panels)
  int repair_guards = 0;               ///< non-simple panels whose regions were guarded
  int guarded_regions = 0;             ///< regions with oriented-triangle rows in the last solve
  int solves = 0;
  int convex_splits = 0;               ///< extra panels made by `convex`
  /// Per cluster: genus and number of boundary cycles of its faces as a surface (a disk: 0, 1;
  /// an annulus: 0, 2).
  std::vector<int> cluster_genus, cluster_boundaries;
  int clusters_with_handles = 0;
  std::vector<std::array<double, 3>> proxy_normals;  ///< per cluster
  std::vector<double> planarity_before, planarity_after;  ///< per region (k-gon measure)
  vtpi::SolveResult solve;             ///< the last solve
  std::vector<std::pair<std::string, double>> energies;
  double seconds_partition = 0, seconds_setup = 0;
  double normalization_scale = 1;
};

/// Throws InputError for non-triangle input or bad options; SolverError if the partition cannot
/// give one polygon per region (e.g. a closed mesh with a single cluster).
VsaResult vsa_planar(const PolyMesh& mesh, const VsaOptions& options, Progress& progress);

}  // namespace facet::planar
