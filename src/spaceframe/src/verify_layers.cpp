// layers_apart and struts_clear of a space frame from coordinates alone (verify_layers.h): a
// segment against a planar polygon, in the polygon's plane, by the crossing number; bounding
// boxes by a sweep along x. Plain code of its own, nothing of the algorithm or of CGAL.
#include "facet/spaceframe/verify_layers.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace facet::spaceframe {

namespace {

using Vec2 = Eigen::Vector2d;

/// A polygon prepared for the test: plane (unit normal n through c), half-thickness `slab`,
/// in-plane axes u, w and the corners in them.
struct Plate {
  std::vector<Vec3> p;
  Vec3 n = Vec3::Zero(), c = Vec3::Zero(), u = Vec3::Zero(), w = Vec3::Zero();
  double slab = 0;
  std::vector<Vec2> q;
  bool area = false;  ///< false: no area, not tested
  Vec3 lo, hi;        ///< bounding box, widened by the slab
};

Plate make_plate(std::vector<Vec3> corners) {
  Plate P;
  P.p = std::move(corners);
  const std::size_t k = P.p.size();
  for (const Vec3& x : P.p) P.c += x;
  P.c /= static_cast<double>(std::max<std::size_t>(k, 1));
  for (std::size_t i = 0; i < k; ++i) P.n += (P.p[i] - P.c).cross(P.p[(i + 1) % k] - P.c);  // Newell
  P.lo = P.hi = k ? P.p[0] : Vec3::Zero();
  double extent = 0;
  for (const Vec3& x : P.p) P.lo = P.lo.cwiseMin(x), P.hi = P.hi.cwiseMax(x);
  extent = (P.hi - P.lo).norm();
  const double len = P.n.norm();
  if (!(len > 1e-14 * extent * extent)) return P;
  P.area = true;
  P.n /= len;
  P.u = (std::abs(P.n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(P.n).normalized();
  P.w = P.n.cross(P.u);
  for (const Vec3& x : P.p) {
    P.slab = std::max(P.slab, std::abs(P.n.dot(x - P.c)));
    P.q.emplace_back(P.u.dot(x - P.c), P.w.dot(x - P.c));
  }
  P.slab += 1e-12 * extent;
  P.lo.array() -= P.slab, P.hi.array() += P.slab;
  return P;
}

int sign(double v) { return (v > 0) - (v < 0); }
double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}
bool in_box(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}
/// Closed segments ab and cd of the plane meet (a crossing, a touching end or an overlap).
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = sign(orient(a, b, c)), o2 = sign(orient(a, b, d));
  const int o3 = sign(orient(c, d, a)), o4 = sign(orient(c, d, b));
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && in_box(a, b, c)) || (o2 == 0 && in_box(a, b, d)) ||
         (o3 == 0 && in_box(c, d, a)) || (o4 == 0 && in_box(c, d, b));
}
/// Point strictly inside the polygon q by the crossing number (even-odd); points on its outline
/// are found by segments_meet.
bool inside(const Vec2& p, const std::vector<Vec2>& q) {
  bool in = false;
  for (std::size_t i = 0, j = q.size() - 1; i < q.size(); j = i++)
    if ((q[i].y() > p.y()) != (q[j].y() > p.y()) &&
        p.x() < (q[j].x() - q[i].x()) * (p.y() - q[i].y()) / (q[j].y() - q[i].y()) + q[i].x())
      in = !in;
  return in;
}

/// The closed segment ab meets the polygon P: its part inside P's slab, seen in P's plane, has
/// an end inside the outline or meets it.
bool segment_meets(const Vec3& a, const Vec3& b, const Plate& P) {
  const double da = P.n.dot(a - P.c), db = P.n.dot(b - P.c);
  if ((da > P.slab && db > P.slab) || (da < -P.slab && db < -P.slab)) return false;
  double t0 = 0, t1 = 1;
  if (da != db) {
    double s0 = (-P.slab - da) / (db - da), s1 = (P.slab - da) / (db - da);
    if (s0 > s1) std::swap(s0, s1);
    t0 = std::max(0.0, s0), t1 = std::min(1.0, s1);
    if (t0 > t1) return false;
  }
  const Vec3 x0 = a + t0 * (b - a), x1 = a + t1 * (b - a);
  const Vec2 A(P.u.dot(x0 - P.c), P.w.dot(x0 - P.c)), B(P.u.dot(x1 - P.c), P.w.dot(x1 - P.c));
  if (inside(A, P.q) || inside(B, P.q)) return true;
  for (std::size_t i = 0; i < P.q.size(); ++i)
    if (segments_meet(A, B, P.q[i], P.q[(i + 1) % P.q.size()])) return true;
  return false;
}

