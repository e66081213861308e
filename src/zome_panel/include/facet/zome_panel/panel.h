#pragma once
// Zometool paneling of freeform patches with planar convex panels (Chapter 10): `facet zome
// panel`. The input is a disk-topology triangle patch S; the output a disk-shaped Zome mesh Z
// whose every face is a panel of P (29 triangles, 118 planar convex quads, Section 8.1), grown
// by an advancing front ordered by a harmonic field of arrival times (Section 10.2), optionally
// mirror-symmetric about a user plane (Section 10.3).
#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "facet/core/mesh.h"
#include "facet/core/progress.h"
#include "facet/core/report.h"
#include "facet/zome/model.h"

namespace facet::zome_panel {

enum class Mode { Free, Symmetry };

struct PanelOptions {
  /// World length of the medium blue strut b1 (input units); > 0 overrides `target_faces`.
  double b1 = 0;
  /// Target panel count |Z| when b1 == 0: b1 = sqrt(area(S) / (0.3 * target_faces)) (0.3 b1^2
  /// is about the mean panel area of the results, see docs/zome_panel.md; |Z| comes out within
  /// a factor of about 1.5 of the target).
  int target_faces = 0;
  Mode mode = Mode::Free;
  /// Symmetry mode (Section 10.3): the plane Sigma = (point, normal) and the Zome plane type
  /// (1 blue, 2 red, 3 yellow normal) aligned with it. Section 10.3 uses type 1.
  std::array<double, 3> plane_point{0, 0, 0}, plane_normal{1, 0, 0};
  int plane_type = 1;
  /// Start of the growing (projected onto S); the harmonic centre (Section 10.2) if not set.
  bool has_start = false;
  std::array<double, 3> start{0, 0, 0};
  /// Cost(p) = (1 - alpha) E_close + alpha E_orient (Section 10.2; alpha = 2/3, Section 10.4).
  double alpha = 2.0 / 3.0;
  /// Algorithm 10.1's maxdepth: panels per segment filling (Section 10.2: 5).
  int max_depth = 5;
  /// Implementation limits of the exhaustive search of Algorithm 10.1 (not in the
  /// dissertation): at most `branching` lowest-cost panels are tried per active strut, and at
  /// most `fill_budget` recursion steps per segment (the best valid filling found so far wins).
  int branching = 24;
  int fill_budget = 3000;
  /// Panels whose normal deviates more than this from the surface normal at the active strut
  /// are not considered (degrees; E_orient of such panels is above (1 - cos)/2 anyway).
  double max_normal_deviation_deg = 70;
  /// Deadlock repair (Section 10.2): radius k * longest strut at the k-th failure near the same
  /// place; a place failing more than `max_repairs_per_place` times is left open.
  int max_repairs_per_place = 4;
  /// The k-th repair near a place deletes the panels within k * repair_radius * b2 (b2 the
  /// longest strut) of the segment's nodes.
  double repair_radius = 1;
  /// Variants that keep a repair at the front (off by default: measured worse, see
  /// docs/zome_panel.md): the radius grows with k up to k = repair_radius_steps only (the
  /// default, max_repairs_per_place, never caps it), and with repair_band > 0 panels all of
  /// whose corners lie more than k x repair_band panel depths (the spread of G over the panels
  /// at the segment) below the segment's earliest arrival time are kept (0: none kept).
  int repair_radius_steps = 4;
  double repair_band = 0;
  /// Tabu rings of a repeated repair (Section 10.2 leaves the choice of what to delete open):
  /// every repair forbids the panels with a corner on the non-fillable segment (they may not be
  /// placed again); the 2nd .. (repair_tabu + 1)-th repair in a place keeps the radius of the
  /// one before and forbids one more ring of panels around the segment instead (ring j: the
  /// panels with a corner on a panel of ring j - 1), so that the re-fill has to choose other
  /// placements there before more is deleted. The k-th repair deletes within
  /// max(1, k - repair_tabu) x repair_radius x b2 and forbids min(k - 1, repair_tabu) rings
  /// beyond the segment's panels (0: the radius grows at every repair, one ring only; 2 is
  /// the measured best, docs/zome_panel.md).
  int repair_tabu = 2;
  int max_repairs = 200;
  /// After a repair the re-fill is ordered differently near the failed place (Section 10.2
  /// re-grows in the same arrival-time order, which rebuilds the same front): front nodes within
  /// the deleted radius + b2 of the failed node are queued by G + u x repair_shuffle x (the
  /// spread of G over the panels at the segment, about one panel depth), u uniform in [0, 1)
  /// from `seed`, the repair and the node (0: plain G). The same seed gives the same result.
  double repair_shuffle = 0;
  /// After a repair, front nodes in the same zone are queued earlier (later for a negative
  /// value) the nearer they are to the failed node: G - repair_lead x (the spread) x
  /// (1 - distance / zone radius) (0: off).
  double repair_lead = 0;
  std::uint64_t seed = 1;
  /// A paneling whose front reached the boundary of S everywhere is "complete" only if it
  /// covers at least this fraction of S's area (PanelStats::covered_area_fraction); else its
  /// status is "low_coverage": Z closed over parts of S narrower than a panel (the fingers of a
  /// hand at a coarse scale) or left given-up places uncovered.
  double min_coverage = 0.9;
  /// Wall-clock limit in seconds (0: none) and an external stop flag (Ctrl-C): the largest
  /// valid partial paneling grown so far is returned with `complete == false`.
  double time_limit = 0;
  const std::atomic<bool>* stop = nullptr;
  int threads = 0;  ///< OpenMP threads for the initial panel's search (0: default)
};

/// One row of Table 10.1 plus distance and coverage.
struct PanelStats {
  int faces = 0, triangles = 0, quads = 0;
  double quad_triangle_ratio = 0;        ///< #quads / #triangles (Table 10.1's second column)
  double red = 0, blue = 0, yellow = 0;  ///< fractions of struts by colour
  int struts = 0, nodes = 0;
  int panel_types_used = 0;
  double rms_distance = 0, max_distance = 0;  ///< panel samples to S, relative to bbox diagonal
  /// Area of S under Z / area of S: the faces of S whose centroid's closest point on Z is off
  /// the boundary of Z (in a panel, or on an interior strut or node) and within 0.5 b2.
  double covered_area_fraction = 0;
};

struct PanelResult {
  zome::ZomeModel model;  ///< exact nodes, struts, faces; transform places it on S
  /// The front reached the boundary of S everywhere and Z covers at least min_coverage of S.
  bool complete = false;
  /// growth_status(): "complete", "low_coverage", "open_front", "time_limit", "stopped".
  std::string status;
  int fixes = 0;          ///< deadlock repairs (Table 10.1's "fix")
  int open_places = 0;    ///< front places given up after max_repairs_per_place repairs
  int fills = 0;          ///< optimal segment fillings committed
  long long fill_steps = 0;  ///< OptFill recursion steps in total
  std::array<int, 3> segment_cases{};  ///< Section 10.2's cases 1, 2, 3
  std::array<double, 3> start{};       ///< the start point on S
  int start_vertex = -1;               ///< vertex of S where G = 0
  std::vector<int> face_panel_type;    ///< PanelType index of each face
  double field_seconds = 0, grow_seconds = 0;
  PanelStats stats;
  json to_json() const;
};

/// Checks that `surface` is a disk (one component, one boundary loop, Euler characteristic 1,
/// manifold); throws TopologyError naming `source` (closed: the hint of Section 10.5).
void require_disk(const PolyMesh& surface, const std::string& source);

/// Grows the paneling. Throws InputError for bad options or a non-disk input.
PanelResult panel_surface(const PolyMesh& surface, const PanelOptions& options,
                          Progress& progress = Progress::none());

/// The status of a growing: "stopped" / "time_limit" (stopped by the flag / the time limit),
/// "open_front" (front nodes inside S left, given-up places), "low_coverage" (the front
/// reached the boundary of S everywhere but covers less than `min_coverage` of S's area),
/// else "complete".
std::string growth_status(bool stopped, bool time_up, int open_front_nodes, double covered,
                          double min_coverage);

/// Table 10.1 columns, distance to S and covered area of a model placed on `surface`.
PanelStats panel_stats(const zome::ZomeModel& model, const PolyMesh& surface);

}  // namespace facet::zome_panel
