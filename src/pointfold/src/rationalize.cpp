// Sections 7.2-7.4: hierarchical prism-cell association (phase I, breadth first), depth-first
// branch-and-bound search (phase II) and the greedy set cover, with exact validation of every
// covered triangle through P3P apex reconstruction and valid(T, a).
#include "facet/pointfold/rationalize.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <atomic>
#include <cmath>
#include <memory>
#include <numeric>
#include <optional>
#include <unordered_map>

#include "facet/core/errors.h"
#include "facet/core/report.h"
#include "facet/pointfold/parachute.h"

namespace facet::pointfold {
namespace {

/// Resident set size of this process in bytes (Linux /proc/self/statm; 0 where unavailable).
std::uint64_t resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long long size = 0, resident = 0;
  const int n = std::fscanf(f, "%llu %llu", &size, &resident);
  std::fclose(f);
  return n == 2 ? resident * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE)) : 0;
}

/// One AVV: a face under one of the three cyclic orderings of its corners (Section 7.1).
struct Parachute {
  int face = 0;
  int ordering = 0;
  BaseTriangle ordered_base;
};

/// A sub-prism (level, index) of a parachute: 8 bytes per association (index < 4^10 fits 24 bits).
/// `split`: whether the next refinement of the cell holding it tests its four children instead
/// of the sub-prism itself (always in step with the octree; with split_margin, decided from its
/// enclosure's margin against the cells that refinement makes, see splits()).
struct PrismRef {
  std::uint32_t parachute;
  std::uint32_t index : 24;
  std::uint32_t level : 7;
  std::uint32_t split : 1 = 0;
};
static_assert(sizeof(PrismRef) == 8);

/// An octree cell [i, j, k, level] with its associated sub-prisms.
struct Cell {
  std::uint32_t i = 0, j = 0, k = 0;
  int level = 0;
  std::vector<PrismRef> prisms;
  int triangles = 0;  ///< distinct faces among the prisms: #parachutes(C) of Figure 7.7
};

struct Cover {
  std::uint64_t stale_visits = 0;  ///< cells visited since the bound last improved
  int bound = 1;  ///< only sets of at least two triangles beat the trivial singleton dies
  AngleTriplet trihedron{};
  std::vector<Element> elements;  ///< covered faces with apex and ordering
};

/// Valid samples of a VV: a grid over its prism (5 layers of 91 barycentric points) and, under
/// CC, a grid over the cylinder's disc (the axis and 3 rings of 12 points, on 5 layers), which
/// the prism grid can miss when the radius is small against the triangle.
std::vector<Vec3> valid_samples(const ValidityVolume& vv, const PrismVolume& prism) {
  std::vector<Vec3> valid;
  for (int layer = 0; layer < 5; ++layer) {
    const double t = (layer + 0.5) / 5.0;
    for (int i = 0; i <= 12; ++i)
      for (int j = 0; j <= 12 - i; ++j) {
        const Vec3 a = prism.point(Vec3(i / 12.0, j / 12.0, (12 - i - j) / 12.0), t);
        if (vv.valid(a)) valid.push_back(a);
      }
    if (vv.centricity_radius >= 0) {
      const Vec3& n = vv.base.normal;
      const Vec3 ex = (vv.base.v[1] - vv.base.v[0]).normalized(), ey = n.cross(ex);
      const Vec3 axis = vv.center + (vv.height + vv.tolerance * (2 * t - 1)) * n;
      for (int ring = 0; ring <= 3; ++ring)
        for (int k = 0; k < (ring ? 12 : 1); ++k) {
          const double r = vv.centricity_radius * ring / 3.5, phi = 2 * M_PI * (k + 0.5 * (ring % 2)) / 12;
          const Vec3 a = axis + r * (std::cos(phi) * ex + std::sin(phi) * ey);
          if (vv.valid(a)) valid.push_back(a);
        }
    }
  }
  return valid;
}

/// A valid apex near the middle of the valid part of a VV: the prism's centroid if valid, then
/// (under CC) the axis point at the prescribed height, else, of valid_samples, the one nearest
/// to their mean (or the mean itself if valid). None if no sample is valid.
std::optional<Vec3> central_valid_apex(const ValidityVolume& vv, const PrismVolume& prism) {
  const Vec3 centroid = prism.centroid();
  if (vv.valid(centroid)) return centroid;
  if (vv.centricity_radius >= 0) {
    const Vec3 axis = vv.center + vv.height * vv.base.normal;
    if (vv.valid(axis)) return axis;
  }
  const std::vector<Vec3> valid = valid_samples(vv, prism);
  if (valid.empty()) return std::nullopt;
  Vec3 mean = Vec3::Zero();
  for (const auto& a : valid) mean += a / double(valid.size());
  if (vv.valid(mean)) return mean;
  return *std::min_element(valid.begin(), valid.end(),
                           [&](const Vec3& a, const Vec3& b) { return (a - mean).squaredNorm() < (b - mean).squaredNorm(); });
}

class Rationalizer {
 public:
  Rationalizer(const PolyMesh& mesh, const RationalizeOptions& options, Progress& progress)
      : options_(options), progress_(progress) {
    volumes_ = validity_volumes(mesh, options.validity, options.face_heights);
    prisms_.reserve(volumes_.size());
    first_parachute_.assign(volumes_.size(), -1);
    for (const auto& vv : volumes_) prisms_.push_back(prism_volume(vv));
    for (std::size_t f = 0; f < volumes_.size(); ++f) {
      if (prisms_[f].empty) continue;
      first_parachute_[f] = static_cast<int>(parachutes_.size());
      for (int o = 0; o < 3; ++o) parachutes_.push_back({static_cast<int>(f), o, volumes_[f].base.rotated(o)});
    }
    // Seed apexes: a valid apex near the middle of each VV's valid region (under CC or ISF the
    // prism's centroid is often invalid, and without a valid seed a thin VV is found only by a
    // cell centre falling into it).
    central_apex_.resize(volumes_.size());
    has_central_apex_.assign(volumes_.size(), 0);
    for (std::size_t f = 0; f < volumes_.size(); ++f) {
      if (prisms_[f].empty) continue;
      if (auto a = central_valid_apex(volumes_[f], prisms_[f])) {
        central_apex_[f] = *a;
        has_central_apex_[f] = 1;
      }
    }
    for (const auto& para : parachutes_) {
      const Vec3 apex = has_central_apex_[para.face] ? central_apex_[para.face] : prisms_[para.face].centroid();
      const AngleTriplet a = apex_angles(para.ordered_base, apex);
      seeds_.push_back({a[0], a[1], a[2]});
      seed_valid_.push_back(has_central_apex_[para.face]);
    }
  }

