#pragma once
// The inter-layer intersection constraints of Section 5.1 (dual-layer space frames), as engine
// constraint blocks (inequalities with exact Jacobians and Hessians):
//   vertex intersection  m_j^T (x_j - v_j) >= c        (dual node in front of its triangle)
//   face intersection    h_i >= c                      (dual plane in front of its vertex)
//   edge intersection    ((x_i - v_i) x (x_j - v_i)) . (v_j - v_i) <= 0
// where the primal quantities (m_j, v_j, v_i) are constants and c is a clearance (0 in the
// dissertation).
#include <array>
#include <string>
#include <vector>

#include "facet/vtpi/engine.h"
#include "facet/vtpi/terms.h"

namespace facet::spaceframe {

/// Vertex intersection: one row per primal triangle, m^T (x_point - corner) >= clearance.
struct VertexIntersectionRow {
  int point = 0;                          ///< dual node (engine point index)
  std::array<double, 3> normal{0, 0, 1};  ///< unit normal m_j of the triangle
  std::array<double, 3> corner{0, 0, 0};  ///< a corner v_j of the triangle
};
class VertexIntersectionConstraints : public vtpi::LinearRowConstraints<VertexIntersectionRow> {
 public:
  using Row = VertexIntersectionRow;
  VertexIntersectionConstraints(vtpi::Layout layout, std::vector<Row> rows, double clearance = 0)
      : LinearRowConstraints(layout, std::move(rows), clearance, vtpi::Problem::inf) {}
  std::string name() const override { return "vertex_intersection"; }
  void eval(const double* x, double* g) const override;
  void jacobian_pattern(std::vector<vtpi::Entry>& out) const override;
  void jacobian_values(const double* x, double* values) const override;
};

/// Face intersection: one row per listed plane, h_i >= clearance.
class FaceIntersectionConstraints : public vtpi::LinearRowConstraints<int> {
 public:
  FaceIntersectionConstraints(vtpi::Layout layout, std::vector<int> planes, double clearance = 0)
      : LinearRowConstraints(layout, std::move(planes), clearance, vtpi::Problem::inf) {}
  std::string name() const override { return "face_intersection"; }
  void eval(const double* x, double* g) const override;
  void jacobian_pattern(std::vector<vtpi::Entry>& out) const override;
  void jacobian_values(const double* x, double* values) const override;
  const std::vector<int>& planes() const { return rows_; }
};

/// Edge intersection: one row per interior primal edge (v_a -> v_b, oriented as the halfedge
/// of the `left` triangle), det[v_b - v_a, x_right - v_a, x_left - v_a] <= 0, i.e. the
/// tetrahedron (v_a, v_b, x_right, x_left) has non-positive signed volume when the dual edge
/// passes in front of the primal edge (Section 5.1, footnote 1). Bilinear in the two points.
struct EdgeIntersectionRow {
  int right = 0, left = 0;           ///< dual nodes of the triangles right / left of a -> b
  std::array<double, 3> a{0, 0, 0};  ///< v_i of Section 5.1
  std::array<double, 3> b{0, 0, 0};  ///< v_j of Section 5.1
  /// Positive row scale (the row is scale * det[...]; same feasible set). The raw values are
  /// cubic in lengths; scaling them to O(1) keeps Ipopt's barrier well conditioned.
  double scale = 1;
};
class EdgeIntersectionConstraints : public vtpi::RowConstraints<EdgeIntersectionRow> {
 public:
  using Row = EdgeIntersectionRow;
  EdgeIntersectionConstraints(vtpi::Layout layout, std::vector<Row> rows)
      : RowConstraints(layout, std::move(rows), -vtpi::Problem::inf, 0.0) {}
  std::string name() const override { return "edge_intersection"; }
  void eval(const double* x, double* g) const override;
  void jacobian_pattern(std::vector<vtpi::Entry>& out) const override;
  void jacobian_values(const double* x, double* values) const override;
  void hessian_pattern(std::vector<vtpi::Entry>& out) const override;
  void hessian_values(const double* x, const double* lambda, double* values) const override;
};

/// Separation from one dual plane (not in the dissertation; the outer loop on the exact
/// intersection test adds these for the pairs it finds): a point on a chosen side of the plane
/// (n_k, h_k) anchored at v_k,
///   sign * (n_k^T (y - v_k) - h_k) >= margin,
/// where y is a dual node (variable) or a constant point (a primal vertex). Two such rows with
/// the same sign keep a whole segment (a strut) or triangle on one side of the plane, hence off
/// the dual face of plane k. Bilinear in (n_k, y) for a node, linear in (n_k, h_k) otherwise.
struct PlaneSideRow {
  int plane = 0;                         ///< engine plane index k
  int point = -1;                        ///< dual node (engine point), or -1: `q` is constant
  std::array<double, 3> q{0, 0, 0};      ///< the constant point (point == -1)
  std::array<double, 3> anchor{0, 0, 0}; ///< v_k
  double sign = -1;                      ///< -1: behind the plane (the primal side), +1: in front
};
class PlaneSideConstraints : public vtpi::RowConstraints<PlaneSideRow> {
 public:
  using Row = PlaneSideRow;
  PlaneSideConstraints(vtpi::Layout layout, std::vector<Row> rows, double margin)
      : RowConstraints(layout, std::move(rows), margin, vtpi::Problem::inf) {}
  std::string name() const override { return "separation"; }
  void eval(const double* x, double* g) const override;
  void jacobian_pattern(std::vector<vtpi::Entry>& out) const override;
  void jacobian_values(const double* x, double* values) const override;
  void hessian_pattern(std::vector<vtpi::Entry>& out) const override;
  void hessian_values(const double* x, const double* lambda, double* values) const override;
};

/// The edge-intersection value det[b - a, r - a, l - a] for plain coordinates (used by the
/// block and by the file-based verification).
double edge_intersection_value(const std::array<double, 3>& a, const std::array<double, 3>& b,
                               const std::array<double, 3>& right, const std::array<double, 3>& left);

}  // namespace facet::spaceframe
