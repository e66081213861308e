#include "facet/vtpi/terms.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace facet::vtpi {
namespace {

Entry lower(int a, int b) { return a >= b ? Entry{a, b} : Entry{b, a}; }

}  // namespace

// ---------------------------------------------------------------- IntersectionConstraints

IntersectionConstraints::IntersectionConstraints(Layout layout, std::vector<Incidence> incidences,
                                                 std::vector<std::array<double, 3>> anchors)
    : l_(layout), inc_(std::move(incidences)), anchor_(std::move(anchors)) {}

void IntersectionConstraints::bounds(double* lower, double* upper) const {
  std::fill(lower, lower + rows(), 0.0);
  std::fill(upper, upper + rows(), 0.0);
}

void IntersectionConstraints::eval(const double* x, double* g) const {
  const int m = rows();
#pragma omp parallel for schedule(static) if (m > 20000)
  for (int r = 0; r < m; ++r) {
    const auto& c = inc_[r];
    const double* n = x + l_.normal(c.plane);
    const double* p = x + l_.point(c.point);
    const auto& a = anchor_[c.plane];
    g[r] = n[0] * (p[0] - a[0]) + n[1] * (p[1] - a[1]) + n[2] * (p[2] - a[2]) -
           x[l_.offset(c.plane)];
  }
}

// Per row: 3 point entries, 3 normal entries, 1 offset entry.
void IntersectionConstraints::jacobian_pattern(std::vector<Entry>& out) const {
  for (int r = 0; r < rows(); ++r) {
    const auto& c = inc_[r];
    for (int k = 0; k < 3; ++k) out.push_back({r, l_.point(c.point) + k});
    for (int k = 0; k < 3; ++k) out.push_back({r, l_.normal(c.plane) + k});
    out.push_back({r, l_.offset(c.plane)});
  }
}

void IntersectionConstraints::jacobian_values(const double* x, double* v) const {
  const int m = rows();
#pragma omp parallel for schedule(static) if (m > 20000)
  for (int r = 0; r < m; ++r) {
    const auto& c = inc_[r];
    const double* n = x + l_.normal(c.plane);
    const double* p = x + l_.point(c.point);
    const auto& a = anchor_[c.plane];
    double* o = v + 7 * r;
    o[0] = n[0], o[1] = n[1], o[2] = n[2];
    o[3] = p[0] - a[0], o[4] = p[1] - a[1], o[5] = p[2] - a[2];
    o[6] = -1.0;
  }
}

// d^2/(dn_k dx_k) = lambda (k = 0, 1, 2).
void IntersectionConstraints::hessian_pattern(std::vector<Entry>& out) const {
  for (const auto& c : inc_)
    for (int k = 0; k < 3; ++k) out.push_back(lower(l_.normal(c.plane) + k, l_.point(c.point) + k));
}

void IntersectionConstraints::hessian_values(const double* x, const double* lambda,
                                             double* v) const {
  for (int r = 0; r < rows(); ++r) v[3 * r] = v[3 * r + 1] = v[3 * r + 2] = lambda[r];
}

// ---------------------------------------------------------------- UnitNormalConstraints

void UnitNormalConstraints::bounds(double* lower, double* upper) const {
  std::fill(lower, lower + rows(), 0.0);
  std::fill(upper, upper + rows(), 0.0);
}

void UnitNormalConstraints::eval(const double* x, double* g) const {
  for (int i = 0; i < rows(); ++i) {
    const double* n = x + l_.normal(i);
    g[i] = n[0] * n[0] + n[1] * n[1] + n[2] * n[2] - 1.0;
  }
}

void UnitNormalConstraints::jacobian_pattern(std::vector<Entry>& out) const {
  for (int i = 0; i < rows(); ++i)
    for (int k = 0; k < 3; ++k) out.push_back({i, l_.normal(i) + k});
}

