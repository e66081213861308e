// The solution of a space frame in words (Chapter 5): the minima of the Section 5.1 families at
// the solver's variables, the most violated row of a failed solve, and the frame's status.
#include <cstdio>
#include <limits>

#include "facet/core/metrics.h"
#include "facet/vtpi/terms.h"
#include "frame_steps.h"

namespace facet::spaceframe::internal {

using namespace facet::vtpi;

std::string fmt_point(const Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p[0], p[1], p[2]);
  return buf;
}

std::vector<InequalityMinimum> solver_minima(const Assembled& a, const Geometry& g,
                                             const std::vector<double>& x, double scale,
                                             const Normalization& norm, double tol) {
  std::vector<InequalityMinimum> out;
  auto family = [&](const ConstraintBlock* b, const char* name, double sign, double unit,
                    auto describe) {
    if (!b) return static_cast<InequalityMinimum*>(nullptr);
    InequalityMinimum m;
    m.family = name;
    m.rows = b->rows();
    std::vector<double> v(b->rows());
    b->eval(x.data(), v.data());
    m.min_value = std::numeric_limits<double>::infinity();
    for (int r = 0; r < b->rows(); ++r) {
      if (b == a.edge.get()) v[r] /= a.edge->row_data()[r].scale;  // raw det, unit frame
      if (sign * v[r] < m.min_value) m.min_value = sign * v[r], m.argmin = r;
    }
    m.satisfied = !(m.min_value < -tol);
    if (m.argmin >= 0) m.where = describe(static_cast<int>(m.argmin));
    m.min_value *= unit;
    if (b->rows() == 0) m.min_value = 0;
    out.push_back(m);
    return &out.back();
  };
  InequalityMinimum* vm = family(a.vertex.get(), "vertex_intersection", 1.0, scale, [&](int r) {
    const auto [j, t] = a.vertex_rows[r];
    if (j == t) return "triangle " + std::to_string(t) + " at " + fmt_point(norm.from_unit(g.c[t]));
    return "boundary node " + std::to_string(j) + " in front of triangle " + std::to_string(t) +
           " at " + fmt_point(norm.from_unit(g.c[t]));
  });
  if (vm && vm->argmin >= 0) vm->argmin = a.vertex_rows[vm->argmin][1];  // row -> triangle
  family(a.face.get(), "face_intersection", 1.0, scale, [&](int r) {
    return "vertex " + std::to_string(r) + " at " + fmt_point(norm.from_unit(g.p[r]));
  });
  InequalityMinimum* em = family(a.edge.get(), "edge_intersection", -1.0, scale * scale * scale, [&](int r) {
    const auto& e = a.edge->row_data()[r];
    return "edge " + std::to_string(a.edge_ids[r]) + " at " +
           fmt_point(norm.from_unit(0.5 * (vec(e.a.data()) + vec(e.b.data()))));
  });
  if (em && em->argmin >= 0) em->argmin = a.edge_ids[em->argmin];  // row -> input edge index
  return out;
}