  RationalizeResult run() {
    RationalizeResult result;
    Stopwatch clock;
    const std::size_t n = volumes_.size();
    result.elements.resize(n);
    for (std::size_t f = 0; f < n; ++f) result.elements[f].face = static_cast<int>(f);
    covered_.assign(n, 0);
    for (std::size_t f = 0; f < n; ++f)
      if (prisms_[f].empty) result.empty_volumes.push_back(static_cast<int>(f));
    result.seconds_volumes = clock.seconds();

    clock.restart();
    phase_one(result);
    result.seconds_phase_one = clock.seconds();
    result.resident_mib_after_phase_one = double(resident_bytes()) / (1 << 20);

    clock.restart();
    phase_two(result);
    finish_singletons(result);
    if (options_.dissolve_max > 0) {
      Stopwatch dissolve_clock;
      dissolve_small_dies(result);
      result.seconds_dissolve = dissolve_clock.seconds();
    }
    result.seconds_phase_two = clock.seconds();
    result.deepest_level = std::max(result.deepest_level, result.phase_one_levels);
    result.gain = n ? double(n - result.dies.size()) / double(n) : 0;
    result.prism_geometries = geometry_calls_;
    result.cache_generations = cache_generations_;
    result.peak_cache_entries = std::max<std::uint64_t>(peak_cache_entries_, cache_.size());
    result.cells_visited = cells_visited_;
    result.expansions = expansions_;
    result.octant_tests = octant_tests_;
    result.candidate_trihedra = candidate_trihedra_;
    result.p3p_solves = p3p_solves_;
    result.seconds_candidates = seconds_candidates_;
    result.seconds_expansions = seconds_expansions_;
    return result;
  }

 private:
  // --------------------------------------------------------------------------- geometry

  bool active(const PrismRef& p) const {
    const Parachute& para = parachutes_[p.parachute];
    const ValidityVolume& vv = volumes_[para.face];
    if (vv.centricity_radius < 0 && !vv.isf) return true;
    const auto lambda = subtriangle_barycentric(p.level, p.index);
    const PrismVolume& prism = prisms_[para.face];
    std::array<Vec3, 7> pts;
    for (int k = 0; k < 3; ++k) {
      pts[k] = prism.point(lambda[k], 0);
      pts[k + 3] = prism.point(lambda[k], 1);
    }
    pts[6] = prism.point((lambda[0] + lambda[1] + lambda[2]) / 3, 0.5);
    if (vv.centricity_radius >= 0 && !meets_cylinder(vv, pts)) return false;
    if (vv.isf) {
      // Section 7.5: deactivate sub-prisms whose sample points all violate the draw angles.
      bool any = false;
      for (const auto& q : pts) {
        const double a = draw_angle(vv.base, q);
        any |= a >= vv.isf_min && a <= vv.isf_max;
      }
      if (!any) return false;
    }
    return true;
  }

