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

namespace {

/// Corners mapped by a fixed invertible affine map with small dyadic coefficients (exact for
/// the small dyadic coordinates below), so that coplanar stays coplanar and no face is
/// axis-aligned.
std::vector<Vec3> placed(const std::vector<Vec3>& xyz) {
  std::vector<Vec3> p;
  for (const Vec3& q : xyz)
    p.emplace_back(q.x() + q.z() + 3, q.y() + 0.5 * q.z() - 2, q.x() + 2 * q.y() - q.z() + 1);
  return p;
}

/// Face pairs of the quad 0-1-2-3 = [0, 2]^2 x {0} (corners 0..3) and the faces `more` over
/// the corners 0..3 followed by `extra`.
std::vector<std::array<int, 2>> pairs_with_square(const std::vector<Vec3>& extra,
                                                  const std::vector<std::vector<int>>& more) {
  std::vector<Vec3> xyz = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  xyz.insert(xyz.end(), extra.begin(), extra.end());
  std::vector<std::vector<int>> faces = {{0, 1, 2, 3}};
  faces.insert(faces.end(), more.begin(), more.end());
  return planar::intersecting_face_pairs(placed(xyz), faces);
}

using Pairs = std::vector<std::array<int, 2>>;

}  // namespace

TEST(DualizeVerifyFacePairs, CrossingQuadsIntersect) {
  // The quad in the plane y = 1 from x = 1 to 3 crosses the square along x in [1, 2].
  EXPECT_EQ(pairs_with_square({{1, 1, -1}, {3, 1, -1}, {3, 1, 1}, {1, 1, 1}}, {{4, 5, 6, 7}}),
            (Pairs{{0, 1}}));
  // Moved past the square (x from 2.5): apart.
  EXPECT_TRUE(pairs_with_square({{2.5, 1, -1}, {3, 1, -1}, {3, 1, 1}, {2.5, 1, 1}}, {{4, 5, 6, 7}}).empty());
}

TEST(DualizeVerifyFacePairs, PiercingTriangleIntersects) {
  // A triangle whose corner pokes through the square's interior; none of the square's edges
  // meets it.
  EXPECT_EQ(pairs_with_square({{1, 1, 0.5}, {0.5, 1, -1}, {1.5, 1, -1}}, {{4, 5, 6}}), (Pairs{{0, 1}}));
  // The same triangle below the square: apart.
  EXPECT_TRUE(pairs_with_square({{1, 1, -0.5}, {0.5, 1, -1}, {1.5, 1, -1}}, {{4, 5, 6}}).empty());
}

TEST(DualizeVerifyFacePairs, SharedEdgeFoldedIsFine) {
  // Sharing the edge 1-2, folded up (and folded back over the square at an acute angle).
  EXPECT_TRUE(pairs_with_square({{3, 2, 1}, {3, 0, 1}}, {{1, 5, 4, 2}}).empty());
  EXPECT_TRUE(pairs_with_square({{1, 2, 1}, {1, 0, 1}}, {{1, 2, 4, 5}}).empty());
  // Continued in the square's plane on the other side of the edge.
  EXPECT_TRUE(pairs_with_square({{3, 2, 0}, {3, 0, 0}}, {{1, 5, 4, 2}}).empty());
}

TEST(DualizeVerifyFacePairs, SharedEdgeOverlappingIntersects) {
  // Folded flat onto the square: overlapping beyond the shared edge 1-2.
  EXPECT_EQ(pairs_with_square({{1, 2, 0}, {1, 0, 0}}, {{1, 2, 4, 5}}), (Pairs{{0, 1}}));
}

TEST(DualizeVerifyFacePairs, SharedCornerTouchingOnlyThereIsFine) {
  // Sharing corner 2 = (2, 2, 0), in the square's plane and out of it.
  EXPECT_TRUE(pairs_with_square({{3, 2, 0}, {3, 3, 0}, {2, 3, 0}}, {{2, 4, 5, 6}}).empty());
  EXPECT_TRUE(pairs_with_square({{3, 2, 1}, {2, 3, 1}}, {{2, 4, 5}}).empty());
  // Sharing the corner and reaching into the square (in its plane; through it): intersecting.
  EXPECT_EQ(pairs_with_square({{1, 1.5, 0}, {1.5, 1, 0}}, {{2, 4, 5}}), (Pairs{{0, 1}}));
  EXPECT_EQ(pairs_with_square({{1, 1, -1}, {1, 1, 1}}, {{2, 4, 5}}), (Pairs{{0, 1}}));
  // Touching the square's corner 2 with a corner of its own (another index): intersecting.
  EXPECT_EQ(pairs_with_square({{2, 2, 0}, {3, 2, 0}, {2, 3, 0}}, {{4, 5, 6}}), (Pairs{{0, 1}}));
}

TEST(DualizeVerifyFacePairs, NonConvexFaceIsNotCoveredByAFan) {
  // An L (corners 4..9) around the square's corner 2 leaves a notch; a triangle in the notch,
  // in the L's plane, touches nothing. A fan from the L's first corner would cover the notch.
  const std::vector<Vec3> xyz = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0},   // unused square
                                 {0, 0, 5}, {4, 0, 5}, {4, 1, 5}, {1, 1, 5}, {1, 4, 5}, {0, 4, 5},
                                 {2, 2, 5}, {3, 2, 5}, {2, 3, 5}};
  EXPECT_TRUE(planar::intersecting_face_pairs(placed(xyz), {{4, 5, 6, 7, 8, 9}, {10, 11, 12}}).empty());
  // Moved so that it overlaps the L's arm: intersecting.
  const std::vector<Vec3> xyz2 = {{0, 0, 5}, {4, 0, 5}, {4, 1, 5}, {1, 1, 5}, {1, 4, 5}, {0, 4, 5},
                                  {2, 0.5, 5}, {3, 2, 5}, {2, 3, 5}};
  EXPECT_EQ(planar::intersecting_face_pairs(placed(xyz2), {{0, 1, 2, 3, 4, 5}, {6, 7, 8}}), (Pairs{{0, 1}}));
}
