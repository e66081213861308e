// The outer loop on the exact intersection test (Chapter 5): after a solve the layers are tested
// with CGAL's exact predicates (check_layer_intersections); each intersecting pair gets
// separation rows, and each dual face that is not simple or intersects another star-shape rows,
// before a re-solve from the last solution.
#include <set>

#include "frame_steps.h"

namespace facet::spaceframe::internal {

using namespace facet::vtpi;

std::size_t add_separation(const Geometry& g, const Layout& l, const std::vector<double>& x,
                           const LayerIntersections& li,
                           const std::vector<std::array<int, 2>>& struts, Separation& sep) {
  const std::size_t before = sep.rows();
  auto side_of = [&](int k, const Vec3& y) {
    return vec(x.data() + l.normal(k)).dot(y - g.p[k]) - x[l.offset(k)];
  };
  for (const auto& p : li.pairs) {
    if (p.kind == LayerIntersections::Pair::StrutDualFace) {
      const int i = struts[p.a][0], j = struts[p.a][1], k = g.dual_face_vertex[p.b];
      const double sign = side_of(k, g.p[i]) < 0 ? -1.0 : 1.0;
      sep.side.insert({k, j, -1, sign});
      sep.side.insert({k, -1, i, sign});
    } else if (p.kind == LayerIntersections::Pair::DualFacePrimalTriangle) {
      const int k = g.dual_face_vertex[p.a];
      for (int c : g.tri[p.b]) sep.side.insert({k, -1, c, -1.0});
    } else if (struts[p.a][1] < g.nf) {
      sep.prism.insert(struts[p.a][1]);
    }  // a boundary node's strut through a primal triangle: no row (the loop stops and says so)
  }
  return sep.rows() - before;
}

std::size_t add_dual_repair(const Geometry& g, const LayerIntersections& li, const SpaceFrameOptions& o,
                            Separation& sep) {
  std::set<int> bad(li.non_simple.begin(), li.non_simple.end());
  for (int f : li.non_simple) {
    const auto [it, fresh] = sep.star.emplace(f, o.star_margin);
    if (!fresh) it->second += o.star_margin_step;
  }
  for (const auto& [f, h] : li.self_pairs) bad.insert(f), bad.insert(h);
  if (o.repair_fairing > 0) {
    std::set<int> nodes;
    for (int f : bad) nodes.insert(g.dual_faces[f].begin(), g.dual_faces[f].end());
    for (int j : nodes) {
      const auto [it, fresh] = sep.fair.emplace(j, o.repair_fairing);
      if (!fresh) it->second *= o.repair_growth;
    }
  }
  return bad.size();
}

Separated solve_separated(const PolyMesh& mesh, const Geometry& g, const std::vector<int>& cls,
                          int npts, const SpaceFrameOptions& o, double H, double clearance,
                          const std::vector<double>* start, const std::vector<int>* prev_cls,
                          const SolverOptions& so, double tol, const Normalization& norm,
                          const std::vector<std::array<int, 2>>& struts, std::vector<char>& mask,
                          Separation& sep, Progress& progress) {
  Separated out;
  std::vector<double> x0;
  const std::vector<double>* st = start;
  const std::vector<int>* pc = prev_cls;
  Warm warm;  // multipliers of the last solve (same node classes throughout this loop)
  for (int round = 0;; ++round) {
    Solved s = solve_lazily(g, cls, npts, o, H, clearance, st, pc, so, progress, mask, &sep,
                            o.warm_start ? &warm : nullptr);
    if (round > 0) {
      s.sr.iterations += out.solved.sr.iterations;
      s.sr.seconds_total += out.solved.sr.seconds_total;
      s.sr.seconds_function += out.solved.sr.seconds_function;
      s.sr.seconds_optimizer = s.sr.seconds_total - s.sr.seconds_function;
      s.rounds += out.solved.rounds;
    }
    out.solved = std::move(s);
    out.ok = usable(out.solved.sr, tol);
    out.x = out.solved.sr.x;
    if (!out.ok) break;
    const Layout& l = out.solved.full.prob.layout;
    out.polish_move = polish(g, cls, l, out.x);
    if (o.separation_rounds <= 0) break;
    const LayerIntersections li =
        check_layer_intersections(mesh, dual_layer(g, cls, l, out.x, norm), g.dual_face_vertex, struts);
    const long pairs = static_cast<long>(li.pairs.size());
    const long defects = static_cast<long>(li.non_simple.size() + li.self_pairs.size());
    if (round == 0) out.pairs_first = pairs, out.dual_defects_first = defects;
    out.pairs_last = pairs;
    out.dual_defects_last = defects;
    out.examples = li.examples;
    const bool repair = o.repair_dual_faces && defects > 0;
    if ((pairs == 0 && !repair) || round >= o.separation_rounds) break;
    const std::size_t added = add_separation(g, l, out.x, li, struts, sep);
    const std::size_t stars = repair ? add_dual_repair(g, li, o, sep) : 0;
    if (added + stars == 0) break;
    progress("separate", -1, std::to_string(pairs) + " intersecting pairs, " + std::to_string(defects) +
                                 " dual defects; re-solving with " + std::to_string(added) +
                                 " separation rows, repairing " + std::to_string(stars) + " dual faces");
    ++out.separation_rounds;
    // The first solve after new separation rows starts from the last point but without its
    // multipliers: the new rows are violated by about the margin there, and a warm start
    // (barrier 1e-6) from that point took BoonieChaotic from 275 to 321 iterations.
    warm.lambda.clear();
    x0 = out.solved.sr.x;
    st = &x0, pc = &cls;
  }
  return out;
}

}  // namespace facet::spaceframe::internal
