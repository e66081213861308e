// Simple-polygon test of the fabrication checks (see verify_polygon.h): the definition of a
// simple polygon tested edge pair by edge pair, nothing of the triangulation code. The only
// CGAL translation unit of the verification (build time).
#include "facet/planar/verify_polygon.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <Eigen/Eigenvalues>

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

}  // namespace facet::planar
