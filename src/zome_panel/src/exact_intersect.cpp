// Exact panel-panel intersection for the growing (Section 10.2, Figure 10.6).
#include "exact_intersect.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace facet::zome_panel::detail {

using zome::GVec;
using zome::Golden;
using zome::ZVec;

PanelGeom make_geom(int sides, const std::array<int, 4>& ids, const std::array<ZVec, 4>& z) {
  PanelGeom g;
  g.sides = sides;
  g.ids = ids;
  g.z = z;
  g.lo = {1e300, 1e300, 1e300};
  g.hi = {-1e300, -1e300, -1e300};
  for (int i = 0; i < sides; ++i) {
    g.d[i] = z[i].to_double();
    for (int k = 0; k < 3; ++k) {
      g.lo[k] = std::min(g.lo[k], g.d[i][k]);
      g.hi[k] = std::max(g.hi[k], g.d[i][k]);
    }
  }
  return g;
}

namespace {

GVec gv(const ZVec& v) { return v.to_golden(); }
GVec neg(const GVec& v) { return {-v[0], -v[1], -v[2]}; }
GVec add(const GVec& a, const GVec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

/// r strictly inside the sector spanned by e1, e2 (angle < 180), n = e1 x e2.
bool strictly_inside(const GVec& e1, const GVec& e2, const GVec& n, const GVec& r) {
  return zome::dot(zome::cross(e1, r), n).sign() > 0 && zome::dot(zome::cross(r, e2), n).sign() > 0;
}
/// r in the closed sector (r assumed in the sector's plane).
bool closed_inside(const GVec& e1, const GVec& e2, const GVec& n, const GVec& r) {
  return zome::dot(zome::cross(e1, r), n).sign() >= 0 && zome::dot(zome::cross(r, e2), n).sign() >= 0;
}
bool same_direction(const GVec& a, const GVec& b) {
  return zome::parallel(a, b) && zome::dot(a, b).sign() > 0;
}

/// The two edge vectors of panel g at its corner i (to the next and the previous corner).
std::array<GVec, 2> spans(const PanelGeom& g, int i) {
  const int n = g.sides;
  return {gv(g.z[(i + 1) % n] - g.z[i]), gv(g.z[(i + n - 1) % n] - g.z[i])};
}

/// Node-based test at a shared corner (p's corner i = q's corner j). `allowed` (if non-null)
/// is the direction of a shared edge from that node.
bool node_intersect(const PanelGeom& p, int i, const PanelGeom& q, int j, const GVec* allowed) {
  auto [e1, e2] = spans(p, i);
  auto [f1, f2] = spans(q, j);
  const GVec np = zome::cross(e1, e2), nq = zome::cross(f1, f2);
  auto allowed_ray = [&](const GVec& r) { return allowed && same_direction(r, *allowed); };
  if (zome::parallel(np, nq)) {  // coplanar (they share the node)
    const std::array<GVec, 6> probes{add(e1, e2), add(f1, f2), add(e1, f1),
                                     add(e1, f2), add(e2, f1), add(e2, f2)};
    for (const GVec& r : probes)
      if (!zome::is_zero(r) && strictly_inside(e1, e2, np, r) && strictly_inside(f1, f2, nq, r))
        return true;
    for (const GVec& a : {e1, e2})
      for (const GVec& b : {f1, f2})
        if (same_direction(a, b) && !allowed_ray(a)) return true;
    return false;
  }
  const GVec t = zome::cross(np, nq);
  for (const GVec& r : {t, neg(t)})
    if (closed_inside(e1, e2, np, r) && closed_inside(f1, f2, nq, r) && !allowed_ray(r))
      return true;
  return false;
}

/// Separating axis test on all candidate axes (normals, in-plane edge normals, edge crosses);
/// doubles first, exact only where the doubles cannot separate with a safe margin.
bool sat_intersect(const PanelGeom& p, const PanelGeom& q) {
  using D3 = std::array<double, 3>;
  auto dsub = [](const D3& a, const D3& b) { return D3{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto dcross = [](const D3& a, const D3& b) {
    return D3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  auto ddot = [](const D3& a, const D3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  // Doubles relative to p's first corner; the axes in the order of the exact ones below.
  std::array<D3, 4> pd, qd, pde, qde;
  for (int i = 0; i < p.sides; ++i) pd[i] = dsub(p.d[i], p.d[0]);
  for (int i = 0; i < q.sides; ++i) qd[i] = dsub(q.d[i], p.d[0]);
  for (int i = 0; i < p.sides; ++i) pde[i] = dsub(pd[(i + 1) % p.sides], pd[i]);
  for (int i = 0; i < q.sides; ++i) qde[i] = dsub(qd[(i + 1) % q.sides], qd[i]);
  const D3 npd = dcross(pde[0], pde[1]), nqd = dcross(qde[0], qde[1]);
  std::array<D3, 2 + 4 + 4 + 16> dax;
  int na = 0;
  dax[na++] = npd;
  dax[na++] = nqd;
  for (int i = 0; i < p.sides; ++i) dax[na++] = dcross(npd, pde[i]);
  for (int i = 0; i < q.sides; ++i) dax[na++] = dcross(nqd, qde[i]);
  for (int i = 0; i < p.sides; ++i)
    for (int j = 0; j < q.sides; ++j) dax[na++] = dcross(pde[i], qde[j]);
  // Double filter (rounding is ~1e-12 at these magnitudes): separated on an axis by more than
  // 1e-7 -> disjoint; overlapping by more than that on every axis -> they intersect (no axis
  // separates them, and the axes are all the separating-axis test needs). An axis of length
  // between 1e-9 (zero, up to rounding) and 1e-6 is left to the exact test.
  bool overlap_everywhere = true;
  for (int a = 0; a < na; ++a) {
    const D3& ad = dax[a];
    const double len = std::sqrt(ddot(ad, ad));
    if (!(len > 1e-6)) {
      if (len > 1e-9) overlap_everywhere = false;
      continue;
    }
    double pmin = 1e300, pmax = -1e300, qmin = 1e300, qmax = -1e300;
    for (int i = 0; i < p.sides; ++i) {
      const double x = ddot(ad, pd[i]) / len;
      pmin = std::min(pmin, x), pmax = std::max(pmax, x);
    }
    for (int i = 0; i < q.sides; ++i) {
      const double x = ddot(ad, qd[i]) / len;
      qmin = std::min(qmin, x), qmax = std::max(qmax, x);
    }
    if (pmax < qmin - 1e-7 || qmax < pmin - 1e-7) return false;
    if (!(pmax > qmin + 1e-7 && qmax > pmin + 1e-7)) overlap_everywhere = false;
  }
  if (overlap_everywhere) return true;
  // Exact data relative to p's first corner keeps the golden coefficients small.
  const ZVec o = p.z[0];
  std::array<GVec, 4> pz, qz, pe, qe;
  for (int i = 0; i < p.sides; ++i) pz[i] = gv(p.z[i] - o);
  for (int i = 0; i < q.sides; ++i) qz[i] = gv(q.z[i] - o);
  for (int i = 0; i < p.sides; ++i) pe[i] = add(pz[(i + 1) % p.sides], neg(pz[i]));
  for (int i = 0; i < q.sides; ++i) qe[i] = add(qz[(i + 1) % q.sides], neg(qz[i]));
  const GVec np = zome::cross(pe[0], pe[1]), nq = zome::cross(qe[0], qe[1]);
  std::vector<GVec> axes;
  axes.reserve(std::size_t(na));
  axes.push_back(np);
  axes.push_back(nq);
  for (int i = 0; i < p.sides; ++i) axes.push_back(zome::cross(np, pe[i]));
  for (int i = 0; i < q.sides; ++i) axes.push_back(zome::cross(nq, qe[i]));
  for (int i = 0; i < p.sides; ++i)
    for (int j = 0; j < q.sides; ++j) axes.push_back(zome::cross(pe[i], qe[j]));
  for (const GVec& ag : axes) {
    if (zome::is_zero(ag)) continue;
    Golden pmin = zome::dot(ag, pz[0]), pmax = pmin, qmin = zome::dot(ag, qz[0]), qmax = qmin;
    for (int i = 1; i < p.sides; ++i) {
      const Golden x = zome::dot(ag, pz[i]);
      if (x < pmin) pmin = x;
      if (pmax < x) pmax = x;
    }
    for (int i = 1; i < q.sides; ++i) {
      const Golden x = zome::dot(ag, qz[i]);
      if (x < qmin) qmin = x;
      if (qmax < x) qmax = x;
    }
    if (pmax < qmin || qmax < pmin) return false;
  }
  return true;
}

/// Squared distance from c to the segment a-b (doubles).
double segment_distance2(const std::array<double, 3>& c, const std::array<double, 3>& a,
                         const std::array<double, 3>& b) {
  std::array<double, 3> ab{}, ac{};
  double ll = 0, t = 0;
  for (int k = 0; k < 3; ++k) {
    ab[k] = b[k] - a[k], ac[k] = c[k] - a[k];
    ll += ab[k] * ab[k], t += ab[k] * ac[k];
  }
  t = ll > 0 ? std::clamp(t / ll, 0.0, 1.0) : 0.0;
  double d2 = 0;
  for (int k = 0; k < 3; ++k) d2 += (ac[k] - t * ab[k]) * (ac[k] - t * ab[k]);
  return d2;
}

/// Corners of `balls` closer than `limit` to an edge of `edges` not ending in them.
bool corners_near_edges(const PanelGeom& balls, const PanelGeom& edges, double limit2) {
  for (int i = 0; i < balls.sides; ++i)
    for (int e = 0; e < edges.sides; ++e) {
      const int a = e, b = (e + 1) % edges.sides;
      if (balls.ids[i] == edges.ids[a] || balls.ids[i] == edges.ids[b]) continue;
      if (segment_distance2(balls.d[i], edges.d[a], edges.d[b]) < limit2) return true;
    }
  return false;
}

}  // namespace

bool ball_clash(const PanelGeom& p, const PanelGeom* q, double radius) {
  const double limit = radius + 1e-9;
  if (!q) return corners_near_edges(p, p, limit * limit);
  for (int k = 0; k < 3; ++k)
    if (p.hi[k] < q->lo[k] - limit || q->hi[k] < p.lo[k] - limit) return false;
  return corners_near_edges(p, *q, limit * limit) || corners_near_edges(*q, p, limit * limit);
}

bool panels_intersect(const PanelGeom& p, const PanelGeom& q) {
  for (int k = 0; k < 3; ++k)
    if (p.hi[k] < q.lo[k] - 1e-7 || q.hi[k] < p.lo[k] - 1e-7) return false;
  int shared = 0;
  std::array<std::pair<int, int>, 4> at{};
  for (int i = 0; i < p.sides; ++i)
    for (int j = 0; j < q.sides; ++j)
      if (p.ids[i] == q.ids[j]) at[shared++] = {i, j};
  if (shared == 0) return sat_intersect(p, q);
  if (shared > 2) return true;
  if (shared == 1) return node_intersect(p, at[0].first, q, at[0].second, nullptr);
  // Two shared nodes: allowed only as an edge of both.
  const auto [i0, j0] = at[0];
  const auto [i1, j1] = at[1];
  const bool edge_p = (i1 - i0 + p.sides) % p.sides == 1 || (i0 - i1 + p.sides) % p.sides == 1;
  const bool edge_q = (j1 - j0 + q.sides) % q.sides == 1 || (j0 - j1 + q.sides) % q.sides == 1;
  if (!edge_p || !edge_q) return true;
  const GVec dir = gv(p.z[i1] - p.z[i0]);
  return node_intersect(p, i0, q, j0, &dir);
}

}  // namespace facet::zome_panel::detail
