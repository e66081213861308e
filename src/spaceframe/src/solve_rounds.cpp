// The solves of one node classing (Chapter 5): the edge inequalities added lazily (an
// active-set outer loop), Ipopt's warm start between the rounds, and the final projection of
// the nodes onto their optimized planes.
#include <Eigen/Dense>
#include <algorithm>

#include "frame_steps.h"

namespace facet::spaceframe::internal {

using namespace facet::vtpi;

namespace {

// Warm start of the lazy edge rounds: a small barrier and small pushes off the bounds, so that
// Ipopt stays near the last solution (pushes of 1e-3 or 1e-2 took BoonieChaotic from 275 to
// 424-1887 iterations; docs/spaceframe.md).
constexpr const char* kWarmMuInit = "1e-6";
constexpr const char* kWarmPush = "1e-6";

}  // namespace

SolverOptions Warm::options(const SolverOptions& so, const Assembled& a) const {
  if (lambda.empty()) return so;
  SolverOptions r = so;
  r.warm_lambda.assign(a.row_keys.size(), 0.0);
  for (std::size_t k = 0; k < a.row_keys.size(); ++k) {
    const auto it = lambda.find(a.row_keys[k]);
    if (it != lambda.end()) r.warm_lambda[k] = it->second;
  }
  r.default_ipopt_option("mu_init", kWarmMuInit);
  r.default_ipopt_option("warm_start_bound_push", kWarmPush);
  r.default_ipopt_option("warm_start_slack_bound_push", kWarmPush);
  r.default_ipopt_option("warm_start_mult_bound_push", kWarmPush);
  return r;
}

void Warm::keep(const Assembled& a, const SolveResult& sr, double tol) {
  lambda.clear();
  if (!usable(sr, tol) || sr.lambda.size() != a.row_keys.size()) return;
  for (std::size_t k = 0; k < a.row_keys.size(); ++k) lambda[a.row_keys[k]] = sr.lambda[k];
}

Solved solve_lazily(const Geometry& g, const std::vector<int>& cls, int npts,
                    const SpaceFrameOptions& o, double H, double clearance,
                    const std::vector<double>* start, const std::vector<int>* prev_cls,
                    const SolverOptions& so, Progress& progress, std::vector<char>& mask,
                    const Separation* sep, Warm* warm) {
  Solved out;
  std::vector<double> x0;
  std::vector<int> cls0;
  const std::vector<double>* st = start;
  const std::vector<int>* pc = prev_cls;
  const int max_rounds = o.edge_active_set ? 12 : 1;
  for (int round = 0; round < max_rounds; ++round) {
    Assembled a = assemble(g, cls, npts, o, H, clearance, st, pc, &mask, sep);
    SolveResult sr = solve(a.prob, warm ? warm->options(so, a) : so, progress);
    if (warm) warm->keep(a, sr, std::max(so.constraint_tolerance, 1e-13));
    ++out.rounds;
    const int it = out.sr.iterations + sr.iterations;
    const double t = out.sr.seconds_total + sr.seconds_total;
    const double tf = out.sr.seconds_function + sr.seconds_function;
    out.sr = std::move(sr);
    out.sr.iterations = it, out.sr.seconds_total = t, out.sr.seconds_function = tf;
    out.sr.seconds_optimizer = t - tf;
    if (!o.edge_constraints || !o.edge_active_set) break;
    // A failed solve (e.g. an infeasible offset) gets no more rows: its iterate says nothing
    // about the active set, and another round would only repeat the failure.
    if (!usable(out.sr, std::max(so.constraint_tolerance, 1e-13))) break;
    const Layout& l = a.prob.layout;
    int added = 0;
    for (std::size_t k = 0; k < g.edges.size(); ++k) {
      const auto& e = g.edges[k];
      const int pr_id = g.point_of(cls, npts, e.right), pl_id = g.point_of(cls, npts, e.left);
      if (mask[k] || pr_id == pl_id) continue;
      const double* pr = out.sr.x.data() + l.point(pr_id);
      const double* pl = out.sr.x.data() + l.point(pl_id);
      const double len = (g.p[e.b] - g.p[e.a]).norm();
      const double v = edge_intersection_value(arr(g.p[e.a]), arr(g.p[e.b]), {pr[0], pr[1], pr[2]},
                                               {pl[0], pl[1], pl[2]}) /
                       (len * g.mean_edge * g.mean_edge);
      if (v > -o.edge_active_margin) mask[k] = 1, ++added;
    }
    if (added == 0) break;
    progress("optimize", -1, "adding " + std::to_string(added) + " edge inequalities");
    x0 = out.sr.x;
    cls0 = cls;
    st = &x0, pc = &cls0;
    if (round + 2 == max_rounds) std::fill(mask.begin(), mask.end(), 1);  // last round: all
  }
  for (char m : mask) out.edge_rows_used += m;
  out.full = assemble(g, cls, npts, o, H, clearance, nullptr, nullptr, nullptr, sep);
  out.sr.max_violation = out.full.prob.max_violation(out.sr.x.data());
  return out;
}

double polish(const Geometry& g, const std::vector<int>& cls, const Layout& l, std::vector<double>& x) {
  std::vector<std::vector<int>> planes_of(l.points);
  const int npts = l.points - g.extra;
  for (int j = 0; j < g.nf + g.extra; ++j)
    for (int i : g.planes_of(j)) planes_of[g.point_of(cls, npts, j)].push_back(i);
  double moved = 0;
  for (int k = 0; k < l.points; ++k) {
    auto& pl = planes_of[k];
    std::sort(pl.begin(), pl.end());
    pl.erase(std::unique(pl.begin(), pl.end()), pl.end());
    Eigen::MatrixXd N(pl.size(), 3);
    Eigen::VectorXd r(pl.size());
    const Vec3 xk = vec(x.data() + l.point(k));
    for (std::size_t q = 0; q < pl.size(); ++q) {
      const Vec3 n = vec(x.data() + l.normal(pl[q]));
      N.row(q) = n.transpose();
      r[q] = n.dot(g.p[pl[q]]) + x[l.offset(pl[q])] - n.dot(xk);
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(N, Eigen::ComputeThinU | Eigen::ComputeThinV);
    svd.setThreshold(1e-8);
    const Vec3 dx = svd.solve(r);
    moved = std::max(moved, dx.norm());
    for (int d = 0; d < 3; ++d) x[l.point(k) + d] += dx[d];
  }
  return moved;
}

/// The dual layer in input units: point j = node id j (dual_layout()), its faces.
PolygonSoup dual_layer(const Geometry& g, const std::vector<int>& cls, const Layout& l,
                       const std::vector<double>& x, const Normalization& norm) {
  PolygonSoup d;
  const int npts = l.points - g.extra;
  for (int j = 0; j < g.nf + g.extra; ++j)
    d.points.push_back(norm.from_unit(vec(x.data() + l.point(g.point_of(cls, npts, j)))));
  d.faces = g.dual_faces;
  return d;
}

}  // namespace facet::spaceframe::internal
