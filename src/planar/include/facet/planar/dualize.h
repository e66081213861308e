#pragma once
// Planar dual meshes (Sections 3.1 and 3.4): one tangent plane per input vertex (free normal
// n_i and offset h_i, anchored at the vertex), one intersection point per input face; the
// output face of vertex i is the cycle of the points of its faces, and it is planar because all
// of them lie on plane i. Triangle meshes give planar hex-dominant meshes of any genus.
//
// Boundary vertices: their dual face is closed along the boundary, so that every output face is
// a planar polygon and nothing dangles. Each boundary edge gets a point on the planes of its two
// end vertices (preferred position: the edge midpoint) and each boundary vertex a corner point on
// its own plane (preferred position: the vertex). The dual face of boundary vertex v is
//   [point of boundary edge out of v, points of v's faces..., point of boundary edge into v,
//    corner point of v],
// so the dual covers the input up to its boundary (like a clipped Voronoi diagram).
//
// Point order of the output: face points (input face order), then boundary-edge points, then
// corner points. Face order of the output: input vertex order.
#include <string>
#include <vector>

#include "facet/core/fabrication.h"
#include "facet/core/mesh.h"
#include "facet/core/metrics.h"
#include "facet/core/progress.h"
#include "facet/vtpi/engine.h"
#include "facet/vtpi/weights.h"

