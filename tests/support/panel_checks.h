#pragma once
// Independent checks of a panel schedule (facet/core/panels.h) against the 3D faces it comes
// from, shared by the unit and the acceptance tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "facet/core/mesh.h"
#include "facet/core/panels.h"

namespace facet::test {

/// Independent checks of one panel against its face's 3D corners.
inline void expect_faithful_panel(const facet::PolyMesh& mesh, const facet::FlatPanel& p) {
  const auto c = facet::face_corners(mesh, mesh.face_handle(p.face));
  ASSERT_EQ(c.size(), p.outline.size());
  double scale = 0;
  for (const facet::Vec3& a : c) scale = std::max(scale, a.norm());
  const double eps = 1e-12 * std::max(1.0, scale);
  // Isometry: every corner-corner distance is kept.
  for (std::size_t a = 0; a < c.size(); ++a)
    for (std::size_t b = a + 1; b < c.size(); ++b)
      EXPECT_NEAR((p.outline[a] - p.outline[b]).norm(), (c[a] - c[b]).norm(), eps) << "face " << p.face;
  // The frame maps the outline back onto the corners; it is orthonormal and right-handed.
  for (std::size_t a = 0; a < c.size(); ++a)
    EXPECT_LE((p.origin + p.outline[a].x() * p.u + p.outline[a].y() * p.v - c[a]).norm(), eps + p.deviation);
  EXPECT_NEAR(p.u.norm(), 1, 1e-14);
  EXPECT_NEAR(p.v.norm(), 1, 1e-14);
  EXPECT_NEAR(p.u.dot(p.v), 0, 1e-14);
  EXPECT_NEAR((p.u.cross(p.v) - p.normal).norm(), 0, 1e-14);
  // Front view: the normal is the face's own (its vector area's direction), so not mirrored.
  facet::Vec3 area_vector = facet::Vec3::Zero();
  for (std::size_t a = 0; a < c.size(); ++a) area_vector += 0.5 * c[a].cross(c[(a + 1) % c.size()]);
  EXPECT_NEAR(p.area, area_vector.norm(), eps);
  EXPECT_GT(area_vector.dot(p.normal), 0);
  // The rectangle [0, w] x [0, h] encloses the outline and touches all four sides.
  EXPECT_GE(p.rect_width, p.rect_height - eps);
  double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
  for (const facet::Vec2& q : p.outline) x0 = std::min(x0, q.x()), y0 = std::min(y0, q.y()), x1 = std::max(x1, q.x()), y1 = std::max(y1, q.y());
  EXPECT_NEAR(x0, 0, eps);
  EXPECT_NEAR(y0, 0, eps);
  EXPECT_NEAR(x1, p.rect_width, eps);
  EXPECT_NEAR(y1, p.rect_height, eps);
  EXPECT_LE(p.min_angle_deg, p.max_angle_deg);
}

}  // namespace facet::test
