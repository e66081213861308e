#pragma once
// The constraint rows that keep a face a simple polygon: dualize's repair of non-simple and
// intersecting dual faces, the same repair of the dual layer of `facet spaceframe`, and the
// repair of non-simple VSA panels.
#include <array>
#include <string>
#include <vector>

#include "facet/vtpi/engine.h"
#include "facet/vtpi/terms.h"

namespace facet::planar::detail {

/// A RowConstraints block whose rows carry their own lower bound (`Row::lower`), each row's
/// range [Row::lower, inf); the shared base of the two row kinds below.
template <class RowT>
class LowerBoundedRows : public vtpi::RowConstraints<RowT> {
 public:
  using Row = RowT;
  LowerBoundedRows(vtpi::Layout layout, std::vector<Row> rows)
      : vtpi::RowConstraints<Row>(layout, std::move(rows), 0.0, vtpi::Problem::inf) {}
  void bounds(double* lower, double* upper) const override {
    for (std::size_t r = 0; r < this->rows_.size(); ++r) lower[r] = this->rows_[r].lower, upper[r] = vtpi::Problem::inf;
  }
};

/// Star-shaped dual faces (the repair of Section 3.4's open problem): for a dual face with
/// corners x_0..x_{k-1} (the points of the input vertex's faces, in order) and a fixed centre c
/// and direction d (the input vertex and its normal), one row per corner pair
///   g = d . ((x_a - c) x (x_b - c)) >= lower,
/// i.e. every fan triangle (c, x_a, x_b) projected along d is positively oriented. A polygon
/// whose fan triangles are all positive and wind once around c is simple (star-shaped from c).
struct StarFaceRow {
  int a = 0, b = 0;                   ///< point ids
  std::array<double, 3> centre{}, direction{};
  double lower = 0;
};
class StarFaceConstraints : public LowerBoundedRows<StarFaceRow> {
 public:
  using LowerBoundedRows::LowerBoundedRows;
  std::string name() const override { return "star_faces"; }
  void eval(const double* x, double* g) const override;
  void jacobian_pattern(std::vector<vtpi::Entry>& out) const override;
  void jacobian_values(const double* x, double* values) const override;
  void hessian_pattern(std::vector<vtpi::Entry>& out) const override;
  void hessian_values(const double* x, const double* lambda, double* values) const override;
};

/// Oriented panel triangles: for a triangle (x_a, x_b, x_c) of a triangulation of a panel made
/// at the start, and a fixed direction d (the panel's start normal), the row
///   g = d . ((x_b - x_a) x (x_c - x_a)) >= lower,
/// i.e. the triangle projected along d keeps its orientation. A planar polygon whose normal
/// agrees with d, triangulated into triangles that all keep a positive orientation, is folded
/// nowhere: its edges can only cross where the corners wind around more than once.
struct OrientedTriangleRow {
  int a = 0, b = 0, c = 0;            ///< point ids
  std::array<double, 3> direction{};
  double lower = 0;
};
class OrientedTriangleConstraints : public LowerBoundedRows<OrientedTriangleRow> {
 public:
  using LowerBoundedRows::LowerBoundedRows;
  std::string name() const override { return "oriented_triangles"; }
  void eval(const double* x, double* g) const override;
  void jacobian_pattern(std::vector<vtpi::Entry>& out) const override;
  void jacobian_values(const double* x, double* values) const override;
  void hessian_pattern(std::vector<vtpi::Entry>& out) const override;
  void hessian_values(const double* x, const double* lambda, double* values) const override;
};

}  // namespace facet::planar::detail
