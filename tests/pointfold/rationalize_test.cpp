// Parachute hierarchy, conservative enclosures, the SAT test, and the rationalization checked
// independently (validity, die angles, cover) on a small generated roof.
#include <gtest/gtest.h>

#include <omp.h>

#include <random>
#include <set>

#include "facet/core/generators.h"
#include "facet/core/metrics.h"
#include "facet/pointfold/parachute.h"
#include "facet/pointfold/rationalize.h"

using namespace facet;
using namespace facet::pointfold;

namespace {
double bary_area(const std::array<Vec3, 3>& t) {
  // Area in the (l1, l2) chart of the barycentric triangle, relative to the unit one (1/2).
  const Eigen::Vector2d a(t[0][1], t[0][2]), b(t[1][1], t[1][2]), c(t[2][1], t[2][2]);
  return std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}
/// Table 7.1's default constraints (CP, h = 20% of the mean edge, eps = 2% of h) with a small
/// hierarchy so that tests stay fast.
RationalizeOptions small_options(const PolyMesh& mesh, int prism_level, int max_level, int phase_one_level) {
  RationalizeOptions o;
  o.validity.height = 0.2 * mean_edge_length(mesh);
  o.validity.tolerance = 0.02 * o.validity.height;
  o.prism_level = prism_level;
  o.max_level = max_level;
  o.phase_one_max_level = phase_one_level;
  return o;
}

/// A random cell of the octree (corner in [-1.5, 1.5]^3, size 0.05..0.55) as its eight octants.
/// Independent check of a rationalization (volumes rebuilt here, the angle map evaluated here):
/// every face in exactly one die, each element's die id, validity flag and validity (for every
/// die that is not custom), and its apex angles equal to its die's to 1e-9 rad.
void expect_verified_cover(const PolyMesh& mesh, const RationalizeOptions& o, const RationalizeResult& r) {
  const auto volumes = validity_volumes(mesh, o.validity, o.face_heights);
  std::vector<int> seen(mesh.n_faces(), 0);
  for (std::size_t d = 0; d < r.dies.size(); ++d)
    for (const int f : r.dies[d].elements) {
      ++seen[f];
      const Element& e = r.elements[f];
      EXPECT_EQ(e.die, static_cast<int>(d));
      EXPECT_EQ(e.valid, volumes[f].valid(e.apex)) << "face " << f;
      if (!r.dies[d].custom) {
        EXPECT_TRUE(volumes[f].valid(e.apex)) << "face " << f;
      }
      const auto angles = apex_angles(volumes[f].base.rotated(e.ordering), e.apex);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(angles[k], r.dies[d].angles[k], 1e-9) << "face " << f;
    }
  for (const int k : seen) EXPECT_EQ(k, 1);
}

void random_octants(std::mt19937_64& rng, std::array<Vec3, 8>& lo, std::array<Vec3, 8>& hi) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Vec3 corner(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng));
  const double size = 0.05 + 0.5 * (u(rng) + 1) / 2;
  for (int c = 0; c < 8; ++c) {
    lo[c] = corner + size * Vec3(c & 1, (c >> 1) & 1, (c >> 2) & 1);
    hi[c] = lo[c] + Vec3::Constant(size);
  }
}

/// The octant mask by the general single-box SAT (the reference of the octant-mask tests).
std::uint8_t single_box_mask(const AnglePrism& p, const std::array<Vec3, 8>& lo, const std::array<Vec3, 8>& hi) {
  std::uint8_t mask = 0;
  for (int c = 0; c < 8; ++c)
    if (overlaps(p, lo[c], hi[c])) mask |= static_cast<std::uint8_t>(1u << c);
  return mask;
}

/// How many masks were empty, full or mixed: a mask test must see all three often.
struct MaskKinds {
  int none = 0, some = 0, all = 0;
  void add(std::uint8_t m) { none += m == 0, all += m == 0xff, some += m != 0 && m != 0xff; }
  void expect_all_kinds() const {
    EXPECT_GT(none, 100);
    EXPECT_GT(some, 100);
    EXPECT_GT(all, 10);
  }
};
}  // namespace

