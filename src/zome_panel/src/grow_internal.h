#pragma once
// Pieces of the growing pipeline shared by grow.cpp, panel.cpp and symmetry.cpp.
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "facet/zome_panel/grower.h"

namespace facet::zome_panel {

/// The input as a triangle mesh (polygons fanned).
PolyMesh as_triangles(const PolyMesh& surface);
/// Throws InputError for options out of range.
void validate(const PanelOptions& options);

/// The best-fitting panel of P with a corner at node `origin` (Section 10.2, "Initial
/// Panel"); if `slots` is non-empty, its first strut must use one of them.
/// `accept` (if set) filters the candidates (sides, corners, edge vector ids).
using PanelFilter = std::function<bool(int, const std::array<zome::ZVec, 4>&, const std::array<int, 4>&)>;
PlacedPanel best_panel_at(Grower& g, const SurfaceProjector& proj, const zome::Similarity& frame,
                          const PanelOptions& o, int origin, const std::vector<int>& slots,
                          const PanelFilter& accept = {});

/// Section 10.2's three cases for the popped front node at index i: the segment to fill.
struct SegmentChoice {
  int kind = 1;           ///< 1 purely convex, 2 convex next to concave, 3 concave
  std::size_t first = 0;  ///< front index of the segment's first node
  int inner = 1;          ///< inner nodes to cover
};
SegmentChoice choose_segment(const Grower& g, std::size_t i, const std::vector<char>& stuck);

/// Bookkeeping of the deadlock repairs (Section 10.2, "Repairing Deadlocks"): repairs are
/// counted per place (a cell of 2 b2, b2 = phi^2 the longest strut, in Zome units), and the
/// places re-filled after a repair may be queued in another order than by G alone.
class RepairPlaces {
 public:
  RepairPlaces(std::uint64_t seed, double shuffle, double lead)
      : seed_(seed), shuffle_(shuffle), lead_(lead) {}
  /// Counts a repair at Zome position p; returns k, the repairs in its place so far.
  int count(const std::array<double, 3>& p);
  /// Z is grown again from the first panel: every place's count starts over (the counts of
  /// the repairs that deleted Z would give the places near the start up at once).
  void restart() { counts_.clear(); }
  /// The re-fill of the repair `salt` around p (Zome units, within `radius`), `span` (about
  /// one panel depth in G) scaling PanelOptions::repair_shuffle and repair_lead.
  void refill(const std::array<double, 3>& p, double radius, double span, std::uint64_t salt);
  /// Queue key of node `id` at Zome position q with arrival time G: G plus, in each re-filled
  /// zone, u x shuffle x span (u in [0, 1) hashed from the seed, the repair and the node) minus
  /// lead x span x (1 - distance / radius). G alone when both are 0.
  double priority(int id, const std::array<double, 3>& q, double G) const;
  /// False while no re-fill reorders the queue (the defaults): the key is G itself.
  bool reorders() const { return !zones_.empty(); }

 private:
  struct Zone {
    std::array<double, 3> centre{};
    double radius = 0, span = 0;
    std::uint64_t salt = 0;
  };
  std::uint64_t seed_;
  double shuffle_, lead_;
  std::map<std::array<long, 3>, int> counts_;
  std::vector<Zone> zones_;
};

/// The k-th repair in a place (k >= 1; Section 10.2, "Repairing Deadlocks"): how many tabu
/// rings of panels beyond those at the segment it forbids, min(k - 1, repair_tabu), and its
/// deletion radius in units of repair_radius x b2, min(max(1, k - repair_tabu),
/// repair_radius_steps): the first repair_tabu repeats keep the radius and forbid more. They
/// do not count towards max_repairs_per_place: the place is given up after
/// max_repairs_per_place + repair_tabu repairs, when the radius has grown as far as without
/// the tabu rings.
struct RepairStep {
  int rings = 0;
  int radius_steps = 1;
  bool give_up = false;
};
RepairStep repair_step(int k, const PanelOptions& o);

struct GrowOutcome {
  PlacedPanel initial;
  bool stopped = false;
  int fixes = 0, open_places = 0, fills = 0, open_front_nodes = 0;
  long long fill_steps = 0;
  std::array<int, 3> cases{};
};
/// The advancing front on the priority queue of front nodes by arrival time until every
/// front node is on the boundary of S, given up, or `stop()` says so.
GrowOutcome grow_front(Grower& g, const PanelOptions& o, Progress& progress,
                       const std::function<bool()>& stop);

}  // namespace facet::zome_panel
