#pragma once
// Dual-layer space frames with planar faces (Chapter 5). The input triangle mesh is the primal
// layer; the dual layer has one node x_j per triangle j and one plane (n_i, h_i) per vertex i,
// x_j on the planes of j's three corners (VTPI, Eq. 3.4), so the dual face of every interior
// vertex (the cycle of its triangles' nodes) is exactly planar and every node has valence 3.
// Struts join each primal vertex to the dual nodes of its triangles (Figure 5.1).
//
// Energies (Section 3.4 set, Chapter 5): E_pos towards the triangle centroids offset by H
// along the triangle normal, E_norm towards the area-weighted vertex normals, E_off towards H,
// E_fair over the dual edges, E_smo over the primal 1-rings. Constraints: C_int, C_norm and the
// Section 5.1 inequalities (interlayer.h). Close valence-3 nodes (Section 5.2) are reported and,
// with `merge_distance` > 0, endorsed: such nodes become one variable lying on all their planes
// (a valence-4+ node) and the problem is re-solved from the first solution. After each solve
// the layers are tested with CGAL's exact predicates and the intersecting pairs get separation
// rows (PlaneSideConstraints, prism rows), the non-simple and intersecting dual faces star-shape
// rows and local E_fair (`repair_dual_faces`), before a re-solve (`separation_rounds`).
//
// Boundary (default `BoundaryMode::Closed`): the dual face of every boundary vertex is closed
// along the border as `facet dualize` does (docs/vtpi.md): one node per boundary edge on the
// planes of its two ends, one corner node per boundary vertex on its own plane, so that the dual
// layer has one planar face per primal vertex. `BoundaryMode::Open` is the dissertation's layer:
// faces of the interior vertices only (see dual_layout()).
#include <array>
#include <string>
#include <vector>

#include "facet/core/mesh.h"
#include "facet/core/progress.h"
#include "facet/vtpi/engine.h"
#include "facet/vtpi/weights.h"

