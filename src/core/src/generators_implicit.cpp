// Built-in shapes meshed from implicit surfaces with CGAL's surface mesher (Boissonnat-Oudot
// Delaunay refinement) and isotropic remeshing. The only translation unit of facet_core using
// CGAL's Surface_mesher and Polygon_mesh_processing remeshing (they are slow to compile).
#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/make_surface_mesh.h>
#include <CGAL/Random.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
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

constexpr double kDecoA = 0.95, kDecoC = 0.01;

/// The decocube of the dissertation's Figure 3.4 (after Fu et al. 2010; the implicit form of
/// Weisstein's MathWorld "Decocube"): six rings on the faces of a cube, fused where they meet
/// at the 12 edge midpoints into a closed surface of genus 13 (6 rings + 12 junctions - 6 + 1).
/// f = A B C - c with A = ring(x, y, z), B = ring(y, z, x), C = ring(z, x, y) and
/// ring(u, v, w) = (u^2 + v^2 - a^2)^2 + (w^2 - 1)^2; `grad` (optional) receives its gradient.
double decocube_value(double x, double y, double z, double* grad = nullptr) {
  const double aa = kDecoA * kDecoA;
  const double pxy = x * x + y * y - aa, pyz = y * y + z * z - aa, pzx = z * z + x * x - aa;
  const double qx = x * x - 1, qy = y * y - 1, qz = z * z - 1;
  const double A = pxy * pxy + qz * qz, B = pyz * pyz + qx * qx, C = pzx * pzx + qy * qy;
  if (grad) {
    // d ring / d u = 4 u (u^2 + v^2 - a^2), d ring / d w = 4 w (w^2 - 1).
    const double dA[3] = {4 * x * pxy, 4 * y * pxy, 4 * z * qz};
    const double dB[3] = {4 * x * qx, 4 * y * pyz, 4 * z * pyz};
    const double dC[3] = {4 * x * pzx, 4 * y * qy, 4 * z * pzx};
    for (int k = 0; k < 3; ++k) grad[k] = B * C * dA[k] + A * C * dB[k] + A * B * dC[k];
  }
  return A * B * C - kDecoC;
}

FT decocube_function(Point3 p) { return decocube_value(p.x(), p.y(), p.z()); }

/// Newton steps along the gradient onto f = 0 (the remeshed vertices lie on the fine mesh's
/// facets, within its distance bound of the surface).
Point3 onto_decocube(const Point3& p) {
  double x[3] = {p.x(), p.y(), p.z()}, g[3];
  for (int it = 0; it < 20; ++it) {
    const double f = decocube_value(x[0], x[1], x[2], g);
    const double gg = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    if (std::abs(f) < 1e-14 || !(gg > 0)) break;
    for (int k = 0; k < 3; ++k) x[k] -= f * g[k] / gg;
  }
  return Point3(x[0], x[1], x[2]);
}

/// The surface mesh of `c2t3` with its vertices in lexicographic order and its faces sorted:
/// facets_in_complex_2_to_triangle_mesh numbers vertices in the order of their handles'
/// addresses, which differs from call to call, and the remeshing's result depends on the order.
CGAL::Surface_mesh<Point3> canonical(const C2t3& c2t3) {
  CGAL::Surface_mesh<Point3> raw;
  CGAL::facets_in_complex_2_to_triangle_mesh(c2t3, raw);
  std::vector<Point3> points;
  for (auto v : raw.vertices()) points.push_back(raw.point(v));
  std::vector<std::size_t> order(points.size()), rank(points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return points[a] < points[b]; });
  for (std::size_t r = 0; r < order.size(); ++r) rank[order[r]] = r;
  std::vector<std::array<std::size_t, 3>> faces;
  for (auto f : raw.faces()) {
    std::array<std::size_t, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(raw.halfedge(f), raw)) t[k++] = rank[v.idx()];
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());  // orientation kept
    faces.push_back(t);
  }
  std::sort(faces.begin(), faces.end());
  CGAL::Surface_mesh<Point3> sm;
  for (std::size_t r : order) sm.add_vertex(points[r]);
  for (const auto& t : faces)
    sm.add_face(CGAL::SM_Vertex_index(static_cast<std::uint32_t>(t[0])), CGAL::SM_Vertex_index(static_cast<std::uint32_t>(t[1])),
                CGAL::SM_Vertex_index(static_cast<std::uint32_t>(t[2])));
  return sm;
}
}  // namespace

PolyMesh decocube(int resolution) {
  if (resolution < 3 || resolution > 40) throw InputError("generate: decocube resolution must be in 3..40");
  using Surface = CGAL::Implicit_surface_3<GT, FT (*)(Point3)>;
  // The bounding sphere is centred on a point inside the surface (on the ring x = a, z = 1).
  const Surface surface(decocube_function, GT::Sphere_3(Point3(0.95, 0, 1), 12.0), 1e-9);
  // A fine Delaunay mesh first (facet angles >= 30 degrees, Delaunay balls of radius <=
  // 0.75/resolution, distance <= 0.075/resolution), then isotropic remeshing to edges of about
  // 0.63/resolution, vertices projected back onto f = 0: a near-uniform triangulation like the
  // dissertation's input, which comes from Fu et al.'s K-set tilable surfaces (triangles in few
  // congruence classes). The pure-E_pos dual is sensitive to this: on the Delaunay mesh of
  // 1038 triangles Ipopt needed 310 iterations and a regularized retry (docs/vtpi.md).
  const CGAL::Surface_mesh_default_criteria_3<Tr> criteria(30.0, 0.75 / resolution, 0.075 / resolution);
  // The mesher's initial points come from CGAL's default random generator, and the remeshing
  // may draw from it too: seed it for both, so that every run gives the same
  // mesh, and give other CGAL code in this thread its generator back afterwards. (Within one
  // process a second call may still differ: the mesher's refinement order follows handle
  // addresses.)
  const CGAL::Random saved = CGAL::get_default_random();
  CGAL::get_default_random() = CGAL::Random(0);
  Tr tr;
  C2t3 c2t3(tr);
  CGAL::make_surface_mesh(c2t3, surface, criteria, CGAL::Manifold_tag());
  CGAL::Surface_mesh<Point3> sm = canonical(c2t3);
  CGAL::Polygon_mesh_processing::isotropic_remeshing(faces(sm), 0.63 / resolution, sm,
                                                     CGAL::parameters::number_of_iterations(10));
  CGAL::get_default_random() = saved;
  sm.collect_garbage();
  for (auto v : sm.vertices()) sm.point(v) = onto_decocube(sm.point(v));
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
