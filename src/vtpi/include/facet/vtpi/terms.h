#pragma once
// The energy terms of Section 3.2 and the constraint blocks of Eq. 3.4/3.5, as engine blocks.
#include <algorithm>
#include <array>
#include <vector>

#include "facet/vtpi/engine.h"

namespace facet::vtpi {

/// One plane-point incidence of the intersection constraints.
struct Incidence {
  int plane = 0, point = 0;
};

/// C_int (Eq. 3.5): n_i^T x_j - n_i^T v_i - h_i = 0, one row per incidence; v_i is the plane's
/// fixed anchor point ("v_i" of Section 3.1).
class IntersectionConstraints : public ConstraintBlock {
 public:
  IntersectionConstraints(Layout layout, std::vector<Incidence> incidences,
                          std::vector<std::array<double, 3>> anchors);
  std::string name() const override { return "intersection"; }
  int rows() const override { return static_cast<int>(inc_.size()); }
  void bounds(double* lower, double* upper) const override;
  void eval(const double* x, double* g) const override;
  void jacobian_pattern(std::vector<Entry>& out) const override;
  void jacobian_values(const double* x, double* values) const override;
  void hessian_pattern(std::vector<Entry>& out) const override;
  void hessian_values(const double* x, const double* lambda, double* values) const override;
  const std::vector<Incidence>& incidences() const { return inc_; }
  const std::vector<std::array<double, 3>>& anchors() const { return anchor_; }

 private:
  Layout l_;
  std::vector<Incidence> inc_;
  std::vector<std::array<double, 3>> anchor_;
};

/// C_norm (Eq. 3.4): |n_i|^2 - 1 = 0, one row per plane.
class UnitNormalConstraints : public ConstraintBlock {
 public:
  explicit UnitNormalConstraints(Layout layout) : l_(layout) {}
  std::string name() const override { return "unit_normal"; }
  int rows() const override { return l_.planes; }
  void bounds(double* lower, double* upper) const override;
  void eval(const double* x, double* g) const override;
  void jacobian_pattern(std::vector<Entry>& out) const override;
  void jacobian_values(const double* x, double* values) const override;
  void hessian_pattern(std::vector<Entry>& out) const override;
  void hessian_values(const double* x, const double* lambda, double* values) const override;

 private:
  Layout l_;
};

/// The points-only form of C_int for planes that carry no energy of their own: the points of
/// each plane are coplanar (the normals and offsets eliminated). A plane with k >= 4 points
/// gets k - 3 rows V(x_a, x_b, x_c, x_m) / A_abc^(3/2): the signed volume (times 6) of the
/// tetrahedron on the plane's reference triangle (a, b, c) and one more point m, over the
/// reference triangle's doubled area A at the start to the power 3/2, i.e. the distance of x_m
/// from the plane through the reference triangle relative to the triangle's size sqrt(A). The reference triangle is the plane's largest-area corner triple at the
/// start (planes with up to 12 points; else corners 0, k/3, 2k/3). Planes with <= 3 points
/// give no rows. Used by the Newton solver (facet/vtpi/newton.h).
class CoplanarityConstraints : public ConstraintBlock {
 public:
  struct Row {
    std::array<int, 4> point;  ///< a, b, c, m
    double scale = 1;          ///< A_abc^(-3/2)
  };
  /// `start` holds the points (3 per point, layout.point(j)) the reference triangles come from.
  CoplanarityConstraints(Layout layout, const std::vector<std::vector<int>>& plane_points,
                         const double* start);
  std::string name() const override { return "coplanarity"; }
  int rows() const override { return static_cast<int>(rows_.size()); }
  void bounds(double* lower, double* upper) const override;
  void eval(const double* x, double* g) const override;
  void jacobian_pattern(std::vector<Entry>& out) const override;
  void jacobian_values(const double* x, double* values) const override;
  void hessian_pattern(std::vector<Entry>& out) const override;
  void hessian_values(const double* x, const double* lambda, double* values) const override;
  int hessian_entries_per_row() const override { return 54; }
  const std::vector<Row>& row_list() const { return rows_; }

 private:
  Layout l_;
  std::vector<Row> rows_;
};

/// Quadratic least squares over points: E = sum_r w_r |sum_k c_rk x_{p_rk} - t_r|^2.
/// E_pos (one point per row, t = preferred position), E_vec (x_j - x_k, t = preferred edge
/// vector) and E_fair (x_j - mean of neighbours, t = 0) are instances (see the factories).
class PointLeastSquares : public EnergyTerm {
 public:
  struct Row {
    std::vector<std::pair<int, double>> coeffs;  ///< (point, coefficient)
    std::array<double, 3> target{0, 0, 0};
    double weight = 1;
  };
  PointLeastSquares(std::string name, Layout layout, std::vector<Row> rows);
  std::string name() const override { return name_; }
  double value(const double* x) const override;
  void add_gradient(const double* x, double factor, double* grad) const override;
  void hessian_pattern(std::vector<Entry>& out) const override;
  void hessian_values(const double* x, double factor, double* values) const override;
  const std::vector<Row>& rows() const { return rows_; }

