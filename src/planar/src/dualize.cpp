#include "facet/planar/dualize.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "facet/core/geometry.h"
#include "facet/vtpi/report_json.h"
#include "facet/core/errors.h"
#include "facet/core/report.h"
#include "facet/core/self_intersections.h"
#include "facet/planar/planarize.h"
#include "facet/vtpi/terms.h"
#include "facet/planar/dualize_star.h"

namespace facet::planar {

using namespace facet::vtpi;


namespace {

/// The combinatorics of the dual: points, their planes, and the dual faces.
struct DualStructure {
  std::vector<Vec3> preferred;                  ///< per point, unit-box frame
  std::vector<std::vector<int>> planes_of;      ///< per point: the input vertices (planes)
  std::vector<std::vector<int>> faces;          ///< per input vertex: cycle of point ids
  std::size_t face_points = 0, edge_points = 0, corner_points = 0;
};

DualStructure build_structure(const PolyMesh& mesh, const std::vector<Vec3>& p) {
  DualStructure d;
  const int nf = static_cast<int>(mesh.n_faces());
  for (auto f : mesh.faces()) {
    Vec3 c = Vec3::Zero();
    std::vector<int> ids;
    for (auto v : mesh.fv_range(f)) c += p[v.idx()], ids.push_back(v.idx());
    d.preferred.push_back(c / static_cast<double>(ids.size()));
    d.planes_of.push_back(ids);
  }
  d.face_points = nf;
  std::map<int, int> edge_point;  // boundary edge -> point id
  for (auto e : mesh.edges()) {
    if (!mesh.is_boundary(e)) continue;
    auto h = mesh.halfedge_handle(e, 0);
    const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
    edge_point[e.idx()] = static_cast<int>(d.preferred.size());
    d.preferred.push_back(0.5 * (p[a] + p[b]));
    d.planes_of.push_back({a, b});
  }
  d.edge_points = edge_point.size();
  d.faces.resize(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    auto& cyc = d.faces[v.idx()];
    if (!mesh.is_boundary(v)) {
      for (auto h : mesh.voh_ccw_range(v)) cyc.push_back(mesh.face_handle(h).idx());
      continue;
    }
    const auto h0 = mesh.halfedge_handle(v);
    if (!mesh.is_boundary(h0))
      throw TopologyError("dualize: boundary vertex " + std::to_string(v.idx()) +
                          " has no boundary outgoing halfedge");
    // CCW from the edge after the hole: [e(h1), faces..., e(h0), corner].
    auto h = mesh.ccw_rotated_halfedge_handle(h0);
    cyc.push_back(edge_point.at(mesh.edge_handle(h).idx()));
    while (h != h0) {
      if (!mesh.face_handle(h).is_valid())
        throw TopologyError("dualize: vertex " + std::to_string(v.idx()) +
                            " is non-manifold (several boundary gaps)");
      cyc.push_back(mesh.face_handle(h).idx());
      h = mesh.ccw_rotated_halfedge_handle(h);
    }
    cyc.push_back(edge_point.at(mesh.edge_handle(h0).idx()));
    cyc.push_back(static_cast<int>(d.preferred.size()));
    d.preferred.push_back(p[v.idx()]);
    d.planes_of.push_back({v.idx()});
    ++d.corner_points;
  }
  return d;
}

/// Closest point to `q` on the intersection of the planes n_i^T x = b_i (least-norm correction;
/// used for 1 and 2 planes), or the least-squares solution for >= 3 planes. Returns
/// sigma_min / sigma_max of N (for >= 3 planes) through `ratio`.
Vec3 tpi_point(const std::vector<Vec3>& n, const std::vector<double>& b, const Vec3& q,
               double& ratio) {
  const int k = static_cast<int>(n.size());
  Eigen::MatrixXd N(k, 3);
  Eigen::VectorXd B(k);
  for (int i = 0; i < k; ++i) N.row(i) = n[i].transpose(), B[i] = b[i];
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(N, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& s = svd.singularValues();
  if (k >= 3) {
    ratio = s[0] > 0 ? s[2] / s[0] : 0.0;
    return svd.solve(B);
  }
  ratio = 1;
  // x = q + N^+ (b - N q): the point of the intersection closest to q.
  return q + svd.solve(B - N * q);
}

/// E_norm with a weight per plane, sum_i w_i |n_i - nhat_i|^2: the repair's local E_norm.
class WeightedNormalTerm : public EnergyTerm {
 public:
  WeightedNormalTerm(Layout layout, std::vector<std::array<double, 3>> preferred,
                     std::vector<double> weights)
      : l_(layout), pref_(std::move(preferred)), w_(std::move(weights)) {}
  std::string name() const override { return "normal"; }
  double value(const double* x) const override {
    double e = 0;
    for (int i = 0; i < l_.planes; ++i)
      for (int k = 0; k < 3; ++k) e += w_[i] * sq(x[l_.normal(i) + k] - pref_[i][k]);
    return e;
  }
  void add_gradient(const double* x, double factor, double* grad) const override {
    for (int i = 0; i < l_.planes; ++i)
      for (int k = 0; k < 3; ++k)
        grad[l_.normal(i) + k] += 2.0 * factor * w_[i] * (x[l_.normal(i) + k] - pref_[i][k]);
  }
  void hessian_pattern(std::vector<Entry>& out) const override {
    for (int i = 0; i < l_.planes; ++i)
      for (int k = 0; k < 3; ++k) out.push_back({l_.normal(i) + k, l_.normal(i) + k});
  }
  void hessian_values(const double*, double factor, double* v) const override {
    for (int i = 0; i < l_.planes; ++i)
      for (int k = 0; k < 3; ++k) *v++ = 2.0 * factor * w_[i];
  }

 private:
  static double sq(double v) { return v * v; }
  Layout l_;
  std::vector<std::array<double, 3>> pref_;
  std::vector<double> w_;
};

/// The weights of one VTPI solve: the user's global E_fair / E_norm weights plus the repair's
/// local additions (empty: none), per point / per plane.
struct SolveWeights {
  double w_fair = 0, w_norm = 0;
  std::vector<double> local_fair, local_norm;
};

/// Everything the VTPI solves of one dualize() call share (unit-box frame).
struct VtpiSetup {
  const PolyMesh& mesh;
  const DualizeOptions& o;
  const DualStructure& d;
  const std::vector<Vec3>& p;   ///< input vertices
  const std::vector<Vec3>& vn;  ///< area-weighted input vertex normals
  double scale = 1;             ///< normalization scale (input units per unit)
  Layout l;
  std::vector<std::array<int, 2>> dual_edges;  ///< consecutive points of the dual faces, once
};

void add_fairness(Problem& prob, const VtpiSetup& s, const SolveWeights& w) {
  std::vector<std::vector<int>> nb(s.l.points);
  for (const auto& [a, b] : s.dual_edges) nb[a].push_back(b), nb[b].push_back(a);
  if (w.local_fair.empty()) {
    if (w.w_fair != 0) prob.add_term(make_fairness_term(s.l, nb), w.w_fair);
    return;
  }
  // Same rows as make_fairness_term, each with its own weight (E_fair raised locally).
  std::vector<PointLeastSquares::Row> rows;
  for (int j = 0; j < s.l.points; ++j) {
    const double wj = w.w_fair + w.local_fair[j];
    if (nb[j].empty() || wj == 0) continue;
    PointLeastSquares::Row r;
    r.coeffs.push_back({j, 1.0});
    for (int k : nb[j]) r.coeffs.push_back({k, -1.0 / static_cast<double>(nb[j].size())});
    r.weight = wj;
    rows.push_back(std::move(r));
  }
  if (!rows.empty())
    prob.add_term(std::make_shared<PointLeastSquares>("fairness", s.l, std::move(rows)), 1.0);
}

/// The Eq. 3.4/3.5 problem: C_int, C_norm and the Section 3.2 energies; `start` (if not null)
/// replaces the default start (preferred positions, input normals, preferred offsets).
Problem build_problem(const VtpiSetup& s, const SolveWeights& w, const std::vector<double>* start) {
  const Layout& l = s.l;
  const DualizeOptions& o = s.o;
  const int np = l.points, nv = l.planes;
  Problem prob;
  prob.allocate(l);
  std::vector<Incidence> inc;
  for (int j = 0; j < np; ++j) {
    for (int k = 0; k < 3; ++k) prob.start[l.point(j) + k] = s.d.preferred[j][k];
    for (int i : s.d.planes_of[j]) inc.push_back({i, j});
  }
  std::vector<std::array<double, 3>> anchors(nv), normals(nv);
  for (int i = 0; i < nv; ++i) {
    anchors[i] = arr(s.p[i]);
    normals[i] = arr(s.vn[i]);
    for (int k = 0; k < 3; ++k) prob.start[l.normal(i) + k] = s.vn[i][k];
    prob.start[l.offset(i)] = o.offset / s.scale;
  }
  if (start) prob.start = *start;
  prob.add_constraint(std::make_shared<IntersectionConstraints>(l, std::move(inc), anchors));
  prob.add_constraint(std::make_shared<UnitNormalConstraints>(l));
  std::vector<std::array<double, 3>> pref(np);
  for (int j = 0; j < np; ++j) pref[j] = arr(s.d.preferred[j]);
  prob.add_term(make_position_term(l, pref), o.weights.pos);
  if (!w.local_norm.empty()) {
    std::vector<double> wn(nv);
    for (int i = 0; i < nv; ++i) wn[i] = w.w_norm + w.local_norm[i];
    prob.add_term(std::make_shared<WeightedNormalTerm>(l, normals, std::move(wn)), 1.0);
  } else if (w.w_norm != 0) {
    prob.add_term(std::make_shared<NormalTerm>(l, normals), w.w_norm);
  }
  if (o.weights.off != 0)
    prob.add_term(std::make_shared<OffsetTerm>(l, std::vector<double>(nv, o.offset / s.scale)), o.weights.off);
  add_fairness(prob, s, w);
  if (o.weights.smo != 0) {
    std::vector<std::vector<int>> nb(nv);
    for (auto v : s.mesh.vertices())
      for (auto u : s.mesh.vv_range(v)) nb[v.idx()].push_back(u.idx());
    prob.add_term(std::make_shared<SmoothnessTerm>(l, nb), o.weights.smo);
  }
  if (o.weights.vec != 0) {
    std::vector<std::array<double, 3>> dhat;
    for (const auto& [a, b] : s.dual_edges) dhat.push_back(arr(s.d.preferred[a] - s.d.preferred[b]));
    prob.add_term(make_edge_vector_term(l, s.dual_edges, dhat), o.weights.vec);
  }
  if (o.weights.len != 0) {
    std::vector<EdgeLengthTerm::Pair> pairs;
    double mean = 0;
    for (const auto& [a, b] : s.dual_edges) {
      pairs.push_back({a, b, (s.d.preferred[a] - s.d.preferred[b]).squaredNorm()});
      mean += pairs.back().preferred;
    }
    mean /= static_cast<double>(std::max<std::size_t>(1, pairs.size()));
    prob.add_term(std::make_shared<EdgeLengthTerm>(l, std::move(pairs)),
                  o.weights.len * (mean > 0 ? 1.0 / (4.0 * mean) : 1.0));
  }
  return prob;
}

/// The output mesh (input units) of the dual points `x` (unit-box frame).
PolyMesh output_mesh(const DualStructure& d, const std::vector<Vec3>& x, const Normalization& norm) {
  PolygonSoup soup;
  for (const auto& q : x) soup.points.push_back(norm.from_unit(q));
  soup.faces = d.faces;
  return build_polymesh(soup, "dual mesh");
}

std::vector<Vec3> points_of(const SolveResult& sr, const Layout& l) {
  std::vector<Vec3> x(l.points);
  for (int j = 0; j < l.points; ++j) x[j] = vec(sr.x.data() + l.point(j));
  return x;
}

/// Offending dual faces (= input vertices) of a fabrication report: the non-simple faces and
/// both faces of every intersecting pair.
std::vector<int> offending_faces(const FabricationReport& f) {
  std::set<int> out;
  for (const auto& c : f.conditions)
    if (c.name == "simple_faces" || c.name == "no_self_intersections")
      for (long id : c.elements) out.insert(static_cast<int>(id));
  return {out.begin(), out.end()};
}

/// verify_dual() listing every failing element: the repair region must hold all offending faces,
/// not the first 100 the report lists (anchor.off: 130 bow-ties, 365 pairs).
constexpr std::size_t kListAll = std::numeric_limits<std::size_t>::max() / 4;

long defect_count(const FabricationReport& f) {
  long n = 0;
  for (const auto& c : f.conditions)
    if (c.name == "simple_faces" || c.name == "no_self_intersections") n += c.count;
  return n;
}

long condition_count(const FabricationReport& f, const std::string& name) {
  for (const auto& c : f.conditions)
    if (c.name == name) return c.count;
  return -1;
}

}  // namespace

namespace {

/// Ipopt iterations without progress after which a solve with a retry after it stops
/// (SolverOptions::ipopt_stall_window).
constexpr int kIpoptStallWindow = 50;

/// The VTPI solve with its regularized retries (Section 3.4's problem is ill-conditioned where
/// tangent planes are nearly parallel), accumulating iterations and times into `res`.
void solve_with_retries(const VtpiSetup& s, const SolverOptions& solver, DualizeResult& res,
                        Progress& progress, Stopwatch& setup_clock) {
  const DualizeOptions& o = s.o;
  auto run = [&](double w_fair, double w_norm, bool retry_follows) {
    SolveWeights w;
    w.w_fair = w_fair, w.w_norm = w_norm;
    Problem prob = build_problem(s, w, nullptr);
    res.seconds_setup += setup_clock.seconds();
    setup_clock.restart();
    // An Ipopt solve that has a retry after it stops where it stalls (kIpoptStallWindow).
    SolverOptions so = solver;
    if (retry_follows && so.ipopt_stall_window == 0) so.ipopt_stall_window = kIpoptStallWindow;
    res.solve = solve(prob, so, progress);
    setup_clock.restart();  // a retry's setup must not count this solve
    ++res.solves;
    res.iterations += res.solve.iterations;
    res.seconds_optimizer += res.solve.seconds_optimizer;
    res.seconds_function += res.solve.seconds_function;
    res.energies = res.solve.term_values;
  };
  res.w_fair_used = o.weights.fair, res.w_norm_used = o.weights.norm;
  const bool fairing_retry = o.retry_fairing > o.weights.fair, normals_retry = o.retry_normals > o.weights.norm;
  run(o.weights.fair, o.weights.norm, fairing_retry || normals_retry);
  // Caps (time, iterations) are the user's; anything else gets up to two regularized retries
  // from the start: a little fairing, then (if that fails too) a little E_norm. Pure E_pos
  // duals are ill-conditioned where tangent planes are nearly parallel or meet at sharp
  // features; whether Ipopt gets through depends even on rounding (couplingdown.off fails
  // both times with one BLAS thread and is solved with w_norm 0.01).
  auto capped = [&] {
    return res.solve.status.find("time") != std::string::npos ||
           res.solve.status.find("maximum") != std::string::npos;
  };
  auto retry = [&](double w_fair, double w_norm, const std::string& what, bool retry_follows) {
    if (res.first_failure.empty()) res.first_failure = res.solve.status;
    progress("optimize", -1, "Ipopt: " + res.solve.status + "; retrying with " + what);
    res.w_fair_used = w_fair, res.w_norm_used = w_norm;
    run(w_fair, w_norm, retry_follows);
  };
  if (!res.solve.success && !capped() && fairing_retry)
    retry(o.retry_fairing, o.weights.norm, "w_fair " + std::to_string(o.retry_fairing), normals_retry);
  if (!res.solve.success && !capped() && normals_retry)
    retry(o.weights.fair, o.retry_normals, "w_norm " + std::to_string(o.retry_normals), false);
}

/// Star-shape rows (detail::StarFaceConstraints) for the dual faces `faces`: centre the input
/// vertex, direction its normal, lower bound `margin` times the face's mean fan-triangle value at
/// the preferred positions (the mean of the positive values; of the magnitudes if none is
/// positive). A per-face bound, not per row: at a sharp crease a fan triangle of the preferred
/// positions can be flat or negative, and a zero bound lets the solve collapse that dual edge
/// (coincident corners: anchor.off, 51 of the 61 repaired faces still not simple at margin 0).
/// Rows touching a boundary corner point (which sits at the vertex) are left out.
std::shared_ptr<detail::StarFaceConstraints> star_rows(const VtpiSetup& s, const std::vector<char>& faces,
                                                       double margin, std::vector<std::pair<int, int>>& keys) {
  keys.clear();
  std::vector<detail::StarFaceConstraints::Row> rows;
  const int first_corner = static_cast<int>(s.d.face_points + s.d.edge_points);
  for (int i = 0; i < s.l.planes; ++i) {
    if (!faces[i]) continue;
    const auto& cyc = s.d.faces[i];
    const std::size_t first = rows.size();
    double positive = 0, magnitude = 0;
    int n_positive = 0;
    for (std::size_t k = 0; k < cyc.size(); ++k) {
      detail::StarFaceConstraints::Row r;
      r.a = cyc[k], r.b = cyc[(k + 1) % cyc.size()];
      if (r.a >= first_corner || r.b >= first_corner) continue;
      r.centre = arr(s.p[i]);
      r.direction = arr(s.vn[i]);
      const Vec3 pa = s.d.preferred[r.a] - s.p[i], pb = s.d.preferred[r.b] - s.p[i];
      const double g = s.vn[i].dot(pa.cross(pb));
      if (g > 0) positive += g, ++n_positive;
      magnitude += std::abs(g);
      rows.push_back(r);
      keys.push_back({r.a, r.b});
    }
    const std::size_t n = rows.size() - first;
    if (n == 0) continue;
    const double scale = n_positive > 0 ? positive / n_positive : magnitude / static_cast<double>(n);
    for (std::size_t r = first; r < rows.size(); ++r) rows[r].lower = margin * scale;
  }
  return std::make_shared<detail::StarFaceConstraints>(s.l, std::move(rows));
}

/// Dual faces within `rings` rings (in the input mesh) of the faces `seeds`.
std::vector<int> ring_region(const PolyMesh& mesh, const std::vector<int>& seeds, int rings) {
  std::vector<char> in(mesh.n_vertices(), 0);
  std::vector<int> front = seeds, region = seeds;
  for (int v : seeds) in[v] = 1;
  for (int r = 0; r < rings; ++r) {
    std::vector<int> next;
    for (int v : front)
      for (auto u : mesh.vv_range(PolyMesh::VertexHandle(v)))
        if (!in[u.idx()]) in[u.idx()] = 1, next.push_back(u.idx()), region.push_back(u.idx());
    front = std::move(next);
  }
  return region;
}

/// The repair rounds (see DualizeOptions::repair_rounds): local E_fair / E_norm raised around
/// the offending faces, re-solved from the current iterate; the best iterate is kept in `res`.
void repair_self_intersections(const VtpiSetup& s, const SolverOptions& solver,
                               const Normalization& norm, DualizeResult& res, Progress& progress,
                               Stopwatch& setup_clock) {
  const DualizeOptions& o = s.o;
  SolveWeights w;
  w.w_fair = res.w_fair_used, w.w_norm = res.w_norm_used;
  w.local_fair.assign(s.l.points, 0.0);
  w.local_norm.assign(s.l.planes, 0.0);
  std::vector<char> raised(s.l.planes, 0);  // faces in the repair region (cumulative)
  SolveResult current = res.solve;
  // The defects of the iterate the next round starts from (the last re-solve's, kept or not):
  // the region grows by them, else a round that moved the defects elsewhere is re-solved with
  // the same region (bob.ply: 1 bow-tie / 0 pairs kept, then 2 / 6 in every later round).
  FabricationReport current_fab = res.fabrication;
  std::map<std::pair<int, int>, double> star_lambda;  // of the last re-solve, by (x_a, x_b)
  double factor = 1;
  for (int round = 1; round <= o.repair_rounds; ++round, factor *= o.repair_growth) {
    const std::vector<int> bad = offending_faces(current_fab);
    if (bad.empty()) break;
    DualizeResult::RepairRound rr;
    rr.faces = static_cast<long>(bad.size());
    rr.local_fairing = o.repair_fairing * factor;
    rr.local_normals = o.repair_normals * factor;
    for (int i : ring_region(s.mesh, bad, o.repair_rings)) {
      raised[i] = 1;
      w.local_norm[i] += rr.local_normals;
      for (int j : s.d.faces[i]) w.local_fair[j] += rr.local_fairing;
    }
    rr.region_faces = std::count(raised.begin(), raised.end(), 1);
    progress("repair", -1,
             "round " + std::to_string(round) + ": " + std::to_string(bad.size()) +
                 " offending dual faces, " + std::to_string(rr.region_faces) + " faces constrained");
    Problem prob = build_problem(s, w, &current.x);
    const int base_rows = prob.constraint_rows();
    // Later rounds start from the last round's feasible iterate and ask for a little more.
    std::vector<std::pair<int, int>> keys;
    if (o.repair_star)
      prob.add_constraint(star_rows(s, raised, o.repair_star_margin + o.repair_star_step * (round - 1), keys));
    res.seconds_setup += setup_clock.seconds();
    SolverOptions repair_solver = solver;  // inequality rows: Ipopt (the SQP has equalities only)
    repair_solver.method = SolverMethod::Ipopt;
    if (o.repair_warm_start && current.lambda.size() >= static_cast<std::size_t>(base_rows)) {
      repair_solver.warm_lambda.assign(prob.constraint_rows(), 0.0);
      std::copy(current.lambda.begin(), current.lambda.begin() + base_rows, repair_solver.warm_lambda.begin());
      for (std::size_t k = 0; k < keys.size(); ++k) {
        const auto it = star_lambda.find(keys[k]);
        if (it != star_lambda.end()) repair_solver.warm_lambda[base_rows + k] = it->second;
      }
      repair_solver.default_ipopt_option("mu_init", "1e-6");
      repair_solver.default_ipopt_option("warm_start_bound_push", "1e-6");
      repair_solver.default_ipopt_option("warm_start_slack_bound_push", "1e-6");
      repair_solver.default_ipopt_option("warm_start_mult_bound_push", "1e-6");
    }
    const SolveResult sr = solve(prob, repair_solver, progress);
    setup_clock.restart();
    ++res.solves;
    res.iterations += sr.iterations;
    res.seconds_optimizer += sr.seconds_optimizer;
    res.seconds_function += sr.seconds_function;
    rr.iterations = sr.iterations;
    rr.status = sr.status;
    if (!sr.success) {
      res.repair.push_back(rr);
      break;  // the last good iterate stays the result
    }
    current = sr;
    star_lambda.clear();
    if (sr.lambda.size() == static_cast<std::size_t>(base_rows) + keys.size())
      for (std::size_t k = 0; k < keys.size(); ++k) star_lambda[keys[k]] = sr.lambda[base_rows + k];
    PolyMesh m = output_mesh(s.d, points_of(sr, s.l), norm);
    FabricationReport f = verify_dual(m, o.planarity_tolerance, kListAll);
    rr.non_simple_after = condition_count(f, "simple_faces");
    rr.pairs_after = condition_count(f, "no_self_intersections");
    current_fab = f;
    if (defect_count(f) < defect_count(res.fabrication)) {
      rr.kept = true;
      res.solve = sr;
      res.energies = sr.term_values;
      res.mesh = std::move(m);
      res.fabrication = std::move(f);
    }
    res.repair.push_back(rr);
  }
}

/// The largest angle (degrees) between a face normal of each input vertex's 1-ring and the
/// vertex normal `vn`.
std::vector<double> ring_spread_degrees(const PolyMesh& mesh, const std::vector<Vec3>& vn) {
  std::vector<double> out(mesh.n_vertices(), 0.0);
  for (auto v : mesh.vertices())
    for (auto f : mesh.vf_range(v)) {
      const Vec3 n = newell_normal(face_corners(mesh, f));
      if (n.squaredNorm() == 0) continue;
      const double c = std::clamp(n.dot(vn[v.idx()]), -1.0, 1.0);
      out[v.idx()] = std::max(out[v.idx()], std::acos(c) * 180.0 / M_PI);
    }
  return out;
}

/// The offending faces of `f` by their vertex's 1-ring (DualizeResult::OffendingByRing).
DualizeResult::OffendingByRing classify_offending(const PolyMesh& mesh, const std::vector<Vec3>& vn,
                                                  const FabricationReport& f) {
  DualizeResult::OffendingByRing out;
  const std::vector<double> spread = ring_spread_degrees(mesh, vn);
  for (int i : offending_faces(f)) {
    const double s = spread[i];
    (s <= DualizeResult::kFlatRingDegrees    ? out.flat
     : s > DualizeResult::kCreaseRingDegrees ? out.crease
                                             : out.smooth)
        .push_back(i);
  }
  return out;
}

}  // namespace

DualizeResult dualize(const PolyMesh& mesh, const DualizeOptions& o, Progress& progress) {
  Stopwatch setup_clock;
  const int nv = static_cast<int>(mesh.n_vertices());
  if (mesh.n_faces() == 0) throw InputError("dualize: the mesh has no faces");
  DualizeResult res;
  const Normalization norm = Normalization::of(mesh);
  res.normalization_scale = norm.scale;
  std::vector<Vec3> p(nv);
  for (auto v : mesh.vertices()) p[v.idx()] = norm.to_unit(to_eigen(mesh.point(v)));
  const std::vector<Vec3> vn = area_weighted_vertex_normals(mesh);
  const DualStructure d = build_structure(mesh, p);
  res.face_points = d.face_points, res.edge_points = d.edge_points, res.corner_points = d.corner_points;
  const int np = static_cast<int>(d.preferred.size());
  std::vector<Vec3> x(np);
  std::optional<VtpiSetup> setup;
  SolverOptions solver = o.solver;

  if (o.method == DualMethod::Tpi) {
    for (int j = 0; j < np; ++j) {
      std::vector<Vec3> n;
      std::vector<double> b;
      for (int i : d.planes_of[j]) n.push_back(vn[i]), b.push_back(vn[i].dot(p[i]));
      double ratio = 1;
      x[j] = tpi_point(n, b, d.preferred[j], ratio);
      if (j < static_cast<int>(d.face_points) && !(ratio >= o.tpi_singular_ratio)) {
        if (res.first_singular_face < 0) res.first_singular_face = j;
        ++res.singular_faces;
      }
    }
    res.seconds_setup = setup_clock.seconds();
  } else {
    setup.emplace(VtpiSetup{mesh, o, d, p, vn, norm.scale, Layout{np, nv, 0}, {}});
    std::set<std::pair<int, int>> edges;
    for (const auto& cyc : d.faces)
      for (std::size_t k = 0; k < cyc.size(); ++k) {
        const int a = cyc[k], b = cyc[(k + 1) % cyc.size()];
        edges.insert({std::min(a, b), std::max(a, b)});
      }
    for (const auto& [a, b] : edges) setup->dual_edges.push_back({a, b});
    // MUMPS on the dual KKT systems: AMD ordering instead of METIS, no scaling, workspace 2x
    // MUMPS's estimate instead of 11x (perf: page faults and memset of it on every
    // factorization): 1.5-2x less CPU per iteration on 1000-3700 triangles, and different
    // iterate paths where the problem is ill-conditioned. --ipopt overrides.
    solver.default_ipopt_option("mumps_pivot_order", "0");
    solver.default_ipopt_option("mumps_scaling", "0");
    solver.default_ipopt_option("mumps_mem_percent", "100");
    res.ipopt_options = solver.ipopt_options;
    solve_with_retries(*setup, solver, res, progress, setup_clock);
    x = points_of(res.solve, setup->l);
  }
  res.mesh = output_mesh(d, x, norm);

  if (o.count_self_intersections) {
    progress("self-intersections", -1, "CGAL, exact predicates");
    Stopwatch w;
    res.fabrication = verify_dual(res.mesh, o.planarity_tolerance, kListAll);
    res.non_simple_before = condition_count(res.fabrication, "simple_faces");
    res.pairs_before = condition_count(res.fabrication, "no_self_intersections");
    res.seconds_self_intersections = w.seconds();
    if (setup && res.solve.success && o.repair_rounds > 0 && defect_count(res.fabrication) > 0)
      repair_self_intersections(*setup, solver, norm, res, progress, setup_clock);
    res.non_simple_faces = condition_count(res.fabrication, "simple_faces");
    res.self_intersecting_pairs = condition_count(res.fabrication, "no_self_intersections");
    res.offending_by_ring = classify_offending(mesh, vn, res.fabrication);
    res.fabrication.limit_listed();  // as verify_dual() lists them by default
  }
  res.after = planarity(res.mesh);
  res.face_planarity = face_polygon_planarity(res.mesh);

  const double worst = worst_planarity(res.after);
  char buf[240];
  if (o.method == DualMethod::Tpi && res.singular_faces > 0) {
    std::snprintf(buf, sizeof buf,
                  "TPI: N is singular (sigma_min/sigma_max < %.1g) at %zu of %zu faces (first: "
                  "face %d); use the variational method (--method vtpi)",
                  o.tpi_singular_ratio, res.singular_faces, d.face_points, res.first_singular_face);
    res.status = buf;
  } else if (o.method == DualMethod::Vtpi) {
    res.success = judge_outcome(res.solve, worst, o.planarity_tolerance, "output", res.status);
  } else {
    SolveResult direct;  // TPI has no solver run: only the planarity is judged
    direct.success = true;
    res.success = judge_outcome(direct, worst, o.planarity_tolerance, "output", res.status);
  }
  return res;
}

}  // namespace facet::planar
