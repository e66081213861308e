// SurfaceProjector on CGAL's AABB tree: the projection pi of Sections 9.4 and 10.1.
#include "facet/core/surface.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

namespace facet {
namespace {
using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Point to_cgal(const Vec3& p) { return {p[0], p[1], p[2]}; }
Vec3 to_vec(const Point& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

struct SurfaceProjector::Impl {
  Hit hit(const Vec3& q, const Point& point, Iterator it) const;
  std::vector<Triangle> triangles;
  std::vector<std::array<int, 3>> corners;  // vertex ids of each triangle
  std::vector<int> face_of_triangle;
  std::vector<Vec3> triangle_normals;
  std::vector<Vec3> vertex_normals;
  Tree tree;
};

SurfaceProjector::SurfaceProjector(const PolyMesh& mesh) : impl_(std::make_unique<Impl>()) {
  auto& d = *impl_;
  d.vertex_normals.assign(mesh.n_vertices(), Vec3::Zero());
  for (auto f : mesh.faces()) {
    std::vector<int> ids;
    for (auto v : mesh.fv_range(f)) ids.push_back(v.idx());
    for (std::size_t k = 1; k + 1 < ids.size(); ++k) {
      const std::array<int, 3> c{ids[0], ids[k], ids[k + 1]};
      const Vec3 a = to_eigen(mesh.point(mesh.vertex_handle(c[0])));
      const Vec3 b = to_eigen(mesh.point(mesh.vertex_handle(c[1])));
      const Vec3 e = to_eigen(mesh.point(mesh.vertex_handle(c[2])));
      const Vec3 area_normal = (b - a).cross(e - a);  // |.| = 2 * area
      d.triangles.emplace_back(to_cgal(a), to_cgal(b), to_cgal(e));
      d.corners.push_back(c);
      d.face_of_triangle.push_back(f.idx());
      const double n = area_normal.norm();
      d.triangle_normals.push_back(n > 0 ? Vec3(area_normal / n) : Vec3::Zero());
      for (int id : c) d.vertex_normals[id] += area_normal;
    }
  }
  for (auto& n : d.vertex_normals) {
    const double l = n.norm();
    if (l > 0) n /= l;
  }
  d.tree.insert(d.triangles.cbegin(), d.triangles.cend());
  d.tree.build();
  d.tree.accelerate_distance_queries();
}

SurfaceProjector::~SurfaceProjector() = default;
SurfaceProjector::SurfaceProjector(SurfaceProjector&&) noexcept = default;
SurfaceProjector& SurfaceProjector::operator=(SurfaceProjector&&) noexcept = default;

std::size_t SurfaceProjector::triangles() const { return impl_->triangles.size(); }

SurfaceProjector::Hit SurfaceProjector::project(const Vec3& q) const {
  const auto& d = *impl_;
  if (d.triangles.empty()) return {};
  const auto [point, it] = d.tree.closest_point_and_primitive(to_cgal(q));
  return d.hit(q, point, it);
}

SurfaceProjector::Hit SurfaceProjector::project(const Vec3& q, const Hit& hint) const {
  const auto& d = *impl_;
  if (d.triangles.empty()) return {};
  if (hint.triangle < 0 || std::size_t(hint.triangle) >= d.triangles.size()) return project(q);
  // The closest point on the hint's triangle bounds the search tighter than the hint's point.
  const Point qc = to_cgal(q);
  const Point start = K().construct_projected_point_3_object()(d.triangles[std::size_t(hint.triangle)], qc);
  const auto [point, it] = d.tree.closest_point_and_primitive(
      qc, std::make_pair(start, d.triangles.cbegin() + hint.triangle));
  return d.hit(q, point, it);
}

SurfaceProjector::Hit SurfaceProjector::Impl::hit(const Vec3& q, const Point& point, Iterator it) const {
  const auto& d = *this;
  Hit hit;
  const std::size_t t = static_cast<std::size_t>(it - d.triangles.cbegin());
  hit.triangle = static_cast<int>(t);
  hit.point = to_vec(point);
  hit.distance = (hit.point - q).norm();
  hit.face = d.face_of_triangle[t];
  hit.face_normal = d.triangle_normals[t];
  // Barycentric interpolation of the vertex normals at the closest point.
  const Vec3 a = to_vec(d.triangles[t][0]), b = to_vec(d.triangles[t][1]), c = to_vec(d.triangles[t][2]);
  const Vec3 n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  if (nn > 0) {
    const double wa = (c - b).cross(hit.point - b).dot(n) / nn;
    const double wb = (a - c).cross(hit.point - c).dot(n) / nn;
    const double wc = 1.0 - wa - wb;
    const auto& ids = d.corners[t];
    Vec3 m = wa * d.vertex_normals[ids[0]] + wb * d.vertex_normals[ids[1]] + wc * d.vertex_normals[ids[2]];
    hit.normal = m.norm() > 0 ? Vec3(m.normalized()) : hit.face_normal;
  } else {
    hit.normal = hit.face_normal;
  }
  return hit;
}

double SurfaceProjector::squared_distance(const Vec3& q) const {
  if (impl_->triangles.empty()) return std::numeric_limits<double>::infinity();
  return impl_->tree.squared_distance(to_cgal(q));
}

}  // namespace facet
