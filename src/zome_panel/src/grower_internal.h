#pragma once
// Internal state of the Grower (grower.cpp, optfill.cpp).
#include <cmath>
#include <cstdint>
#include <vector>

#include "exact_intersect.h"
#include "facet/zome_panel/grower.h"

namespace facet::zome_panel {

inline std::uint64_t edge_key(int a, int b) {
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

/// Cell size of the face grid in Zome units: a little more than the longest strut
/// (b2 = phi^2 = 2.618).
inline constexpr double kGridCell = 2.7;

inline std::vector<std::uint64_t> grid_cells(const detail::PanelGeom& g) {
  std::vector<std::uint64_t> out;
  std::array<long, 3> lo{}, hi{};
  for (int k = 0; k < 3; ++k) {
    lo[k] = long(std::floor(g.lo[k] / kGridCell));
    hi[k] = long(std::floor(g.hi[k] / kGridCell));
  }
  for (long x = lo[0]; x <= hi[0]; ++x)
    for (long y = lo[1]; y <= hi[1]; ++y)
      for (long z = lo[2]; z <= hi[2]; ++z)
        out.push_back((std::uint64_t(x & 0x1fffff) << 42) | (std::uint64_t(y & 0x1fffff) << 21) |
                      std::uint64_t(z & 0x1fffff));
  return out;
}

/// The sample inside an edge a third of the way from `near` to `far` (the same point whichever
/// panel on the edge asks).
inline Vec3 edge_sample(const Vec3& near, const Vec3& far) { return (2.0 * near + far) / 3.0; }
/// The projections of an edge's two inner samples, edge_sample(a, b) then edge_sample(b, a),
/// searched from the corners' hits.
EdgeHits edge_sample_hits(const SurfaceProjector& proj, const Vec3& a, const Vec3& b,
                          const SurfaceProjector::Hit& ha, const SurfaceProjector::Hit& hb);
/// Cost(p, S) = (1 - alpha) E_close + alpha E_orient on regular samples (Section 10.2);
/// b0 is the world length of the short blue strut. `corner`: the corners' projections;
/// `edge[k]`: edge_sample_hits of the edge from corner k to corner k + 1. The samples inside
/// the panel are projected here.
double panel_cost(const SurfaceProjector& proj, int sides, const std::array<Vec3, 4>& corners,
                  double b0, double alpha, const std::array<SurfaceProjector::Hit, 4>& corner,
                  const std::array<EdgeHits, 4>& edge);
/// The same with every sample projected here.
double panel_cost(const SurfaceProjector& proj, int sides, const std::array<Vec3, 4>& corners,
                  double b0, double alpha);
/// The part of panel_cost from the samples at the corners (projections `corner_hits`) and on
/// the edges k with `edge[k]` given: a lower bound of the cost, all its terms being >= 0.
double panel_cost_lower_bound(int sides, const std::array<Vec3, 4>& corners, double b0, double alpha,
                              const std::array<SurfaceProjector::Hit, 4>& corner_hits,
                              const std::array<const EdgeHits*, 4>& edge);

struct Grower::Node {
  zome::ZVec z;
  Vec3 w;          ///< world position
  Vec3 normal;     ///< surface normal at pi(w)
  SurfaceProjector::Hit hit;  ///< pi(w)
  double G = 0;    ///< arrival time G(pi(w))
  double dist = 0; ///< |w - pi(w)|
  bool outside = false;
  int side = 1;    ///< symmetry mode: sign of dot(z, plane normal), exact
  int faces = 0;   ///< committed faces with this corner
  int slot_row = -1;  ///< its row in Grower::slot_rows_ once a strut of Z ends here
  int tentative = 0;  ///< corners of OptFill's tentative panels at this node
};

struct Grower::Face {
  PlacedPanel panel;
  detail::PanelGeom geom;
  bool alive = false;
};

/// A partial filling (Algorithm 10.1's F and the updated segment S).
struct Grower::State {
  std::vector<int> front;
  std::vector<PlacedPanel> panels;
  std::vector<detail::PanelGeom> geoms;
  double cost = 0;
};

struct Grower::Search {
  std::vector<int> inner;  ///< the segment's inner nodes, left to right
  double min_g = 0;        ///< min G over the segment's nodes
  int depth_limit = 0;     ///< the current depth of the iterative deepening
  double best_cost = 1e300;
  Filling best;
  long long steps = 0;
};

}  // namespace facet::zome_panel
