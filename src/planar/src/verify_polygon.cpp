// Simple-polygon and face-pair tests of the fabrication checks (see verify_polygon.h): the
// definition of a simple polygon tested edge pair by edge pair, and an ear clipping and triangle
// pair test of their own, nothing of core's triangulation code. The only CGAL translation unit
// of the verification (build time).
#include "facet/planar/verify_polygon.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <iterator>
#include <set>

namespace facet::planar {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

/// The corners projected along the coordinate axis closest to the normal of their least-squares
/// plane (covariance eigenvector of the smallest eigenvalue; double precision only picks the
/// axis, and it is defined for bow-ties, whose Newell normal may vanish). Dropping a coordinate
/// is exact, so the predicates decide on the coordinates as written; a parallel projection onto a
/// plane not perpendicular to the polygon's keeps a planar polygon simple or not simple.
std::vector<K::Point_2> project(const std::vector<Vec3>& points, const std::vector<int>& cycle) {
  Vec3 c = Vec3::Zero();
  for (int i : cycle) c += points[i];
  c /= static_cast<double>(cycle.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : cycle) cov += (points[i] - c) * (points[i] - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // ascending eigenvalues
  int axis = 0;
  eig.eigenvectors().col(0).cwiseAbs().maxCoeff(&axis);
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  std::vector<K::Point_2> uv;
  for (int i : cycle) uv.emplace_back(points[i][u], points[i][w]);
  return uv;
}

}  // namespace

bool simple_polygon(const std::vector<Vec3>& points, const std::vector<int>& cycle) {
  const std::size_t k = cycle.size();
  if (k < 3) return false;
  const std::vector<K::Point_2> p = project(points, cycle);
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = i + 1; j < k; ++j)
      if (p[i] == p[j]) return false;  // repeated corner
  for (std::size_t i = 0; i < k; ++i) {
    const K::Segment_2 ei(p[i], p[(i + 1) % k]);
    for (std::size_t j = i + 1; j < k; ++j) {
      const std::size_t n = (j + 1) % k;
      if (j == i + 1 || n == i) {
        // Adjacent edges share exactly one corner b; they overlap iff a, b, c are collinear
        // and a, c lie on the same side of b (the edge folds back).
        const std::size_t a = j == i + 1 ? i : j, b = j == i + 1 ? j : i, cc = j == i + 1 ? n : i + 1;
        if (CGAL::collinear(p[a], p[b], p[cc]) && CGAL::angle(p[a], p[b], p[cc]) == CGAL::ACUTE)
          return false;
        continue;
      }
      if (CGAL::do_intersect(ei, K::Segment_2(p[j], p[n]))) return false;
    }
  }
  return true;
}

