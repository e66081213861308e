// Preparation of an almost-disk input (prepare.h): fans of non-manifold vertices split, the
// part in front of a cut plane kept, the largest component kept, small holes filled, boundary
// loops joined by seams cut open (Section 10.5).
#include "facet/zome_panel/prepare.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <queue>
#include <set>

#include "facet/core/errors.h"
#include "facet/core/stats.h"

namespace facet::zome_panel {

namespace {

struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int find(int x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void join(int a, int b) { p[find(a)] = find(b); }
};

using Edge = std::pair<int, int>;
Edge undirected(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

/// Splits every vertex into one copy per fan: the faces around v joined across the edges
/// (v, u) that have two faces and are not in `cut`. The first fan keeps the vertex id.
/// Returns the number of vertices that were split.
int split_fans(PolygonSoup& soup, const std::set<Edge>& cut) {
  std::map<Edge, int> edge_faces;
  std::vector<std::vector<int>> incident(soup.points.size());
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    const auto& loop = soup.faces[f];
    for (std::size_t k = 0; k < loop.size(); ++k) {
      edge_faces[undirected(loop[k], loop[(k + 1) % loop.size()])] += 1;
      incident[loop[k]].push_back(int(f));
    }
  }
  int split = 0;
  const std::size_t n = soup.points.size();
  for (std::size_t v = 0; v < n; ++v) {
    const auto& fs = incident[v];
    if (fs.size() < 2) continue;
    UnionFind uf(fs.size());
    std::map<int, int> across;  // neighbour u -> first local face index with edge (v, u)
    for (std::size_t i = 0; i < fs.size(); ++i) {
      const auto& loop = soup.faces[fs[i]];
      const std::size_t m = loop.size();
      const std::size_t k = std::size_t(std::find(loop.begin(), loop.end(), int(v)) - loop.begin());
      for (const int u : {loop[(k + 1) % m], loop[(k + m - 1) % m]}) {
        const Edge e = undirected(int(v), u);
        if (edge_faces[e] != 2 || cut.count(e)) continue;
        auto [it, fresh] = across.emplace(u, int(i));
        if (!fresh) uf.join(int(i), it->second);
      }
    }
    std::map<int, int> copy;  // fan root -> vertex id
    for (std::size_t i = 0; i < fs.size(); ++i) {
      const int root = uf.find(int(i));
      if (!copy.count(root)) {
        if (copy.empty()) {
          copy[root] = int(v);
        } else {
          copy[root] = int(soup.points.size());
          soup.points.push_back(soup.points[v]);
        }
      }
    }
    if (copy.size() < 2) continue;
    ++split;
    for (std::size_t i = 0; i < fs.size(); ++i)
      for (int& w : soup.faces[fs[i]])
        if (w == int(v)) w = copy[uf.find(int(i))];
  }
  return split;
}

double face_area(const PolygonSoup& s, const std::vector<int>& f) {
  Vec3 a = Vec3::Zero();
  for (std::size_t k = 0; k < f.size(); ++k) a += s.points[f[k]].cross(s.points[f[(k + 1) % f.size()]]);
  return 0.5 * a.norm();
}

/// The faces `keep` with their vertices renumbered compactly.
PolygonSoup compact(const PolygonSoup& s, const std::vector<int>& keep) {
  PolygonSoup out;
  std::vector<int> id(s.points.size(), -1);
  for (int f : keep) {
    std::vector<int> loop;
    for (int v : s.faces[f]) {
      if (id[v] < 0) {
        id[v] = int(out.points.size());
        out.points.push_back(s.points[v]);
      }
      loop.push_back(id[v]);
    }
    out.faces.push_back(loop);
  }
  return out;
}

/// Boundary loop label per vertex (-1: interior), the loops numbered 0..count-1.
std::vector<int> boundary_loop_labels(const PolygonSoup& s, int& count) {
  std::set<Edge> directed;
  for (const auto& f : s.faces)
    for (std::size_t k = 0; k < f.size(); ++k) directed.insert({f[k], f[(k + 1) % f.size()]});
  UnionFind uf(s.points.size());
  std::vector<char> on(s.points.size(), 0);
  for (const auto& [a, b] : directed)
    if (!directed.count({b, a})) uf.join(a, b), on[a] = on[b] = 1;
  std::map<int, int> label;
  std::vector<int> out(s.points.size(), -1);
  for (std::size_t v = 0; v < s.points.size(); ++v)
    if (on[v]) out[v] = label.emplace(uf.find(int(v)), int(label.size())).first->second;
  count = int(label.size());
  return out;
}

/// Closes every boundary loop but the longest by a fan around its centroid.
int fill_holes(PolygonSoup& s) {
  std::map<int, int> next;  // boundary half-edges a -> b (the patch on their left)
  {
    std::set<Edge> directed;
    for (const auto& f : s.faces)
      for (std::size_t k = 0; k < f.size(); ++k) directed.insert({f[k], f[(k + 1) % f.size()]});
    for (const auto& [a, b] : directed)
      if (!directed.count({b, a})) next[a] = b;
  }
  std::vector<std::vector<int>> loops;
  std::set<int> seen;
  for (const auto& [a, b] : next) {
    if (seen.count(a)) continue;
    std::vector<int> loop;
    for (int v = a; !seen.count(v) && next.count(v); v = next[v]) seen.insert(v), loop.push_back(v);
    loops.push_back(loop);
  }
  if (loops.size() < 2) return 0;
  auto length = [&](const std::vector<int>& l) {
    double t = 0;
    for (std::size_t k = 0; k < l.size(); ++k) t += (s.points[l[(k + 1) % l.size()]] - s.points[l[k]]).norm();
    return t;
  };
  std::size_t longest = 0;
  for (std::size_t i = 1; i < loops.size(); ++i)
    if (length(loops[i]) > length(loops[longest])) longest = i;
  int filled = 0;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    if (i == longest) continue;
    const auto& l = loops[i];
    Vec3 c = Vec3::Zero();
    for (int v : l) c += s.points[v];
    const int centre = int(s.points.size());
    s.points.push_back(c / double(l.size()));
    for (std::size_t k = 0; k < l.size(); ++k) s.faces.push_back({l[(k + 1) % l.size()], l[k], centre});
    ++filled;
  }
  return filled;
}

/// Seams joining all boundary loops: repeatedly the shortest edge path (Dijkstra, Euclidean
/// lengths) from the loops joined so far (and their seams) to the nearest other loop.
std::set<Edge> seam_tree(const PolygonSoup& s, const std::vector<int>& loop, int loops, PreparedPatch& r) {
  const std::size_t n = s.points.size();
  std::vector<std::vector<int>> adj(n);
  std::set<Edge> edges;
  for (const auto& f : s.faces)
    for (std::size_t k = 0; k < f.size(); ++k) edges.insert(undirected(f[k], f[(k + 1) % f.size()]));
  for (const auto& [a, b] : edges) adj[a].push_back(b), adj[b].push_back(a);
  std::vector<char> joined_loop(std::size_t(loops), 0), source(n, 0);
  joined_loop[0] = 1;
  for (std::size_t v = 0; v < n; ++v) source[v] = loop[v] == 0;
  std::set<Edge> cut;
  for (int round = 1; round < loops; ++round) {
    std::vector<double> d(n, 1e300);
    std::vector<int> from(n, -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
    for (std::size_t v = 0; v < n; ++v)
      if (source[v]) d[v] = 0, pq.push({0, int(v)});
    int target = -1;
    while (!pq.empty()) {
      const auto [dv, v] = pq.top();
      pq.pop();
      if (dv > d[v]) continue;
      if (loop[v] >= 0 && !joined_loop[loop[v]]) {
        target = v;
        break;
      }
      for (int u : adj[v]) {
        const double du = dv + (s.points[u] - s.points[v]).norm();
        if (du < d[u]) d[u] = du, from[u] = v, pq.push({du, u});
      }
    }
    if (target < 0) break;  // another component: nothing to join
    r.seams += 1;
    r.seam_length += d[target];
    for (int v = target; from[v] >= 0; v = from[v]) {
      cut.insert(undirected(v, from[v]));
      r.seam_edges += 1;
      source[v] = 1;
    }
    const int l = loop[target];
    joined_loop[l] = 1;
    for (std::size_t v = 0; v < n; ++v) source[v] = source[v] || loop[v] == l;
  }
  return cut;
}

}  // namespace

PreparedPatch prepare_patch(const PolyMesh& mesh, const PatchPreparation& o) {
  PreparedPatch r;
  PolygonSoup soup = to_soup(mesh);
  if (!o.any()) {
    r.mesh = mesh;
    return r;
  }
  r.split_vertices = split_fans(soup, {});
  if (o.has_cut_plane) {
    const Vec3 p0(o.cut_plane[0], o.cut_plane[1], o.cut_plane[2]);
    const Vec3 n(o.cut_plane[3], o.cut_plane[4], o.cut_plane[5]);
    std::vector<int> keep;
    for (std::size_t f = 0; f < soup.faces.size(); ++f) {
      Vec3 c = Vec3::Zero();
      for (int v : soup.faces[f]) c += soup.points[v];
      if ((c / double(soup.faces[f].size()) - p0).dot(n) > 0) keep.push_back(int(f));
    }
    r.cut_faces = int(soup.faces.size() - keep.size());
    soup = compact(soup, keep);
    r.split_vertices += split_fans(soup, {});  // the cut can leave bowties
  }
  // Components (after the split, faces sharing a vertex share an edge-connected fan).
  UnionFind uf(soup.points.size());
  for (const auto& f : soup.faces)
    for (int v : f) uf.join(v, f[0]);
  std::map<int, double> area;
  double total = 0;
  for (const auto& f : soup.faces) {
    const double a = face_area(soup, f);
    area[uf.find(f[0])] += a;
    total += a;
  }
  r.components = int(area.size());
  if (o.largest_component && area.size() > 1) {
    const int best = std::max_element(area.begin(), area.end(), [](const auto& a, const auto& b) {
                       return a.second < b.second;
                     })->first;
    std::vector<int> keep;
    for (std::size_t f = 0; f < soup.faces.size(); ++f)
      if (uf.find(soup.faces[f][0]) == best) keep.push_back(int(f));
    r.dropped_faces = int(soup.faces.size() - keep.size());
    r.kept_area_fraction = total > 0 ? area[best] / total : 1;
    soup = compact(soup, keep);
  } else {
    std::vector<int> all(soup.faces.size());
    std::iota(all.begin(), all.end(), 0);
    soup = compact(soup, all);  // drops isolated vertices
  }
  int loops = 0;
  boundary_loop_labels(soup, loops);
  r.boundary_loops = loops;
  if (o.fill_holes) r.filled_holes = fill_holes(soup);
  const std::vector<int> label = boundary_loop_labels(soup, loops);
  if (o.cut_seams && loops > 1) split_fans(soup, seam_tree(soup, label, loops, r));
  r.mesh = build_polymesh(soup, "prepared patch");
  return r;
}

PatchPreparation preparation_from(const std::string& component, const std::vector<double>& cut_plane,
                                  bool fill_holes, bool cut_seams) {
  PatchPreparation prep;
  if (!component.empty() && component != "largest")
    throw InputError("zome panel: --component must be 'largest'");
  prep.largest_component = component == "largest";
  prep.cut_seams = cut_seams;
  prep.fill_holes = fill_holes;
  if (!cut_plane.empty()) {
    if (cut_plane.size() != 6) throw InputError("zome panel: --cut-plane needs x,y,z,nx,ny,nz");
    prep.has_cut_plane = true;
    std::copy(cut_plane.begin(), cut_plane.end(), prep.cut_plane.begin());
  }
  return prep;
}

json PreparedPatch::to_json() const {
  return {{"split_vertices", split_vertices},   {"cut_faces", cut_faces},
          {"filled_holes", filled_holes},       {"components", components},
          {"dropped_faces", dropped_faces},     {"kept_area_fraction", kept_area_fraction},
          {"boundary_loops", boundary_loops},   {"seams", seams},
          {"seam_edges", seam_edges},           {"seam_length", seam_length}};
}

}  // namespace facet::zome_panel
