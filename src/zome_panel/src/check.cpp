// Independent exact check of a paneling (see check.h). Written apart from the growing code: it
// uses the Zome core only for "is this loop of struts a panel type of P" and does all geometry
// in CGAL on CORE::Expr.
#include "facet/zome_panel/check.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel_with_sqrt.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace facet::zome_panel {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel_with_sqrt;
using FT = K::FT;
using P3 = K::Point_3;
using V3 = K::Vector_3;
using T3 = K::Triangle_3;
using S3 = K::Segment_3;

FT golden(const zome::Golden& g) {
  // (a phi + b) / 2^k with phi = (1 + sqrt 5) / 2.
  static const FT sqrt5 = CGAL::sqrt(FT(5));
  const FT a = FT(double(g.phi_coefficient())), b = FT(double(g.integer_coefficient()));
  FT v = (a * (FT(1) + sqrt5) / FT(2) + b);
  for (int i = 0; i < g.exponent(); ++i) v = v / FT(2);
  return v;
}
P3 point(const zome::ZVec& z) {
  return {golden(z[0].to_golden()), golden(z[1].to_golden()), golden(z[2].to_golden())};
}

struct Issues {
  std::vector<std::string>& list;
  void add(const std::string& s) {
    if (list.size() < 20) list.push_back(s);
  }
};

/// Is every point of the intersection of two triangles on a shared node or a shared strut?
bool allowed(const std::vector<P3>& pts, const std::vector<P3>& nodes, const std::vector<S3>& edges) {
  auto on_node = [&](const P3& p) {
    return std::any_of(nodes.begin(), nodes.end(), [&](const P3& q) { return p == q; });
  };
  if (pts.size() == 1) {
    if (on_node(pts[0])) return true;
    return std::any_of(edges.begin(), edges.end(), [&](const S3& e) { return e.has_on(pts[0]); });
  }
  if (pts.size() == 2)
    return std::any_of(edges.begin(), edges.end(),
                       [&](const S3& e) { return e.has_on(pts[0]) && e.has_on(pts[1]); });
  return false;  // a 2D overlap
}



/// Every face a panel of P (Zome core lookup) and exactly planar and strictly convex.
void check_faces(const zome::ZomeModel& m, const std::vector<P3>& pts, PanelingCheck& r, Issues& is) {
  const int n = int(m.nodes.size());
  const zome::ZomeSystem& sys = zome::zome_system();
  // 1. Panels of P, exactly planar and strictly convex.
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& F = m.faces[f];
    const std::string name = "face " + std::to_string(f);
    bool ok_index = F.size() == 3 || F.size() == 4;
    for (int v : F) ok_index = ok_index && v >= 0 && v < n;
    if (!ok_index) {
      ++r.not_in_p;
      is.add(name + ": not a triangle or quad of existing nodes");
      continue;
    }
    std::vector<int> edges;
    for (std::size_t i = 0; i < F.size(); ++i) edges.push_back(sys.find(m.nodes[F[(i + 1) % F.size()]] - m.nodes[F[i]]));
    if (sys.panel_type_of(edges) < 0) {
      ++r.not_in_p;
      is.add(name + ": not a panel of P");
    }
    bool pc = true;
    const std::size_t k = F.size();
    if (k == 4) pc = CGAL::orientation(pts[F[0]], pts[F[1]], pts[F[2]], pts[F[3]]) == CGAL::COPLANAR;
    const V3 nrm = CGAL::cross_product(pts[F[1]] - pts[F[0]], pts[F[2]] - pts[F[1]]);
    for (std::size_t i = 0; i < k && pc; ++i) {
      const V3 a = pts[F[(i + 1) % k]] - pts[F[i]], b = pts[F[(i + 2) % k]] - pts[F[(i + 1) % k]];
      pc = CGAL::cross_product(a, b) * nrm > 0;
    }
    if (!pc) {
      ++r.not_planar_convex;
      is.add(name + ": not planar and strictly convex");
    }
  }
}