TEST(PrismHierarchy, ChildrenPartitionTheirParentRowByRow) {
  for (int level = 0; level <= 4; ++level) {
    const std::uint32_t count = 1u << (2 * level);
    std::set<std::uint32_t> all_children;
    for (std::uint32_t index = 0; index < count; ++index) {
      const auto parent = subtriangle_barycentric(level, index);
      EXPECT_NEAR(bary_area(parent), 1.0 / count, 1e-12);
      const auto kids = subtriangle_children(level, index);
      double area = 0;
      Vec3 centroid = Vec3::Zero();
      for (auto k : kids) {
        EXPECT_LT(k, 4 * count);
        all_children.insert(k);
        const auto child = subtriangle_barycentric(level + 1, k);
        area += bary_area(child);
        // Every child corner is a corner or an edge midpoint of the parent.
        for (const auto& corner : child) {
          bool found = false;
          for (int i = 0; i < 3; ++i)
            for (int j = i; j < 3; ++j) found |= (corner - 0.5 * (parent[i] + parent[j])).norm() < 1e-12;
          EXPECT_TRUE(found);
          centroid += corner / 12.0;
        }
      }
      EXPECT_NEAR(area, 1.0 / count, 1e-12);
      EXPECT_NEAR((centroid - (parent[0] + parent[1] + parent[2]) / 3).norm(), 0.0, 1e-12);
    }
    EXPECT_EQ(all_children.size(), 4 * count);  // children of all parents: every index once
  }
}

