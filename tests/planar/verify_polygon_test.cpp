// The independent simple-polygon test of the dual fabrication checks (verify_polygon.h, issue
// #18 item 1) on hand-made polygons, each in a tilted plane (exactly, or rotated) so that the projection is
// exercised.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "facet/planar/verify_polygon.h"

using namespace facet;

namespace {

/// Corners (x, y) placed exactly (small dyadic numbers) in the tilted plane z = x + 2y + 1,
/// so that degenerate cases stay degenerate in double precision.
std::vector<Vec3> tilted(const std::vector<std::array<double, 2>>& xy) {
  std::vector<Vec3> p;
  for (const auto& [x, y] : xy) p.emplace_back(5 + x, y - 2, x + 2 * y + 1);
  return p;
}

/// The same corners rotated into a generic plane (rounded: only for polygons far from degenerate).
std::vector<Vec3> rotated(const std::vector<std::array<double, 2>>& xy) {
  const Eigen::Matrix3d rot =
      (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(0.3, Vec3::UnitX()))
          .toRotationMatrix();
  std::vector<Vec3> p;
  for (const auto& [x, y] : xy) p.push_back(rot * Vec3(x, y, 0) + Vec3(5, -2, 1));
  return p;
}

std::vector<int> cycle(std::size_t k) {
  std::vector<int> c(k);
  for (std::size_t i = 0; i < k; ++i) c[i] = static_cast<int>(i);
  return c;
}

bool simple(const std::vector<std::array<double, 2>>& xy) {
  return planar::simple_polygon(tilted(xy), cycle(xy.size()));
}

bool simple_rotated(const std::vector<std::array<double, 2>>& xy) {
  return planar::simple_polygon(rotated(xy), cycle(xy.size()));
}

}  // namespace

TEST(DualizeVerifyPolygon, ConvexQuadIsSimple) {
  EXPECT_TRUE(simple({{0, 0}, {2, 0}, {2.5, 1}, {0, 1.5}}));
  EXPECT_TRUE(simple({{0, 0}, {0, 1.5}, {2.5, 1}, {2, 0}}));  // either orientation
  EXPECT_TRUE(simple_rotated({{0, 0}, {2, 0}, {2.5, 1}, {0, 1.5}}));
  EXPECT_FALSE(simple_rotated({{0, 0}, {2.5, 1}, {2, 0}, {0, 1.5}}));  // two corners swapped
}

TEST(DualizeVerifyPolygon, BowTieIsNotSimple) {
  EXPECT_FALSE(simple({{0, 0}, {1, 1}, {1, 0}, {0, 1}}));  // equal lobes: zero signed area
  EXPECT_FALSE(simple({{0, 0}, {2, 1}, {2, 0}, {0, 1}, {-0.5, 0.5}}));
}

TEST(DualizeVerifyPolygon, RepeatedCornerIsNotSimple) {
  // Two triangles touching at one corner (2, 1): a figure eight with no crossing edges.
  EXPECT_FALSE(simple({{0, 0}, {2, 1}, {4, 0}, {4, 2}, {2, 1}, {0, 2}}));
  // The same index twice in the cycle.
  const std::vector<Vec3> p = tilted({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_FALSE(planar::simple_polygon(p, {0, 1, 2, 0, 3}));
  EXPECT_FALSE(planar::simple_polygon(p, {0, 1}));  // fewer than 3 corners
}

TEST(DualizeVerifyPolygon, NonConvexLShapeIsSimple) {
  EXPECT_TRUE(simple({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}));
  EXPECT_TRUE(simple_rotated({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}));
  // The L with its reflex corner pushed out through the edge at x = 0 is no longer simple.
  EXPECT_FALSE(simple({{0, 0}, {2, 0}, {2, 1}, {-0.5, 1}, {1, 2}, {0, 2}}));
  // A corner on a straight edge (collinear, not folding back) keeps it simple.
  EXPECT_TRUE(simple({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}));
}

TEST(DualizeVerifyPolygon, EdgeFoldingBackIsNotSimple) {
  // The edge (2, 0) -> (1, 0) runs back along the previous edge (0, 0) -> (2, 0).
  EXPECT_FALSE(simple({{0, 0}, {2, 0}, {1, 0}, {1, 1}}));
  // The closing edge (1, 0) -> (0, 0) runs back along the first edge.
  EXPECT_FALSE(simple({{0, 0}, {2, 0}, {2, 1}, {1, 0}}));
  // A degenerate triangle: all corners on one line. Its edges are pairwise adjacent, so only the
  // fold-back test (at corners 0 and 1, including the closing corner) can find it.
  EXPECT_FALSE(simple({{0, 0}, {2, 0}, {1, 0}}));
}