namespace facet::spaceframe {

/// How the dual layer ends at the border of the design.
enum class BoundaryMode {
  Closed,  ///< one dual face per vertex: boundary edge nodes and corner nodes close the faces
  Open,    ///< the dissertation's layer: dual faces of the interior vertices only
};

/// The combinatorics of the dual layer, from the primal triangle mesh alone (shared by the
/// solver and the file-based verification). Node ids: 0..nf-1 the node of triangle j; Closed
/// adds, after them, one node per boundary edge (in the order of the triangles, and within
/// triangle j its edges (c0,c1), (c1,c2), (c2,c0)), then one corner node per boundary vertex (in
/// increasing vertex order).
struct DualLayout {
  BoundaryMode mode = BoundaryMode::Closed;
  int triangles = 0;
  /// Per boundary edge node: {a, b, t}, a -> b a halfedge of triangle t (the node is on the
  /// planes of a and b).
  std::vector<std::array<int, 3>> edge_nodes;
  /// Per corner node: its boundary vertex (the node is on that vertex's plane).
  std::vector<int> corner_nodes;
  /// Per corner node: the triangles of the two boundary edges at its vertex (may be equal).
  std::vector<std::array<int, 2>> corner_triangles;
  /// Per corner node: the edge node ids of the boundary edges leaving / entering its vertex.
  std::vector<std::array<int, 2>> corner_edge_nodes;
  /// Dual faces (node ids) and the primal vertex of each: every vertex (Closed, the boundary
  /// vertex v as [node of the boundary edge leaving v, its triangles' nodes counter-clockwise,
  /// node of the boundary edge entering v, corner node of v]) or the interior ones (Open).
  std::vector<std::vector<int>> faces;
  std::vector<int> face_vertex;
  /// Struts (primal vertex, node id), sorted: every node of the dual face of vertex i is joined
  /// to i (a triangle node to its 3 corners, a boundary edge node to both ends of its edge, a
  /// corner node to its vertex).
  std::vector<std::array<int, 2>> struts;
  int boundary_vertices = 0;
  int nodes() const {
    return triangles + static_cast<int>(edge_nodes.size() + corner_nodes.size());
  }
  int corner_id(int k) const { return triangles + static_cast<int>(edge_nodes.size()) + k; }
};
/// Throws TopologyError for a non-manifold boundary vertex (several boundary gaps) in Closed mode.
DualLayout dual_layout(const PolyMesh& primal, BoundaryMode mode);

struct SpaceFrameOptions {
  /// Preferred layer offset H (input units, > 0), along the orientation of the input normals.
  double offset = 0;
  /// Closed: dual faces of the boundary vertices too (boundary edge and corner nodes).
  BoundaryMode boundary = BoundaryMode::Closed;
  /// Section 3.2 energy weights (the model is normalized to a unit bounding box); vec, len unused.
  vtpi::EnergyWeights weights{.pos = 1.0, .norm = 0.1, .off = 1.0, .fair = 0.1, .smo = 0.1};
  /// Section 5.1 families (all on by default; off only for experiments).
  bool vertex_constraints = true, face_constraints = true, edge_constraints = true;
  /// Add the edge inequalities lazily (rows violated or within `edge_active_margin`, in their
  /// O(1) scaling, of being active at the last solution), re-solving until all rows hold. Same
  /// feasible set and result as all rows at once; false: all rows from the start.
  bool edge_active_set = true;
  double edge_active_margin = 0.05;
  /// Lower bound of the vertex and face inequalities in input units (0 in the dissertation).
  double clearance = 0;
  /// Adjacent dual nodes closer than this are reported as close pairs (input units; <= 0:
  /// `close_fraction` times the mean primal edge length).
  double close_distance = 0;
  double close_fraction = 0.1;
  /// Section 5.2 endorses merging close valence-3 nodes: adjacent dual nodes closer than the
  /// merge threshold become one node on all their planes and the problem is re-solved from the
  /// first solution. Threshold: `merge_distance` (input units) if > 0, else `merge_fraction`
  /// times the mean primal edge length. `merge` false: no merging (close pairs only reported).
  bool merge = true;
  double merge_distance = 0;
  double merge_fraction = 0.01;
  /// Re-solves after merging: nodes that a re-solve brings closer than the threshold are merged
  /// too and the frame is re-solved again, at most this many times.
  int merge_passes = 3;
  /// Outer loop on the exact intersection test: after a solve, the layers are tested with
  /// CGAL's exact predicates, and each intersecting pair gets separation rows (a strut's two
  /// ends on one side of the plane of the dual face it crosses; a primal triangle's corners
  /// behind the plane of a dual face it crosses; a strut's node in front of a primal triangle it
  /// crosses), then the problem is re-solved from the last solution. At most this many
  /// re-solves (0: off, the test is left to the caller).
  int separation_rounds = 8;
  /// Warm-start the lazy edge rounds and the separation re-solves with the last solution and
  /// its multipliers (Ipopt's warm_start_init_point); false: each re-solve starts Ipopt afresh
  /// from the last solution's point.
  bool warm_start = true;
  /// Margin of the separation rows, as a fraction of the offset H.
  double separation_margin = 0.05;
  /// Repair of the dual layer's self-intersections within the same outer loop: a dual face that
  /// is not a simple polygon or intersects another gets star-shape rows (planar/dualize_star.h:
  /// every fan triangle from the mean of its nodes' preferred positions positively oriented
  /// along the vertex normal, at least `star_margin` times its value at the preferred
  /// positions), raised by `star_margin_step` each time the face offends again; then the
  /// problem is re-solved from the last solution. false: no repair.
  bool repair_dual_faces = true;
  double star_margin = 0.0;
  double star_margin_step = 0.05;
  /// Local E_fair of the repair on the nodes of the offending faces (unit-box frame, as
  /// weights.fair), times `repair_growth` each time a node's face offends again.
  double repair_fairing = 1.0;
  double repair_growth = 4.0;
  /// Largest k-gon planarity accepted for the dual faces.
  double planarity_tolerance = 1e-9;
  vtpi::SolverOptions solver;
};

/// The minimum of one inequality family at the solution (in the direction of feasibility:
/// for "edge_intersection" the value reported is -g, so that >= 0 means satisfied).
struct InequalityMinimum {
  std::string family;
  long rows = 0;
  double min_value = 0;   ///< input units (length; edge family: length^3)
  long argmin = -1;       ///< triangle / vertex / edge index in the input mesh
  std::string where;      ///< element and its position, in words
  bool satisfied = true;  ///< min_value >= -tolerance
};

struct ClosePair {
  int a = 0, b = 0;       ///< triangles (dual nodes)
  double distance = 0;    ///< input units
  std::array<double, 3> position{0, 0, 0};
};

struct SpaceFrameResult {
  bool success = false;
  std::string status;
  /// Dual layer: point j = node j of dual_layout() (j < nf: the node of triangle j), input
  /// units; faces as in dual_layout() (`dual_face_vertex` gives the primal vertex of each).
  PolygonSoup dual;
  std::vector<int> dual_face_vertex;
  /// Struts (primal vertex, node id), as dual_layout().struts.
  std::vector<std::array<int, 2>> struts;
  /// Plane per primal vertex (input units): unit normal and offset h_i.
  std::vector<std::array<double, 3>> plane_normals;
  std::vector<double> plane_offsets;
  /// Per node: the representative node of its merged node (itself if not merged). Corner
  /// nodes are never merged; a boundary edge node closer than the merge threshold to its
  /// triangle's node takes that node's coordinates and class (it lies on the planes of both
  /// edge ends already).
  std::vector<int> node_class;
  std::vector<ClosePair> close_pairs;  ///< of the first solve
  double close_distance_used = 0;
  double merge_distance_used = 0;      ///< the merge threshold (input units), also with merge off
  int merged_nodes = 0;                ///< nodes merged into another's (triangle and boundary nodes)
  int merge_passes = 0;                ///< re-solves after merging
  int refused_merges = 0;              ///< close pairs of the last pass left apart (a face would collapse)
  std::vector<InequalityMinimum> inequalities;  ///< from the solver's variables
  vtpi::SolveResult solve;                   ///< first solve
  vtpi::SolveResult solve_merged;            ///< last re-solve after merging (iterations and times: all of them; 0 if none)
  int rounds = 0;                      ///< Ipopt solves in total (active-set rounds)
  long edge_rows_used = 0;             ///< edge rows in the last solve of the first frame
  int separation_rounds = 0;           ///< re-solves made to separate intersecting pairs
  long separation_rows = 0;            ///< separation rows in the last solve
  long separation_pairs_first = 0;     ///< inter-layer pairs after the first solve
  long separation_pairs_last = 0;      ///< inter-layer pairs after the last solve (0: separated)
  /// Non-simple dual faces + intersecting dual face pairs (the separation rounds' test) after
  /// the first and the last solve, and the dual faces given star-shape rows.
  long dual_defects_first = 0, dual_defects_last = 0;
  int star_faces = 0;
  std::vector<std::pair<std::string, double>> energies;
  double seconds_setup = 0;
  double normalization_scale = 1;
  /// Largest node move of the final projection onto the optimized planes (input units).
  double polish_max_move = 0;
  /// Largest violation of any constraint row after that projection (unit-box frame).
  double max_constraint_violation = 0;
  /// Ipopt stopped without certifying optimality, at an iterate satisfying every constraint
  /// (max violation <= the constraint tolerance); accepted, and said so in the report.
  bool accepted_without_optimality = false;
  int boundary_vertices = 0;
  int boundary_edge_nodes = 0, corner_nodes = 0;  ///< 0 with BoundaryMode::Open
};

/// Throws InputError for non-triangle input, offset <= 0 or a mesh with no interior vertex.
SpaceFrameResult build_space_frame(const PolyMesh& primal, const SpaceFrameOptions& options,
                                   Progress& progress);

/// The three Section 5.1 families recomputed from plain coordinates (independent of the solver):
/// `dual_points` has one node per triangle of `primal` (Open) or dual_layout(Closed).nodes()
/// nodes (Closed; the mode is told by the count); the face family uses the plane fitted to the
/// nodes of each vertex with >= 3 distinct nodes, oriented by the vertex normal. Closed adds the
/// boundary rows (docs/spaceframe.md): each boundary edge node in front of the plane of its
/// triangle, each corner node in front of the planes of the triangles of its two boundary edges
/// (vertex family), and the edge inequality of each boundary edge with its edge node on the
/// outer side (edge family).
std::vector<InequalityMinimum> evaluate_inequalities(const PolyMesh& primal,
                                                     const std::vector<Vec3>& dual_points,
                                                     double tolerance);

}  // namespace facet::spaceframe