/// Two polygons meet exactly when an edge of one meets the other: their intersection is a
/// nonempty compact set, and its extreme points (on the planes' common line, or its boundary in
/// a common plane) lie on the outline of one of them.
bool plates_meet(const Plate& P, const Plate& T) {
  for (std::size_t i = 0; i < P.p.size(); ++i)
    if (segment_meets(P.p[i], P.p[(i + 1) % P.p.size()], T)) return true;
  for (std::size_t i = 0; i < T.p.size(); ++i)
    if (segment_meets(T.p[i], T.p[(i + 1) % T.p.size()], P)) return true;
  return false;
}

struct Box {
  Vec3 lo, hi;
};
bool overlap(const Box& a, const Box& b) {
  return (a.lo.array() <= b.hi.array()).all() && (b.lo.array() <= a.hi.array()).all();
}

/// Calls f(i, k) for every pair of boxes A[i], B[k] that overlap, once. Sweep along x over both
/// lists sorted by lo.x: the box that starts first scans the other list's boxes that start
/// before it ends. `all_pairs`: every pair, unfiltered.
template <class F>
void box_pairs(const std::vector<Box>& A, const std::vector<Box>& B, bool all_pairs, F f) {
  if (all_pairs) {
    for (std::size_t i = 0; i < A.size(); ++i)
      for (std::size_t k = 0; k < B.size(); ++k) f(static_cast<int>(i), static_cast<int>(k));
    return;
  }
  auto order = [](const std::vector<Box>& v) {
    std::vector<int> o(v.size());
    std::iota(o.begin(), o.end(), 0);
    std::sort(o.begin(), o.end(), [&](int x, int y) { return v[x].lo.x() < v[y].lo.x(); });
    return o;
  };
  const std::vector<int> oa = order(A), ob = order(B);
  std::size_t ia = 0, ib = 0;
  while (ia < oa.size() && ib < ob.size()) {
    const Box &a = A[oa[ia]], &b = B[ob[ib]];
    if (a.lo.x() <= b.lo.x()) {
      for (std::size_t k = ib; k < ob.size() && B[ob[k]].lo.x() <= a.hi.x(); ++k)
        if (overlap(a, B[ob[k]])) f(oa[ia], ob[k]);
      ++ia;
    } else {
      for (std::size_t k = ia; k < oa.size() && A[oa[k]].lo.x() <= b.hi.x(); ++k)
        if (overlap(A[oa[k]], b)) f(oa[k], ob[ib]);
      ++ib;
    }
  }
}

}  // namespace

LayerClearance verify_layer_clearance(const std::vector<Vec3>& primal_points,
                                      const std::vector<std::array<int, 3>>& triangles,
                                      const std::vector<Vec3>& dual_points,
                                      const std::vector<std::vector<int>>& dual_faces,
                                      const std::vector<std::array<int, 2>>& struts, bool all_pairs) {
  std::vector<Plate> tri, face;
  std::vector<Box> tri_box, face_box, strut_box;
  std::vector<int> face_id;  // faces with an area
  for (const auto& t : triangles) {
    tri.push_back(make_plate({primal_points[t[0]], primal_points[t[1]], primal_points[t[2]]}));
    tri_box.push_back({tri.back().lo, tri.back().hi});
  }
  for (std::size_t f = 0; f < dual_faces.size(); ++f) {
    std::vector<Vec3> corners;
    for (int k : dual_faces[f]) corners.push_back(dual_points[k]);
    Plate P = make_plate(std::move(corners));
    if (!P.area) continue;
    face.push_back(std::move(P));
    face_box.push_back({face.back().lo, face.back().hi});
    face_id.push_back(static_cast<int>(f));
  }
  for (const auto& [i, j] : struts) {
    const Vec3 &a = primal_points[i], &b = dual_points[j];
    strut_box.push_back({a.cwiseMin(b), a.cwiseMax(b)});
  }
  LayerClearance out;
  box_pairs(face_box, tri_box, all_pairs, [&](int f, int t) {
    if (tri[t].area && plates_meet(face[f], tri[t])) out.face_triangle.push_back({face_id[f], t});
  });
  box_pairs(strut_box, tri_box, all_pairs, [&](int s, int t) {
    const auto& c = triangles[t];
    const int i = struts[s][0];
    if (c[0] == i || c[1] == i || c[2] == i || !tri[t].area) return;
    if (segment_meets(primal_points[i], dual_points[struts[s][1]], tri[t]))
      out.strut_triangle.push_back({s, t});
  });
  box_pairs(strut_box, face_box, all_pairs, [&](int s, int f) {
    const Vec3& end = dual_points[struts[s][1]];
    if (std::find(face[f].p.begin(), face[f].p.end(), end) != face[f].p.end()) return;
    if (segment_meets(primal_points[struts[s][0]], end, face[f]))
      out.strut_face.push_back({s, face_id[f]});
  });
  for (auto* v : {&out.face_triangle, &out.strut_triangle, &out.strut_face}) std::sort(v->begin(), v->end());
  return out;
}

}  // namespace facet::spaceframe