void UnitNormalConstraints::jacobian_values(const double* x, double* v) const {
  for (int i = 0; i < rows(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = 2.0 * x[l_.normal(i) + k];
}

void UnitNormalConstraints::hessian_pattern(std::vector<Entry>& out) const {
  for (int i = 0; i < rows(); ++i)
    for (int k = 0; k < 3; ++k) out.push_back({l_.normal(i) + k, l_.normal(i) + k});
}

void UnitNormalConstraints::hessian_values(const double* x, const double* lambda,
                                           double* v) const {
  for (int i = 0; i < rows(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = 2.0 * lambda[i];
}

// ---------------------------------------------------------------- CoplanarityConstraints

namespace {

using M3 = std::array<std::array<double, 3>, 3>;

// [v]_x, the cross-product matrix: [v]_x w = v x w.
M3 skew(const double* v, double s) {
  return {{{0, -s * v[2], s * v[1]}, {s * v[2], 0, -s * v[0]}, {-s * v[1], s * v[0], 0}}};
}

void sub3(const double* a, const double* b, double* out) {
  out[0] = a[0] - b[0], out[1] = a[1] - b[1], out[2] = a[2] - b[2];
}

void cross3(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

}  // namespace

CoplanarityConstraints::CoplanarityConstraints(Layout layout,
                                               const std::vector<std::vector<int>>& plane_points,
                                               const double* start)
    : l_(layout) {
  auto area2 = [&](int a, int b, int c) {
    double u[3], v[3], w[3];
    sub3(start + l_.point(b), start + l_.point(a), u);
    sub3(start + l_.point(c), start + l_.point(a), v);
    cross3(u, v, w);
    return std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  };
  for (const auto& pts : plane_points) {
    const int k = static_cast<int>(pts.size());
    if (k < 4) continue;
    std::array<int, 3> best{0, k / 3, 2 * k / 3};
    if (k <= 12) {
      double top = -1;
      for (int a = 0; a < k; ++a)
        for (int b = a + 1; b < k; ++b)
          for (int c = b + 1; c < k; ++c)
            if (const double s = area2(pts[a], pts[b], pts[c]); s > top) top = s, best = {a, b, c};
    }
    const double area = area2(pts[best[0]], pts[best[1]], pts[best[2]]);
    // Divided by A^(3/2): the distance relative to the reference triangle's size, so that the
    // constraint tolerance means relative planarity whatever the panel size.
    const double scale = area > 0 ? 1.0 / (area * std::sqrt(area)) : 1.0;
    for (int m = 0; m < k; ++m)
      if (m != best[0] && m != best[1] && m != best[2])
        rows_.push_back({{pts[best[0]], pts[best[1]], pts[best[2]], pts[m]}, scale});
  }
}

void CoplanarityConstraints::bounds(double* lower, double* upper) const {
  std::fill(lower, lower + rows(), 0.0);
  std::fill(upper, upper + rows(), 0.0);
}

// V = a . (b x c) with a = x1 - x0, b = x2 - x0, c = x3 - x0.
void CoplanarityConstraints::eval(const double* x, double* g) const {
  for (int r = 0; r < rows(); ++r) {
    const auto& q = rows_[r];
    double a[3], b[3], c[3], bc[3];
    sub3(x + l_.point(q.point[1]), x + l_.point(q.point[0]), a);
    sub3(x + l_.point(q.point[2]), x + l_.point(q.point[0]), b);
    sub3(x + l_.point(q.point[3]), x + l_.point(q.point[0]), c);
    cross3(b, c, bc);
    g[r] = q.scale * (a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2]);
  }
}

void CoplanarityConstraints::jacobian_pattern(std::vector<Entry>& out) const {
  for (int r = 0; r < rows(); ++r)
    for (int p : rows_[r].point)
      for (int k = 0; k < 3; ++k) out.push_back({r, l_.point(p) + k});
}

// dV/dx1 = b x c, dV/dx2 = c x a, dV/dx3 = a x b, dV/dx0 = -(their sum).
void CoplanarityConstraints::jacobian_values(const double* x, double* v) const {
  for (int r = 0; r < rows(); ++r) {
    const auto& q = rows_[r];
    double a[3], b[3], c[3], d[4][3];
    sub3(x + l_.point(q.point[1]), x + l_.point(q.point[0]), a);
    sub3(x + l_.point(q.point[2]), x + l_.point(q.point[0]), b);
    sub3(x + l_.point(q.point[3]), x + l_.point(q.point[0]), c);
    cross3(b, c, d[1]);
    cross3(c, a, d[2]);
    cross3(a, b, d[3]);
    for (int k = 0; k < 3; ++k) d[0][k] = -(d[1][k] + d[2][k] + d[3][k]);
    double* o = v + 12 * r;
    for (int p = 0; p < 4; ++p)
      for (int k = 0; k < 3; ++k) o[3 * p + k] = q.scale * d[p][k];
  }
}

// V is affine in each point, so only the 6 blocks between distinct points are nonzero.
static constexpr int kPairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

void CoplanarityConstraints::hessian_pattern(std::vector<Entry>& out) const {
  for (const auto& q : rows_)
    for (const auto& pr : kPairs)
      for (int s = 0; s < 3; ++s)
        for (int t = 0; t < 3; ++t)
          out.push_back(lower(l_.point(q.point[pr[0]]) + s, l_.point(q.point[pr[1]]) + t));
}

// With Q_ab = -[c]_x, Q_ac = [b]_x, Q_bc = -[a]_x (d^2 V / da db etc.) and x0 entering a, b
// and c with -1: H_12 = Q_ab, H_13 = Q_ac, H_23 = Q_bc, H_01 = -(Q_ba + Q_ca),
// H_02 = -(Q_ab + Q_cb), H_03 = -(Q_ac + Q_bc), H_00 = 0 (Q_ba = Q_ab^T).
void CoplanarityConstraints::hessian_values(const double* x, const double* lambda,
                                            double* v) const {
  for (int r = 0; r < rows(); ++r) {
    const auto& q = rows_[r];
    const double f = lambda[r] * q.scale;
    double a[3], b[3], c[3];
    sub3(x + l_.point(q.point[1]), x + l_.point(q.point[0]), a);
    sub3(x + l_.point(q.point[2]), x + l_.point(q.point[0]), b);
    sub3(x + l_.point(q.point[3]), x + l_.point(q.point[0]), c);
    const M3 qab = skew(c, -f), qac = skew(b, f), qbc = skew(a, -f);
    M3 blocks[6];
    for (int s = 0; s < 3; ++s)
      for (int t = 0; t < 3; ++t) {
        blocks[3][s][t] = qab[s][t];                      // (1, 2)
        blocks[4][s][t] = qac[s][t];                      // (1, 3)
        blocks[5][s][t] = qbc[s][t];                      // (2, 3)
        blocks[0][s][t] = -(qab[t][s] + qac[t][s]);       // (0, 1): -(Q_ba + Q_ca)
        blocks[1][s][t] = -(qab[s][t] + qbc[t][s]);       // (0, 2): -(Q_ab + Q_cb)
        blocks[2][s][t] = -(qac[s][t] + qbc[s][t]);       // (0, 3): -(Q_ac + Q_bc)
      }
    double* o = v + 54 * r;
    for (int p = 0; p < 6; ++p)
      for (int s = 0; s < 3; ++s)
        for (int t = 0; t < 3; ++t) *o++ = blocks[p][s][t];
  }
}

// ---------------------------------------------------------------- PointLeastSquares

PointLeastSquares::PointLeastSquares(std::string name, Layout layout, std::vector<Row> rows)
    : name_(std::move(name)), l_(layout), rows_(std::move(rows)) {
  std::map<std::pair<int, int>, double> h;
  for (const auto& r : rows_)
    for (const auto& [p, cp] : r.coeffs)
      for (const auto& [q, cq] : r.coeffs)
        if (p >= q) h[{p, q}] += 2.0 * r.weight * cp * cq;
  for (const auto& [pq, val] : h) {
    pairs_.push_back(pq);
    pair_values_.push_back(val);
  }
}

double PointLeastSquares::value(const double* x) const {
  double e = 0;
  for (const auto& r : rows_) {
    double d[3] = {-r.target[0], -r.target[1], -r.target[2]};
    for (const auto& [p, c] : r.coeffs)
      for (int k = 0; k < 3; ++k) d[k] += c * x[l_.point(p) + k];
    e += r.weight * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  }
  return e;
}

void PointLeastSquares::add_gradient(const double* x, double factor, double* grad) const {
  for (const auto& r : rows_) {
    double d[3] = {-r.target[0], -r.target[1], -r.target[2]};
    for (const auto& [p, c] : r.coeffs)
      for (int k = 0; k < 3; ++k) d[k] += c * x[l_.point(p) + k];
    const double s = 2.0 * factor * r.weight;
    for (const auto& [p, c] : r.coeffs)
      for (int k = 0; k < 3; ++k) grad[l_.point(p) + k] += s * c * d[k];
  }
}

void PointLeastSquares::hessian_pattern(std::vector<Entry>& out) const {
  for (const auto& [p, q] : pairs_)
    for (int k = 0; k < 3; ++k) out.push_back({l_.point(p) + k, l_.point(q) + k});
}

void PointLeastSquares::hessian_values(const double*, double factor, double* v) const {
  for (std::size_t i = 0; i < pairs_.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = factor * pair_values_[i];
}

std::shared_ptr<PointLeastSquares> make_position_term(
    Layout layout, const std::vector<std::array<double, 3>>& preferred,
    const std::vector<double>& weights) {
  std::vector<PointLeastSquares::Row> rows;
  for (std::size_t j = 0; j < preferred.size(); ++j) {
    const double w = weights.empty() ? 1.0 : weights[j];
    if (w == 0) continue;
    rows.push_back({{{static_cast<int>(j), 1.0}}, preferred[j], w});
  }
  return std::make_shared<PointLeastSquares>("position", layout, std::move(rows));
}

std::shared_ptr<PointLeastSquares> make_edge_vector_term(
    Layout layout, const std::vector<std::array<int, 2>>& edges,
    const std::vector<std::array<double, 3>>& preferred) {
  std::vector<PointLeastSquares::Row> rows;
  for (std::size_t e = 0; e < edges.size(); ++e)
    rows.push_back({{{edges[e][0], 1.0}, {edges[e][1], -1.0}}, preferred[e], 1.0});
  return std::make_shared<PointLeastSquares>("edge_vector", layout, std::move(rows));
}

std::shared_ptr<PointLeastSquares> make_fairness_term(
    Layout layout, const std::vector<std::vector<int>>& neighbours) {
  std::vector<PointLeastSquares::Row> rows;
  for (std::size_t j = 0; j < neighbours.size(); ++j) {
    if (neighbours[j].empty()) continue;
    PointLeastSquares::Row r;
    r.coeffs.push_back({static_cast<int>(j), 1.0});
    const double c = -1.0 / static_cast<double>(neighbours[j].size());
    for (int k : neighbours[j]) r.coeffs.push_back({k, c});
    rows.push_back(std::move(r));
  }
  return std::make_shared<PointLeastSquares>("fairness", layout, std::move(rows));
}

// ---------------------------------------------------------------- TangentPlaneTerm

double TangentPlaneTerm::value(const double* x) const {
  double e = 0;
  for (const auto& r : rows_) {
    const double* p = x + l_.point(r.point);
    const double d = r.normal[0] * p[0] + r.normal[1] * p[1] + r.normal[2] * p[2] - r.offset;
    e += r.weight * d * d;
  }
  return e;
}

void TangentPlaneTerm::add_gradient(const double* x, double factor, double* grad) const {
  for (const auto& r : rows_) {
    const double* p = x + l_.point(r.point);
    const double d = r.normal[0] * p[0] + r.normal[1] * p[1] + r.normal[2] * p[2] - r.offset;
    for (int k = 0; k < 3; ++k) grad[l_.point(r.point) + k] += 2.0 * factor * r.weight * d * r.normal[k];
  }
}

void TangentPlaneTerm::hessian_pattern(std::vector<Entry>& out) const {
  for (const auto& r : rows_)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b <= a; ++b) out.push_back({l_.point(r.point) + a, l_.point(r.point) + b});
}

void TangentPlaneTerm::hessian_values(const double*, double factor, double* v) const {
  for (const auto& r : rows_)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b <= a; ++b) *v++ = 2.0 * factor * r.weight * r.normal[a] * r.normal[b];
}

// ---------------------------------------------------------------- NormalTerm

double NormalTerm::value(const double* x) const {
  double e = 0;
  for (int i = 0; i < l_.planes; ++i)
    for (int k = 0; k < 3; ++k) {
      const double d = x[l_.normal(i) + k] - pref_[i][k];
      e += d * d;
    }
  return e;
}

void NormalTerm::add_gradient(const double* x, double factor, double* grad) const {
  for (int i = 0; i < l_.planes; ++i)
    for (int k = 0; k < 3; ++k) grad[l_.normal(i) + k] += 2.0 * factor * (x[l_.normal(i) + k] - pref_[i][k]);
}

void NormalTerm::hessian_pattern(std::vector<Entry>& out) const {
  for (int i = 0; i < l_.planes; ++i)
    for (int k = 0; k < 3; ++k) out.push_back({l_.normal(i) + k, l_.normal(i) + k});
}

void NormalTerm::hessian_values(const double*, double factor, double* v) const {
  std::fill(v, v + 3 * l_.planes, 2.0 * factor);
}

// ---------------------------------------------------------------- OffsetTerm

double OffsetTerm::value(const double* x) const {
  double e = 0;
  for (int i = 0; i < l_.planes; ++i) {
    const double d = x[l_.offset(i)] - pref_[i];
    e += d * d;
  }
  return e;
}

void OffsetTerm::add_gradient(const double* x, double factor, double* grad) const {
  for (int i = 0; i < l_.planes; ++i) grad[l_.offset(i)] += 2.0 * factor * (x[l_.offset(i)] - pref_[i]);
}

void OffsetTerm::hessian_pattern(std::vector<Entry>& out) const {
  for (int i = 0; i < l_.planes; ++i) out.push_back({l_.offset(i), l_.offset(i)});
}

void OffsetTerm::hessian_values(const double*, double factor, double* v) const {
  std::fill(v, v + l_.planes, 2.0 * factor);
}

// ---------------------------------------------------------------- SmoothnessTerm

SmoothnessTerm::SmoothnessTerm(Layout layout, const std::vector<std::vector<int>>& neighbours)
    : l_(layout) {
  for (std::size_t i = 0; i < neighbours.size(); ++i) {
    if (neighbours[i].empty()) continue;
    const double c = 1.0 / static_cast<double>(neighbours[i].size());
    for (int k : neighbours[i]) pairs_.push_back({static_cast<int>(i), k, c});
  }
}

double SmoothnessTerm::value(const double* x) const {
  double e = 0;
  for (const auto& p : pairs_) {
    const double* a = x + l_.normal(p.i);
    const double* b = x + l_.normal(p.k);
    e += p.c * (1.0 - (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]));
  }
  return e;
}

void SmoothnessTerm::add_gradient(const double* x, double factor, double* grad) const {
  for (const auto& p : pairs_)
    for (int k = 0; k < 3; ++k) {
      grad[l_.normal(p.i) + k] -= factor * p.c * x[l_.normal(p.k) + k];
      grad[l_.normal(p.k) + k] -= factor * p.c * x[l_.normal(p.i) + k];
    }
}

void SmoothnessTerm::hessian_pattern(std::vector<Entry>& out) const {
  for (const auto& p : pairs_)
    for (int k = 0; k < 3; ++k) {
      if (p.i == p.k)
        out.push_back({l_.normal(p.i) + k, l_.normal(p.i) + k});
      else
        out.push_back(lower(l_.normal(p.i) + k, l_.normal(p.k) + k));
    }
}

void SmoothnessTerm::hessian_values(const double*, double factor, double* v) const {
  for (const auto& p : pairs_)
    for (int k = 0; k < 3; ++k) *v++ = (p.i == p.k ? -2.0 : -1.0) * factor * p.c;
}

// ---------------------------------------------------------------- EdgeLengthTerm

double EdgeLengthTerm::value(const double* x) const {
  double e = 0;
  for (const auto& p : pairs_) {
    const double* a = x + l_.point(p.j);
    const double* b = x + l_.point(p.k);
    const double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    const double r = d0 * d0 + d1 * d1 + d2 * d2 - p.preferred;
    e += p.weight * r * r;
  }
  return e;
}

void EdgeLengthTerm::add_gradient(const double* x, double factor, double* grad) const {
  for (const auto& p : pairs_) {
    const double* a = x + l_.point(p.j);
    const double* b = x + l_.point(p.k);
    double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    const double r = d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - p.preferred;
    for (int k = 0; k < 3; ++k) {
      const double g = 4.0 * factor * p.weight * r * d[k];
      grad[l_.point(p.j) + k] += g;
      grad[l_.point(p.k) + k] -= g;
    }
  }
}

// Per pair: M = w (8 d d^T + 4 r I); blocks jj = kk = M, jk = -M. Lower triangle: the two
// diagonal blocks' lower halves (6 + 6) and the full off-diagonal block (9).
void EdgeLengthTerm::hessian_pattern(std::vector<Entry>& out) const {
  for (const auto& p : pairs_) {
    const int J = l_.point(p.j), K = l_.point(p.k);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b <= a; ++b) out.push_back({J + a, J + b});
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b <= a; ++b) out.push_back({K + a, K + b});
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) out.push_back(lower(J + a, K + b));
  }
}

void EdgeLengthTerm::hessian_values(const double* x, double factor, double* v) const {
  const int n = static_cast<int>(pairs_.size());
#pragma omp parallel for schedule(static) if (n > 20000)
  for (int i = 0; i < n; ++i) {
    const auto& p = pairs_[i];
    const double* a = x + l_.point(p.j);
    const double* b = x + l_.point(p.k);
    double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    const double r = d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - p.preferred;
    const double s = factor * p.weight;
    double M[3][3];
    for (int u = 0; u < 3; ++u)
      for (int w = 0; w < 3; ++w) M[u][w] = s * (8.0 * d[u] * d[w] + (u == w ? 4.0 * r : 0.0));
    double* o = v + 21 * i;
    for (int u = 0; u < 3; ++u)
      for (int w = 0; w <= u; ++w) *o++ = M[u][w];
    for (int u = 0; u < 3; ++u)
      for (int w = 0; w <= u; ++w) *o++ = M[u][w];
    for (int u = 0; u < 3; ++u)
      for (int w = 0; w < 3; ++w) *o++ = -M[u][w];
  }
}

}  // namespace facet::vtpi