/// Connected oriented 2-manifold with one boundary loop and Euler characteristic 1.
void check_disk(const zome::ZomeModel& m, PanelingCheck& r, Issues& is) {
  // 2. Oriented disk.
  std::map<std::pair<int, int>, int> directed;
  bool manifold = true;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& F = m.faces[f];
    for (std::size_t i = 0; i < F.size(); ++i) {
      const std::pair<int, int> e{F[i], F[(i + 1) % F.size()]};
      if (directed.count(e)) {
        manifold = false;
        is.add("edge " + std::to_string(e.first) + "->" + std::to_string(e.second) + " used twice in one direction");
      }
      directed[e] = int(f);
    }
  }
  std::map<int, std::vector<int>> boundary_out;
  std::set<std::pair<int, int>> undirected;
  std::set<int> used;
  for (const auto& [e, f] : directed) {
    undirected.insert({std::min(e.first, e.second), std::max(e.first, e.second)});
    used.insert(e.first);
    if (!directed.count({e.second, e.first})) boundary_out[e.first].push_back(e.second);
  }
  for (const auto& [v, outs] : boundary_out)
    if (outs.size() != 1) {
      manifold = false;
      is.add("node " + std::to_string(v) + " is a pinch (several boundary gaps)");
    }
  // Boundary loops and connectivity.
  std::set<int> visited;
  for (const auto& [v, outs] : boundary_out) {
    if (visited.count(v) || outs.size() != 1) continue;
    ++r.boundary_loops;
    int u = v;
    while (!visited.count(u) && boundary_out.count(u) && boundary_out[u].size() == 1) {
      visited.insert(u);
      u = boundary_out[u][0];
    }
  }
  std::map<int, int> parent;
  std::function<int(int)> find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (int v : used) parent[v] = v;
  for (const auto& [a, b] : undirected) parent[find(a)] = find(b);
  std::set<int> roots;
  for (int v : used) roots.insert(find(v));
  r.euler_characteristic = int(used.size()) - int(undirected.size()) + int(m.faces.size());
  r.disk = manifold && roots.size() == 1 && r.boundary_loops == 1 && r.euler_characteristic == 1;
  if (!r.disk)
    is.add("not a disk: " + std::to_string(roots.size()) + " components, " +
           std::to_string(r.boundary_loops) + " boundary loops, Euler characteristic " +
           std::to_string(r.euler_characteristic));
}

using D3 = std::array<double, 3>;

/// The corners of triangle `b` that are not corners of `a` (by node id) lie more than a safe
/// margin (1e-9 of a's size, far above the rounding of the double coordinates of the exact
/// points) on one side of a's plane. Then b meets a's plane, and so a, only in the convex hull
/// of their shared corners: nowhere, a shared corner or a shared segment.
bool meets_only_in_shared_corners(const std::array<int, 3>& a, const std::array<int, 3>& b,
                                  const std::vector<D3>& dpts) {
  D3 e1{}, e2{};
  double size = 0;
  for (int c = 0; c < 3; ++c) {
    e1[c] = dpts[a[1]][c] - dpts[a[0]][c], e2[c] = dpts[a[2]][c] - dpts[a[0]][c];
    size = std::max({size, std::abs(e1[c]), std::abs(e2[c])});
  }
  const D3 n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(len > 1e-12 * size * size)) return false;
  int above = 0, below = 0, others = 0;
  for (int v : b) {
    if (std::find(a.begin(), a.end(), v) != a.end()) continue;
    ++others;
    const D3& q = dpts[v];
    const double d = ((q[0] - dpts[a[0]][0]) * n[0] + (q[1] - dpts[a[0]][1]) * n[1] +
                      (q[2] - dpts[a[0]][2]) * n[2]) / len;
    above += d > 1e-9 * size;
    below += d < -1e-9 * size;
  }
  return others > 0 && (above == others || below == others);
}

/// All pairs of faces with overlapping boxes, split into triangles, intersected exactly.
void check_intersections(const zome::ZomeModel& m, const std::vector<P3>& pts,
                         const std::vector<std::array<double, 3>>& dpts, PanelingCheck& r, Issues& is) {
  // 3. No two panels meet except in shared nodes and struts (triangle pairs, exact).
  const std::size_t F = m.faces.size();
  std::vector<std::array<double, 6>> box(F);
  for (std::size_t f = 0; f < F; ++f) {
    box[f] = {1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
    for (int v : m.faces[f])
      for (int c = 0; c < 3; ++c) {
        box[f][c] = std::min(box[f][c], dpts[v][c]);
        box[f][3 + c] = std::max(box[f][3 + c], dpts[v][c]);
      }
  }
  std::vector<std::size_t> order(F);
  for (std::size_t f = 0; f < F; ++f) order[f] = f;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return box[a][0] < box[b][0]; });
  auto triangles = [&](const std::vector<int>& f) {
    std::vector<std::array<int, 3>> t{{f[0], f[1], f[2]}};
    if (f.size() == 4) t.push_back({f[0], f[2], f[3]});
    return t;
  };
  for (std::size_t ii = 0; ii < F; ++ii) {
    const std::size_t a = order[ii];
    for (std::size_t jj = ii + 1; jj < F; ++jj) {
      const std::size_t b = order[jj];
      if (box[b][0] > box[a][3] + 1e-6) break;
      bool overlap = true;
      for (int c = 1; c < 3; ++c)
        overlap = overlap && box[b][c] <= box[a][3 + c] + 1e-6 && box[a][c] <= box[b][3 + c] + 1e-6;
      if (!overlap) continue;
      ++r.pairs_tested;
      const auto& A = m.faces[a];
      const auto& B = m.faces[b];
      std::vector<P3> shared_nodes;
      std::vector<S3> shared_edges;
      for (int v : A)
        if (std::find(B.begin(), B.end(), v) != B.end()) shared_nodes.push_back(pts[v]);
      for (std::size_t i = 0; i < A.size(); ++i) {
        const int u = A[i], w = A[(i + 1) % A.size()];
        for (std::size_t j = 0; j < B.size(); ++j) {
          const int x = B[j], y = B[(j + 1) % B.size()];
          if ((u == x && w == y) || (u == y && w == x)) shared_edges.push_back(S3(pts[u], pts[w]));
        }
      }
      auto is_shared_strut = [&](int u, int w) {
        auto strut_of = [&](const std::vector<int>& f) {
          for (std::size_t i = 0; i < f.size(); ++i) {
            const int x = f[i], y = f[(i + 1) % f.size()];
            if ((x == u && y == w) || (x == w && y == u)) return true;
          }
          return false;
        };
        return strut_of(A) && strut_of(B);
      };
      bool bad = false;
      for (const auto& ta : triangles(A)) {
        const T3 t1(pts[ta[0]], pts[ta[1]], pts[ta[2]]);
        for (const auto& tb : triangles(B)) {
          if (bad) break;
          if (meets_only_in_shared_corners(ta, tb, dpts) || meets_only_in_shared_corners(tb, ta, dpts)) {
            // Allowed unless two shared corners span a segment that is not a shared strut.
            std::vector<int> common;
            for (int v : ta)
              if (std::find(tb.begin(), tb.end(), v) != tb.end()) common.push_back(v);
            if (common.size() < 2 || is_shared_strut(common[0], common[1])) continue;
          }
          const T3 t2(pts[tb[0]], pts[tb[1]], pts[tb[2]]);
          if (!CGAL::do_intersect(t1, t2)) continue;
          if (shared_nodes.empty()) {
            bad = true;
            break;
          }
          const auto x = CGAL::intersection(t1, t2);
          if (!x) continue;
          std::vector<P3> where;
          if (const P3* p = boost::get<P3>(&*x)) where = {*p};
          else if (const S3* s = boost::get<S3>(&*x)) where = {s->source(), s->target()};
          else where = {P3(), P3(), P3()};  // a triangle or polygon: an overlap of area
          if (!allowed(where, shared_nodes, shared_edges)) bad = true;
        }
      }
      if (bad) {
        ++r.intersecting_pairs;
        is.add("faces " + std::to_string(a) + " and " + std::to_string(b) + " intersect");
      }
    }
  }
}

}  // namespace