  /// Conservative: does the convex hull of the points, projected on the base plane, meet the
  /// CC disk? (distance from the axis to the hull <= radius).
  static bool meets_cylinder(const ValidityVolume& vv, const std::array<Vec3, 7>& pts) {
    const Vec3& n = vv.base.normal;
    const Vec3 ex = (vv.base.v[1] - vv.base.v[0]).normalized(), ey = n.cross(ex);
    std::array<Eigen::Vector2d, 6> q;
    for (int k = 0; k < 6; ++k) q[k] = {ex.dot(pts[k] - vv.center), ey.dot(pts[k] - vv.center)};
    auto cross2 = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
    // Inside some triangle of the points (Caratheodory) -> the axis pierces the hull.
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b)
        for (int c = b + 1; c < 6; ++c) {
          const double s1 = cross2(q[b] - q[a], -q[a]), s2 = cross2(q[c] - q[b], -q[b]), s3 = cross2(q[a] - q[c], -q[c]);
          if ((s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0)) return true;
        }
    double best = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b) {
        const Eigen::Vector2d d = q[b] - q[a];
        const double t = d.squaredNorm() > 0 ? std::clamp(-q[a].dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
        best = std::min(best, (q[a] + t * d).norm());
      }
    return best <= vv.centricity_radius;
  }

  AnglePrism geometry(const PrismRef& p) const {
    const Parachute& para = parachutes_[p.parachute];
    ++geometry_calls_;
    return angle_prism(prisms_[para.face], para.ordered_base, p.level, p.index);
  }

  /// Whether a sub-prism whose enclosure has the dilation `margin` is split into its four
  /// children when tested against cells of size `cell_size`. Section 7.2 refines the parachutes
  /// in step with the octree (split_margin 0: always). With split_margin R > 0 a sub-prism is
  /// split only where its enclosure is loose against the cells. Testing a sub-prism instead of
  /// its children is conservative: its enclosure holds its image and so each child's (a cell
  /// meeting a child's image meets it), so no valid overlap is lost. What it adds are cells its
  /// enclosure meets beyond its image: the hull of the first-order images lies within the
  /// second-order remainder of the image and the margin is twice that remainder, so these
  /// cells lie within about 1.5 margins of the image, i.e. within 1.5 R cells; they fall away
  /// as the cells shrink (the sub-prism then splits). In step with the octree, a cell crossed by
  /// many parachutes carries all their sub-prisms of its own level, most of them far tighter
  /// than the cell needs.
  bool splits(double margin, double cell_size) const {
    return options_.split_margin <= 0 || margin > options_.split_margin * cell_size;
  }

  /// Key of a sub-prism in the geometry cache: the same sub-prism is tested against the
  /// children of every cell it overlaps, at every visit of a greedy round.
  static std::uint64_t cache_key(const PrismRef& p) {
    return (std::uint64_t(p.parachute) << 26) | (std::uint64_t(p.level) << 21) | p.index;
  }

  /// What the cache keeps of a sub-prism: the hull corners and margin (the separating axes are
  /// rebuilt from them when the bounding box does not already decide), and CC/ISF activity.
  struct CachedPrism {
    std::array<Vec3, 6> corners;
    double margin = 0;
    Vec3 lo, hi;
    bool active = true;
  };

  CachedPrism compute_cached(const PrismRef& p, bool check_activity) const {
    CachedPrism c;
    c.active = !check_activity || active(p);
    if (!c.active) return c;
    const Parachute& para = parachutes_[p.parachute];
    ++geometry_calls_;
    angle_prism_hull(prisms_[para.face], para.ordered_base, p.level, p.index, c.corners, c.margin);
    dilated_bounds(c.corners, c.margin, c.lo, c.hi);
    return c;
  }

  /// Phase I: computes (in parallel) and stores the geometry of every distinct sub-prism the
  /// refinement of `frontier` will test, while the memory budget allows, so that the cells'
  /// refinements (in parallel) only read the cache.
  template <class Frontier>
  void prefill(const Frontier& frontier) {
    if (!cache_open()) return;
    // Parents with their split flag in bit 63 (the cache key uses bits 0..57).
    constexpr std::uint64_t kSplitBit = 1ull << 63;
    std::vector<std::uint64_t> parents;
    for (const auto* n : frontier)
      for (const auto& p : n->cell.prisms)
        parents.push_back(cache_key(p) | (p.level < options_.prism_level && p.split ? kSplitBit : 0));
    std::sort(parents.begin(), parents.end());
    parents.erase(std::unique(parents.begin(), parents.end()), parents.end());
    std::vector<std::uint64_t> keys;
    keys.reserve(parents.size() * 4);
    for (const std::uint64_t key : parents) {
      const std::uint64_t k = key & ~kSplitBit;
      const PrismRef p = from_key(k);
      if (key & kSplitBit) {
        for (const auto idx : subtriangle_children(p.level, p.index)) {
          const std::uint64_t c = cache_key({p.parachute, idx, static_cast<std::uint8_t>(p.level + 1)});
          if (!cache_.count(c)) keys.push_back(c);
        }
      } else if (!cache_.count(k)) {
        keys.push_back(k);
      }
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    // Only what fits: the cache may take its share of the budget.
    const std::uint64_t room = cache_room(keys.size());
    if (keys.size() > room) keys.resize(room);
    std::vector<CachedPrism> computed(keys.size());
#pragma omp parallel for schedule(dynamic, 64)
    for (long k = 0; k < static_cast<long>(keys.size()); ++k) computed[k] = compute_cached(from_key(keys[k]), true);
    cache_.reserve(cache_.size() + keys.size());
    for (std::size_t k = 0; k < keys.size(); ++k) cache_.emplace(keys[k], computed[k]);
  }

  static PrismRef from_key(std::uint64_t k) {
    return {static_cast<std::uint32_t>(k >> 26), static_cast<std::uint32_t>(k & ((1u << 21) - 1)),
            static_cast<std::uint8_t>((k >> 21) & 31)};
  }

  void cell_box(const Cell& c, Vec3& lo, Vec3& hi) const {
    const double size = root_size_ / double(1u << c.level);
    lo = root_lo_ + size * Vec3(c.i, c.j, c.k);
    hi = lo + Vec3::Constant(size);
  }

  Vec3 cell_centre(const Cell& c) const {
    Vec3 lo, hi;
    cell_box(c, lo, hi);
    return 0.5 * (lo + hi);
  }

  /// Per-thread marks for counting distinct faces or parachutes in O(#prisms), without sorting:
  /// a slot holds the epoch of the last call that saw it.
  struct Marks {
    std::vector<std::uint32_t> slot;
    std::uint32_t epoch = 0;
    void begin(std::size_t n) {
      if (slot.size() != n) slot.assign(n, 0), epoch = 0;
      if (++epoch == 0) std::fill(slot.begin(), slot.end(), 0), epoch = 1;
    }
    bool first(std::size_t k) { return slot[k] != epoch ? (slot[k] = epoch, true) : false; }
  };
  static Marks& face_marks() {
    thread_local Marks m;
    return m;
  }

  /// Distinct faces among `prisms` (only uncovered ones if `uncovered_only`).
  int distinct_faces(const std::vector<PrismRef>& prisms, bool uncovered_only) const {
    Marks& marks = face_marks();
    marks.begin(volumes_.size());
    int count = 0;
    for (const auto& p : prisms) {
      const int f = parachutes_[p.parachute].face;
      if (uncovered_only && covered_[f]) continue;
      count += marks.first(f);
    }
    return count;
  }

  int count_triangles(const std::vector<PrismRef>& prisms) const { return distinct_faces(prisms, false); }

  /// The 8 children of `cell` with their associated (refined) prisms; children with fewer
  /// than two distinct triangles are dropped (a single triangle is always coverable alone).
  /// `store`: add computed geometry to the cache (only where no other thread refines at the same
  /// time); `parallel`: split the work among threads.
  std::vector<Cell> refine(const Cell& cell, bool store, bool parallel, int min_triangles = 2) const {
    std::array<Cell, 8> children;
    std::array<Vec3, 8> lo, hi;
    for (int c = 0; c < 8; ++c) {
      children[c].i = 2 * cell.i + (c & 1);
      children[c].j = 2 * cell.j + ((c >> 1) & 1);
      children[c].k = 2 * cell.k + ((c >> 2) & 1);
      children[c].level = cell.level + 1;
      cell_box(children[c], lo[c], hi[c]);
    }
    // Sub-prisms to test: the four children of each prism marked for splitting (above the
    // finest prism level, Section 7.2: prisms stop refining there), the prism itself otherwise.
    std::vector<PrismRef> subs;
    std::vector<char> fresh;  // a new child (its CC/ISF activity still to check)
    subs.reserve(cell.prisms.size() * 4);
    for (const auto& p : cell.prisms) {
      // Covered triangles never count again (Fig. 7.7 counts uncovered parachutes only), so
      // their prisms are not refined: later rounds only refine what can still be covered.
      if (covered_[parachutes_[p.parachute].face]) continue;
      if (p.level < options_.prism_level && p.split) {
        const auto idx = subtriangle_children(p.level, p.index);
        for (int s = 0; s < 4; ++s) {
          subs.push_back({p.parachute, idx[s], static_cast<std::uint8_t>(p.level + 1)});
          fresh.push_back(1);
        }
      } else {
        PrismRef q = p;
        q.split = 0;
        subs.push_back(q);
        fresh.push_back(0);
      }
    }
    // Whether a sub-prism splits at the children's own refinement (into cells half their size).
    const double next_size = root_size_ / double(1ull << (cell.level + 2));
    const long m = static_cast<long>(subs.size());
    // A full cache starts a new generation here, before any entry is read by address.
    if (store && cache_open() && cache_room(1) == 0) {
      peak_cache_entries_ = std::max<std::uint64_t>(peak_cache_entries_, cache_.size());
      cache_.clear();
      ++cache_generations_;
    }
    // Geometry from the cache where present; the rest computed here in chunks (in parallel,
    // so that a coarse cell of a large mesh needs no transient copy of all its sub-prisms)
    // and, when `store` is set and the budget allows, stored in prism order (insertions keep
    // the addresses of other entries valid).
    std::vector<const CachedPrism*> known(m, nullptr);
    std::vector<long> missing;
    for (long i = 0; i < m; ++i) {
      const auto it = cache_.find(cache_key(subs[i]));
      if (it != cache_.end()) known[i] = &it->second;
      else missing.push_back(i);
    }
    std::vector<std::uint8_t> mask(subs.size(), 0);
    auto test = [&](const CachedPrism& g, long i) {
      if (!g.active) return;
      bool any = false;
      for (int c = 0; c < 8 && !any; ++c) {
        bool in = true;
        for (int d = 0; d < 3 && in; ++d) in = !(g.hi[d] < lo[c][d] || g.lo[d] > hi[c][d]);
        any = in;
      }
      if (any) {
        mask[i] = octant_mask_frustum(g.corners, g.margin, lo, hi);
        octant_tests_.fetch_add(1, std::memory_order_relaxed);
        if (mask[i] && subs[i].level < options_.prism_level) subs[i].split = splits(g.margin, next_size);
      }
    };
    constexpr std::size_t kChunk = 1 << 15;
    std::vector<CachedPrism> computed;
    for (std::size_t first = 0; first < missing.size(); first += kChunk) {
      const std::size_t count = std::min(kChunk, missing.size() - first);
      computed.assign(count, CachedPrism{});
#pragma omp parallel for schedule(dynamic, 8) if (parallel && count > 256)
      for (long k = 0; k < static_cast<long>(count); ++k) {
        const long i = missing[first + k];
        computed[k] = compute_cached(subs[i], fresh[i]);
        test(computed[k], i);
      }
      if (store && cache_open()) {
        const std::size_t room = cache_room(count);
        for (std::size_t k = 0; k < room; ++k) cache_.emplace(cache_key(subs[missing[first + k]]), computed[k]);
      }
    }
    // Prism-cell tests of the cached sub-prisms; results assembled in prism order.
#pragma omp parallel for schedule(dynamic, 64) if (parallel && m > 1024)
    for (long i = 0; i < m; ++i)
      if (known[i]) test(*known[i], i);
    for (long i = 0; i < m; ++i)
      for (int c = 0; c < 8; ++c)
        if (mask[i] & (1u << c)) children[c].prisms.push_back(subs[i]);
    std::vector<Cell> kept;
    for (auto& c : children) {
      c.triangles = count_triangles(c.prisms);
      if (c.triangles < min_triangles || c.prisms.empty()) continue;
      c.prisms.shrink_to_fit();  // the budget counts what is stored
      kept.push_back(std::move(c));
    }
    return kept;
  }

  // --------------------------------------------------------------------------- octree

  /// A node of the persistent octree: a cell, and its children once expanded. Children are kept
  /// across greedy rounds (covered triangles only shrink the sets, so an expansion stays a valid
  /// superset); covered triangles' prisms are filtered when counting.
  struct Node {
    Cell cell;
    std::vector<std::unique_ptr<Node>> children;
    bool expanded = false;
  };

  std::uint64_t associations_of(const Node& node) const { return node.cell.prisms.size(); }

  void expand(Node& node) {
    auto cells = refine(node.cell, true, true);
    node.children.clear();
    for (auto& c : cells) {
      auto child = std::make_unique<Node>();
      child->cell = std::move(c);
      stored_associations_ += child->cell.prisms.size();
      ++stored_nodes_;
      node.children.push_back(std::move(child));
    }
    node.expanded = true;
  }

  /// Removes the prisms of covered triangles from a kept cell (they never count again): later
  /// rounds neither scan nor refine them, and the kept octree shrinks as triangles are covered.
  void drop_covered(Cell& cell, int uncovered) {
    if (uncovered == cell.triangles) return;
    const std::size_t before = cell.prisms.size();
    std::erase_if(cell.prisms, [&](const PrismRef& p) { return covered_[parachutes_[p.parachute].face] != 0; });
    cell.prisms.shrink_to_fit();
    cell.triangles = uncovered;
    stored_associations_ -= std::min<std::uint64_t>(stored_associations_, before - cell.prisms.size());
  }

  /// Distinct uncovered faces among the node's prisms: #parachutes(C) of Figure 7.7.
  int uncovered_triangles(const Cell& cell) const { return distinct_faces(cell.prisms, true); }

  /// The root cell: a cube around every active parachute's level-0 enclosure (sets root_lo_,
  /// root_size_), holding those level-0 prisms.
  Cell make_root() {
    Cell root;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    std::vector<double> margins;
    for (std::uint32_t p = 0; p < parachutes_.size(); ++p) {
      const PrismRef ref{p, 0, 0};
      if (!active(ref)) continue;
      const AnglePrism g = geometry(ref);
      lo = lo.cwiseMin(g.lo);
      hi = hi.cwiseMax(g.hi);
      root.prisms.push_back(ref);
      margins.push_back(g.margin);
    }
    if (root.prisms.empty()) return root;
    root_size_ = (hi - lo).maxCoeff() * (1 + 1e-9) + 1e-12;
    root_lo_ = lo;
    // Level-0 prisms split at the root's refinement if large against its children.
    for (std::size_t k = 0; k < root.prisms.size(); ++k)
      root.prisms[k].split = options_.prism_level > 0 && splits(margins[k], 0.5 * root_size_);
    root.triangles = count_triangles(root.prisms);
    return root;
  }

 public:
  /// The test hook associations_along_path() (see rationalize.h).
  std::vector<std::vector<PathAssociation>> path(const Vec3& angles, int levels) {
    std::vector<std::vector<PathAssociation>> out;
    covered_.assign(volumes_.size(), 0);
    Cell cell = make_root();
    for (int level = 0; level <= levels && !cell.prisms.empty(); ++level) {
      std::vector<PathAssociation> here;
      for (const auto& p : cell.prisms) {
        const Parachute& para = parachutes_[p.parachute];
        here.push_back({para.face, para.ordering, static_cast<int>(p.level)});
      }
      out.push_back(std::move(here));
      if (level == levels) break;
      Vec3 lo, hi;
      cell_box(cell, lo, hi);
      const Vec3 mid = 0.5 * (lo + hi);
      const std::uint32_t i = 2 * cell.i + (angles[0] >= mid[0]), j = 2 * cell.j + (angles[1] >= mid[1]),
                          k = 2 * cell.k + (angles[2] >= mid[2]);
      Cell next;
      next.i = i, next.j = j, next.k = k, next.level = cell.level + 1;
      for (auto& c : refine(cell, false, false, 0))
        if (c.i == i && c.j == j && c.k == k) next = std::move(c);
      cell = std::move(next);
    }
    return out;
  }

 private:
  /// Phase I (Section 7.3): breadth-first expansion, level by level in parallel, until the
  /// memory budget would be exceeded or the phase-I level is reached.
  void phase_one(RationalizeResult& result) {
    Cell root = make_root();
    root_ = std::make_unique<Node>();
    if (root.prisms.empty()) return;
    root_->cell = std::move(root);
    stored_associations_ = root_->cell.prisms.size();
    std::vector<Node*> frontier{root_.get()};
    const int last = std::min(options_.phase_one_max_level, options_.max_level);
    int level = 0;
    // Growth of the associations per level and resident bytes per association, measured on
    // the levels done so far (first guesses: the worst case 32 = 4 sub-prisms x 8 octants, and
    // the size of a reference with vector slack).
    double growth = 32, bytes_per_association = 2.0 * sizeof(PrismRef);
    while (level < last && !frontier.empty()) {
      std::uint64_t associations = 0;
      for (const Node* n : frontier) associations += associations_of(*n);
      const double projected = associations * growth * bytes_per_association;
      if (memory_in_use(true) + projected > kPhaseOneFraction * options_.memory_budget) break;
      prefill(frontier);
      const std::uint64_t rss_before = memory_in_use(true);
#pragma omp parallel for schedule(dynamic, 1)
      for (long i = 0; i < static_cast<long>(frontier.size()); ++i) {
        auto cells = refine(frontier[i]->cell, false, false);
        for (auto& c : cells) {
          auto child = std::make_unique<Node>();
          child->cell = std::move(c);
          frontier[i]->children.push_back(std::move(child));
        }
        frontier[i]->expanded = true;
      }
      std::vector<Node*> next;
      for (Node* n : frontier)
        for (auto& c : n->children) {
          stored_associations_ += c->cell.prisms.size();
          ++stored_nodes_;
          next.push_back(c.get());
        }
      frontier = std::move(next);
      std::uint64_t added = 0;
      for (const Node* n : frontier) added += associations_of(*n);
      if (associations && added) growth = std::max(1.0, double(added) / double(associations));
      const std::uint64_t rss_after = memory_in_use(true);
      if (added > 100000 && rss_after > rss_before)
        bytes_per_association = std::max<double>(sizeof(PrismRef), double(rss_after - rss_before) / double(added));
      ++level;
      progress_("phase I", -1, "level " + std::to_string(level) + ": " + std::to_string(frontier.size()) + " cells");
    }
    result.phase_one_levels = level;
    result.peak_associations = std::max<std::uint64_t>(result.peak_associations, stored_associations_);
  }

  // --------------------------------------------------------------------------- phase II

  /// trianglesValidlyCovered of Figure 7.7: the uncovered triangles of `cell` that have a valid
  /// pyramid with apex angles `trihedron` (P3P, Section 7.4, then valid(T, a)).
  /// Distinct (face, parachute) pairs of the uncovered faces of a cell, grouped by face.
  std::vector<std::pair<int, int>> covering_pairs(const Cell& cell) const {
    thread_local Marks marks;
    marks.begin(parachutes_.size());
    std::vector<std::pair<int, int>> pairs;
    for (const auto& p : cell.prisms) {
      const Parachute& para = parachutes_[p.parachute];
      if (!covered_[para.face] && marks.first(p.parachute)) pairs.emplace_back(para.face, static_cast<int>(p.parachute));
    }
    std::sort(pairs.begin(), pairs.end());
    return pairs;
  }

  std::vector<Element> validly_covered(const std::vector<std::pair<int, int>>& pairs, const AngleTriplet& trihedron) const {
    // Each face is tried in its orderings (parachutes) until one yields a valid apex.
    std::vector<Element> covered;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const int face = pairs[k].first;
      if (!covered.empty() && covered.back().face == face) continue;  // already covered here
      const Parachute& para = parachutes_[pairs[k].second];
      p3p_solves_.fetch_add(1, std::memory_order_relaxed);
      for (const Vec3& apex : reconstruct_apexes(para.ordered_base, trihedron)) {
        if (volumes_[face].valid(apex)) {
          Element e;
          e.face = face;
          e.apex = apex;
          e.ordering = para.ordering;
          e.valid = true;
          e.height = volumes_[face].height_of(apex);
          covered.push_back(e);
          break;
        }
      }
    }
    return covered;
  }

  /// Candidate trihedra of a cell: its centre (Figure 7.7's centerOfGravity(C)) and up to
  /// kSeedsPerCell seed trihedra (angles of each parachute's central valid apex) that lie inside
  /// the cell. Seeds are real valid trihedra of one triangle, so they find covers on
  /// thin parachutes long before a cell centre does, which tightens the bound early.
  void evaluate_candidates(const Cell& cell, Cover& best) const {
    const Vec3 c = cell_centre(cell);
    std::vector<AngleTriplet> candidates{{c[0], c[1], c[2]}};
    Vec3 lo, hi;
    cell_box(cell, lo, hi);
    std::vector<std::uint32_t> inside;
    for (const auto& p : cell.prisms) {
      if (covered_[parachutes_[p.parachute].face] || !seed_valid_[p.parachute]) continue;
      if (!inside.empty() && inside.back() == p.parachute) continue;
      const Vec3& s = seeds_[p.parachute];
      if ((s.array() >= lo.array()).all() && (s.array() < hi.array()).all()) inside.push_back(p.parachute);
    }
    std::sort(inside.begin(), inside.end());
    inside.erase(std::unique(inside.begin(), inside.end()), inside.end());
    // At most kSeedsPerCell seeds per cell, evenly strided, so large cells stay affordable.
    const std::size_t stride = std::max<std::size_t>(1, (inside.size() + kSeedsPerCell - 1) / kSeedsPerCell);
    for (std::size_t k = 0; k < inside.size(); k += stride) {
      const Vec3& s = seeds_[inside[k]];
      candidates.push_back({s[0], s[1], s[2]});
    }
    // Candidates in parallel (on large cells), chosen in candidate order: the same result for
    // any thread count.
    const auto pairs = covering_pairs(cell);
    candidate_trihedra_ += candidates.size();
    std::vector<std::vector<Element>> covers(candidates.size());
#pragma omp parallel for schedule(dynamic, 1) if (candidates.size() > 1 && pairs.size() > 128)
    for (long k = 0; k < static_cast<long>(candidates.size()); ++k) covers[k] = validly_covered(pairs, candidates[k]);
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (static_cast<int>(covers[k].size()) > best.bound) {
        best.bound = static_cast<int>(covers[k].size());
        best.stale_visits = 0;
        best.trihedron = candidates[k];
        best.elements = std::move(covers[k]);
      }
    }
  }

  /// depthTraverse of Figure 7.7 with branch-and-bound on #parachutes(C). Every visited cell's
  /// centre is a candidate trihedron (the dissertation evaluates only the final level), so
  /// valid covers tighten the bound early. Expansions are kept while the memory budget allows;
  /// beyond it children are computed, traversed and deleted, as in the pseudo-code.
  void depth_traverse(Node& node, Cover& best, int& deepest) {
    const int count_here = uncovered_triangles(node.cell);
    if (count_here <= best.bound) return;
    // Before the first shared cover, the cap is kNoCoverFactor times larger: a round among the
    // last few triangles whose (conservative) parachutes overlap but share no valid trihedron
    // would otherwise descend to the finest level everywhere in the overlap.
    if (options_.search_budget &&
        best.stale_visits >= options_.search_budget * (best.bound >= 2 ? 1 : kNoCoverFactor))
      return;
    ++best.stale_visits;
    ++cells_visited_;
    drop_covered(node.cell, count_here);
    deepest = std::max(deepest, node.cell.level);
    Stopwatch clock;
    evaluate_candidates(node.cell, best);
    seconds_candidates_ += clock.seconds();
    if (node.cell.level >= options_.max_level) return;
    const bool keep = keep_expansions();
    if (!node.expanded) {
      clock.restart();
      expand(node);
      seconds_expansions_ += clock.seconds();
      ++expansions_;
    }
    std::vector<std::pair<int, Node*>> order;
    for (auto& c : node.children) order.emplace_back(uncovered_triangles(c->cell), c.get());
    std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (auto& [count, child] : order) {
      if (count <= best.bound) break;
      depth_traverse(*child, best, deepest);
    }
    if (!keep) {
      for (auto& c : node.children) forget(*c);
      node.children.clear();
      node.expanded = false;
    }
  }

  void phase_two(RationalizeResult& result) {
    std::size_t done = 0;
    if (!root_ || root_->cell.prisms.empty()) return;
    while (true) {
      Cover best;
      int deepest = 0;
      Stopwatch clock;
      RationalizeResult::Round round{0, cells_visited_, expansions_, octant_tests_, geometry_calls_, p3p_solves_, 0};
      depth_traverse(*root_, best, deepest);
      round.covered = static_cast<int>(best.elements.size());
      round.cells_visited = cells_visited_ - round.cells_visited;
      round.expansions = expansions_ - round.expansions;
      round.octant_tests = octant_tests_ - round.octant_tests;
      round.prism_geometries = geometry_calls_ - round.prism_geometries;
      round.p3p_solves = p3p_solves_ - round.p3p_solves;
      round.seconds = clock.seconds();
      result.rounds.push_back(round);
      result.deepest_level = std::max(result.deepest_level, deepest);
      result.peak_associations = std::max<std::uint64_t>(result.peak_associations, stored_associations_);
      ++result.greedy_rounds;
      if (best.bound < 2) break;
      add_die(result, best, done);
    }
    // The octree search found no further shared cover (it stops after its effort cap, and
    // conservative parachutes may overlap where no common trihedron is valid): the leftover
    // triangles are few, so pair them directly, greedily, over sampled valid trihedra.
    Stopwatch clock;
    leftover_pass(result, done);
    result.seconds_leftovers = clock.seconds();
  }

  /// Makes the die of a cover and marks its triangles covered.
  void add_die(RationalizeResult& result, Cover& best, std::size_t& done) {
    const std::size_t n = volumes_.size();
    Die die;
    die.angles = best.trihedron;
    const int id = static_cast<int>(result.dies.size());
    for (auto& e : best.elements) {
      e.die = id;
      covered_[e.face] = 1;
      die.elements.push_back(e.face);
      result.elements[e.face] = e;
    }
    done += best.elements.size();
    result.dies.push_back(std::move(die));
    progress_("phase II", double(done) / double(std::max<std::size_t>(1, n)),
              std::to_string(result.dies.size()) + " dies, " + std::to_string(done) + " of " + std::to_string(n) +
                  " triangles covered");
  }

  /// Greedy set cover of the uncovered triangles over candidate trihedra taken from valid
  /// apexes of their VVs (the central one and up to K strided grid samples each, K = 4096 /
  /// #uncovered in 2..32), each validated exactly (P3P, valid) once: a triangle's validity under
  /// a trihedron does not depend on the other triangles, so later rounds only drop covered
  /// triangles from the sets (no re-evaluation; the pass costs one evaluation of the candidates
  /// plus the set sizes per round). Candidates are evaluated in parallel and chosen in order
  /// (ties to the first), so any thread count gives the same dies.
  void leftover_pass(RationalizeResult& result, std::size_t& done) {
    std::vector<int> left;
    for (std::size_t f = 0; f < volumes_.size(); ++f)
      if (!covered_[f] && has_central_apex_[f]) left.push_back(static_cast<int>(f));
    if (left.size() < 2) return;
    const std::size_t per_face = std::clamp<std::size_t>(4096 / left.size(), 2, 32);
    std::vector<std::pair<int, int>> pairs;
    std::vector<AngleTriplet> candidates;
    for (const int f : left) {
      for (int o = 0; o < 3; ++o) pairs.emplace_back(f, first_parachute_[f] + o);
      const ValidityVolume& vv = volumes_[f];
      const PrismVolume& prism = prisms_[f];
      std::vector<Vec3> apexes{central_apex_[f]};
      const std::vector<Vec3> grid = valid_samples(vv, prism);
      const std::size_t stride = std::max<std::size_t>(1, (grid.size() + per_face - 2) / std::max<std::size_t>(1, per_face - 1));
      for (std::size_t k = 0; k < grid.size(); k += stride) apexes.push_back(grid[k]);
      for (const auto& a : apexes) candidates.push_back(apex_angles(vv.base, a));
    }
    std::vector<std::vector<Element>> covers(candidates.size());
#pragma omp parallel for schedule(dynamic, 4)
    for (long k = 0; k < static_cast<long>(candidates.size()); ++k) covers[k] = validly_covered(pairs, candidates[k]);
    while (true) {
      int best = -1, best_size = 1;
      for (std::size_t k = 0; k < covers.size(); ++k) {
        int size = 0;
        for (const auto& e : covers[k]) size += !covered_[e.face];
        if (size > best_size) best_size = size, best = static_cast<int>(k);
      }
      if (best < 0) break;
      Cover cover;
      cover.bound = best_size;
      cover.trihedron = candidates[best];
      for (const auto& e : covers[best])
        if (!covered_[e.face]) cover.elements.push_back(e);
      ++result.greedy_rounds;
      ++result.leftover_dies;
      add_die(result, cover, done);
    }
  }

  // --------------------------------------------------------------------------- dissolving

  /// A trihedron valid on every face of `faces` (sorted, distinct, non-empty VVs), by a
  /// depth-first search of the octree restricted to their sub-prisms that visits only cells
  /// all of them reach (refine() drops the others), trying each cell's centre and the seeds of
  /// their parachutes inside it; at most `max_visits` cells and `max_octant_tests` sub-prism x
  /// octant tests (the cost of a visit where the VVs are large, e.g. under CP). The elements are exactly
  /// validated (P3P, valid) like every cover of the search.
  bool common_trihedron(const std::vector<int>& faces, AngleTriplet& trihedron, std::vector<Element>& elements,
                        std::uint64_t max_visits, std::uint64_t max_octant_tests, std::uint64_t& visits) const {
    Cell root;
    for (const int f : faces)
      for (int o = 0; o < 3; ++o) {
        PrismRef ref{static_cast<std::uint32_t>(first_parachute_[f] + o), 0, 0};
        if (!active(ref)) continue;
        ref.split = options_.prism_level > 0 && splits(geometry(ref).margin, 0.5 * root_size_);
        root.prisms.push_back(ref);
      }
    root.triangles = count_triangles(root.prisms);
    const int need = static_cast<int>(faces.size());
    std::vector<std::pair<int, int>> pairs;
    for (const int f : faces)
      for (int o = 0; o < 3; ++o) pairs.emplace_back(f, first_parachute_[f] + o);
    const std::uint64_t first = visits, first_octant_tests = octant_tests_;
    std::function<bool(const Cell&)> visit = [&](const Cell& cell) {
      if (cell.triangles < need || visits - first >= max_visits ||
          octant_tests_.load(std::memory_order_relaxed) - first_octant_tests >= max_octant_tests)
        return false;
      ++visits;
      Vec3 lo, hi;
      cell_box(cell, lo, hi);
      const Vec3 c = 0.5 * (lo + hi);
      std::vector<AngleTriplet> candidates{{c[0], c[1], c[2]}};
      for (const auto& [f, para] : pairs) {
        const Vec3& q = seeds_[para];
        if (seed_valid_[para] && (q.array() >= lo.array()).all() && (q.array() < hi.array()).all())
          candidates.push_back({q[0], q[1], q[2]});
      }
      for (const auto& t : candidates) {
        auto covered = validly_covered(pairs, t);
        if (static_cast<int>(covered.size()) == need) {
          trihedron = t;
          elements = std::move(covered);
          return true;
        }
      }
      if (cell.level >= options_.max_level) return false;
      for (const Cell& child : refine(cell, false, false, need))
        if (visit(child)) return true;
      return false;
    };
    return visit(root);
  }

  /// Post-pass (ours, after the greedy set cover): dissolves dies of at most
  /// options_.dissolve_max triangles, smallest first. Each of a die's triangles t moves to
  /// another die whose triangles and t still share a trihedron (common_trihedron; that die's
  /// trihedron and apexes change, every element exactly validated again). Tried: the
  /// kCandidateDies dies nearest to the trihedra of t's valid samples, if within kReach rad (max
  /// norm). A die is dropped only if all its triangles moved. The greedy rounds miss such
  /// merges where their effort cap stopped first or no cell centre or seed fell into the common
  /// part of the AVVs. Never adds a die. Effort: joins only dies of fewer than kLargestJoined
  /// triangles (a search refines every sub-prism of all of them), at most kVisits cells and
  /// kOctantTests octant tests per search (every successful search measured on the Boonie
  /// designs under CC needed at most 30,000; failing ones under CP needed 300,000-780,000 for a
  /// few hundred cells), and a quarter of phase II's visits in all.
  void dissolve_small_dies(RationalizeResult& result) {
    constexpr int kCandidateDies = 8;
    constexpr std::uint64_t kVisits = 4000;
    constexpr std::uint64_t kOctantTests = 50000;
    constexpr std::size_t kLargestJoined = 16;
    constexpr double kReach = 0.05;
    const std::uint64_t budget = cells_visited_ / 4;
    std::uint64_t visits = 0;
    std::fill(covered_.begin(), covered_.end(), 0);  // refine() must see every face's prisms
    std::vector<Die>& dies = result.dies;
    std::vector<char> alive(dies.size(), 1);
    std::vector<int> order(dies.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return dies[a].elements.size() < dies[b].elements.size(); });
    for (const int d : order) {
      if (visits >= budget) break;
      if (!alive[d] || dies[d].custom || static_cast<int>(dies[d].elements.size()) > options_.dissolve_max) continue;
      // Tentative moves on copies: committed only if every triangle of d found a die.
      std::unordered_map<int, Die> changed;
      std::unordered_map<int, std::vector<Element>> changed_elements;
      bool all = true;
      for (const int t : dies[d].elements) {
        // Trihedra of t's valid samples (all orderings): dies far from all of them are skipped.
        std::vector<AngleTriplet> samples;
        for (const Vec3& a : valid_samples(volumes_[t], prisms_[t]))
          for (int o = 0; o < 3; ++o) samples.push_back(apex_angles(parachutes_[first_parachute_[t] + o].ordered_base, a));
        std::vector<std::pair<double, int>> near;
        for (std::size_t e = 0; e < dies.size(); ++e)
          if (alive[e] && static_cast<int>(e) != d && !dies[e].custom) {
            const Die& now = changed.count(e) ? changed[e] : dies[e];
            if (now.elements.size() >= kLargestJoined) continue;
            const AngleTriplet& at = now.angles;
            double dist = std::numeric_limits<double>::infinity();
            for (const auto& q : samples) {
              double m = 0;
              for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(q[k] - at[k]));
              dist = std::min(dist, m);
            }
            if (dist <= kReach) near.emplace_back(dist, static_cast<int>(e));
          }
        std::sort(near.begin(), near.end());
        if (static_cast<int>(near.size()) > kCandidateDies) near.resize(kCandidateDies);
        bool moved = false;
        for (const auto& [dist, e] : near) {
          std::vector<int> faces = changed.count(e) ? changed[e].elements : dies[e].elements;
          faces.push_back(t);
          std::sort(faces.begin(), faces.end());
          if (visits >= budget) break;
          AngleTriplet trihedron{};
          std::vector<Element> elements;
          const bool found = common_trihedron(faces, trihedron, elements, kVisits, kOctantTests, visits);
          if (!found) continue;
          Die merged;
          merged.angles = trihedron;
          merged.elements = faces;
          changed[e] = merged;
          changed_elements[e] = std::move(elements);
          moved = true;
          break;
        }
        if (!moved) {
          all = false;
          break;
        }
      }
      if (!all) continue;
      alive[d] = 0;
      for (auto& [e, die] : changed) {
        dies[e].angles = die.angles;
        dies[e].elements = die.elements;
        dies[e].singleton = false;
        for (Element el : changed_elements[e]) result.elements[el.face] = el;
      }
      ++result.dissolved_dies;
    }
    // Renumber the surviving dies (in their order) and the elements' die ids.
    std::vector<Die> kept;
    for (std::size_t d = 0; d < dies.size(); ++d)
      if (alive[d]) kept.push_back(std::move(dies[d]));
    dies = std::move(kept);
    for (std::size_t d = 0; d < dies.size(); ++d)
      for (const int f : dies[d].elements) result.elements[f].die = static_cast<int>(d);
  }

  /// Triangles no shared die covers get their own die: a valid apex of their VV
  /// (central_valid_apex), or, where no sample of the VV is valid, the prescribed apex over
  /// the centre, marked invalid (custom).
  void finish_singletons(RationalizeResult& result) {
    for (std::size_t f = 0; f < volumes_.size(); ++f) {
      if (covered_[f]) continue;
      const ValidityVolume& vv = volumes_[f];
      Element e;
      e.face = static_cast<int>(f);
      const bool found = has_central_apex_[f];
      e.apex = found ? central_apex_[f] : Vec3(vv.center + vv.height * vv.base.normal);
      e.valid = vv.valid(e.apex);
      e.height = vv.height_of(e.apex);
      e.ordering = 0;
      Die die;
      die.singleton = true;
      die.custom = !e.valid;
      die.angles = apex_angles(vv.base, e.apex);
      e.die = static_cast<int>(result.dies.size());
      die.elements.push_back(e.face);
      result.dies.push_back(die);
      result.elements[f] = e;
      // A VV whose prism is non-empty but has no valid sample counts as empty too.
      if (!e.valid && !prisms_[f].empty) result.empty_volumes.push_back(static_cast<int>(f));
      covered_[f] = 1;
    }
    std::sort(result.empty_volumes.begin(), result.empty_volumes.end());
  }

  const RationalizeOptions& options_;
  Progress& progress_;
  std::vector<ValidityVolume> volumes_;
  std::vector<PrismVolume> prisms_;
  std::vector<Parachute> parachutes_;
  std::vector<Vec3> seeds_;          ///< seed trihedron of each parachute
  std::vector<char> seed_valid_;
  std::vector<int> first_parachute_; ///< per face: index of its ordering-0 parachute (-1: empty VV)
  std::vector<Vec3> central_apex_;   ///< per face: central_valid_apex of its VV
  std::vector<char> has_central_apex_;
  static constexpr std::size_t kSeedsPerCell = 24;
  static constexpr std::uint64_t kNoCoverFactor = 100;
  std::vector<char> covered_;
  mutable std::unordered_map<std::uint64_t, CachedPrism> cache_;
  std::unique_ptr<Node> root_;
  std::uint64_t stored_associations_ = 0, stored_nodes_ = 0;
  static constexpr std::uint64_t kCacheEntryBytes = sizeof(CachedPrism) + 40;  // + hash node and bucket

  // Memory: the budget limits the process's resident set, measured (not estimated) from
  // /proc/self/statm every few queries. The persistent octree keeps expansions while below
  // kKeepFraction of the budget, the geometry cache (at most kCacheShare of the budget) grows
  // while below kCacheFraction; phase I
  // stops before a level whose projected size would pass kPhaseOneFraction.
  static constexpr double kPhaseOneFraction = 0.55, kKeepFraction = 0.7, kCacheFraction = 0.85, kCacheShare = 0.35;
  mutable std::uint64_t rss_ = 0;
  mutable std::uint64_t cache_generations_ = 0, peak_cache_entries_ = 0;
  mutable unsigned rss_queries_ = 0;
  std::uint64_t memory_in_use(bool fresh = false) const {
    if (fresh || rss_queries_++ % 32 == 0) rss_ = std::max<std::uint64_t>(resident_bytes(), 1);
    return rss_;
  }
  /// The cache holds at most kCacheShare of the budget (counted per entry); when full, phase II
  /// clears it and starts a new generation (the freed entries are reused by the next ones, so
  /// the resident set does not grow). It stops growing if the process nears the budget anyway.
  std::uint64_t cache_room(std::size_t wanted) const {
    const std::uint64_t cap = options_.cache_capacity
                                  ? options_.cache_capacity
                                  : static_cast<std::uint64_t>(kCacheShare * options_.memory_budget) / kCacheEntryBytes;
    return cache_.size() + wanted <= cap ? wanted : (cap > cache_.size() ? cap - cache_.size() : 0);
  }
  bool cache_open() const { return memory_in_use() < kCacheFraction * options_.memory_budget; }
  bool keep_expansions() const { return memory_in_use() < kKeepFraction * options_.memory_budget; }

  void forget(const Node& node) {
    for (const auto& c : node.children) forget(*c);
    stored_associations_ -= std::min<std::uint64_t>(stored_associations_, node.cell.prisms.size());
    stored_nodes_ -= std::min<std::uint64_t>(stored_nodes_, 1);
  }
  mutable std::atomic<std::uint64_t> geometry_calls_{0};
  // Profiling counters (Section 7.3 work measures; no influence on the result).
  mutable std::atomic<std::uint64_t> octant_tests_{0}, p3p_solves_{0};
  std::uint64_t cells_visited_ = 0, expansions_ = 0;
  mutable std::uint64_t candidate_trihedra_ = 0;
  double seconds_candidates_ = 0, seconds_expansions_ = 0;

 public:
  std::uint64_t geometry_calls() const { return geometry_calls_; }

 private:
  Vec3 root_lo_ = Vec3::Zero();
  double root_size_ = 1;
};

}  // namespace

RationalizeResult rationalize(const PolyMesh& mesh, const RationalizeOptions& options, Progress& progress) {
  if (!(options.validity.height > 0) || !(options.validity.tolerance >= 0)) {
    throw InputError("pointfold: height must be positive and tolerance non-negative");
  }
  if (options.prism_level < 0 || options.prism_level > 10) throw InputError("pointfold: prism level must be in 0..10");
  if (options.max_level < 1 || options.max_level > 20) throw InputError("pointfold: octree level must be in 1..20");
  Rationalizer r(mesh, options, progress);
  return r.run();
}

std::vector<std::vector<PathAssociation>> associations_along_path(const PolyMesh& mesh, const RationalizeOptions& options,
                                                                  const Vec3& angles, int levels) {
  Rationalizer r(mesh, options, Progress::none());
  return r.path(angles, levels);
}

}  // namespace facet::pointfold
