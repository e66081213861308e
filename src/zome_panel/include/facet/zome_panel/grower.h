#pragma once
// The Zome mesh Z being grown over S (Section 10.2): exact nodes, panels of P, the front dZ as
// one oriented cycle of nodes, and Algorithm 10.1 (OptFill) on segments of the front. Used by
// panel_surface(); public so that tests can fill hand-made segments.
//
// Conventions: faces are oriented counter-clockwise about the surface normal; the front lists
// the boundary nodes so that Z lies to the left of each front strut front[i] -> front[i+1].
// A panel is grown onto the front strut (x -> y) as the loop y -> x -> c2 (-> c3) -> y.
#include <array>
#include <memory>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "facet/core/surface.h"
#include "facet/zome/model.h"
#include "facet/zome_panel/growing_field.h"
#include "facet/zome_panel/panel.h"

namespace facet::zome_panel {

namespace detail {
struct PanelGeom;
}

/// The projections of the two samples inside an edge (Section 10.2's regular samples).
using EdgeHits = std::array<SurfaceProjector::Hit, 2>;

/// A panel placed or to be placed: corner node ids (loop order), its type in P, its cost.
struct PlacedPanel {
  int sides = 0;
  std::array<int, 4> nodes{-1, -1, -1, -1};
  int type = -1;
  double cost = 0;
  /// Zome vector id of the strut from corner k to corner k + 1 (set for OptFill's tentative
  /// panels; -1 elsewhere).
  std::array<int, 4> struts{-1, -1, -1, -1};
};

/// Result of OptFill on one segment.
struct Filling {
  bool found = false;
  std::vector<PlacedPanel> panels;
  double cost = 0;        ///< sum of panel costs times the pointy-filling penalty
  double penalty = 1;     ///< the penalty factor (Section 10.2, "Penalizing Pointy Fillings")
  std::vector<int> front; ///< the whole front after the filling
  long long steps = 0;    ///< recursion steps spent
};

class Grower {
 public:
  /// `frame` maps Zome coordinates to the world of S (world = t + s R z).
  Grower(const PolyMesh& surface, const SurfaceProjector& projector, const GrowingField& field,
         const zome::Similarity& frame, const PanelOptions& options);
  ~Grower();

  /// The node at exact position z (created, and projected onto S, on first use).
  int node(const zome::ZVec& z);
  const zome::ZVec& position(int node) const;
  double arrival_time(int node) const;  ///< G(pi(v))
  /// pi(v) lies on the boundary of S (G = 1): the front stops there.
  bool outside(int node) const;

  /// Cost(p, S) of the panel with these corners (Section 10.2, "Panel Cost Function"), cached.
  double cost(int sides, const std::array<int, 4>& nodes);
  /// Front angle A(v) in degrees of the front node at index i (Section 10.2).
  double front_angle(std::size_t i) const;
  double front_angle(int prev, int v, int next) const;

  /// Starts Z with one panel (its loop becomes the front). Z must be empty.
  void start(const PlacedPanel& panel);
  /// Algorithm 10.1 on the segment front[first] -> ... -> front[first + inner + 1] whose
  /// `inner` inner nodes are to be covered. Does not change Z.
  Filling opt_fill(std::size_t first, int inner);
  /// Adds a filling found by opt_fill (the front must not have changed since).
  void commit(const Filling& filling);
  /// Deadlock repair (Section 10.2): deletes the panels with a corner within `radius` (Zome
  /// units) of any of `around`, keeps the largest disk that can be rebuilt from the rest in
  /// growing order, rebuilds the front. Returns the number of panels removed.
  /// Panels all of whose corners have G below `g_floor` (behind the front) are kept.
  int remove_around(const std::vector<int>& around, double radius, double g_floor = 0);
  /// max G - min G over the corners of the panels with a corner in `around`.
  double arrival_span(const std::vector<int>& around) const;
  /// Replaces Z by these panels (a disk grown earlier, e.g. faces() before a repair), in this
  /// order; the front is rebuilt.
  void restore(const std::vector<PlacedPanel>& panels);
  /// Deadlock repair: the panel (these corners, this orientation) may not be placed again, so
  /// that the re-fill cannot rebuild the configuration that ended in the deadlock.
  void forbid(const PlacedPanel& panel);
  /// The panels of Z with a corner on `around` (rings = 0), and `rings` times more the panels
  /// with a corner on one of those (the tabu rings of a repeated repair), in growing order.
  std::vector<PlacedPanel> panels_around(const std::vector<int>& around, int rings) const;
  bool forbidden(const PlacedPanel& panel) const { return forbidden_.count(loop_key(panel.sides, panel.nodes)) > 0; }
  int forbidden_count() const { return int(forbidden_.size()); }

  /// Symmetry mode (Section 10.3): panels stay in the closed half-space dot(z, normal) >= 0 of
  /// the Zome plane through the origin with exact normal `normal`, use only Zome vectors whose
  /// mirror image is one (`mirrorable[v]`), never lie in the plane, and meet it only along the
  /// chain of symmetry nodes. A symmetry node counts as covered when both its front neighbours
  /// are symmetry nodes (its mirrored 1-ring is complete).
  void set_symmetry(const zome::GVec& normal, const std::vector<char>& mirrorable);
  bool on_plane(int node) const;
  /// No more growing needed at the front node at index i: outside S, or a covered symmetry
  /// node.
  bool finished(std::size_t i) const;

  const std::vector<int>& front() const { return front_; }
  int face_count() const;
  /// Faces in growing order (alive only).
  std::vector<PlacedPanel> faces() const;
  /// Z as a model (nodes compacted, struts from the faces' edges).
  zome::ZomeModel model() const;

