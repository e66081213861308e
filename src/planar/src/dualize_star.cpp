#include "facet/planar/dualize_star.h"

#include <algorithm>

namespace facet::planar::detail {

using vtpi::Entry;

namespace {
using V3 = std::array<double, 3>;
V3 minus(const double* x, const V3& c) { return {x[0] - c[0], x[1] - c[1], x[2] - c[2]}; }
V3 at(const double* x) { return {x[0], x[1], x[2]}; }
V3 cross(const V3& u, const V3& v) {
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}
double dot(const V3& u, const V3& v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; }
}  // namespace

void StarFaceConstraints::eval(const double* x, double* g) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const Row& w = rows_[r];
    g[r] = dot(w.direction, cross(minus(x + l_.point(w.a), w.centre), minus(x + l_.point(w.b), w.centre)));
  }
}

void StarFaceConstraints::jacobian_pattern(std::vector<Entry>& out) const {
  for (std::size_t r = 0; r < rows_.size(); ++r)
    for (int p : {rows_[r].a, rows_[r].b})
      for (int k = 0; k < 3; ++k) out.push_back({static_cast<int>(r), l_.point(p) + k});
}

void StarFaceConstraints::jacobian_values(const double* x, double* v) const {
  // d/da (d . (a' x b')) = b' x d, d/db = d x a'  (a' = a - c, b' = b - c).
  for (const Row& w : rows_) {
    const V3 a = minus(x + l_.point(w.a), w.centre), b = minus(x + l_.point(w.b), w.centre);
    const V3 ga = cross(b, w.direction), gb = cross(w.direction, a);
    for (int k = 0; k < 3; ++k) *v++ = ga[k];
    for (int k = 0; k < 3; ++k) *v++ = gb[k];
  }
}

void StarFaceConstraints::hessian_pattern(std::vector<Entry>& out) const {
  // d^2 g / da_k db_l = d . (e_k x e_l): the six entries k != l, lower triangle.
  for (const Row& w : rows_)
    for (int k = 0; k < 3; ++k)
      for (int m = 0; m < 3; ++m) {
        if (k == m) continue;
        const int i = l_.point(w.a) + k, j = l_.point(w.b) + m;
        out.push_back({std::max(i, j), std::min(i, j)});
      }
}

void StarFaceConstraints::hessian_values(const double*, const double* lambda, double* v) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const V3& d = rows_[r].direction;
    for (int k = 0; k < 3; ++k)
      for (int m = 0; m < 3; ++m) {
        if (k == m) continue;
        V3 ek{0, 0, 0}, em{0, 0, 0};
        ek[k] = 1, em[m] = 1;
        *v++ = lambda[r] * dot(d, cross(ek, em));
      }
  }
}

// g = d . (a x b + b x c + c x a): three pairs, each bilinear like a star row with centre 0.
void OrientedTriangleConstraints::eval(const double* x, double* g) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const Row& w = rows_[r];
    const V3 a = at(x + l_.point(w.a));
    g[r] = dot(w.direction, cross(minus(x + l_.point(w.b), a), minus(x + l_.point(w.c), a)));
  }
}

void OrientedTriangleConstraints::jacobian_pattern(std::vector<Entry>& out) const {
  for (std::size_t r = 0; r < rows_.size(); ++r)
    for (int p : {rows_[r].a, rows_[r].b, rows_[r].c})
      for (int k = 0; k < 3; ++k) out.push_back({static_cast<int>(r), l_.point(p) + k});
}

void OrientedTriangleConstraints::jacobian_values(const double* x, double* v) const {
  // dg/da = (b - c) x d, dg/db = (c - a) x d, dg/dc = (a - b) x d.
  for (const Row& w : rows_) {
    const V3 a = at(x + l_.point(w.a)), b = at(x + l_.point(w.b)), c = at(x + l_.point(w.c));
    for (const V3& g : {cross(minus(b.data(), c), w.direction), cross(minus(c.data(), a), w.direction),
                        cross(minus(a.data(), b), w.direction)})
      for (int k = 0; k < 3; ++k) *v++ = g[k];
  }
}

void OrientedTriangleConstraints::hessian_pattern(std::vector<Entry>& out) const {
  // Per pair (p, q) in (a, b), (b, c), (c, a): d^2 g / dp_k dq_m = d . (e_k x e_m), k != m.
  for (const Row& w : rows_)
    for (const auto& [p, q] : {std::pair{w.a, w.b}, std::pair{w.b, w.c}, std::pair{w.c, w.a}})
      for (int k = 0; k < 3; ++k)
        for (int m = 0; m < 3; ++m) {
          if (k == m) continue;
          const int i = l_.point(p) + k, j = l_.point(q) + m;
          out.push_back({std::max(i, j), std::min(i, j)});
        }
}

void OrientedTriangleConstraints::hessian_values(const double*, const double* lambda, double* v) const {
  // d . (e_k x e_m) = +d_j for (k, m, j) a cyclic permutation of (0, 1, 2), -d_j otherwise.
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const V3& d = rows_[r].direction;
    for (int pair = 0; pair < 3; ++pair)
      for (int k = 0; k < 3; ++k)
        for (int m = 0; m < 3; ++m) {
          if (k == m) continue;
          const int j = 3 - k - m;
          *v++ = lambda[r] * ((m == (k + 1) % 3) ? d[j] : -d[j]);
        }
  }
}

}  // namespace facet::planar::detail
