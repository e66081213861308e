// Step 5 of VSA with planar faces (ours, `--convex`): a non-convex planar panel is split into
// convex panels along diagonals between its own corners (CGAL Partition_2), so no new corner
// and no new plane is needed: the pieces stay exactly in the panel's plane.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Partition_traits_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/partition_2.h>

#include <algorithm>
#include <map>
#include <set>

#include "vsa_steps.h"

namespace facet::planar::detail {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Traits = CGAL::Partition_traits_2<K>;
using Polygon = Traits::Polygon_2;
}  // namespace

bool simple_in_plane(const std::vector<Vec3>& pts, const Vec3& normal) {
  const Vec3 n = normal.normalized();
  const Vec3 u = n.unitOrthogonal(), w = n.cross(u);
  Polygon poly;
  std::set<std::pair<double, double>> seen;
  for (const Vec3& p : pts) {
    if (!seen.insert({p.dot(u), p.dot(w)}).second) return false;
    poly.push_back(Traits::Point_2(p.dot(u), p.dot(w)));
  }
  return pts.size() >= 3 && poly.is_simple();
}

namespace {

double segment_distance_2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                          const Eigen::Vector2d& d) {
  auto point_segment = [](const Eigen::Vector2d& p, const Eigen::Vector2d& s, const Eigen::Vector2d& t) {
    const Eigen::Vector2d e = t - s;
    const double l2 = e.squaredNorm();
    const double x = l2 > 0 ? std::clamp((p - s).dot(e) / l2, 0.0, 1.0) : 0.0;
    return (s + x * e - p).norm();
  };
  auto side = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
    const double o = (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
    return (o > 0) - (o < 0);
  };
  if (side(a, b, c) * side(a, b, d) < 0 && side(c, d, a) * side(c, d, b) < 0) return 0;
  return std::min({point_segment(a, c, d), point_segment(b, c, d), point_segment(c, a, b),
                   point_segment(d, a, b)});
}

}  // namespace

bool simple_with_margin(const std::vector<Vec3>& pts, const Vec3& normal, double margin) {
  if (!simple_in_plane(pts, normal)) return false;
  const Vec3 n = normal.normalized();
  const Vec3 u = n.unitOrthogonal(), w = n.cross(u);
  const std::size_t k = pts.size();
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : pts) c += p;
  c /= static_cast<double>(k);
  double size = 0;
  std::vector<Eigen::Vector2d> q;
  for (const Vec3& p : pts) {
    q.emplace_back((p - c).dot(u), (p - c).dot(w));
    size = std::max(size, q.back().norm());
  }
  const double eps = margin * size;
  for (std::size_t i = 0; i < k; ++i) {
    if (!((q[(i + 1) % k] - q[i]).norm() > eps)) return false;
    for (std::size_t j = i + 2; j < k; ++j) {
      if (i == 0 && j == k - 1) continue;  // adjacent through the first corner
      if (!(segment_distance_2(q[i], q[(i + 1) % k], q[j], q[(j + 1) % k]) > eps)) return false;
    }
  }
  return true;
}

std::vector<std::vector<int>> convex_pieces(const std::vector<Vec3>& pts, const Vec3& normal) {
  const Vec3 n = normal.normalized();
  const Vec3 u = n.unitOrthogonal(), w = n.cross(u);
  Polygon poly;
  std::map<std::pair<double, double>, int> index;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const double x = pts[k].dot(u), y = pts[k].dot(w);
    if (!index.emplace(std::pair{x, y}, static_cast<int>(k)).second) return {};  // repeated corner
    poly.push_back(Traits::Point_2(x, y));
  }
  if (!poly.is_simple()) return {};
  const bool reversed = poly.is_clockwise_oriented();
  if (reversed) poly.reverse_orientation();
  if (poly.is_convex()) {
    std::vector<int> all(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) all[k] = static_cast<int>(k);
    return {all};
  }
  std::vector<Polygon> parts;
  CGAL::optimal_convex_partition_2(poly.vertices_begin(), poly.vertices_end(), std::back_inserter(parts));
  std::vector<std::vector<int>> out;
  for (const Polygon& p : parts) {
    std::vector<int> ids;
    for (auto it = p.vertices_begin(); it != p.vertices_end(); ++it)
      ids.push_back(index.at({it->x(), it->y()}));
    if (reversed) std::reverse(ids.begin(), ids.end());  // back to the panel's orientation
    out.push_back(std::move(ids));
  }
  return out;
}

}  // namespace facet::planar::detail