namespace {

using Tri = std::array<int, 3>;

/// Ear clipping of a simple polygon in the projection of simple_polygon(): the polygon made
/// counter-clockwise (orientation at its lexicographically smallest corner, which is strictly
/// convex in a simple polygon), then repeatedly a strictly convex corner whose closed triangle
/// with its two neighbours holds no other remaining corner is cut off. A simple polygon always
/// has such an ear (two-ears theorem; collinear corners are never cut, so they stay triangle
/// corners). False (and `out` partial) if none is found.
bool ear_clip(const std::vector<Vec3>& points, const std::vector<int>& cycle, std::vector<Tri>& out) {
  const std::vector<K::Point_2> p = project(points, cycle);
  std::vector<int> rem(cycle.size());  // positions in `cycle`
  for (std::size_t i = 0; i < rem.size(); ++i) rem[i] = static_cast<int>(i);
  const auto low = std::min_element(p.begin(), p.end()) - p.begin();
  const std::size_t k = p.size();
  if (CGAL::orientation(p[(low + k - 1) % k], p[low], p[(low + 1) % k]) == CGAL::RIGHT_TURN)
    std::reverse(rem.begin(), rem.end());
  while (rem.size() > 3) {
    const std::size_t m = rem.size();
    bool cut = false;
    for (std::size_t i = 0; i < m && !cut; ++i) {
      const int a = rem[(i + m - 1) % m], b = rem[i], c = rem[(i + 1) % m];
      if (CGAL::orientation(p[a], p[b], p[c]) != CGAL::LEFT_TURN) continue;
      bool empty = true;
      for (std::size_t j = 0; j < m && empty; ++j) {
        const int q = rem[j];
        if (q == a || q == b || q == c) continue;
        empty = CGAL::orientation(p[a], p[b], p[q]) == CGAL::RIGHT_TURN ||
                CGAL::orientation(p[b], p[c], p[q]) == CGAL::RIGHT_TURN ||
                CGAL::orientation(p[c], p[a], p[q]) == CGAL::RIGHT_TURN;
      }
      if (!empty) continue;
      out.push_back({cycle[a], cycle[b], cycle[c]});
      rem.erase(rem.begin() + static_cast<long>(i));
      cut = true;
    }
    if (!cut) return false;
  }
  out.push_back({cycle[rem[0]], cycle[rem[1]], cycle[rem[2]]});
  return true;
}

/// The triangles of one face: ear clipping if the face is simple, else (or if no ear is found)
/// a fan from the first corner.
std::vector<Tri> face_triangles(const std::vector<Vec3>& points, const std::vector<int>& cycle) {
  std::vector<Tri> t;
  if (simple_polygon(points, cycle) && ear_clip(points, cycle, t)) return t;
  t.clear();
  for (std::size_t i = 1; i + 1 < cycle.size(); ++i) t.push_back({cycle[0], cycle[i], cycle[i + 1]});
  return t;
}

/// Whether triangles s and t (of different faces, non-degenerate) meet beyond their common
/// corner indices (see verify_polygon.h).
bool triangles_meet(const std::vector<K::Point_3>& p, const Tri& s, const Tri& t) {
  std::vector<int> shared, s_only, t_only;
  for (int i : s) (std::find(t.begin(), t.end(), i) != t.end() ? shared : s_only).push_back(i);
  for (int i : t)
    if (std::find(s.begin(), s.end(), i) == s.end()) t_only.push_back(i);
  const K::Triangle_3 ts(p[s[0]], p[s[1]], p[s[2]]), tt(p[t[0]], p[t[1]], p[t[2]]);
  switch (shared.size()) {
    case 0:
      return CGAL::do_intersect(ts, tt);
    case 1:
      return CGAL::do_intersect(K::Segment_3(p[s_only[0]], p[s_only[1]]), tt) ||
             CGAL::do_intersect(K::Segment_3(p[t_only[0]], p[t_only[1]]), ts);
    case 2: {
      const K::Point_3 &a = p[shared[0]], &b = p[shared[1]], &x = p[s_only[0]], &y = p[t_only[0]];
      return CGAL::coplanar(a, b, x, y) && CGAL::coplanar_orientation(a, b, x, y) == CGAL::POSITIVE;
    }
    default:
      return true;  // the same triangle in two faces
  }
}

}  // namespace

std::vector<std::array<int, 2>> intersecting_face_pairs(const std::vector<Vec3>& points,
                                                        const std::vector<std::vector<int>>& faces) {
  std::vector<K::Point_3> p;
  for (const Vec3& q : points) p.emplace_back(q.x(), q.y(), q.z());
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::size_t>;
  std::vector<Tri> tris;
  std::vector<int> owner;
  std::vector<Box> boxes;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (faces[f].size() < 3) continue;
    for (const Tri& t : face_triangles(points, faces[f])) {
      if (CGAL::collinear(p[t[0]], p[t[1]], p[t[2]])) continue;  // no area: nothing to test
      boxes.emplace_back(p[t[0]].bbox() + p[t[1]].bbox() + p[t[2]].bbox(), tris.size());
      tris.push_back(t);
      owner.push_back(static_cast<int>(f));
    }
  }
  std::set<std::array<int, 2>> pairs;
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& x, const Box& y) {
    const int a = owner[x.info()], b = owner[y.info()];
    if (a == b || pairs.count({std::min(a, b), std::max(a, b)})) return;
    if (triangles_meet(p, tris[x.info()], tris[y.info()])) pairs.insert({std::min(a, b), std::max(a, b)});
  });
  return {pairs.begin(), pairs.end()};
}

}  // namespace facet::planar
