// Close valence-3 nodes and their merging (Section 5.2): adjacent dual nodes closer than a
// threshold are reported, and, merged, become one node on all their planes.
#include <algorithm>
#include <numeric>
#include <set>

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

NodeClasses merge_classes(const Geometry& g, const Layout& l, const std::vector<int>& cls,
                          const std::vector<double>& x, double s, double threshold) {
  NodeClasses out;
  // Union-find seeded with the current classes (the first node of each class represents it).
  std::vector<int> parent(g.nf), first(g.nf, -1);
  for (int j = 0; j < g.nf; ++j) {
    if (first[cls[j]] < 0) first[cls[j]] = j;
    parent[j] = first[cls[j]];
  }
  std::vector<std::vector<int>> members(g.nf), faces_of(g.nf);
  for (int j = 0; j < g.nf; ++j) members[parent[j]].push_back(j);
  for (std::size_t f = 0; f < g.dual_faces.size(); ++f)
    for (int j : g.dual_faces[f])
      if (j < g.nf) faces_of[j].push_back(static_cast<int>(f));
  // Merging classes ra and rb must leave every dual face at least 3 distinct nodes (a face of
  // fewer is no panel): count the distinct classes of the faces through their members.
  auto keeps_faces = [&](int ra, int rb) {
    std::set<int> affected;
    for (int r : {ra, rb})
      for (int j : members[r]) affected.insert(faces_of[j].begin(), faces_of[j].end());
    for (int f : affected) {
      std::set<int> distinct;
      for (int j : g.dual_faces[f]) {
        const int r = j < g.nf ? find(parent, j) : g.nf + j;  // boundary nodes are never merged
        distinct.insert(r == rb ? ra : r);
      }
      if (distinct.size() < 3) return false;
    }
    return true;
  };
  // Candidates: interior dual edges shorter than the threshold, the shortest first.
  std::vector<std::pair<double, int>> candidates;
  for (std::size_t k = 0; k < g.edges.size(); ++k) {
    const auto& e = g.edges[k];
    if (e.boundary || cls[e.left] == cls[e.right]) continue;
    const double d =
        (vec(x.data() + l.point(cls[e.left])) - vec(x.data() + l.point(cls[e.right]))).norm() * s;
    if (d < threshold) candidates.push_back({d, static_cast<int>(k)});
  }
  std::sort(candidates.begin(), candidates.end());
  bool any = false;
  for (const auto& [d, k] : candidates) {
    int ra = find(parent, g.edges[k].left), rb = find(parent, g.edges[k].right);
    if (ra == rb) continue;
    if (ra > rb) std::swap(ra, rb);
    if (!keeps_faces(ra, rb)) {
      out.refused.push_back({g.edges[k].left, g.edges[k].right});
      continue;
    }
    parent[rb] = ra;
    members[ra].insert(members[ra].end(), members[rb].begin(), members[rb].end());
    members[rb].clear();
    any = true;
  }
  if (!any) return out;
  out.changed = true;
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
  std::vector<std::vector<int>> faces_of(res.dual.points.size());
  for (std::size_t f = 0; f < res.dual.faces.size(); ++f)
    for (int j : res.dual.faces[f]) faces_of[j].push_back(static_cast<int>(f));
  // Node `id` takes the coordinates of node `to` unless a face through it would be left fewer
  // than 3 distinct points (no panel).
  auto snap = [&](int id, int to) {
    auto& pts = res.dual.points;
    if (pts[id] == pts[to] || (pts[id] - pts[to]).norm() >= threshold) return false;
    const Vec3 keep = pts[id];
    pts[id] = pts[to];
    for (int f : faces_of[id]) {
      std::vector<Vec3> distinct;
      for (int j : res.dual.faces[f])
        if (std::find(distinct.begin(), distinct.end(), pts[j]) == distinct.end()) distinct.push_back(pts[j]);
      if (distinct.size() < 3) {
        pts[id] = keep;
        return false;
      }
    }
    res.node_class[id] = res.node_class[to];
    return true;
  };
  int snapped = 0;
  for (std::size_t k = 0; k < g.layout.edge_nodes.size(); ++k)
    snapped += snap(g.nf + static_cast<int>(k), g.layout.edge_nodes[k][2]);
  // A corner node of vertex v closer than the threshold to one of its two edge nodes becomes
  // that node: the edge node lies on the planes of both ends of its edge, v among them.
  for (std::size_t k = 0; k < g.layout.corner_nodes.size(); ++k) {
    const int id = g.layout.corner_id(static_cast<int>(k));
    for (int en : g.layout.corner_edge_nodes[k])
      if (snap(id, en)) {
        ++snapped;
        break;
      }
  }
  return snapped;
}

}  // namespace facet::spaceframe::internal
