// Dual-layer space frames with planar faces (Chapter 5): build_space_frame() as its steps, the
// first solve with its separation rounds, the close nodes of Section 5.2, their merging and
// re-solve, the results in input units and the status (frame_steps.h lists the files).
#include <algorithm>
#include <cmath>
#include <numeric>

#include "facet/core/errors.h"
#include "facet/core/report.h"
#include "frame_steps.h"

namespace facet::spaceframe {

using namespace facet::vtpi;
using namespace facet::spaceframe::internal;

namespace {

void check_options(const PolyMesh& mesh, const SpaceFrameOptions& o) {
  if (mesh.n_faces() == 0) throw InputError("spaceframe: the mesh has no faces");
  if (!(o.offset > 0) || !std::isfinite(o.offset))
    throw InputError("spaceframe: --offset must be a positive number (input units)");
  for (double w : {o.weights.pos, o.weights.norm, o.weights.off, o.weights.fair, o.weights.smo})
    if (!(w >= 0) || !std::isfinite(w)) throw InputError("spaceframe: weights must be >= 0");
  if (!(o.weights.pos > 0)) throw InputError("spaceframe: the position weight must be > 0");
  if (o.clearance < 0 || o.merge_distance < 0 || o.merge_fraction < 0)
    throw InputError("spaceframe: --clearance, --merge-close and --merge-fraction must be >= 0");
}

/// Mean primal edge length in input units (the unit of the close and merge thresholds).
double input_mean_edge(const PolyMesh& mesh) {
  double mean_edge = 0;
  int ne = 0;
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    mean_edge += (mesh.point(mesh.to_vertex_handle(h)) - mesh.point(mesh.from_vertex_handle(h))).norm();
    ++ne;
  }
  return mean_edge / std::max(1, ne);
}

/// What one build carries from step to step: the problem's constants, and the current frame
/// (node classes, the problem with all rows, the polished solution).
struct Build {
  const PolyMesh& mesh;
  const SpaceFrameOptions& o;
  Progress& progress;
  Normalization norm;
  Geometry g;
  double H = 0, clearance = 0, tol = 0;
  SolverOptions so;
  std::vector<char> mask;  ///< edge rows present (lazy edge rounds)
  Separation sep;          ///< separation rows, kept across the re-solve after merging
  // The current frame.
  std::vector<int> cls;
  Assembled a;
  std::vector<double> x;
  double polish_move = 0;
  bool solved = false;
  std::vector<std::string> pair_examples;

  Build(const PolyMesh& m, const SpaceFrameOptions& options, Progress& p)
      : mesh(m), o(options), progress(p), norm(Normalization::of(m)),
        g(build_geometry(m, norm, options.boundary)) {}