/// The most violated constraint row at x, in words.
std::string worst_row(const Assembled& a, const Geometry& g, const std::vector<double>& x,
                      const Normalization& norm) {
  double worst = 0;
  std::string where;
  const Layout& l = a.prob.layout;
  for (const auto& b : a.prob.constraints) {
    const int m = b->rows();
    std::vector<double> v(m), lo(m), up(m);
    b->eval(x.data(), v.data());
    b->bounds(lo.data(), up.data());
    for (int r = 0; r < m; ++r) {
      const double viol = std::max(lo[r] - v[r], v[r] - up[r]);
      if (!(viol > worst)) continue;
      worst = viol;
      char buf[64];
      std::snprintf(buf, sizeof buf, " (violation %.3g)", viol);
      const std::string name = b->name();
      if (name == "intersection") {
        const auto& inc = static_cast<const IntersectionConstraints&>(*b).incidences()[r];
        where = "plane of vertex " + std::to_string(inc.plane) + " at " +
                fmt_point(norm.from_unit(g.p[inc.plane])) + " through its dual node" + buf;
      } else if (name == "unit_normal") {
        where = "normal of vertex " + std::to_string(r) + buf;
      } else if (name == "vertex_intersection" && b.get() == a.front.get()) {
        const auto& w = a.front->row_data()[r];
        where = "dual node " + std::to_string(w.point) + " outside the prism of its triangle near " +
                fmt_point(norm.from_unit(vec(w.corner.data()))) + " (separation)" + buf;
      } else if (name == "vertex_intersection") {
        const auto [j, t] = a.vertex_rows[r];
        where = (j == t ? "dual node of triangle " + std::to_string(t)
                        : "boundary dual node " + std::to_string(j)) +
                " behind triangle " + std::to_string(t) + " at " + fmt_point(norm.from_unit(g.c[t])) + buf;
      } else if (name == "face_intersection") {
        where = "plane of vertex " + std::to_string(r) + " behind its vertex at " +
                fmt_point(norm.from_unit(g.p[r])) + buf;
      } else if (name == "edge_intersection") {
        const auto& e = a.edge->row_data()[r];
        where = "dual edge below primal edge " + std::to_string(a.edge_ids[r]) + " at " +
                fmt_point(norm.from_unit(0.5 * (vec(e.a.data()) + vec(e.b.data())))) + buf;
      } else if (name == "separation") {
        const auto& w = a.separation->row_data()[r];
        where = (w.point >= 0 ? std::string("a dual node") : std::string("a primal vertex")) +
                " on the wrong side of the plane of vertex " + std::to_string(w.plane) + " at " +
                fmt_point(norm.from_unit(g.p[w.plane])) + " (separation)" + buf;
      } else {
        where = name + " row " + std::to_string(r) + buf;
      }
    }
  }
  (void)l;
  return where.empty() ? "no constraint is violated" : where;
}


std::string judge_frame(const SpaceFrameResult& res, const Geometry& g, const SpaceFrameOptions& o,
                        const Normalization& norm, const std::vector<std::string>& pair_examples) {
  const double s = norm.scale;
  // Planarity of the dual faces, from the output coordinates.
  double worst_planarity = 0;
  int worst_face = -1;
  for (std::size_t f = 0; f < res.dual.faces.size(); ++f) {
    std::vector<Vec3> corners;
    for (int k : res.dual.faces[f]) corners.push_back(res.dual.points[k]);
    const double pl = polygon_planarity(corners);
    if (!(pl <= worst_planarity)) worst_planarity = pl, worst_face = static_cast<int>(f);
  }
  for (const auto& m : res.inequalities)
    if (!m.satisfied)
      return "inequality " + m.family + " violated (min " + std::to_string(m.min_value) + ") at " +
             m.where;
  if (o.separation_rounds > 0 && res.separation_pairs_last > 0) {
    std::string status = "the layers still intersect after " + std::to_string(res.separation_rounds) +
                         " separation re-solves (" + std::to_string(res.separation_pairs_last) +
                         " pairs left";
    if (!pair_examples.empty()) status += "; e.g. " + pair_examples.front();
    return status + ")";
  }
  if (!(worst_planarity <= o.planarity_tolerance)) {
    // Nodes on their planes to rounding but a large relative planarity means a collapsed face:
    // the offset exceeds what the design's curvature allows there (Section 5.2, limitations).
    const auto& f = res.dual.faces[worst_face];
    double perim = 0;
    for (std::size_t k = 0; k < f.size(); ++k)
      perim += (res.dual.points[f[k]] - res.dual.points[f[(k + 1) % f.size()]]).norm();
    const double mean_len = perim / static_cast<double>(f.size());
    const int v = g.dual_face_vertex[worst_face];
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "dual face of vertex %d at %s has planarity %.3g > %.3g; its mean edge length is "
                  "%.3g (%.2g of the primal mean edge)%s",
                  v, fmt_point(norm.from_unit(g.p[v])).c_str(), worst_planarity,
                  o.planarity_tolerance, mean_len, mean_len / (g.mean_edge * s),
                  mean_len < 1e-3 * g.mean_edge * s
                      ? ": the face has collapsed, the offset is too large for the design there"
                      : "");
    return buf;
  }
  return "";
}

}  // namespace facet::spaceframe::internal
