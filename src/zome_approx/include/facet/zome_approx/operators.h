#pragma once
// The seven local modification operators of Sections 9.3 and 9.5 and their common interface
// (rand_entity, tag_region, valid, simulate, commit, untag_region).
//
//   INSNODE(f)     new node in quad f, joined to every link node it reaches
//   ADDDIAG(f)     a diagonal strut splits quad f (MERGEVECTORS of two sides)
//   SPLITSTRUT(s)  new node splitting strut s (SPLITVECTOR), joined to both ends and to every
//                  other link node it reaches
//   REMDIAG(s)     removes the strut s between two triangles (they become a quad)
//   FLIPDIAG(s)    flips the strut s between two triangles
//   MOVNODE(n)     moves node n (SPLITVECTOR on a link edge or CHANGEDIRECTIONS on two link
//                  edges or on two of n's struts), joined to every link node it reaches
//   REMNODE(n)     removes node n; its link is re-tiled by triangles and quads (struts between
//                  link nodes only)
//
// Every operator replaces the faces of a disk-shaped support region by a disk with the same
// oriented boundary (the link), so the topology never changes. Validity (Sections 9.3, 9.5):
// triangles and quads only (no corner with parallel sides); every side a Zome vector; no
// coincident nodes; no slot used twice at a node; no doubly connected nodes (a new strut that
// already exists outside the region); no link node pointed to twice; no node of valence < 3
// (dangling).
#include <mutex>
#include <random>
#include <vector>

#include "facet/zome_approx/energy.h"
#include "facet/zome_approx/zome_mesh.h"

namespace facet::zome_approx {

enum class OpKind : int { InsNode = 0, AddDiag, SplitStrut, RemDiag, FlipDiag, MovNode, RemNode };
inline constexpr int kOperatorCount = 7;
const char* operator_name(OpKind k);  ///< "INSNODE", ...

using Rng = std::mt19937_64;

/// Node tags of Algorithm 9.1: a node belongs to at most one operator's tag region at a time.
/// Every member function is a critical section (one mutex).
class TagSet {
 public:
  /// Tags all `nodes` for `owner` (> 0) if none is tagged; otherwise tags nothing.
  bool tag(const std::vector<int>& nodes, int owner);
  void untag(const std::vector<int>& nodes, int owner);

 private:
  std::mutex mutex_;
  std::vector<int> owner_;
};

/// Support region of a set of faces: its oriented boundary loop (the link) and interior nodes.
/// False when the region is not a disk bounded by one simple loop (a link node pointed to
/// twice, several loops, or Euler characteristic != 1).
bool region_link(const ZomeMesh& mesh, const std::vector<int>& faces, std::vector<int>* link,
                 std::vector<int>* interior);

/// The generic validity test of a change (see the header comment).
bool valid_change(const ZomeMesh& mesh, const Change& change);

/// True if a new face of `change` meets an existing face outside the region or another new
/// face beyond what they share (a node: its opposite sides must miss the other face; a side:
/// they fold onto each other). Exact predicates on the double node positions; quads split as
/// quad_split() says. An optional constraint beyond Section 9.5 (AnnealOptions).
bool change_intersects(const ZomeMesh& mesh, const Change& change);

class Operator {
 public:
  explicit Operator(OpKind kind) : kind_(kind) {}
  OpKind kind() const { return kind_; }

  /// Picks a random entity of the operator's type (face, strut or node) and its support
  /// region; false if the entity does not suit the operator (e.g. ADDDIAG on a triangle).
  bool rand_entity(const ZomeMesh& mesh, Rng& rng);
  /// Uses a given entity instead (tests): face f, strut (a, b) or node a.
  bool set_entity(const ZomeMesh& mesh, int a, int b = -1);
  /// Tags the region's nodes (Algorithm 9.1).
  bool tag_region(TagSet& tags, int owner);
  /// Builds the modification (random choices from the Section 9.5 tables) and tests validity.
  bool valid(const ZomeMesh& mesh, Rng& rng);
  /// Energy difference E(after) - E(before) from the region's sums; `current` = sums now.
  double simulate(const ZomeMesh& mesh, const Energy& energy, const EnergySums& current);
  /// Performs the modification and adds its sums to `sums`.
  void commit(ZomeMesh& mesh, EnergySums& sums);
  void untag_region(TagSet& tags, int owner);

  const Change& change() const { return change_; }
  const EnergySums& delta() const { return delta_; }
  const std::vector<int>& tag_nodes() const { return tag_nodes_; }

 private:
  bool build_region(const ZomeMesh& mesh);
  bool fan_fill(const ZomeMesh& mesh, const ZVec& c, int required_a, int required_b);
  bool random_link_position(const ZomeMesh& mesh, Rng& rng, ZVec* out) const;

  OpKind kind_;
  int a_ = -1, b_ = -1;  // face (a_), strut (a_, b_) or node (a_)
  std::vector<int> region_faces_, link_, interior_, tag_nodes_;
  Change change_;
  EnergySums delta_;
};

}  // namespace facet::zome_approx
