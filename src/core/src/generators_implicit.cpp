// Built-in shapes meshed from implicit surfaces with CGAL's surface mesher (Boissonnat-Oudot
// Delaunay refinement). The only translation unit of facet_core using CGAL's Surface_mesher.
#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/make_surface_mesh.h>
#include <CGAL/Random.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

#include "facet/core/errors.h"
#include "facet/core/generators.h"
#include "facet/core/mesh.h"

namespace facet::generate {

namespace {
using Tr = CGAL::Surface_mesh_default_triangulation_3;
using C2t3 = CGAL::Complex_2_in_triangulation_3<Tr>;
using GT = Tr::Geom_traits;
using Point3 = GT::Point_3;
using FT = GT::FT;

/// The decocube of the dissertation's Figure 3.4 (after Fu et al. 2010; the implicit form of
/// Weisstein's MathWorld "Decocube"): six rings on the faces of a cube, fused where they meet
/// at the 12 edge midpoints into a closed surface of genus 13 (6 rings + 12 junctions - 6 + 1).
FT decocube_function(Point3 p) {
  constexpr double a = 0.95, c = 0.01;
  const double x2 = p.x() * p.x(), y2 = p.y() * p.y(), z2 = p.z() * p.z();
  auto ring = [&](double u2, double v2, double w2) {
    return (u2 + v2 - a * a) * (u2 + v2 - a * a) + (w2 - 1) * (w2 - 1);
  };
  return ring(x2, y2, z2) * ring(y2, z2, x2) * ring(z2, x2, y2) - c;
}
}  // namespace

PolyMesh decocube(int resolution) {
  if (resolution < 3 || resolution > 40) throw InputError("generate: decocube resolution must be in 3..40");
  using Surface = CGAL::Implicit_surface_3<GT, FT (*)(Point3)>;
  // The bounding sphere is centred on a point inside the surface (on the ring x = a, z = 1).
  const Surface surface(decocube_function, GT::Sphere_3(Point3(0.95, 0, 1), 12.0), 1e-9);
  // Facets: angles >= 30 degrees, Delaunay balls of radius <= 2/resolution, distance to the
  // surface <= 0.2/resolution.
  const CGAL::Surface_mesh_default_criteria_3<Tr> criteria(30.0, 2.0 / resolution, 0.2 / resolution);
  // The mesher's initial points come from CGAL's default random generator: seed it for a
  // deterministic mesh, and give other CGAL code in this thread its generator back afterwards.
  const CGAL::Random saved = CGAL::get_default_random();
  CGAL::get_default_random() = CGAL::Random(0);
  Tr tr;
  C2t3 c2t3(tr);
  CGAL::make_surface_mesh(c2t3, surface, criteria, CGAL::Manifold_tag());
  CGAL::get_default_random() = saved;
  CGAL::Surface_mesh<Point3> sm;
  CGAL::facets_in_complex_2_to_triangle_mesh(c2t3, sm);
  PolygonSoup soup;
  for (auto v : sm.vertices()) {
    const Point3& q = sm.point(v);
    soup.points.push_back(Vec3(q.x(), q.y(), q.z()));
  }
  for (auto f : sm.faces()) {
    std::vector<int> ids;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) ids.push_back(static_cast<int>(v.idx()));
    soup.faces.push_back(ids);
  }
  return build_polymesh(soup, "decocube");
}

}  // namespace facet::generate
