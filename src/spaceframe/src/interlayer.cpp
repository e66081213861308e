// Section 5.1: the inter-layer intersection constraints as engine blocks.
#include "facet/spaceframe/detail/interlayer.h"

#include <algorithm>
#include <limits>

namespace facet::spaceframe {

using namespace facet::vtpi;
namespace {

Entry lower_entry(int a, int b) { return a >= b ? Entry{a, b} : Entry{b, a}; }

}  // namespace

// ---------------------------------------------------------------- vertex intersection

void VertexIntersectionConstraints::eval(const double* x, double* g) const {
  for (int r = 0; r < rows(); ++r) {
    const Row& w = rows_[r];
    const double* p = x + l_.point(w.point);
    g[r] = w.normal[0] * (p[0] - w.corner[0]) + w.normal[1] * (p[1] - w.corner[1]) +
           w.normal[2] * (p[2] - w.corner[2]);
  }
}

void VertexIntersectionConstraints::jacobian_pattern(std::vector<Entry>& out) const {
  for (int r = 0; r < rows(); ++r)
    for (int k = 0; k < 3; ++k) out.push_back({r, l_.point(rows_[r].point) + k});
}

void VertexIntersectionConstraints::jacobian_values(const double*, double* v) const {
  for (int r = 0; r < rows(); ++r)
    for (int k = 0; k < 3; ++k) v[3 * r + k] = rows_[r].normal[k];
}

// ---------------------------------------------------------------- face intersection

void FaceIntersectionConstraints::eval(const double* x, double* g) const {
  for (int r = 0; r < rows(); ++r) g[r] = x[l_.offset(rows_[r])];
}

void FaceIntersectionConstraints::jacobian_pattern(std::vector<Entry>& out) const {
  for (int r = 0; r < rows(); ++r) out.push_back({r, l_.offset(rows_[r])});
}

void FaceIntersectionConstraints::jacobian_values(const double*, double* v) const {
  std::fill(v, v + rows(), 1.0);
}

// ---------------------------------------------------------------- edge intersection

double edge_intersection_value(const std::array<double, 3>& a, const std::array<double, 3>& b,
                               const std::array<double, 3>& r, const std::array<double, 3>& l) {
  const double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double u[3] = {r[0] - a[0], r[1] - a[1], r[2] - a[2]};
  const double w[3] = {l[0] - a[0], l[1] - a[1], l[2] - a[2]};
  // d . (u x w)
  return d[0] * (u[1] * w[2] - u[2] * w[1]) + d[1] * (u[2] * w[0] - u[0] * w[2]) +
         d[2] * (u[0] * w[1] - u[1] * w[0]);
}

void EdgeIntersectionConstraints::eval(const double* x, double* g) const {
  for (int r = 0; r < rows(); ++r) {
    const Row& e = rows_[r];
    const double* pr = x + l_.point(e.right);
    const double* pl = x + l_.point(e.left);
    g[r] = e.scale * edge_intersection_value(e.a, e.b, {pr[0], pr[1], pr[2]}, {pl[0], pl[1], pl[2]});
  }
}

// Per row: 3 entries for the right point (w x d), 3 for the left point (d x u).
void EdgeIntersectionConstraints::jacobian_pattern(std::vector<Entry>& out) const {
  for (int r = 0; r < rows(); ++r) {
    for (int k = 0; k < 3; ++k) out.push_back({r, l_.point(rows_[r].right) + k});
    for (int k = 0; k < 3; ++k) out.push_back({r, l_.point(rows_[r].left) + k});
  }
}

void EdgeIntersectionConstraints::jacobian_values(const double* x, double* v) const {
  for (int r = 0; r < rows(); ++r) {
    const Row& e = rows_[r];
    const double* pr = x + l_.point(e.right);
    const double* pl = x + l_.point(e.left);
    const double d[3] = {e.scale * (e.b[0] - e.a[0]), e.scale * (e.b[1] - e.a[1]),
                         e.scale * (e.b[2] - e.a[2])};
    const double u[3] = {pr[0] - e.a[0], pr[1] - e.a[1], pr[2] - e.a[2]};
    const double w[3] = {pl[0] - e.a[0], pl[1] - e.a[1], pl[2] - e.a[2]};
    double* o = v + 6 * r;
    // dg/du = w x d
    o[0] = w[1] * d[2] - w[2] * d[1];
    o[1] = w[2] * d[0] - w[0] * d[2];
    o[2] = w[0] * d[1] - w[1] * d[0];
    // dg/dw = d x u
    o[3] = d[1] * u[2] - d[2] * u[1];
    o[4] = d[2] * u[0] - d[0] * u[2];
    o[5] = d[0] * u[1] - d[1] * u[0];
  }
}

// d^2 g / (du_k dw_l) = eps_klm d_m: the six off-diagonal (k != l) entries per row.
namespace {
constexpr int kPairs[6][2] = {{0, 1}, {1, 0}, {0, 2}, {2, 0}, {1, 2}, {2, 1}};
}

void EdgeIntersectionConstraints::hessian_pattern(std::vector<Entry>& out) const {
  for (const Row& e : rows_)
    for (const auto& kl : kPairs)
      out.push_back(lower_entry(l_.point(e.right) + kl[0], l_.point(e.left) + kl[1]));
}

void EdgeIntersectionConstraints::hessian_values(const double*, const double* lambda,
                                                 double* v) const {
  for (int r = 0; r < rows(); ++r) {
    const Row& e = rows_[r];
    const double d[3] = {e.b[0] - e.a[0], e.b[1] - e.a[1], e.b[2] - e.a[2]};
    const double L = e.scale * lambda[r];
    double* o = v + 6 * r;
    o[0] = L * d[2];   // (0,1): eps_012 d_2
    o[1] = -L * d[2];  // (1,0)
    o[2] = -L * d[1];  // (0,2): eps_021 d_1
    o[3] = L * d[1];   // (2,0)
    o[4] = L * d[0];   // (1,2): eps_120 d_0
    o[5] = -L * d[0];  // (2,1)
  }
}

// ---------------------------------------------------------------- separation

void PlaneSideConstraints::eval(const double* x, double* g) const {
  for (int r = 0; r < rows(); ++r) {
    const Row& w = rows_[r];
    const double* n = x + l_.normal(w.plane);
    const double* y = w.point >= 0 ? x + l_.point(w.point) : w.q.data();
    double v = -x[l_.offset(w.plane)];
    for (int k = 0; k < 3; ++k) v += n[k] * (y[k] - w.anchor[k]);
    g[r] = w.sign * v;
  }
}

// Per row: 3 normal entries, 1 offset entry, and 3 point entries for a node.
void PlaneSideConstraints::jacobian_pattern(std::vector<Entry>& out) const {
  for (int r = 0; r < rows(); ++r) {
    const Row& w = rows_[r];
    for (int k = 0; k < 3; ++k) out.push_back({r, l_.normal(w.plane) + k});
    out.push_back({r, l_.offset(w.plane)});
    if (w.point >= 0)
      for (int k = 0; k < 3; ++k) out.push_back({r, l_.point(w.point) + k});
  }
}

void PlaneSideConstraints::jacobian_values(const double* x, double* v) const {
  for (int r = 0; r < rows(); ++r) {
    const Row& w = rows_[r];
    const double* n = x + l_.normal(w.plane);
    const double* y = w.point >= 0 ? x + l_.point(w.point) : w.q.data();
    for (int k = 0; k < 3; ++k) *v++ = w.sign * (y[k] - w.anchor[k]);
    *v++ = -w.sign;
    if (w.point >= 0)
      for (int k = 0; k < 3; ++k) *v++ = w.sign * n[k];
  }
}

// d^2 g / dn_k dy_k = sign (identity), for node rows only.
void PlaneSideConstraints::hessian_pattern(std::vector<Entry>& out) const {
  for (const Row& w : rows_)
    if (w.point >= 0)
      for (int k = 0; k < 3; ++k) out.push_back(lower_entry(l_.normal(w.plane) + k, l_.point(w.point) + k));
}

void PlaneSideConstraints::hessian_values(const double*, const double* lambda, double* v) const {
  for (int r = 0; r < rows(); ++r)
    if (rows_[r].point >= 0)
      for (int k = 0; k < 3; ++k) *v++ = lambda[r] * rows_[r].sign;
}

}  // namespace facet::spaceframe
