#pragma once
// Private to facet_spaceframe: the steps of build_space_frame() (Chapter 5), one file each:
//   dual_layout.cpp   the layers' combinatorics and the primal layer in the unit-box frame
//   assemble.cpp      the VTPI problem with the Section 5.1 inter-layer constraints, offset H
//   solve_rounds.cpp  the lazy edge rounds, the warm start, the projection onto the planes
//   separation.cpp    the outer loop on the exact intersection test (separation rows)
//   merge.cpp         close valence-3 nodes and their merging (Section 5.2)
//   diagnostics.cpp   the families' minima, the worst row and the status, in words
#include <array>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "facet/core/geometry.h"
#include "facet/spaceframe/detail/interlayer.h"
#include "facet/spaceframe/layer_intersections.h"
#include "facet/spaceframe/spaceframe.h"
#include "facet/vtpi/engine.h"

namespace facet::spaceframe::internal {

std::string fmt_point(const Vec3& p);

/// The primal layer in the unit-box frame and its combinatorics.
struct Geometry {
  int nv = 0, nf = 0;
  std::vector<Vec3> p;                   ///< vertices
  std::vector<std::array<int, 3>> tri;   ///< triangle corners
  std::vector<Vec3> m, c;                ///< triangle unit normals and centroids
  std::vector<Vec3> vn;                  ///< area-weighted vertex normals
  struct Edge {
    int id, a, b, left, right;           ///< a -> b is a halfedge of `left`
    bool boundary;                       ///< `right` is the boundary edge node (a node id >= nf)
  };
  /// Interior edges, then (BoundaryMode::Closed) the boundary edges, `right` = their edge node.
  std::vector<Edge> edges;
  std::vector<std::vector<int>> ring;    ///< primal 1-rings
  DualLayout layout;                     ///< node ids, dual faces, struts
  std::vector<std::vector<int>> dual_faces;  ///< = layout.faces
  std::vector<int> dual_face_vertex;         ///< = layout.face_vertex
  int extra = 0;                         ///< boundary edge and corner nodes (ids nf .. nf+extra-1)
  int boundary_vertices = 0, interior_vertices = 0;
  double mean_edge = 1;                  ///< mean edge length (unit frame)
  /// Engine point of node id j when the triangle nodes use `cls` (npts points): extra nodes
  /// follow the triangle classes and are never merged.
  int point_of(const std::vector<int>& cls, int npts, int j) const {
    return j < nf ? cls[j] : npts + (j - nf);
  }
  /// The planes (primal vertices) node id j lies on.
  std::vector<int> planes_of(int j) const {
    if (j < nf) return {tri[j][0], tri[j][1], tri[j][2]};
    if (j < nf + static_cast<int>(layout.edge_nodes.size()))
      return {layout.edge_nodes[j - nf][0], layout.edge_nodes[j - nf][1]};
    return {layout.corner_nodes[j - layout.corner_id(0)]};
  }
};

Geometry build_geometry(const PolyMesh& mesh, const Normalization& norm, BoundaryMode mode);

/// Blocks of one assembled problem (kept for the evaluation of the solution).
struct Assembled {
  vtpi::Problem prob;
  std::shared_ptr<VertexIntersectionConstraints> vertex;
  std::shared_ptr<FaceIntersectionConstraints> face;
  std::shared_ptr<EdgeIntersectionConstraints> edge;
  std::shared_ptr<PlaneSideConstraints> separation;     ///< outer-loop rows (may be null)
  std::shared_ptr<VertexIntersectionConstraints> front;  ///< outer-loop rows (may be null)
  std::shared_ptr<const vtpi::ConstraintBlock> star;     ///< star-shape rows (may be null)
  std::vector<int> edge_ids;                ///< input edge index per edge row
  /// Per vertex-family row: {node id, triangle whose plane the node is in front of}.
  std::vector<std::array<int, 2>> vertex_rows;
  /// Per constraint row (in the problem's row order): {block, key, key}, the same for the same
  /// row in another assembly with the same node classes (to carry multipliers over).
  std::vector<std::array<long long, 3>> row_keys;
  std::vector<std::string> block_names;
};

/// Separation rows added by the outer loop on the exact intersection test, in terms of
/// node ids and triangles (so that they survive merging): a node or a primal vertex on one side of a dual
/// plane, and a node inside the prism of its extruded triangle (Section 5.1 suggests these:
/// "to enforce dual vertices to remain within the prisms of their extruded base triangles").
struct Separation {
  struct Side {
    int plane = 0;      ///< primal vertex k (its dual plane)
    int node = -1;      ///< node id j (dual_layout()), or -1 for the primal vertex `vertex`
    int vertex = -1;
    double sign = -1;
    bool operator<(const Side& o) const {
      return std::tie(plane, node, vertex, sign) < std::tie(o.plane, o.node, o.vertex, o.sign);
    }
  };
  std::set<Side> side;
  std::set<int> prism;  ///< triangles whose node stays inside the triangle's prism (3 rows each)
  /// Dual faces (index into Geometry::dual_faces) with star-shape rows, and their margin (a
  /// fraction of each row's value at the preferred positions).
  std::map<int, double> star;
  /// Dual nodes (node ids) with a local E_fair weight (the repair of intersecting dual faces).
  std::map<int, double> fair;
  std::size_t rows() const { return side.size() + 3 * prism.size(); }
};

/// `cls[j]`: point index of triangle j's node (0 .. npts-1); the g.extra boundary nodes follow
/// as points npts .. npts+extra-1. `start`: previous solution of a problem with the same planes
/// and `prev_cls` triangle classes, or null.
Assembled assemble(const Geometry& g, const std::vector<int>& cls, int npts,
                   const SpaceFrameOptions& o, double H, double clearance,
                   const std::vector<double>* start, const std::vector<int>* prev_cls,
                   const std::vector<char>* edge_mask = nullptr, const Separation* sep = nullptr);

/// The user's solver options with the space frame's Ipopt defaults.
vtpi::SolverOptions with_defaults(const vtpi::SolverOptions& s);

/// Ipopt's optimum, or an iterate where it stopped without its optimality certificate (e.g. a
/// failed restoration phase close to the optimum) that satisfies every constraint: still a
/// valid frame, the verification decides, and the report keeps Ipopt's status.
inline bool usable(const vtpi::SolveResult& sr, double tol) {
  return sr.success || sr.max_violation <= tol;
}

/// Ipopt warm start between the solves of one node classing (lazy edge rounds, separation
/// re-solves): the start point is the last solution (assemble's `start`), and the multipliers
/// of the rows present before are carried over by row key; new rows start at 0 (Ipopt pushes
/// them off the bound by warm_start_mult_bound_push).
struct Warm {
  std::map<std::array<long long, 3>, double> lambda;
  vtpi::SolverOptions options(const vtpi::SolverOptions& so, const Assembled& a) const;
  void keep(const Assembled& a, const vtpi::SolveResult& sr, double tol);
};

/// Solves with the edge inequalities added lazily (an active-set outer loop): first without
/// them, then with the rows that are violated or nearly active at the last solution, until the
/// solution satisfies every row. A solution of the relaxed problem that satisfies all rows solves
/// the full problem, so the result is the same as with all rows, in far fewer Ipopt iterations
/// where most rows are inactive. Returns the problem with all rows (for evaluation).
struct Solved {
  Assembled full;
  vtpi::SolveResult sr;
  int rounds = 0;
  long edge_rows_used = 0;
};

/// `mask` (one flag per interior edge: row present) persists between calls, so re-solves keep
/// the rows found active before.
Solved solve_lazily(const Geometry& g, const std::vector<int>& cls, int npts,
                    const SpaceFrameOptions& o, double H, double clearance,
                    const std::vector<double>* start, const std::vector<int>* prev_cls,
                    const vtpi::SolverOptions& so, Progress& progress, std::vector<char>& mask,
                    const Separation* sep, Warm* warm);

/// Moves every node onto its optimized planes exactly (least-norm correction x + N^+ (b - N x),
/// the TPI point for three planes in general position). The solver leaves a residual at its
/// constraint tolerance (~1e-10); this takes the planarity to rounding level. Returns the
/// largest move (unit frame).
double polish(const Geometry& g, const std::vector<int>& cls, const vtpi::Layout& l,
              std::vector<double>& x);

/// The dual layer in input units: point j = node id j (dual_layout()), its faces.
PolygonSoup dual_layer(const Geometry& g, const std::vector<int>& cls, const vtpi::Layout& l,
                       const std::vector<double>& x, const Normalization& norm);

/// Separation rows for the pairs the exact test found at x (unit frame): a strut through a dual
/// face gets its node and its primal end on the side of the face's plane where the primal end
/// is; a dual face through a primal triangle gets the triangle's corners behind the face's
/// plane; a strut through a primal triangle gets its node inside the prism of its own triangle
/// (whose walls separate it from the neighbouring triangles). Returns the number of rows added.
std::size_t add_separation(const Geometry& g, const vtpi::Layout& l, const std::vector<double>& x,
                           const LayerIntersections& li,
                           const std::vector<std::array<int, 2>>& struts, Separation& sep);

/// The repair of the dual faces the test found not simple or intersecting another (both of a
/// pair): star-shape rows on the non-simple ones (new faces get `star_margin`, faces that had
/// rows `star_margin_step` more) and local E_fair on the nodes of all of them (`repair_fairing`,
/// times `repair_growth` for nodes that had it). Returns the faces repaired.
std::size_t add_dual_repair(const Geometry& g, const LayerIntersections& li, const SpaceFrameOptions& o,
                            Separation& sep);

/// The outer loop on the exact intersection test: solve (edge rows lazily), project,
/// test the layers with CGAL's exact predicates, add separation rows for the intersecting pairs
/// and re-solve from the last solution, until no pair is left, no row can be added, or
/// `separation_rounds` re-solves were made. `x` receives the polished solution.
struct Separated {
  Solved solved;
  std::vector<double> x;           ///< polished
  double polish_move = 0;          ///< unit frame
  int separation_rounds = 0;       ///< re-solves made for separation
  long pairs_first = 0;            ///< inter-layer pairs after the first solve
  long pairs_last = 0;             ///< after the last solve
  long dual_defects_first = 0;     ///< non-simple dual faces + dual face pairs, first solve
  long dual_defects_last = 0;      ///< after the last solve
  std::vector<std::string> examples;  ///< of the pairs left after the last solve
  bool ok = false;                 ///< the last solve is usable
};

Separated solve_separated(const PolyMesh& mesh, const Geometry& g, const std::vector<int>& cls,
                          int npts, const SpaceFrameOptions& o, double H, double clearance,
                          const std::vector<double>* start, const std::vector<int>* prev_cls,
                          const vtpi::SolverOptions& so, double tol, const Normalization& norm,
                          const std::vector<std::array<int, 2>>& struts, std::vector<char>& mask,
                          Separation& sep, Progress& progress);

/// Close valence-3 nodes (Section 5.2): the triangle nodes adjacent across an interior edge
/// closer than `threshold` (input units) at x (layout l, unit frame; scale s).
std::vector<ClosePair> find_close_pairs(const Geometry& g, const vtpi::Layout& l,
                                        const std::vector<double>& x, double s,
                                        const Normalization& norm, double threshold);

/// Section 5.2's merging: the triangle nodes joined by interior dual edges shorter than
/// `threshold` (input units) at x, as classes (union-find, the smallest id representing).
/// `rep[j]`: the representative of node j, `cls[j]`: its class index (0 .. npts-1).
struct NodeClasses {
  std::vector<int> rep, cls;
  int npts = 0;
  int merged = 0;  ///< nodes represented by another
  bool changed = false;  ///< some classes were merged (rep, cls and npts filled)
  /// Close pairs (node ids) left apart: merging them would leave a dual face < 3 nodes.
  std::vector<std::array<int, 2>> refused;
};
/// Empty `rep` (changed false) when no classes were merged.
/// `cls`: the current classes of the triangle nodes (x in layout l); nodes already one point
/// stay together, so the classes only grow. Pairs are merged shortest first, and none whose
/// merging would leave a dual face fewer than 3 distinct nodes (such a face is no panel).
NodeClasses merge_classes(const Geometry& g, const vtpi::Layout& l, const std::vector<int>& cls,
                          const std::vector<double>& x, double s, double threshold);

/// Section 5.2's merging for the boundary edge nodes: a boundary edge node closer than
/// `threshold` to the node of its triangle becomes that node (same coordinates, node_class the
/// triangle's representative). It stays on its planes: the triangle's node lies on the planes
/// of all three corners, the edge's two ends among them. Then a corner node closer than
/// `threshold` to one of its edge nodes becomes that node (which lies on the corner's plane).
/// Returns the number snapped.
int snap_boundary_edge_nodes(const Geometry& g, double threshold, SpaceFrameResult& res);

/// Minimum of each Section 5.1 family at x (solver variables), in input units.
std::vector<InequalityMinimum> solver_minima(const Assembled& a, const Geometry& g,
                                             const std::vector<double>& x, double scale,
                                             const Normalization& norm, double tol);

/// The most violated constraint row at x, in words.
std::string worst_row(const Assembled& a, const Geometry& g, const std::vector<double>& x,
                      const Normalization& norm);

/// The first failed condition of a usable solve, in words (inequalities, separation, planarity
/// of the dual faces from the output coordinates), or "" when the frame is accepted.
std::string judge_frame(const SpaceFrameResult& res, const Geometry& g, const SpaceFrameOptions& o,
                        const Normalization& norm, const std::vector<std::string>& pair_examples);

}  // namespace facet::spaceframe::internal
