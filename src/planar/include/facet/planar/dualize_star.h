#pragma once
// The constraint rows that keep a dual face a simple polygon: dualize's repair of non-simple
// and intersecting dual faces, and the same repair of the dual layer of `facet spaceframe`.
#include <array>
#include <vector>

#include "facet/vtpi/engine.h"
#include "facet/vtpi/terms.h"

namespace facet::planar::detail {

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
class StarFaceConstraints : public vtpi::RowConstraints<StarFaceRow> {
 public:
  using Row = StarFaceRow;
  StarFaceConstraints(vtpi::Layout layout, std::vector<Row> rows)
      : RowConstraints(layout, std::move(rows), 0.0, vtpi::Problem::inf) {}
  std::string name() const override { return "star_faces"; }
  void bounds(double* lower, double* upper) const override;  ///< [Row::lower, inf)
  void eval(const double* x, double* g) const override;
  void jacobian_pattern(std::vector<vtpi::Entry>& out) const override;
  void jacobian_values(const double* x, double* values) const override;
  void hessian_pattern(std::vector<vtpi::Entry>& out) const override;
  void hessian_values(const double* x, const double* lambda, double* values) const override;
};

}  // namespace facet::planar::detail
