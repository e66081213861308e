#pragma once
// Anti-diversification of triangle-based point-folded elements (Chapter 7): find few trihedra
// (dies) such that every triangle of the design gets a valid pyramid cut from one of them.
#include <cstdint>
#include <string>
#include <vector>

#include "facet/core/mesh.h"
#include "facet/core/progress.h"
#include "facet/pointfold/pyramid.h"
#include "facet/pointfold/validity.h"

namespace facet::pointfold {

struct RationalizeOptions {
  ValidityOptions validity;   ///< absolute height and tolerance must be set
  /// Per-face heights overriding validity.height (e.g. the ISF height field); empty: uniform.
  std::vector<double> face_heights;
  int prism_level = 7;        ///< finest 1-to-4 refinement of the parachutes (Section 7.2)
  int max_level = 15;         ///< finest octree level: 2^15 cells per axis (Section 7.2)
  /// Budget (bytes) for the process's measured resident set (Section 7.3): phase II (depth
  /// first) takes over when the next breadth-first level would pass 55% of it; phase II keeps
  /// octree expansions below 70% and grows the geometry cache (at most 35%) below 85%. The
  /// result does not depend on it, only the run time.
  std::uint64_t memory_budget = 2ull << 30;
  /// Phase I stops at this level at the latest (then phase II), even within the budget.
  int phase_one_max_level = 5;
  /// Effort cap of each greedy round's depth-first search: it stops after this many cells were
  /// visited without improving the best cover, 100x as many while it has none of two or more
  /// triangles yet (0: exhaustive branch-and-bound, as in the
  /// dissertation). The cover found is always exactly validated; only its optimality within
  /// the round is given up.
  std::uint64_t search_budget = 2000;
  /// Most sub-prism enclosures the geometry cache holds before it starts a new generation
  /// (0: as many as 35% of memory_budget allows). Changes the run time only, never the result.
  std::uint64_t cache_capacity = 0;
  /// Sub-prism refinement (Section 7.2). 0: in step with the octree (a cell's refinement tests
  /// the four children of every sub-prism above `prism_level`), as in the dissertation. R > 0:
  /// a sub-prism is split only where its enclosure's margin exceeds R times the cells it is
  /// tested against, else tested itself (conservative: its enclosure holds its children's
  /// images). Changes the associations, hence possibly the dies; cuts the enclosures computed
  /// where many parachutes cross the same cells (large designs of similar triangles).
  double split_margin = 0;
  /// Post-pass (ours): dies of at most this many triangles are dissolved where each of their
  /// triangles can join another die (a restricted octree search finds a trihedron valid on
  /// that die's triangles and it; every element validated exactly). 0: off.
  int dissolve_max = 3;
};

/// One point-folded element: the pyramid over input face `face`.
struct Element {
  int face = -1;
  int die = -1;
  Vec3 apex = Vec3::Zero();
  double height = 0;
  int ordering = 0;  ///< cyclic shift of the base corners under which the apex angles equal the die's
  bool valid = false;  ///< valid(T, apex) (false only for custom elements of empty VVs)
};

/// A die: a trihedron given by its apex angle triplet.
struct Die {
  AngleTriplet angles{};
  std::vector<int> elements;  ///< faces cut from this die
  /// A die of one triangle, made after the greedy rounds for a triangle no shared die covers.
  bool singleton = false;
  /// A custom, invalid element: the triangle's VV is empty (listed in empty_volumes), so its
  /// pyramid (apex at the prescribed height over the VV's centre) violates its constraints.
  /// Always a singleton; a valid singleton is not custom.
  bool custom = false;
};

struct RationalizeResult {
  std::vector<Element> elements;  ///< one per input face, in input order
  std::vector<Die> dies;
  std::vector<int> empty_volumes; ///< faces whose VV is empty (custom, invalid elements)
  double gain = 0;                ///< (n_F - |D|) / n_F
  int phase_one_levels = 0;       ///< deepest level reached breadth-first
  int deepest_level = 0;          ///< deepest octree level visited
  std::uint64_t peak_associations = 0;
  int greedy_rounds = 0;
  int leftover_dies = 0;          ///< shared dies found by pairing the octree search's leftovers directly
  int dissolved_dies = 0;         ///< dies removed by the post-pass (their triangles joined other dies)
  std::uint64_t prism_geometries = 0;  ///< sub-prism enclosures computed
  std::uint64_t cache_generations = 0; ///< times the full geometry cache was cleared
  std::uint64_t peak_cache_entries = 0;
  double resident_mib_after_phase_one = 0;  ///< measured resident set when phase II starts
  /// Phase II work counters (profiling; they do not affect the result).
  std::uint64_t cells_visited = 0;      ///< depth-first visits (evaluated cells), all rounds
  std::uint64_t expansions = 0;         ///< cells refined into their children in phase II
  std::uint64_t octant_tests = 0;       ///< sub-prism x 8-octant SAT tests (phase I and II)
  std::uint64_t candidate_trihedra = 0; ///< trihedra evaluated against a cell's triangles
  std::uint64_t p3p_solves = 0;         ///< P3P reconstructions (octree search and leftover pass)
  double seconds_candidates = 0;        ///< phase II wall time in candidate evaluation (P3P, valid)
  double seconds_expansions = 0;        ///< phase II wall time refining cells (enclosures, SAT)
  double seconds_leftovers = 0;         ///< wall time of the leftover pass
  /// Per greedy round of the octree search: the die's size and the round's work.
  struct Round {
    int covered = 0;  ///< triangles of the die found (0 or 1: the search found no shared cover)
    std::uint64_t cells_visited = 0, expansions = 0, octant_tests = 0, prism_geometries = 0, p3p_solves = 0;
    double seconds = 0;
  };
  std::vector<Round> rounds;
  double seconds_volumes = 0, seconds_phase_one = 0, seconds_phase_two = 0, seconds_dissolve = 0;
};

/// Runs the rationalization on a triangle mesh (throws TopologyError for other faces).
RationalizeResult rationalize(const PolyMesh& mesh, const RationalizeOptions& options, Progress& progress);

/// A sub-prism associated with an octree cell: its face, the cyclic ordering of the parachute
/// and its level in the 1-to-4 refinement.
struct PathAssociation {
  int face = -1, ordering = 0, prism_level = 0;
};

/// For tests of the prism-cell association (Sections 7.2-7.3): the sub-prisms associated with
/// the octree cell holding the point `angles` of A^3, at levels 0..`levels`, refining only the
/// cells on that path as the search does (but keeping cells of fewer than two triangles).
/// Ends early where no sub-prism meets the cell.
std::vector<std::vector<PathAssociation>> associations_along_path(const PolyMesh& mesh, const RationalizeOptions& options,
                                                                  const Vec3& angles, int levels);

}  // namespace facet::pointfold
