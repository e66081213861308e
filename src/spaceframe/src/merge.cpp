// Close valence-3 nodes and their merging (Section 5.2): adjacent dual nodes closer than a
// threshold are reported, and, merged, become one node on all their planes.
#include <algorithm>
#include <numeric>

#include "frame_steps.h"

namespace facet::spaceframe::internal {

using namespace facet::vtpi;

namespace {

int find(std::vector<int>& parent, int k) {
  while (parent[k] != k) k = parent[k] = parent[parent[k]];
  return k;
}

}  // namespace

std::vector<ClosePair> find_close_pairs(const Geometry& g, const Layout& l,
                                        const std::vector<double>& x, double s,
                                        const Normalization& norm, double threshold) {
  std::vector<ClosePair> out;
  for (const auto& e : g.edges) {
    if (e.boundary) continue;  // boundary edge nodes are not merged
    const Vec3 pa = vec(x.data() + l.point(e.left)), pb = vec(x.data() + l.point(e.right));
    const double d = (pa - pb).norm() * s;
    if (d < threshold) out.push_back({e.left, e.right, d, arr(norm.from_unit(0.5 * (pa + pb)))});
  }
  return out;
}

NodeClasses merge_classes(const Geometry& g, const Layout& l, const std::vector<double>& x,
                          double s, double threshold) {
  NodeClasses out;
  std::vector<int> parent(g.nf);
  std::iota(parent.begin(), parent.end(), 0);
  bool any = false;
  for (const auto& e : g.edges) {
    if (e.boundary) continue;
    const double d = (vec(x.data() + l.point(e.left)) - vec(x.data() + l.point(e.right))).norm() * s;
    if (d < threshold) {
      const int ra = find(parent, e.left), rb = find(parent, e.right);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb), any = true;
    }
  }
  if (!any) return out;
  out.rep.resize(g.nf);
  out.cls.resize(g.nf);
  std::vector<int> index(g.nf, -1);
  for (int j = 0; j < g.nf; ++j) {
    out.rep[j] = find(parent, j);
    if (index[out.rep[j]] < 0) index[out.rep[j]] = out.npts++;
    out.cls[j] = index[out.rep[j]];
    if (out.rep[j] != j) ++out.merged;
  }
  return out;
}

int snap_boundary_edge_nodes(const Geometry& g, double threshold, SpaceFrameResult& res) {
  int snapped = 0;
  for (std::size_t k = 0; k < g.layout.edge_nodes.size(); ++k) {
    const int id = g.nf + static_cast<int>(k), t = g.layout.edge_nodes[k][2];
    if ((res.dual.points[id] - res.dual.points[t]).norm() >= threshold) continue;
    res.dual.points[id] = res.dual.points[t];
    res.node_class[id] = res.node_class[t];
    ++snapped;
  }
  return snapped;
}

}  // namespace facet::spaceframe::internal