 private:
  struct State;
  struct Search;
  struct Node;
  struct Face;
  void recurse(Search& s, State& st, int depth);
  /// Panels(s) on the active strut (x -> y) that pass the cheap tests, with their costs: of
  /// those that do not reach a node of Z, only the ones that can be among the `branching`
  /// cheapest (by cost_lower_bound), which are all recurse() tries of them.
  std::vector<PlacedPanel> candidates(const Search& s, const State& st, int x, int y);
  /// A lower bound of cost(): the cost's terms at the panel's corners (their projections are
  /// the nodes') and on its edges whose samples are projected already, or the cost if it is
  /// cached.
  double cost_lower_bound(int sides, const std::array<int, 4>& nodes) const;
  /// Keeps of `cands` (each flagged whether it reaches a node of Z) those recurse() can try
  /// and gives them their costs; see candidates(). `known`: strut_costs() of the active strut,
  /// `table_index`: each candidate's index in its Panels(s).
  void keep_cheapest(std::vector<PlacedPanel>& cands, const std::vector<char>& closes,
                     std::vector<double>& known, const std::vector<int>& table_index);
  /// Lower bounds and costs of the panels of Panels(s) on the strut from node y (Zome vector
  /// vid), 2 per panel, -1 where not known yet.
  std::vector<double>& strut_costs(int y, int vid, std::size_t panels);
  /// node(position(y) + offset), where offset_id is offset's index in OptFill's panel table.
  int node_near(int y, int offset_id, const zome::ZVec& offset);
  bool used(int node) const;  ///< a corner of a placed or tentative panel
  /// No panel of Z or of the tentative ones has the half-edge a -> b (Zome vector v).
  bool edge_free(const State& st, int a, int b, int v) const;
  /// The node at the other end of the strut of Z (or of a tentative panel) in node's slot, or -1.
  int slot_at(int node, int slot) const;
  void set_slot(int node, int slot, int other);
  /// The slots of a and b that the strut a -> b (Zome vector v) takes are free.
  bool slot_free(int a, int b, int v) const;
  /// OptFill's tentative panel p enters the slots and node counts of Z (undo: the slots it
  /// changed, with their old values) and leaves them again.
  void place_tentative(const PlacedPanel& p, std::vector<std::array<int, 3>>& undo);
  void remove_tentative(const PlacedPanel& p, const std::vector<std::array<int, 3>>& undo);
  bool intersects(const State& st, const detail::PanelGeom& g) const;
  void add_face(const PlacedPanel& p);
  void rebuild(const std::vector<int>& keep);
  /// Deletes the faces marked in `removed` and keeps the largest disk that can be rebuilt
  /// from the rest in growing order. Returns the number of faces removed.
  int remove_faces(const std::vector<char>& removed);
  /// The disk rebuilt from face `seed` by adding faces of `order` that attach along one run of
  /// their edges and touch it nowhere else; sorted face ids.
  std::vector<int> replay(const std::vector<int>& order, int seed) const;
  double penalty(const State& st) const;
  /// edge_sample_hits of the edge a -> b, cached per edge.
  EdgeHits edge_hits(int a, int b);

  const PolyMesh& surface_;
  const SurfaceProjector& projector_;
  const GrowingField& field_;
  zome::Similarity frame_;
  PanelOptions options_;
  std::vector<Node> nodes_;
  std::unordered_map<zome::ZVec, int, zome::ZVecHash> node_index_;
  std::vector<std::vector<int>> near_;  ///< node_near()'s tables, per front node
  std::vector<Face> faces_;
  std::unordered_map<std::uint64_t, int> halfedges_;  ///< (a, b) -> face
  std::vector<std::array<int, zome::kSlotCount>> slot_rows_;  ///< per node with a strut: slot -> other node
  std::unordered_map<std::uint64_t, std::vector<int>> grid_;  ///< cell -> faces
  std::vector<int> front_;
  bool symmetric_ = false;
  zome::GVec plane_normal_{};
  std::array<double, 3> plane_unit_{};  ///< plane_normal_ normalized (doubles)
  /// The mirror image of a panel in Sigma in doubles (ids of off-plane corners negated), for
  /// the ball clearance across Sigma.
  detail::PanelGeom mirrored(const detail::PanelGeom& g) const;
  bool mirror_clash(const State& st, const detail::PanelGeom& g, double ball) const;
  /// The alive faces in the grid cells of g's box grown by margin, each once.
  std::vector<int> faces_near(const detail::PanelGeom& g, double margin) const;
  std::vector<char> mirrorable_;
  bool symmetry_ok(const PlacedPanel& p) const;
  bool covered(const State& st, std::size_t pos) const;
  bool one_chain(const std::vector<int>& front) const;
  struct CostKey {
    std::array<int, 4> n;
    bool operator==(const CostKey& o) const { return n == o.n; }
  };
  struct CostKeyHash {
    std::size_t operator()(const CostKey& k) const;
  };
  static CostKey loop_key(int sides, const std::array<int, 4>& nodes);
  std::unordered_map<CostKey, double, CostKeyHash> cost_cache_;
  std::unordered_map<std::uint64_t, EdgeHits> edge_samples_;  ///< edge_key(lo, hi) -> hits
  std::unordered_map<std::uint64_t, std::vector<double>> strut_costs_;  ///< strut_costs()
  std::size_t strut_cost_numbers_ = 0;  ///< numbers held by strut_costs_
  std::unordered_set<CostKey, CostKeyHash> forbidden_;
};

}  // namespace facet::zome_panel