  /// Solves with triangle classes `classes` (npts points) from `start` (classes `prev_cls`) or
  /// from the preferred positions, and makes the result the current frame.
  Separated solve(const std::vector<int>& classes, int npts, const std::vector<double>* start,
                  const std::vector<int>* prev_cls) {
    Separated s = solve_separated(mesh, g, classes, npts, o, H, clearance, start, prev_cls, so, tol,
                                  norm, g.layout.struts, mask, sep, progress);
    pair_examples = s.examples;
    solved = s.ok;
    x = s.x;
    polish_move = s.polish_move;
    cls = classes;
    a = std::move(s.solved.full);
    return s;
  }
};

/// Section 5.2: the close pairs of the first solution, and with merging on, the merged nodes
/// and the re-solve from the first solution; nodes that come closer than the threshold in that
/// re-solve are merged too and the frame re-solved again (up to `merge_passes` re-solves).
void close_and_merge(Build& b, SpaceFrameResult& res) {
  const double s = b.norm.scale;
  const double mean_edge = input_mean_edge(b.mesh);
  res.close_distance_used = b.o.close_distance > 0 ? b.o.close_distance : b.o.close_fraction * mean_edge;
  const Layout l0 = b.a.prob.layout;
  if (b.solved) res.close_pairs = find_close_pairs(b.g, l0, b.x, s, b.norm, res.close_distance_used);
  res.node_class.resize(b.g.nf + b.g.extra);
  std::iota(res.node_class.begin(), res.node_class.end(), 0);
  res.merge_distance_used = b.o.merge_distance > 0 ? b.o.merge_distance : b.o.merge_fraction * mean_edge;
  if (!b.solved || !b.o.merge || !(res.merge_distance_used > 0)) return;
  for (int pass = 0; pass < b.o.merge_passes && b.solved; ++pass) {
    const NodeClasses m = merge_classes(b.g, b.a.prob.layout, b.cls, b.x, s, res.merge_distance_used);
    // Pairs that cannot be merged (a dual face would collapse) stay apart and are named by the
    // distinct_nodes condition. (Local E_fair on them pulls the small face together instead:
    // on gdl_BoonieBraced its face then collapsed to a point.)
    res.refused_merges = static_cast<int>(m.refused.size());
    if (!m.changed) break;
    res.merged_nodes = m.merged;
    ++res.merge_passes;
    b.progress("merge", 0, std::to_string(res.merged_nodes) + " nodes merged, " +
                               std::to_string(m.refused.size()) + " close pairs kept apart; re-solving");
    const std::vector<double> x_prev = b.x;
    const std::vector<int> cls_prev = b.cls;
    const Separated next = b.solve(m.cls, m.npts, &x_prev, &cls_prev);
    const int it = res.solve_merged.iterations + next.solved.sr.iterations;
    const double t = res.solve_merged.seconds_total + next.solved.sr.seconds_total;
    const double tf = res.solve_merged.seconds_function + next.solved.sr.seconds_function;
    res.solve_merged = next.solved.sr;
    res.solve_merged.iterations = it, res.solve_merged.seconds_total = t;
    res.solve_merged.seconds_function = tf, res.solve_merged.seconds_optimizer = t - tf;
    res.rounds += next.solved.rounds;
    res.separation_rounds += next.separation_rounds;
    res.separation_pairs_last = next.pairs_last;
    res.dual_defects_last = next.dual_defects_last;
    res.accepted_without_optimality = b.solved && !next.solved.sr.success;
    std::copy(m.rep.begin(), m.rep.end(), res.node_class.begin());
  }
}

/// The frame in input units: dual layer, planes, struts, the families' minima and energies.
void fill_results(const Build& b, SpaceFrameResult& res) {
  const double s = b.norm.scale;
  const Layout& l = b.a.prob.layout;
  res.separation_rows = static_cast<long>(b.sep.rows());
  res.star_faces = static_cast<int>(b.sep.star.size());
  res.polish_max_move = b.polish_move * s;
  res.dual = dual_layer(b.g, b.cls, l, b.x, b.norm);
  for (int i = 0; i < b.g.nv; ++i) {
    Vec3 n = vec(b.x.data() + l.normal(i));
    res.plane_normals.push_back(arr(n));
    res.plane_offsets.push_back(b.x[l.offset(i)] * s);
  }
  if (b.solved && b.o.merge && res.merge_distance_used > 0)
    res.merged_nodes += snap_boundary_edge_nodes(b.g, res.merge_distance_used, res);
  res.struts = b.g.layout.struts;
  res.inequalities = solver_minima(b.a, b.g, b.x, s, b.norm, b.tol);
  res.max_constraint_violation = b.a.prob.max_violation(b.x.data());
}

}  // namespace

SpaceFrameResult build_space_frame(const PolyMesh& mesh, const SpaceFrameOptions& o, Progress& progress) {
  Stopwatch setup_clock;
  check_options(mesh, o);
  SpaceFrameResult res;
  Build b(mesh, o, progress);
  const Geometry& g = b.g;
  const double s = b.norm.scale;
  res.normalization_scale = s;
  if (g.dual_faces.empty())
    throw InputError("spaceframe: the mesh has no interior vertex, so the dual layer has no face");
  res.boundary_vertices = g.boundary_vertices;
  res.boundary_edge_nodes = static_cast<int>(g.layout.edge_nodes.size());
  res.corner_nodes = static_cast<int>(g.layout.corner_nodes.size());
  res.dual_face_vertex = g.dual_face_vertex;
  b.H = o.offset / s;
  b.clearance = o.clearance / s;
  b.tol = std::max(o.solver.constraint_tolerance, 1e-13);
  b.so = with_defaults(o.solver);
  b.mask.assign(g.edges.size(), o.edge_active_set ? 0 : 1);

  std::vector<int> cls(g.nf);
  std::iota(cls.begin(), cls.end(), 0);
  res.seconds_setup = setup_clock.seconds();
  progress("optimize", 0, "dual layer: " + std::to_string(g.nf) + " nodes, " +
                              std::to_string(g.nv) + " planes");
  const Separated first = b.solve(cls, g.nf, nullptr, nullptr);
  res.solve = first.solved.sr;
  res.rounds = first.solved.rounds;
  res.edge_rows_used = first.solved.edge_rows_used;
  res.separation_rounds = first.separation_rounds;
  res.separation_pairs_first = first.pairs_first;
  res.separation_pairs_last = first.pairs_last;
  res.dual_defects_first = first.dual_defects_first;
  res.dual_defects_last = first.dual_defects_last;
  res.accepted_without_optimality = b.solved && !res.solve.success;

  close_and_merge(b, res);
  fill_results(b, res);
  const SolveResult& last = res.solve_merged.iterations > 0 || res.merged_nodes > 0 ? res.solve_merged : res.solve;
  res.energies = last.term_values;
  if (!b.solved) {
    res.status = "Ipopt: " + last.status + "; worst constraint: " + worst_row(b.a, g, b.x, b.norm);
    return res;
  }
  res.status = judge_frame(res, g, o, b.norm, b.pair_examples);
  if (!res.status.empty()) return res;
  res.success = true;
  res.status = "ok";
  return res;
}

}  // namespace facet::spaceframe