PanelingCheck check_paneling(const zome::ZomeModel& m) {
  PanelingCheck r;
  Issues is{r.issues};
  const int n = int(m.nodes.size());
  r.faces = int(m.faces.size());
  std::vector<P3> pts(n);
  std::vector<std::array<double, 3>> dpts(n);
  for (int i = 0; i < n; ++i) pts[i] = point(m.nodes[i]), dpts[i] = m.nodes[i].to_double();
  check_faces(m, pts, r, is);
  if (r.not_in_p) {
    r.valid = false;
    return r;
  }
  check_disk(m, r, is);
  check_intersections(m, pts, dpts, r, is);
  r.valid = r.not_in_p == 0 && r.not_planar_convex == 0 && r.disk && r.intersecting_pairs == 0;
  return r;
}

bool is_mirror_symmetric(const zome::ZomeModel& m, const zome::GVec& normal) {
  const V3 nv(golden(normal[0]), golden(normal[1]), golden(normal[2]));
  const FT nn = nv * nv;
  std::vector<P3> pts;
  for (const auto& z : m.nodes) pts.push_back(point(z));
  // Node images by exact comparison (lexicographic order on exact coordinates).
  auto less = [](const P3& a, const P3& b) { return CGAL::compare_xyz(a, b) == CGAL::SMALLER; };
  std::vector<int> order(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) order[i] = int(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return less(pts[a], pts[b]); });
  std::vector<int> image(pts.size(), -1);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const V3 p = pts[i] - CGAL::ORIGIN;
    const P3 q = CGAL::ORIGIN + (p - nv * (FT(2) * (p * nv) / nn));
    auto it = std::lower_bound(order.begin(), order.end(), q, [&](int a, const P3& x) { return less(pts[a], x); });
    if (it == order.end() || !(pts[*it] == q)) return false;
    image[i] = *it;
  }
  auto canonical = [](std::vector<int> f) {
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
    return f;
  };
  std::set<std::vector<int>> faces;
  for (const auto& f : m.faces) faces.insert(canonical(f));
  for (const auto& f : m.faces) {
    std::vector<int> g(f.rbegin(), f.rend());
    for (int& v : g) v = image[v];
    if (!faces.count(canonical(g))) return false;
  }
  return true;
}

json PanelingCheck::to_json() const {
  return {{"valid", valid},
          {"method", "independent exact check (CGAL on CORE::Expr, phi = (1 + sqrt 5)/2)"},
          {"faces", faces},
          {"faces_not_in_P", not_in_p},
          {"faces_not_planar_convex", not_planar_convex},
          {"intersecting_pairs", intersecting_pairs},
          {"pairs_tested", pairs_tested},
          {"disk", disk},
          {"boundary_loops", boundary_loops},
          {"euler_characteristic", euler_characteristic},
          {"issues", issues}};
}

}  // namespace facet::zome_panel