 private:
  std::string name_;
  Layout l_;
  std::vector<Row> rows_;
  // Constant Hessian 2 * sum_r w_r c_r c_r^T (per coordinate), lower triangle over points.
  std::vector<std::pair<int, int>> pairs_;
  std::vector<double> pair_values_;
};

/// E_pos = sum_j w_j |x_j - xhat_j|^2.
std::shared_ptr<PointLeastSquares> make_position_term(Layout layout,
                                                      const std::vector<std::array<double, 3>>& preferred,
                                                      const std::vector<double>& weights = {});
/// E_vec = sum_jk |(x_j - x_k) - dhat_jk|^2.
std::shared_ptr<PointLeastSquares> make_edge_vector_term(
    Layout layout, const std::vector<std::array<int, 2>>& edges,
    const std::vector<std::array<double, 3>>& preferred);
/// E_fair = sum_j |x_j - mean_{k in N1(j)} x_k|^2.
std::shared_ptr<PointLeastSquares> make_fairness_term(Layout layout,
                                                      const std::vector<std::vector<int>>& neighbours);

/// Scalar least squares on points along fixed directions: sum_r w_r (m_r^T x_{p_r} - c_r)^2.
/// The linearized point-to-tangent-plane closeness energy of `planarize`.
class TangentPlaneTerm : public EnergyTerm {
 public:
  struct Row {
    int point = 0;
    std::array<double, 3> normal{0, 0, 1};
    double offset = 0;
    double weight = 1;
  };
  TangentPlaneTerm(Layout layout, std::vector<Row> rows) : l_(layout), rows_(std::move(rows)) {}
  std::string name() const override { return "closeness"; }
  double value(const double* x) const override;
  void add_gradient(const double* x, double factor, double* grad) const override;
  void hessian_pattern(std::vector<Entry>& out) const override;
  void hessian_values(const double* x, double factor, double* values) const override;

 private:
  Layout l_;
  std::vector<Row> rows_;
};

/// The common part of the terms pulling each plane's parameters towards preferred values.
template <class Value>
class PreferredPlaneTerm : public EnergyTerm {
 public:
  PreferredPlaneTerm(Layout layout, std::vector<Value> preferred)
      : l_(layout), pref_(std::move(preferred)) {}

 protected:
  Layout l_;
  std::vector<Value> pref_;  ///< one per plane
};

/// E_norm = sum_i |n_i - nhat_i|^2.
class NormalTerm : public PreferredPlaneTerm<std::array<double, 3>> {
 public:
  using PreferredPlaneTerm::PreferredPlaneTerm;
  std::string name() const override { return "normal"; }
  double value(const double* x) const override;
  void add_gradient(const double* x, double factor, double* grad) const override;
  void hessian_pattern(std::vector<Entry>& out) const override;
  void hessian_values(const double* x, double factor, double* values) const override;
};

/// E_off = sum_i (h_i - hhat_i)^2.
class OffsetTerm : public PreferredPlaneTerm<double> {
 public:
  using PreferredPlaneTerm::PreferredPlaneTerm;
  std::string name() const override { return "offset"; }
  double value(const double* x) const override;
  void add_gradient(const double* x, double factor, double* grad) const override;
  void hessian_pattern(std::vector<Entry>& out) const override;
  void hessian_values(const double* x, double factor, double* values) const override;
};

/// E_smo = sum_i 1/|N1(i)| sum_{k in N1(i)} (1 - n_i^T n_k).
class SmoothnessTerm : public EnergyTerm {
 public:
  SmoothnessTerm(Layout layout, const std::vector<std::vector<int>>& neighbours);
  std::string name() const override { return "smoothness"; }
  double value(const double* x) const override;
  void add_gradient(const double* x, double factor, double* grad) const override;
  void hessian_pattern(std::vector<Entry>& out) const override;
  void hessian_values(const double* x, double factor, double* values) const override;

 private:
  struct Pair {
    int i, k;
    double c;
  };
  Layout l_;
  std::vector<Pair> pairs_;
};

/// E_len = sum_jk w_jk (|x_j - x_k|^2 - lhat_jk)^2 (quartic; lhat are squared lengths).
class EdgeLengthTerm : public EnergyTerm {
 public:
  struct Pair {
    int j, k;
    double preferred;  ///< preferred squared length
    double weight = 1;
  };
  EdgeLengthTerm(Layout layout, std::vector<Pair> pairs) : l_(layout), pairs_(std::move(pairs)) {}
  std::string name() const override { return "length"; }
  double value(const double* x) const override;
  void add_gradient(const double* x, double factor, double* grad) const override;
  void hessian_pattern(std::vector<Entry>& out) const override;
  void hessian_values(const double* x, double factor, double* values) const override;
  const std::vector<Pair>& pairs() const { return pairs_; }

 private:
  Layout l_;
  std::vector<Pair> pairs_;
};

/// The common part of a constraint block of rows of one kind (Chapter 5's inter-layer rows,
/// dualize's star rows): the layout, the rows and, unless a block overrides bounds(), the same
/// bounds [lower, upper] for every row.
template <class Row>
class RowConstraints : public ConstraintBlock {
 public:
  RowConstraints(Layout layout, std::vector<Row> rows, double lower, double upper)
      : l_(layout), rows_(std::move(rows)), lower_(lower), upper_(upper) {}
  int rows() const override { return static_cast<int>(rows_.size()); }
  void bounds(double* lower, double* upper) const override {
    std::fill(lower, lower + rows(), lower_);
    std::fill(upper, upper + rows(), upper_);
  }
  const std::vector<Row>& row_data() const { return rows_; }

 protected:
  Layout l_;
  std::vector<Row> rows_;
  double lower_, upper_;
};

/// A RowConstraints block whose rows are linear in the variables (no Hessian).
template <class Row>
class LinearRowConstraints : public RowConstraints<Row> {
 public:
  using RowConstraints<Row>::RowConstraints;
  void hessian_pattern(std::vector<Entry>&) const override {}
  void hessian_values(const double*, const double*, double*) const override {}
};

}  // namespace facet::vtpi
