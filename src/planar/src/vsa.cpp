// Section 3.4, "Variational Shape Approximation with Planar Faces": the VSA partition (step 1),
// its clusters split into disk regions (2), one polygon per region through its anchors (3),
// VTPI to make every panel exactly planar (4), repaired where a panel is not simple, and with
// `convex` the non-convex panels split (5). Steps 1-3 and 5: vsa_steps.h.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "facet/core/errors.h"
#include "facet/core/geometry.h"
#include "facet/core/metrics.h"
#include "facet/core/polygon_triangulation.h"
#include "facet/core/report.h"
#include "facet/planar/dualize_star.h"
#include "facet/planar/vsa.h"
#include "facet/vtpi/report_json.h"
#include "facet/vtpi/terms.h"
#include "vsa_regions.h"

namespace facet::planar {

using namespace facet::vtpi;

namespace {

void validate(const PolyMesh& mesh, const VsaOptions& o) {
  if (mesh.n_faces() == 0) throw InputError("vsa: the mesh has no faces");
  if (o.proxies < 0) throw InputError("vsa: --proxies must be positive");
  if (o.proxies == 0 && !(o.error_drop > 0 && o.error_drop < 1))
    throw InputError("vsa: --error must be in (0, 1)");
  if (o.proxies > static_cast<int>(mesh.n_faces()) / 3)
    throw InputError("vsa: --proxies " + std::to_string(o.proxies) + " exceeds a third of the " +
                     std::to_string(mesh.n_faces()) + " faces (CGAL's limit)");
  if (!(o.weights.pos > 0) || !(o.weights.norm >= 0))
    throw InputError("vsa: weights must be >= 0 (position > 0)");
  if (o.repair_rounds < 0) throw InputError("vsa: --repair-rounds must be >= 0");
  if (o.repair_patience < 0) throw InputError("vsa: --repair-patience must be >= 0");
  if (o.repair_max_iterations < 1) throw InputError("vsa: --repair-max-iter must be >= 1");
  if (!(o.repair_collapse >= 0) || o.repair_collapse >= 1) throw InputError("vsa: --repair-collapse must be in [0, 1)");
}

/// Per region: area-weighted centroid and unit normal (the L2,1 proxy of its faces; the
/// cluster's proxy where the region's normals cancel out).
void region_planes(const PolyMesh& m, const std::vector<Vec3>& pts, const detail::DiskRegions& d,
                   const std::vector<Vec3>& proxy, std::vector<Vec3>& centroid, std::vector<Vec3>& normal) {
  const std::size_t n = d.region_cluster.size();
  centroid.assign(n, Vec3::Zero());
  normal.assign(n, Vec3::Zero());
  std::vector<double> area(n, 0);
  for (auto f : m.faces()) {
    const std::vector<int> v = face_vertex_ids(m, f);
    const Vec3 an = 0.5 * (pts[v[1]] - pts[v[0]]).cross(pts[v[2]] - pts[v[0]]);
    const int r = d.face_region[f.idx()];
    centroid[r] += an.norm() * (pts[v[0]] + pts[v[1]] + pts[v[2]]) / 3.0;
    area[r] += an.norm();
    normal[r] += an;
  }
  for (std::size_t r = 0; r < n; ++r) {
    centroid[r] /= std::max(area[r], 1e-300);
    normal[r] = normal[r].norm() > 1e-3 * area[r] ? normal[r].normalized() : proxy[d.region_cluster[r]];
  }
}

/// The repair's margin (simple_with_margin): a thousand times the fabrication check's.
constexpr double kSimpleMargin = 1e-6;

struct PanelSolve {
  Layout layout;
  SolveResult solve;
};

/// Corners the repair merged (ours): pairs of mesh vertices whose corners are one point, i.e.
/// where four regions meet. Applied to the polygons of every round: each merged corner becomes
/// its group's first anchor (preferred position: the group's mean), repeats removed. A merge
/// after which the polygons no longer form a mesh (a polygon pinched at the merged corner, a
/// vertex whose panels are no fan, fewer than 3 corners) is skipped. Returns the merges made.
int merge_corners(detail::RegionPolygons& poly, const std::vector<std::pair<int, int>>& merged) {
  if (merged.empty()) return 0;
  const int na = static_cast<int>(poly.anchor_points.size());
  std::map<int, int> anchor_of;
  for (int a = 0; a < na; ++a) anchor_of[poly.anchor_vertex[a]] = a;
  std::vector<int> rep(na);
  for (int a = 0; a < na; ++a) rep[a] = a;
  auto find = [&](int a) {
    while (rep[a] != a) a = rep[a] = rep[rep[a]];
    return a;
  };
  auto reduced = [&](const std::vector<int>& polygon) {
    std::vector<int> out;
    for (int a : polygon)
      if (out.empty() || out.back() != find(a)) out.push_back(find(a));
    while (out.size() > 1 && out.back() == out.front()) out.pop_back();
    return out;
  };
  auto forms_mesh = [&] {
    PolygonSoup soup{poly.anchor_points, {}};
    std::set<std::pair<int, int>> directed;  // OpenMesh asserts on some of these, so first
    for (const auto& polygon : poly.polygons) {
      const std::vector<int> q = reduced(polygon);
      if (q.size() < 3 || std::set<int>(q.begin(), q.end()).size() != q.size()) return false;
      for (std::size_t i = 0; i < q.size(); ++i)
        if (!directed.insert({q[i], q[(i + 1) % q.size()]}).second) return false;
      soup.faces.push_back(q);
    }
    try {
      build_polymesh(soup, "merged corners");
    } catch (const InputError&) {
      return false;
    }
    return true;
  };
  int made = 0;
  for (const auto& [u, v] : merged) {
    const auto iu = anchor_of.find(u), iv = anchor_of.find(v);
    if (iu == anchor_of.end() || iv == anchor_of.end()) continue;  // no longer both corners
    const int a = find(iu->second), b = find(iv->second);
    if (a == b) continue;
    const std::vector<int> saved = rep;
    rep[std::max(a, b)] = std::min(a, b);
    if (forms_mesh()) ++made;
    else rep = saved;
  }
  std::vector<Vec3> sum(na, Vec3::Zero());
  std::vector<int> count(na, 0);
  for (int a = 0; a < na; ++a) sum[find(a)] += poly.anchor_points[a], ++count[find(a)];
  for (int a = 0; a < na; ++a)
    if (find(a) == a) poly.anchor_points[a] = sum[a] / count[a];
  for (auto& polygon : poly.polygons) polygon = reduced(polygon);
  return made;
}

/// The repair's first remedy for a non-simple panel whose corners came together (ours): its
/// shortest edge, if shorter than `fraction` of the panel's median edge and if both regions along
/// it keep at least 3 corners without it. Returns the edge's two mesh vertices, or {-1, -1}.
std::pair<int, int> collapsed_edge(const detail::RegionPolygons& poly, int r, const std::vector<Vec3>& solved,
                                   double fraction) {
  const std::vector<int>& polygon = poly.polygons[r];
  const std::size_t k = polygon.size();
  std::vector<double> len(k);
  for (std::size_t i = 0; i < k; ++i) len[i] = (solved[polygon[(i + 1) % k]] - solved[polygon[i]]).norm();
  const std::size_t i = std::min_element(len.begin(), len.end()) - len.begin();
  std::vector<double> sorted = len;
  std::nth_element(sorted.begin(), sorted.begin() + k / 2, sorted.end());
  if (!(len[i] < fraction * sorted[k / 2])) return {-1, -1};
  const int a = polygon[i], b = polygon[(i + 1) % k];
  for (const auto& q : poly.polygons) {  // the regions along edge (a, b) keep 3 corners
    const bool has_a = std::find(q.begin(), q.end(), a) != q.end(), has_b = std::find(q.begin(), q.end(), b) != q.end();
    if (has_a && has_b && q.size() < 4) return {-1, -1};
  }
  return {poly.anchor_vertex[a], poly.anchor_vertex[b]};
}

/// The repair's rows (ours): the polygon of every guarded region, triangulated at its anchors in
/// the plane of its start normal, keeps every triangle's orientation along that normal with at
/// least `margin` of its start area. A corner between two edges along the same neighbour is on
/// one line with them in every solution (both edges lie on the two regions' planes), so it is
/// left out of the triangulation. Regions whose start polygon is not simple in that plane (no
/// triangulation) get no rows and are listed in `unguardable`.
std::vector<detail::OrientedTriangleRow> guard_rows(const detail::RegionPolygons& poly,
                                                    const std::vector<Vec3>& normal,
                                                    const std::vector<char>& guarded, double margin,
                                                    std::vector<int>& unguardable) {
  std::map<std::pair<int, int>, std::vector<int>> edge_regions;
  for (std::size_t r = 0; r < poly.polygons.size(); ++r) {
    const std::vector<int>& q = poly.polygons[r];
    for (std::size_t i = 0; i < q.size(); ++i)
      edge_regions[std::minmax(q[i], q[(i + 1) % q.size()])].push_back(static_cast<int>(r));
  }
  auto across = [&](int r, int a, int b) {  // the other region along edge (a, b); -1: none
    for (int q : edge_regions[std::minmax(a, b)])
      if (q != r) return q;
    return -1;
  };
  std::vector<detail::OrientedTriangleRow> rows;
  for (std::size_t r = 0; r < poly.polygons.size(); ++r) {
    if (!guarded[r]) continue;
    const std::vector<int>& full = poly.polygons[r];
    const std::size_t k = full.size();
    std::vector<int> polygon;  // the corners that are not forced onto a line
    for (std::size_t i = 0; i < k; ++i) {
      const int prev = full[(i + k - 1) % k], c = full[i], next = full[(i + 1) % k];
      const int n1 = across(static_cast<int>(r), prev, c), n2 = across(static_cast<int>(r), c, next);
      if (n1 < 0 || n1 != n2) polygon.push_back(c);
    }
    if (polygon.size() < 3) {
      unguardable.push_back(static_cast<int>(r));
      continue;
    }
    const Vec3 n = normal[r];
    const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
    std::vector<Vec3> flat;
    std::vector<int> cycle;
    for (int a : polygon) {
      const Vec3& p = poly.anchor_points[a];
      cycle.push_back(static_cast<int>(flat.size()));
      flat.emplace_back(u.dot(p), v.dot(p), 0.0);
    }
    std::vector<std::array<int, 3>> tris;
    if (!triangulate_planar_polygon(flat, cycle, tris)) {
      unguardable.push_back(static_cast<int>(r));
      continue;
    }
    for (const auto& t : tris) {
      const Vec3 &pa = poly.anchor_points[polygon[t[0]]], &pb = poly.anchor_points[polygon[t[1]]],
                 &pc = poly.anchor_points[polygon[t[2]]];
      const double g0 = n.dot((pb - pa).cross(pc - pa));  // the polygon's winding decides the sign
      const Vec3 d = g0 >= 0 ? n : Vec3(-n);
      rows.push_back({polygon[t[0]], polygon[t[1]], polygon[t[2]], arr(d), margin * std::abs(g0)});
    }
  }
  return rows;
}

/// Step 4: one plane per region, one point per anchor, every polygon's anchors on its plane
/// (and the repair's oriented triangles).
PanelSolve solve_panels(const detail::RegionPolygons& poly, const std::vector<Vec3>& centroid,
                        const std::vector<Vec3>& normal, std::vector<detail::OrientedTriangleRow> guard,
                        const VsaOptions& o, Progress& progress) {
  const int np = static_cast<int>(poly.anchor_points.size()), nk = static_cast<int>(poly.polygons.size());
  const Layout l{np, nk, 0};
  Problem prob;
  prob.allocate(l);
  std::vector<std::array<double, 3>> anchors3(nk), normals(nk), pref(np);
  std::set<std::pair<int, int>> inc_set;
  for (int p = 0; p < nk; ++p) {
    anchors3[p] = arr(centroid[p]);
    normals[p] = arr(normal[p]);
    for (int a : poly.polygons[p]) inc_set.insert({p, a});
  }
  std::vector<Incidence> inc;
  for (const auto& [p, a] : inc_set) inc.push_back({p, a});
  for (int a = 0; a < np; ++a) {
    pref[a] = arr(poly.anchor_points[a]);
    for (int d = 0; d < 3; ++d) prob.start[l.point(a) + d] = poly.anchor_points[a][d];
  }
  for (int p = 0; p < nk; ++p) {
    double h = 0;
    for (int a : poly.polygons[p]) h += normal[p].dot(poly.anchor_points[a] - centroid[p]);
    for (int d = 0; d < 3; ++d) prob.start[l.normal(p) + d] = normal[p][d];
    prob.start[l.offset(p)] = poly.polygons[p].empty() ? 0.0 : h / static_cast<double>(poly.polygons[p].size());
  }
  prob.add_constraint(std::make_shared<IntersectionConstraints>(l, std::move(inc), anchors3));
  prob.add_constraint(std::make_shared<UnitNormalConstraints>(l));
  if (!guard.empty()) prob.add_constraint(std::make_shared<detail::OrientedTriangleConstraints>(l, std::move(guard)));
  prob.add_term(make_position_term(l, pref), o.weights.pos);
  if (o.weights.norm != 0) prob.add_term(std::make_shared<NormalTerm>(l, normals), o.weights.norm);
  return {l, solve(prob, o.solver, progress)};
}

std::vector<Vec3> corners(const std::vector<int>& polygon, const std::vector<Vec3>& pts) {
  std::vector<Vec3> c;
  for (int a : polygon) c.push_back(pts[a]);
  return c;
}

/// Cluster topology of CGAL's partition (genus, boundary cycles), for the report.
void report_cluster_topology(const PolyMesh& m, const detail::VsaPartition& part, VsaResult& res) {
  const auto topo = detail::region_topology(m, part.face_cluster, res.clusters);
  for (const auto& t : topo) {
    res.cluster_genus.push_back(t.genus);
    res.cluster_boundaries.push_back(t.boundaries);
    res.clusters_with_handles += t.genus > 0 ? 1 : 0;
    res.non_disk_clusters += t.disk() ? 0 : 1;
  }
}

/// Step 5 and the output meshes: panels (input units) from the solved points, region order;
/// with `convex` each non-convex panel replaced by its convex pieces.
void build_panels(const detail::RegionPolygons& poly, const std::vector<Vec3>& solved,
                  const std::vector<Vec3>& normal, const Normalization& norm, const VsaOptions& o,
                  VsaResult& res) {
  std::vector<int> out_id(poly.anchor_points.size(), -1);
  PolygonSoup before, after;
  auto id = [&](int a) {
    if (out_id[a] < 0) {
      out_id[a] = static_cast<int>(after.points.size());
      before.points.push_back(norm.from_unit(poly.anchor_points[a]));
      after.points.push_back(norm.from_unit(solved[a]));
    }
    return out_id[a];
  };
  for (std::size_t r = 0; r < poly.polygons.size(); ++r) {
    std::vector<int> f;
    for (int a : poly.polygons[r]) f.push_back(id(a));
    before.faces.push_back(f);
    std::vector<std::vector<int>> pieces{f};
    if (o.convex) {
      const auto cp = detail::convex_pieces(corners(poly.polygons[r], solved), normal[r]);
      if (cp.size() > 1) {
        pieces.clear();
        for (const auto& piece : cp) {
          std::vector<int> g;
          for (int k : piece) g.push_back(f[k]);
          pieces.push_back(g);
        }
        res.convex_splits += static_cast<int>(cp.size()) - 1;
      }
    }
    for (auto& g : pieces) {
      after.faces.push_back(std::move(g));
      res.panel_region.push_back(static_cast<int>(r));
    }
  }
  try {
    res.unplanar = build_polymesh(before, "VSA polygons");
    res.mesh = build_polymesh(after, "VSA planar panels");
  } catch (const InputError& e) {
    throw SolverError(std::string("vsa: the region polygons do not form a mesh: ") + e.what());
  }
}

/// Step 3 with the regions that give no proper panel (fewer than 3 corners) split until none is
/// left; a one-triangle region gets its three vertices as corners.
detail::RegionPolygons polygons_of_regions(const PolyMesh& unit, const std::vector<Vec3>& pts,
                                           detail::DiskRegions& regions, const detail::VsaPartition& part) {
  std::vector<int> forced;
  for (;;) {
    std::vector<int> degenerate;
    detail::RegionPolygons poly = detail::region_polygons(
        unit, pts, regions.face_region, static_cast<int>(regions.region_cluster.size()), part, forced,
        degenerate);
    if (degenerate.empty()) return poly;
    bool split = false;
    for (int r : degenerate) {
      if (detail::split_region(unit, regions, r)) {
        split = true;
        continue;
      }
      const std::size_t before = forced.size();
      for (auto f : unit.faces())
        if (regions.face_region[f.idx()] == r)
          for (int v : face_vertex_ids(unit, f))
            if (std::find(forced.begin(), forced.end(), v) == forced.end()) forced.push_back(v);
      if (forced.size() == before)
        throw SolverError("vsa: region " + std::to_string(r) + " (cluster " +
                          std::to_string(regions.region_cluster[r]) + ") gives no panel of 3 corners");
    }
    if (split) ++regions.corner_splits;
    detail::make_disks(unit, regions);
  }
}

/// One repair step on the regions whose panels are not simple (ours): a collapsed edge has its
/// corners merged; else a region not yet guarded is guarded, with every region sharing a corner
/// with it; else (guarded already, or its start polygon cannot be triangulated) it is split, so
/// that a third plane meets the panel's edges where they crossed.
void repair_step(const PolyMesh& unit, const detail::RegionPolygons& poly, const std::vector<Vec3>& solved,
                 const std::vector<int>& bad, const std::vector<int>& unguardable, bool guarding,
                 const VsaOptions& o, detail::DiskRegions& regions, std::vector<std::pair<int, int>>& merged,
                 std::vector<char>& guarded, std::vector<int>& last_guarded, VsaResult& res, Progress& progress) {
  std::vector<std::vector<int>> corner_regions(poly.anchor_points.size());
  for (std::size_t r = 0; r < poly.polygons.size(); ++r)
    for (int a : poly.polygons[r]) corner_regions[a].push_back(static_cast<int>(r));
  int split = 0, merges = 0;
  last_guarded.clear();
  for (int r : bad) {
    const auto e = collapsed_edge(poly, r, solved, o.repair_collapse);
    detail::RegionPolygons trial = e.first >= 0 ? poly : detail::RegionPolygons{};
    if (e.first >= 0 && merge_corners(trial, {e}) == 1) {
      merged.push_back(e);
      ++merges;
    } else if (guarding && !guarded[r] && std::find(unguardable.begin(), unguardable.end(), r) == unguardable.end()) {
      for (int a : poly.polygons[r])
        for (int q : corner_regions[a]) guarded[q] = 1;
      last_guarded.push_back(r);
    } else if (detail::split_region(unit, regions, r)) {
      ++split;
    }
  }
  res.repair_splits += split;
  res.repair_guards += static_cast<int>(last_guarded.size());
  progress("repair", -1, std::to_string(bad.size()) + " panels not simple: " + std::to_string(merges) +
                             " collapsed edges merged, " + std::to_string(last_guarded.size()) +
                             " regions guarded, " + std::to_string(split) + " split");
  if (split > 0) detail::make_disks(unit, regions);
}

}  // namespace

bool repair_stalled(int round, int best_round, int patience) {
  return patience > 0 && round - best_round >= patience;
}

VsaResult vsa_planar(const PolyMesh& mesh, const VsaOptions& o, Progress& progress) {
  validate(mesh, o);
  VsaResult res;
  const Normalization norm = Normalization::of(mesh);
  res.normalization_scale = norm.scale;
  PolyMesh unit = mesh;  // steps 1-3 on the unit-box model
  std::vector<Vec3> pts;
  for (auto v : unit.vertices()) {
    pts.push_back(norm.to_unit(to_eigen(mesh.point(v))));
    unit.set_point(v, PolyMesh::Point(pts.back()[0], pts.back()[1], pts.back()[2]));
  }
  Stopwatch clock;
  progress("partition", 0, "CGAL VSA, L2,1 metric");
  const detail::VsaPartition part = detail::vsa_partition(unit, o);
  res.clusters = static_cast<int>(part.proxy_normals.size());
  res.face_cluster = part.face_cluster;
  for (const Vec3& n : part.proxy_normals) res.proxy_normals.push_back(arr(n));
  report_cluster_topology(unit, part, res);
  detail::DiskRegions regions = detail::split_into_disks(unit, part.face_cluster, res.clusters);
  res.seconds_partition = clock.seconds();

  detail::RegionPolygons poly;
  std::vector<Vec3> centroid, normal, solved;
  PanelSolve ps;
  std::vector<char> guarded;                // regions whose panel triangles keep their orientation
  std::vector<std::pair<int, int>> merged;  // mesh vertices whose corners are one
  std::vector<int> last_guarded;            // bad regions guarded by the last repair step
  bool guarding = o.repair_margin >= 0;
  struct Best {  // the successful round with the fewest non-simple panels
    int bad = -1, round = -1, guarded_regions = 0, merges = 0;
    detail::DiskRegions regions;
    detail::RegionPolygons poly;
    PanelSolve ps;
  } best;
  int last_round = -1;  // the round whose solve is in `ps`
  for (int round = 0;; ++round) {
    clock.restart();
    poly = polygons_of_regions(unit, pts, regions, part);
    const int merges = merge_corners(poly, merged);
    res.repair_merges = merges;  // merged corners in this round's polygons
    const int nr = static_cast<int>(regions.region_cluster.size());
    guarded.resize(nr, 0);
    region_planes(unit, pts, regions, part.proxy_normals, centroid, normal);
    std::vector<int> unguardable;
    auto rows = guard_rows(poly, normal, guarded, o.repair_margin, unguardable);
    res.guarded_regions = static_cast<int>(std::count(guarded.begin(), guarded.end(), 1)) -
                          static_cast<int>(unguardable.size());
    res.seconds_setup += clock.seconds();
    VsaOptions ro = o;  // a repair's re-solve starts where the first one did; capped
    if (round > 0) ro.solver.max_iterations = std::min(o.solver.max_iterations, o.repair_max_iterations);
    ps = solve_panels(poly, centroid, normal, std::move(rows), ro, progress);
    ++res.solves;
    last_round = round;
    solved.assign(poly.anchor_points.size(), Vec3::Zero());
    for (std::size_t a = 0; a < solved.size(); ++a) solved[a] = vec(ps.solve.x.data() + ps.layout.point(static_cast<int>(a)));
    if (!ps.solve.success && !last_guarded.empty() && round < o.repair_rounds) {
      // The guarded problem did not solve: no more guarding; the regions it was for are split.
      progress("repair", -1, "the guarded solve failed: " + std::to_string(last_guarded.size()) + " regions split instead");
      guarding = false;
      std::fill(guarded.begin(), guarded.end(), 0);
      for (int r : last_guarded) res.repair_splits += detail::split_region(unit, regions, r) ? 1 : 0;
      last_guarded.clear();
      detail::make_disks(unit, regions);
      continue;
    }
    if (!ps.solve.success) break;
    std::vector<int> bad;  // regions whose solved panel is not simple in its plane
    for (int r = 0; r < nr; ++r)
      if (!detail::simple_with_margin(corners(poly.polygons[r], solved), vec(ps.solve.x.data() + ps.layout.normal(r)),
                                      kSimpleMargin))
        bad.push_back(r);
    progress("repair", -1, "round " + std::to_string(round) + ": " + std::to_string(nr) + " regions, " +
                               std::to_string(bad.size()) + " panels not simple");
    if (best.bad < 0 || static_cast<int>(bad.size()) < best.bad)
      best = {static_cast<int>(bad.size()), round, res.guarded_regions, merges, regions, poly, ps};
    if (bad.empty() || round >= o.repair_rounds) break;
    if (repair_stalled(round, best.round, o.repair_patience)) {
      progress("repair", -1, "no fewer non-simple panels since round " + std::to_string(best.round) + ": stopped");
      break;
    }
    repair_step(unit, poly, solved, bad, unguardable, guarding, o, regions, merged, guarded, last_guarded, res, progress);
  }
  if (best.bad >= 0 && best.round != last_round) {  // the best round's panels
    res.guarded_regions = best.guarded_regions;
    res.repair_merges = best.merges;
    regions = std::move(best.regions);
    poly = std::move(best.poly);
    ps = std::move(best.ps);
    solved.assign(poly.anchor_points.size(), Vec3::Zero());
    for (std::size_t a = 0; a < solved.size(); ++a) solved[a] = vec(ps.solve.x.data() + ps.layout.point(static_cast<int>(a)));
    normal.resize(poly.polygons.size());
  }
  res.solve = ps.solve;
  res.energies = res.solve.term_values;
  res.regions = static_cast<int>(regions.region_cluster.size());
  res.face_region = regions.face_region;
  res.region_cluster = regions.region_cluster;
  res.components_split = regions.components_split;
  res.disk_splits = regions.disk_splits;
  res.corner_splits = regions.corner_splits;
  res.anchors = static_cast<int>(poly.anchor_points.size());
  for (std::size_t r = 0; r < poly.polygons.size(); ++r) {
    res.planarity_before.push_back(polygon_planarity(corners(poly.polygons[r], poly.anchor_points)));
    res.planarity_after.push_back(polygon_planarity(corners(poly.polygons[r], solved)));
    normal[r] = vec(ps.solve.x.data() + ps.layout.normal(static_cast<int>(r)));
  }
  build_panels(poly, solved, normal, norm, o, res);
  const auto worst = std::max_element(res.planarity_after.begin(), res.planarity_after.end());
  res.success = judge_outcome(res.solve, worst == res.planarity_after.end() ? 0.0 : *worst,
                              o.planarity_tolerance, "panel", res.status);
  if (!res.success && worst != res.planarity_after.end()) {  // name the region at fault
    const long r = worst - res.planarity_after.begin();
    res.status += "; least planar: region " + std::to_string(r) + " (cluster " +
                  std::to_string(res.region_cluster[r]) + ", " + std::to_string(poly.polygons[r].size()) +
                  " corners, planarity " + std::to_string(*worst) + ")";
  }
  return res;
}

}  // namespace facet::planar