namespace facet::planar {

enum class DualMethod {
  Vtpi,  ///< the variational formulation (Eq. 3.4/3.5), solved by Ipopt
  Tpi,   ///< classic TPI (Section 3.1): x_j = N_j^{-1} b_j with the input vertex normals
};

struct DualizeOptions {
  DualMethod method = DualMethod::Vtpi;
  /// Section 3.2 weights (default: E_pos alone, weight 1). E_pos: preferred positions = face
  /// barycenters (boundary: edge midpoints and the vertices themselves). E_norm: preferred
  /// normals = area-weighted input vertex normals. E_off: preferred offset `offset` for every
  /// plane (Figure 3.4e). E_fair: every point towards the mean of its neighbours in the dual
  /// mesh. E_smo: normal variation over the input's 1-ring. E_vec / E_len over the dual edges
  /// (preferred: differences / squared distances of the preferred positions; E_len is scaled as
  /// in planarize).
  vtpi::EnergyWeights weights{};
  /// The preferred offset of E_off (input units).
  double offset = 0.0;
  /// If the VTPI solve fails and weights.fair is below this, solve once more from the start with
  /// w_fair = retry_fairing (a little fairing regularizes nearly singular plane triples; the
  /// report says so). 0: no retry.
  double retry_fairing = 0.01;
  /// If that fails too (or there was none) and weights.norm is below this, solve once more from the
  /// start with the user's w_fair and w_norm = retry_normals (the report says so). 0: no retry.
  double retry_normals = 0.01;
  /// Largest planarity (k-gon measure) accepted in the output.
  double planarity_tolerance = 1e-9;
  /// TPI: faces whose N has sigma_min / sigma_max below this are singular.
  double tpi_singular_ratio = 1e-6;
  /// Count self-intersecting face pairs of the output (CGAL, exact predicates) and fill the
  /// fabrication section (verify_dual). false: neither, and no repair.
  bool count_self_intersections = true;
  /// Repair of the Section 3.4 open problem (non-simple and intersecting dual faces): after the
  /// solve, every face verify_dual() names (the full list, not the 100 the report keeps) and
  /// the input vertices within `repair_rings` rings of them form the repair region; every dual
  /// face of the region gets star-shape rows (each fan triangle (input vertex, x_a, x_b)
  /// positively oriented along the vertex normal, at least `repair_star_margin` +
  /// (round-1) `repair_star_step` times the face's mean fan-triangle value at the preferred
  /// positions), and the problem is re-solved from the current iterate. The region grows by the
  /// faces offending in the last re-solve's iterate (kept or not), up to `repair_rounds` rounds;
  /// the iterate with the fewest defects is kept (a failed re-solve ends the repair). 0 rounds:
  /// no repair (VTPI only). Margin 0 lets rows end on the bound, i.e. collapsed dual edges
  /// (coincident corners, not simple): on anchor.off 51 of the 61 repaired faces still not
  /// simple. Margin 0.001: decocube 3 bow-ties / 16 pairs after the first round (187
  /// iterations); 0.01: 10 / 33 (305 iterations); 0 (rows per corner pair): 14 / 48.
  /// `repair_fairing` / `repair_normals` (default 0) also add local E_fair on the region's
  /// points and E_norm on its planes, times repair_growth^(round-1): on the decocube global
  /// fairing or E_norm raises the defects (w_fair 1: 66 bow-ties, w_norm 1: 207, from 18), so
  /// they are off unless asked for.
  int repair_rounds = 4;
  bool repair_star = true;
  double repair_star_margin = 0.001;
  double repair_star_step = 0.01;  ///< margin added per round after the first
  double repair_fairing = 0.0;
  double repair_normals = 0.0;
  double repair_growth = 4.0;
  int repair_rings = 0;
  /// Start each re-solve from the last one's multipliers (Ipopt warm start, mu_init 1e-6).
  bool repair_warm_start = true;
  /// The SQP with the condensed KKT solver by default (Ipopt where it does not apply, e.g. with
  /// E_fair, or if it fails or stalls): 6.5-24x faster than Ipopt on the duals of triangle meshes
  /// (docs/planar.md, Performance). Not the points-only Newton path (facet/vtpi/newton.h): on duals it is slower
  /// (measured: torus.obj 1181 iterations) and meets rank-deficient coplanarity Jacobians where
  /// dual faces degenerate.
  vtpi::SolverOptions solver = [] {
    vtpi::SolverOptions s;
    s.method = vtpi::SolverMethod::Sqp;
    return s;
  }();
};

struct DualizeResult {
  PolyMesh mesh;
  bool success = false;
  std::string status;
  vtpi::SolveResult solve;                   ///< VTPI only (the last solve)
  int iterations = 0;                  ///< over all solves
  int solves = 0;
  std::string first_failure;           ///< status of the failed first solve, if retried
  double w_fair_used = 0, w_norm_used = 0;
  /// The Ipopt options the solves ran with: the user's and dualize's MUMPS defaults.
  std::vector<std::pair<std::string, std::string>> ipopt_options;
  double seconds_optimizer = 0, seconds_function = 0, seconds_setup = 0;
  std::vector<std::pair<std::string, double>> energies;
  PlanarityReport after;
  std::vector<double> face_planarity;  ///< k-gon measure per output face
  std::size_t face_points = 0, edge_points = 0, corner_points = 0;
  /// TPI: faces with singular N (0 for VTPI).
  std::size_t singular_faces = 0;
  int first_singular_face = -1;
  /// Pairs of output faces that intersect other than in shared vertices/edges; -1 if not counted.
  long self_intersecting_pairs = -1;
  /// Output faces that are not simple polygons; -1 if not counted.
  long non_simple_faces = -1;
  double seconds_self_intersections = 0;
  double normalization_scale = 1;
  /// verify_dual() of the output (empty if count_self_intersections is false).
  FabricationReport fabrication;
  /// One entry per repair round that ran.
  struct RepairRound {
    long faces = 0;            ///< offending dual faces before the round
    long region_faces = 0;     ///< dual faces whose weights were raised (cumulative)
    double local_fairing = 0;  ///< weight added this round
    double local_normals = 0;
    int iterations = 0;
    std::string status;        ///< of the re-solve
    long non_simple_after = 0, pairs_after = 0;
    bool kept = false;         ///< the round's iterate became the result
  };
  std::vector<RepairRound> repair;
  /// Defects of the first solution (before the repair; -1 if not counted).
  long non_simple_before = -1, pairs_before = -1;
  /// The dual faces still offending after the repair (non-simple or in an intersecting pair),
  /// by the 1-ring of their input vertex: `flat` if every face normal there is within
  /// kFlatRingDegrees of the vertex normal (the tangent planes of the vertex and its neighbours
  /// nearly coincide, so the intersection points of its faces are ill-determined: a small tilt
  /// moves them far; flat CAD regions), `crease` if one is more than kCreaseRingDegrees off (a
  /// sharp feature that the vertex's one tangent plane cuts across), else `smooth`. All ids.
  struct OffendingByRing {
    std::vector<long> flat, crease, smooth;
  };
  OffendingByRing offending_by_ring;
  static constexpr double kFlatRingDegrees = 10, kCreaseRingDegrees = 45;
};

/// The fabrication conditions of a planar dual mesh, from its coordinates alone (core's
/// metrics, simple_polygon() of verify_polygon.h, core's exact self-intersection test for face
/// pairs; nothing of the solver): "planar_faces" (k-gon planarity <= `planarity_tolerance`,
/// element: face), "simple_faces" (every face a simple polygon in its plane, face),
/// "no_self_intersections" (no two faces intersect other than in shared vertices/edges,
/// face_pair). Face ids are the output face ids (= input vertex ids); each condition lists its
/// first `max_listed` failing elements (`count` is always the full number).
FabricationReport verify_dual(const PolyMesh& dual, double planarity_tolerance,
                              std::size_t max_listed = FabricationReport::kListed);

DualizeResult dualize(const PolyMesh& mesh, const DualizeOptions& options, Progress& progress);

}  // namespace facet::planar