TEST(Parachute, EnclosuresAreConservative) {
  // Dense samples of sub-prisms of real VVs map inside their enclosures, on every level.
  const PolyMesh roof = generate::shell_roof(4);
  ValidityOptions o;
  o.height = 0.2 * mean_edge_length(roof);
  o.tolerance = 0.02 * o.height;
  const auto volumes = validity_volumes(roof, o);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  int checked = 0;
  for (std::size_t f = 0; f < volumes.size(); f += 7) {
    const PrismVolume prism = prism_volume(volumes[f]);
    ASSERT_FALSE(prism.empty);
    for (int ordering = 0; ordering < 3; ++ordering) {
      const BaseTriangle base = volumes[f].base.rotated(ordering);
      for (int level : {0, 1, 3, 5, 7}) {
        const std::uint32_t index = static_cast<std::uint32_t>(u(rng) * (1u << (2 * level))) % (1u << (2 * level));
        const AnglePrism enclosure = angle_prism(prism, base, level, index);
        const auto lambda = subtriangle_barycentric(level, index);
        for (int s = 0; s < 200; ++s) {
          double a = u(rng), b = u(rng);
          if (a + b > 1) { a = 1 - a; b = 1 - b; }
          const Vec3 l = (1 - a - b) * lambda[0] + a * lambda[1] + b * lambda[2];
          const Vec3 p = prism.point(l, u(rng));
          const auto alpha = apex_angles(base, p);
          const Vec3 q(alpha[0], alpha[1], alpha[2]);
          ASSERT_TRUE(overlaps(enclosure, q, q)) << "face " << f << " level " << level << " sample " << s;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 10000);
}

TEST(Parachute, FastAngleMatchesAtan2) {
  // The enclosures' atan2 replacement, against std::atan2 over all quadrants of y >= 0 and
  // ratios from 1e-12 to 1e12 (and the reduction thresholds 0.66 and 1).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-12, 12), s(0.1, 10);
  double worst = 0;
  auto check = [&](double y, double x) {
    const double e = std::abs(angle_from_sin_cos(y, x) - std::atan2(y, x));
    worst = std::max(worst, e);
    ASSERT_LE(e, 1e-15) << y << ' ' << x;
  };
  for (int k = 0; k < 200000; ++k) {
    const double r = s(rng), y = r * std::pow(10.0, u(rng)), x = (k % 2 ? -1 : 1) * r;
    check(y, x);
    check(x < 0 ? -x : x, y * (k % 3 ? 1 : -1));
  }
  for (double t : {0.0, 0.66, 0.66 + 1e-15, 1.0, 1.0 / 0.66}) {
    check(t, 1.0);
    check(t, -1.0);
  }
  check(1.0, 0.0);
  EXPECT_GT(worst, 0.0);  // it is an approximation: the check above is not vacuous
}

TEST(Parachute, SeparatingAxisTestHasNoFalseNegatives) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  int separated = 0, hits = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::array<Vec3, 6> corners;
    for (auto& c : corners) c = Vec3(u(rng), u(rng), u(rng));
    const AnglePrism p = enclosure_from_corners(corners, 0.0);
    const Vec3 centre(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng));
    const double half = 0.05 + 0.3 * (u(rng) + 1) / 2;
    const Vec3 lo = centre - Vec3::Constant(half), hi = centre + Vec3::Constant(half);
    // Brute force: random convex combinations of the corners inside the box prove an overlap.
    bool inside = false;
    for (int s = 0; s < 400 && !inside; ++s) {
      Eigen::Matrix<double, 6, 1> w;
      for (int k = 0; k < 6; ++k) w[k] = -std::log((u(rng) + 1) / 2 + 1e-300);
      w /= w.sum();
      Vec3 q = Vec3::Zero();
      for (int k = 0; k < 6; ++k) q += w[k] * p.corners[k];
      inside = (q.array() >= lo.array()).all() && (q.array() <= hi.array()).all();
    }
    const bool result = overlaps(p, lo, hi);
    if (inside) {
      EXPECT_TRUE(result) << "trial " << trial;
      ++hits;
    }
    separated += !result;
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(separated, 100);
}

TEST(Parachute, OctantMaskAgreesWithTheSingleBoxTest) {
  // overlaps_octants() shares each axis' projection among a cell's eight children; it must give
  // exactly the per-box answers of overlaps() (random hulls, margins and cells).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  MaskKinds kinds;
  for (int trial = 0; trial < 4000; ++trial) {
    std::array<Vec3, 6> corners;
    for (auto& c : corners) c = Vec3(u(rng), u(rng), u(rng)) * (0.2 + 0.8 * (u(rng) + 1) / 2);
    const AnglePrism p = enclosure_from_corners(corners, trial % 3 == 0 ? 0.0 : 0.02 * (u(rng) + 1));
    std::array<Vec3, 8> lo, hi;
    random_octants(rng, lo, hi);
    const std::uint8_t expected = single_box_mask(p, lo, hi);
    ASSERT_EQ(int(overlaps_octants(p, lo, hi)), int(expected)) << "trial " << trial;
    kinds.add(expected);
  }
  kinds.expect_all_kinds();
}

TEST(Parachute, FrustumOctantMaskAgreesWithTheSingleBoxTest) {
  // Random frusta (a triangle and its image under a homothety, ratio 0.05..1.5, or a
  // translation), mapped by a random affine map, against the general single-box SAT.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1, 1);
  MaskKinds kinds;
  for (int trial = 0; trial < 4000; ++trial) {
    std::array<Vec3, 6> corners;
    for (int k = 0; k < 3; ++k) corners[k] = Vec3(u(rng), u(rng), u(rng));
    const Vec3 o(2 * u(rng), 2 * u(rng), 2 * u(rng)), shift(u(rng), u(rng), u(rng));
    const double ratio = 0.05 + 1.45 * (u(rng) + 1) / 2;
    for (int k = 0; k < 3; ++k) corners[k + 3] = trial % 5 == 0 ? Vec3(corners[k] + shift) : Vec3(o + ratio * (corners[k] - o));
    Eigen::Matrix3d a;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a(r, c) = (r == c) + 0.5 * u(rng);
    for (auto& c : corners) c = 0.9 * (a * c);
    const double margin = trial % 3 == 0 ? 0.0 : 0.02 * (u(rng) + 1);
    const AnglePrism p = enclosure_from_corners(corners, margin);
    std::array<Vec3, 8> lo, hi;
    random_octants(rng, lo, hi);
    const std::uint8_t expected = single_box_mask(p, lo, hi);
    ASSERT_EQ(int(octant_mask_frustum(corners, margin, lo, hi)), int(expected)) << "trial " << trial;
    kinds.add(expected);
  }
  kinds.expect_all_kinds();
}

TEST(Parachute, SubPrismEnclosuresAreFrusta) {
  // What octant_mask_frustum() relies on: the enclosure hull's end triangles have parallel
  // corresponding edges (checked on real VVs, every ordering, several levels).
  const PolyMesh roof = generate::shell_roof(4);
  ValidityOptions o;
  o.height = 0.2 * mean_edge_length(roof);
  o.tolerance = 0.02 * o.height;
  const auto volumes = validity_volumes(roof, o);
  double worst = 0;
  for (std::size_t f = 0; f < volumes.size(); f += 5) {
    const PrismVolume prism = prism_volume(volumes[f]);
    for (int ordering = 0; ordering < 3; ++ordering)
      for (int level : {0, 2, 5, 7}) {
        std::array<Vec3, 6> c;
        double margin = 0;
        angle_prism_hull(prism, volumes[f].base.rotated(ordering), level, (1u << (2 * level)) / 3, c, margin);
        for (int k = 0; k < 3; ++k) {
          const Vec3 b = c[(k + 1) % 3] - c[k], t = c[(k + 1) % 3 + 3] - c[k + 3];
          worst = std::max(worst, b.cross(t).norm() / (b.norm() * t.norm()));
        }
      }
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(Rationalize, SmallRoofIsCoveredByValidPyramidsOfFewDies) {
  const PolyMesh roof = generate::shell_roof(3);
  RationalizeOptions o = small_options(roof, 5, 10, 4);
  o.search_budget = 2000;
  const auto r = rationalize(roof, o, Progress::none());
  ASSERT_EQ(r.elements.size(), roof.n_faces());
  EXPECT_TRUE(r.empty_volumes.empty());
  // Independent checks: VVs rebuilt here, the angle map evaluated here.
  const auto volumes = validity_volumes(roof, o.validity);
  std::vector<int> per_face(roof.n_faces(), 0);
  std::size_t in_dies = 0;
  for (std::size_t d = 0; d < r.dies.size(); ++d) {
    for (int f : r.dies[d].elements) {
      ++per_face[f];
      const Element& e = r.elements[f];
      EXPECT_EQ(e.die, static_cast<int>(d));
      EXPECT_TRUE(volumes[f].valid(e.apex)) << "face " << f;
      const auto angles = apex_angles(volumes[f].base.rotated(e.ordering), e.apex);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(angles[k], r.dies[d].angles[k], 1e-9) << "face " << f;
      EXPECT_NEAR(volumes[f].height_of(e.apex), o.validity.height, o.validity.tolerance * (1 + 1e-12));
    }
    in_dies += r.dies[d].elements.size();
  }
  EXPECT_EQ(in_dies, roof.n_faces());
  for (int c : per_face) EXPECT_EQ(c, 1);
  EXPECT_DOUBLE_EQ(r.gain, double(roof.n_faces() - r.dies.size()) / roof.n_faces());
  EXPECT_LT(r.dies.size(), roof.n_faces() / 2) << "a regular roof shares dies";
}

TEST(Rationalize, CoarseSubPrismsKeepEveryValidOverlap) {
  // Section 7.2 refines the parachutes with the octree; with split_margin a sub-prism is split
  // only where its enclosure is loose against the cells, and a cell is tested against the
  // coarser enclosure otherwise. A valid apex of triangle T under ordering o gives a trihedron (its apex angles)
  // that must keep T's parachute o associated with every cell on its path down the octree, at
  // coarse levels (where sub-prisms stay coarser than the octree level) as at fine ones.
  const PolyMesh roof = generate::shell_roof(6);
  RationalizeOptions o = small_options(roof, 7, 15, 5);
  o.split_margin = 1.0 / 16;
  const auto volumes = validity_volumes(roof, o.validity);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  constexpr int kLevels = 12;
  int paths = 0, coarse = 0, finest = 0;
  Vec3 first_trihedron = Vec3::Zero();
  for (std::size_t f = 0; f < volumes.size(); f += 9) {
    const PrismVolume prism = prism_volume(volumes[f]);
    ASSERT_FALSE(prism.empty);
    for (int ordering = 0; ordering < 3; ++ordering) {
      double a = u(rng), b = u(rng);
      if (a + b > 1) a = 1 - a, b = 1 - b;
      const Vec3 apex = prism.point(Vec3(1 - a - b, a, b), u(rng));
      if (!volumes[f].valid(apex)) continue;
      const AngleTriplet t = apex_angles(volumes[f].base.rotated(ordering), apex);
      if (!paths) first_trihedron = Vec3(t[0], t[1], t[2]);
      const auto path = associations_along_path(roof, o, Vec3(t[0], t[1], t[2]), kLevels);
      ASSERT_EQ(path.size(), std::size_t(kLevels + 1)) << "face " << f << " ordering " << ordering;
      for (int level = 0; level <= kLevels; ++level) {
        bool found = false;
        for (const auto& p : path[level]) {
          if (p.face != static_cast<int>(f) || p.ordering != ordering) continue;
          found = true;
          coarse += p.prism_level < std::min(level, o.prism_level);
          finest += p.prism_level == o.prism_level;
        }
        ASSERT_TRUE(found) << "face " << f << " ordering " << ordering << " lost at level " << level;
      }
      ++paths;
    }
  }
  EXPECT_GT(paths, 20);
  EXPECT_GT(coarse, 0);  // the path met sub-prisms kept coarser than the octree level
  EXPECT_GT(finest, 0);  // and sub-prisms of the finest level
  // In step with the octree (split_margin 0, the default), every sub-prism of a cell at level L
  // is of level min(L, prism_level).
  o.split_margin = 0;
  const auto path = associations_along_path(roof, o, first_trihedron, kLevels);
  ASSERT_EQ(path.size(), std::size_t(kLevels + 1));
  int checked = 0;
  for (std::size_t level = 0; level < path.size(); ++level)
    for (const auto& p : path[level]) {
      ASSERT_EQ(p.prism_level, std::min<int>(level, o.prism_level)) << "level " << level;
      ++checked;
    }
  EXPECT_GT(checked, 0);
}

TEST(Rationalize, IsDeterministic) {
  const PolyMesh roof = generate::shell_roof(2);
  const RationalizeOptions o = small_options(roof, 4, 8, 3);
  const auto a = rationalize(roof, o, Progress::none()), b = rationalize(roof, o, Progress::none());
  ASSERT_EQ(a.dies.size(), b.dies.size());
  for (std::size_t f = 0; f < a.elements.size(); ++f) EXPECT_EQ(a.elements[f].apex, b.elements[f].apex);
}

TEST(Rationalize, SameResultForAnyThreadCountAndMemoryBudget) {
  // The parallel parts (phase I levels, geometry, prism-cell tests, candidates) assemble their
  // results in a fixed order, and the memory budget only decides what is kept or recomputed:
  // one thread, two threads and a budget too small to keep anything give the same dies.
  for (const double split_margin : {0.0, 1.0 / 16}) {
    const PolyMesh roof = generate::shell_roof(2);
    RationalizeOptions o = small_options(roof, 4, 9, 3);
    o.split_margin = split_margin;  // in step with the octree, and split where loose
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const auto one = rationalize(roof, o, Progress::none());
    omp_set_num_threads(2);
    const auto two = rationalize(roof, o, Progress::none());
    o.cache_capacity = 500;  // the geometry cache starts many new generations
    const auto small_cache = rationalize(roof, o, Progress::none());
    o.cache_capacity = 0;
    o.memory_budget = 1;  // below the process's resident set: no phase-I level, no cache, no kept nodes
    const auto tight = rationalize(roof, o, Progress::none());
    omp_set_num_threads(threads);
    EXPECT_EQ(tight.phase_one_levels, 0);
    EXPECT_GT(one.phase_one_levels, 0);
    EXPECT_GT(small_cache.prism_geometries, one.prism_geometries);
    EXPECT_GT(tight.prism_geometries, small_cache.prism_geometries);
    for (const auto* r : {&two, &small_cache, &tight}) {
      ASSERT_EQ(one.dies.size(), r->dies.size());
      for (std::size_t d = 0; d < one.dies.size(); ++d) {
        EXPECT_EQ(one.dies[d].angles, r->dies[d].angles) << "die " << d;
        EXPECT_EQ(one.dies[d].elements, r->dies[d].elements) << "die " << d;
      }
      for (std::size_t f = 0; f < one.elements.size(); ++f) EXPECT_EQ(one.elements[f].apex, r->elements[f].apex);
    }
  }
}

TEST(Rationalize, NoWorseThanGreedySetCoverOverDenseSamples) {
  // Brute force on a tiny mesh: candidate trihedra are the angle triplets (all three cyclic
  // orderings) of dense apex samples of every VV; each candidate's set is computed exactly (P3P +
  // valid); a greedy set cover over those sets is the reference. The octree search must need no
  // more dies, and its first die must cover as many triangles as the best sampled candidate.
  const PolyMesh roof = generate::shell_roof(2);
  RationalizeOptions o = small_options(roof, 5, 10, 4);
  o.search_budget = 0;  // exhaustive branch-and-bound
  const auto r = rationalize(roof, o, Progress::none());
  const auto volumes = validity_volumes(roof, o.validity);
  const int n = static_cast<int>(volumes.size());
  std::vector<std::vector<int>> sets;
  for (int f = 0; f < n; ++f) {
    const PrismVolume prism = prism_volume(volumes[f]);
    for (int ti = 0; ti <= 2; ++ti)
      for (int i = 0; i <= 6; ++i)
        for (int j = 0; j <= 6 - i; ++j) {
          const Vec3 apex = prism.point(Vec3(i / 6.0, j / 6.0, (6 - i - j) / 6.0), ti / 2.0);
          if (!volumes[f].valid(apex)) continue;
          for (int ordering = 0; ordering < 3; ++ordering) {
            const AngleTriplet alpha = apex_angles(volumes[f].base.rotated(ordering), apex);
            std::vector<int> set;
            for (int g = 0; g < n; ++g)
              for (int og = 0; og < 3; ++og) {
                bool ok = false;
                for (const Vec3& a : reconstruct_apexes(volumes[g].base.rotated(og), alpha)) ok |= volumes[g].valid(a);
                if (ok) {
                  set.push_back(g);
                  break;
                }
              }
            sets.push_back(set);
          }
        }
  }
  std::vector<char> covered(n, 0);
  int reference_dies = 0, best_first = 0;
  for (const auto& s : sets) best_first = std::max(best_first, static_cast<int>(s.size()));
  for (;;) {
    int best = -1, best_gain = 0;
    for (std::size_t k = 0; k < sets.size(); ++k) {
      int gain = 0;
      for (int g : sets[k]) gain += !covered[g];
      if (gain > best_gain) {
        best_gain = gain;
        best = static_cast<int>(k);
      }
    }
    if (best < 0) break;
    for (int g : sets[best]) covered[g] = 1;
    ++reference_dies;
  }
  for (int f = 0; f < n; ++f) EXPECT_TRUE(covered[f]);
  EXPECT_LE(r.dies.size(), static_cast<std::size_t>(reference_dies));
  std::size_t first = 0;
  for (const auto& d : r.dies) first = std::max(first, d.elements.size());
  EXPECT_GE(first, static_cast<std::size_t>(best_first));
}

TEST(Rationalize, LeftoverTrianglesShareNoSampledTrihedron) {
  // Regression: under CC (and ISF) the VVs are thin, a tight effort cap ends the octree search
  // with pairable triangles left over, and those became dies of one triangle each (rgs_Taut
  // CP+ISF: 9 such dies, every one pairable with another). Independent check: random valid
  // apexes of each singleton's VV (drawn in the CC disc), their trihedra rebuilt by P3P on every
  // other singleton in each cyclic ordering, are never valid there; and a die of one triangle
  // is invalid (custom) only where no random sample of the VV is valid.
  const PolyMesh roof = generate::shell_roof(6);
  RationalizeOptions o = small_options(roof, 4, 9, 3);
  o.validity.centricity_radius = 0.03 * mean_edge_length(roof);
  o.search_budget = 20;
  const auto r = rationalize(roof, o, Progress::none());
  const auto volumes = validity_volumes(roof, o.validity);
  std::vector<int> singles;
  for (const auto& d : r.dies)
    if (d.elements.size() == 1) singles.push_back(d.elements[0]);
  ASSERT_GE(singles.size(), 2u) << "the test needs leftovers; dies " << r.dies.size();
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0, 1);
  auto random_valid_apexes = [&](const ValidityVolume& vv, int wanted) {
    std::vector<Vec3> out;
    const Vec3& n = vv.base.normal;
    const Vec3 ex = (vv.base.v[1] - vv.base.v[0]).normalized(), ey = n.cross(ex);
    for (int i = 0; i < 20000 && static_cast<int>(out.size()) < wanted; ++i) {
      const double radius = vv.centricity_radius * std::sqrt(u(rng)), phi = 2 * M_PI * u(rng);
      const Vec3 a = vv.center + (vv.height + vv.tolerance * (2 * u(rng) - 1)) * n + radius * (std::cos(phi) * ex + std::sin(phi) * ey);
      if (vv.valid(a)) out.push_back(a);
    }
    return out;
  };
  int pairable = 0;
  for (const int f : singles) {
    const auto apexes = random_valid_apexes(volumes[f], 40);
    EXPECT_EQ(r.dies[r.elements[f].die].custom, apexes.empty()) << "face " << f;
    EXPECT_EQ(r.elements[f].valid, volumes[f].valid(r.elements[f].apex)) << "face " << f;
    for (const auto& a : apexes) {
      const auto alpha = apex_angles(volumes[f].base, a);
      for (const int g : singles) {
        if (g == f) continue;
        bool shared = false;
        for (int ord = 0; ord < 3 && !shared; ++ord)
          for (const Vec3& q : reconstruct_apexes(volumes[g].base.rotated(ord), alpha)) shared |= volumes[g].valid(q);
        pairable += shared;
      }
    }
  }
  EXPECT_EQ(pairable, 0) << "dies of one triangle that could have shared a die";
}

TEST(Rationalize, LeftoverPassCoversAreVerifiedAndNoWorse) {
  // The leftover pass evaluates its candidate trihedra once and then only removes covered
  // triangles from their sets (a triangle's validity under a trihedron does not depend on the
  // others). On cases where the octree search (effort cap 1) leaves pairable triangles (CP+CC
  // on a 6-row roof, CP on an 8-row roof): every element is re-verified here, the pass found
  // shared dies, and the result needs no more dies than the per-round re-evaluation of the
  // candidates did before (19 and 12 dies, with 2 leftover dies each).
  struct Case {
    int rows;
    double radius;
    std::size_t previous_dies;
  };
  for (const Case c : {Case{6, 0.03, 19}, Case{8, -1, 12}}) {
    const PolyMesh roof = generate::shell_roof(c.rows);
    RationalizeOptions o = small_options(roof, 4, 9, 3);
    if (c.radius > 0) o.validity.centricity_radius = c.radius * mean_edge_length(roof);
    o.search_budget = 1;
    const auto r = rationalize(roof, o, Progress::none());
    expect_verified_cover(roof, o, r);
    EXPECT_GE(r.leftover_dies, 1) << c.rows << " rows: the case must exercise the leftover pass";
    EXPECT_LE(r.dies.size(), c.previous_dies) << c.rows << " rows";
  }
}

TEST(Rationalize, DissolvingSmallDiesNeverAddsAndKeepsEveryElementValid) {
  // Under a tight centricity constraint the capped greedy rounds leave small dies; the post-pass
  // may only remove dies, and its result is checked here from scratch: every face in exactly one
  // die, every element valid with fresh volumes, its apex angles equal to its die's.
  const PolyMesh roof = generate::shell_roof(4);
  RationalizeOptions o = small_options(roof, 5, 12, 3);
  o.validity.centricity_radius = 0.03 * mean_edge_length(roof);
  o.dissolve_max = 0;
  const auto plain = rationalize(roof, o, Progress::none());
  o.dissolve_max = 3;
  const auto r = rationalize(roof, o, Progress::none());
  EXPECT_GT(r.dissolved_dies, 0) << "the test must exercise the post-pass";
  EXPECT_EQ(r.dies.size() + r.dissolved_dies, plain.dies.size());
  EXPECT_TRUE(r.empty_volumes.empty());  // so every element must be valid
  expect_verified_cover(roof, o, r);
  std::printf("shell-roof 4, CC: %zu dies without the post-pass, %zu with (%d dissolved)\n", plain.dies.size(), r.dies.size(),
              r.dissolved_dies);
}
