#pragma once
// Closest-point queries on a surface: the projection operator pi of Sections 9.4 and 10.1.
#include <memory>

#include "facet/core/mesh.h"

namespace facet {

/// Closest points on a (triangulated) mesh, on CGAL's AABB tree. Construction builds the tree
/// and its distance-query acceleration, so `project` is const and safe from many threads.
class SurfaceProjector {
 public:
  explicit SurfaceProjector(const PolyMesh& mesh);
  ~SurfaceProjector();
  SurfaceProjector(SurfaceProjector&&) noexcept;
  SurfaceProjector& operator=(SurfaceProjector&&) noexcept;

  struct Hit {
    Vec3 point;         ///< closest point pi(q)
    Vec3 face_normal;   ///< unit normal of the triangle hit
    Vec3 normal;        ///< unit normal interpolated from area-weighted vertex normals
    int face = -1;      ///< face of the source mesh that contains `point`
    int triangle = -1;  ///< triangle of the tree (a face fanned into triangles) containing `point`
    double distance = 0;
  };
  Hit project(const Vec3& q) const;
  /// The same closest point, searched from `hint` (the hit of a nearby query): the closest
  /// point on the hint's triangle bounds the search from the start, which makes queries near
  /// earlier ones cheaper. A hint without a triangle gives the plain search.
  Hit project(const Vec3& q, const Hit& hint) const;
  double squared_distance(const Vec3& q) const;

  std::size_t triangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace facet
