// panel_surface: the growing pipeline of Figure 10.1 (free mode; symmetry mode in
// symmetry.cpp): field, initial panel, priority queue by arrival time, the three segment cases
// of Section 10.2, optimal filling, deadlock repair.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <queue>
#include <sstream>

#include "facet/core/errors.h"
#include "facet/core/stats.h"
#include "grow_internal.h"
#include "grower_internal.h"

namespace facet::zome_panel {

using zome::ZVec;

void require_disk(const PolyMesh& s, const std::string& source) {
  const MeshStats st = compute_mesh_stats(s);
  if (st.closed)
    throw TopologyError(source + ": the surface is closed; zome panel needs a disk-topology patch "
                                 "(Section 10.5: cut it open first, e.g. at the bottom or the back: --cut-plane)");
  if (st.components != 1)
    throw TopologyError(source + ": the patch has " + std::to_string(st.components) +
                        " components; zome panel needs one disk-topology patch (--component "
                        "largest panels the largest one)");
  if (!st.manifold)
    throw TopologyError(source + ": " + std::to_string(st.nonmanifold_vertices) +
                        " non-manifold vertices (the boundary touches itself); zome panel needs a "
                        "disk (--component largest splits them into their fans and keeps the "
                        "largest part)");
  if (st.boundary_loops != 1 || st.euler_characteristic != 1)
    throw TopologyError(source + ": not a disk (" + std::to_string(st.boundary_loops) +
                        " boundary loops, Euler characteristic " +
                        std::to_string(st.euler_characteristic) + "); zome panel needs one boundary loop" +
                        (st.boundary_loops > 1 && st.genus == 0
                             ? " (--fill-holes closes all but the longest, --cut-seams cuts it open along the "
                               "shortest paths between its loops)"
                             : std::string()));
}

PolyMesh as_triangles(const PolyMesh& s) {
  bool tri = true;
  for (auto f : s.faces()) tri = tri && s.valence(f) == 3;
  if (tri) return s;
  const TriMesh t = triangulate(s);
  PolygonSoup soup;
  for (auto v : t.vertices()) soup.points.push_back(to_eigen(t.point(v)));
  for (auto f : t.faces()) {
    std::vector<int> ids;
    for (auto v : t.fv_range(f)) ids.push_back(v.idx());
    soup.faces.push_back(ids);
  }
  return build_polymesh(soup, "triangulated patch");
}

void validate(const PanelOptions& o) {
  if (!(o.b1 > 0) && o.target_faces <= 0)
    throw InputError("zome panel: give the scale: --b1 LENGTH or --faces N");
  if (o.b1 < 0 || !std::isfinite(o.b1)) throw InputError("zome panel: --b1 must be a positive length");
  if (!(o.alpha >= 0 && o.alpha <= 1)) throw InputError("zome panel: --alpha must be in [0, 1]");
  if (o.max_depth < 1 || o.max_depth > 8) throw InputError("zome panel: --max-depth must be in 1..8");
  if (o.branching < 1) throw InputError("zome panel: --branching must be >= 1");
  if (o.fill_budget < 1) throw InputError("zome panel: --fill-budget must be >= 1");
  if (o.time_limit < 0) throw InputError("zome panel: --time-limit must be >= 0");
  if (!(o.repair_radius > 0)) throw InputError("zome panel: --repair-radius must be > 0");
  if (o.repair_radius_steps < 1) throw InputError("zome panel: --repair-radius-steps must be >= 1");
  if (o.repair_tabu < 0) throw InputError("zome panel: --repair-tabu must be >= 0");
  if (o.max_repairs_per_place < 0) throw InputError("zome panel: --max-repairs-per-place must be >= 0");
  if (!(o.min_coverage >= 0 && o.min_coverage <= 1))
    throw InputError("zome panel: --min-coverage must be in [0, 1]");
  if (!(o.repair_band >= 0)) throw InputError("zome panel: --repair-band must be >= 0");
  if (!(o.repair_shuffle >= 0)) throw InputError("zome panel: --repair-shuffle must be >= 0");
  if (!std::isfinite(o.repair_lead)) throw InputError("zome panel: --repair-lead must be a number");
  if (o.mode == Mode::Symmetry && (o.plane_type < 1 || o.plane_type > 3))
    throw InputError("zome panel: --plane-type must be 1, 2 or 3");
}

PlacedPanel best_panel_at(Grower& g, const SurfaceProjector& proj, const zome::Similarity& frame,
                          const PanelOptions& o, int origin, const std::vector<int>& slots,
                          const PanelFilter& accept) {
  // Free mode (Section 10.2, "Initial Panel"): the best-fitting panel of P with a corner at the
  // start; in symmetry mode `slots` restricts its first strut (to the plane Sigma).
  const zome::ZomeSystem& sys = zome::zome_system();
  struct Try {
    int sides;
    int type;
    std::array<ZVec, 4> z;
    double cost;
  };
  std::vector<Try> tries;
  const ZVec z0 = g.position(origin);
  const auto w0 = frame.apply(z0);
  const auto hit = proj.project(Vec3(w0[0], w0[1], w0[2]));
  for (int v = 0; v < zome::kZomeVectorCount; ++v) {
    if (!slots.empty() && std::find(slots.begin(), slots.end(), v / 3) == slots.end()) continue;
    for (const zome::PanelLoop& L : sys.panels(v / 3, v % 3)) {
      const auto n = zome::to_double(sys.vector(L.edges[0]).vector.cross(sys.vector(L.edges[1]).vector));
      Vec3 nz(n[0], n[1], n[2]);
      nz.normalize();
      const auto& R = frame.rotation;
      const Vec3 nw(R[0] * nz[0] + R[1] * nz[1] + R[2] * nz[2], R[3] * nz[0] + R[4] * nz[1] + R[5] * nz[2],
                    R[6] * nz[0] + R[7] * nz[1] + R[8] * nz[2]);
      if (nw.dot(hit.normal) < 0.8) continue;
      Try t{L.sides, L.type, sys.panel_corners(L, z0), 0};
      const std::array<int, 4> edges{L.edges[0], L.edges[1], L.edges[2], L.edges[3]};
      if (accept && !accept(L.sides, t.z, edges)) continue;
      tries.push_back(t);
    }
  }
  if (tries.empty()) throw SolverError("zome panel: no panel of P fits at the start");
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t i = 0; i < tries.size(); ++i) {
    std::array<Vec3, 4> w;
    for (int k = 0; k < tries[i].sides; ++k) {
      const auto p = frame.apply(tries[i].z[k]);
      w[k] = Vec3(p[0], p[1], p[2]);
    }
    tries[i].cost = panel_cost(proj, tries[i].sides, w, frame.scale, o.alpha);
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < tries.size(); ++i)
    if (tries[i].cost < tries[best].cost) best = i;
  PlacedPanel p;
  p.sides = tries[best].sides;
  p.type = tries[best].type;
  p.cost = tries[best].cost;
  for (int k = 0; k < p.sides; ++k) p.nodes[k] = g.node(tries[best].z[k]);
  return p;
}

SegmentChoice choose_segment(const Grower& g, std::size_t i, const std::vector<char>& stuck) {
  const auto& f = g.front();
  const std::size_t m = f.size();
  auto idx = [&](long k) { return std::size_t(((k % long(m)) + long(m)) % long(m)); };
  auto angle = [&](std::size_t k) { return g.front_angle(k); };
  auto usable = [&](std::size_t k) {
    const int v = f[k];
    return !g.outside(v) && !g.on_plane(v) && !(std::size_t(v) < stuck.size() && stuck[v]);
  };
  SegmentChoice c;
  std::size_t centre = i;
  const double a = angle(i);
  if (a > 180) {
    const std::size_t l = idx(long(i) - 1), r = idx(long(i) + 1);
    const double al = angle(l), ar = angle(r);
    const bool lc = al <= 180 && usable(l), rc = ar <= 180 && usable(r);
    if (!lc && !rc) {  // case 1: purely convex (or its concave neighbours are finished)
      c.kind = 1;
      c.first = idx(long(i) - 1);
      c.inner = 1;
      return c;
    }
    c.kind = 2;  // case 2: the most concave neighbour's segment first
    centre = (lc && (!rc || al <= ar)) ? l : r;
  } else {
    c.kind = 3;
  }
  // The concave segment around `centre`: concave inner nodes, angle sum below 360 degrees.
  long lo = long(centre), hi = long(centre);
  double sum = angle(centre);
  bool grew = true;
  while (grew && hi - lo + 3 < long(m)) {
    grew = false;
    const std::size_t l = idx(lo - 1), r = idx(hi + 1);
    const double al = angle(l), ar = angle(r);
    const bool lok = al <= 180 && usable(l) && sum + al < 360;
    const bool rok = ar <= 180 && usable(r) && sum + ar < 360;
    if (lok && (!rok || al <= ar)) {
      --lo, sum += al, grew = true;
    } else if (rok) {
      ++hi, sum += ar, grew = true;
    }
  }
  c.first = idx(lo - 1);
  c.inner = int(hi - lo + 1);
  return c;
}

namespace {

std::uint64_t mix64(std::uint64_t x) {  // splitmix64's finalizer
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double squared_distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
}

}  // namespace

int RepairPlaces::count(const std::array<double, 3>& p) {
  const double cell = 2 * zome::kPhi * zome::kPhi;
  return ++counts_[{long(std::floor(p[0] / cell)), long(std::floor(p[1] / cell)), long(std::floor(p[2] / cell))}];
}

void RepairPlaces::refill(const std::array<double, 3>& p, double radius, double span, std::uint64_t salt) {
  if (shuffle_ > 0 || lead_ != 0) zones_.push_back({p, radius, span, salt});
}

double RepairPlaces::priority(int id, const std::array<double, 3>& q, double G) const {
  double key = G;
  for (const Zone& z : zones_) {
    const double d2 = squared_distance(q, z.centre);
    if (d2 > z.radius * z.radius) continue;
    key -= lead_ * z.span * (1 - std::sqrt(d2) / z.radius);
    if (shuffle_ == 0) continue;
    const std::uint64_t h = mix64(mix64(mix64(seed_) ^ z.salt) ^ std::uint64_t(std::uint32_t(id)));
    key += shuffle_ * z.span * double(h >> 11) * 0x1.0p-53;
  }
  return key;
}

RepairStep repair_step(int k, const PanelOptions& o) {
  RepairStep r;
  r.rings = std::max(0, std::min(k - 1, o.repair_tabu));
  r.radius_steps = std::min(std::max(1, k - o.repair_tabu), o.repair_radius_steps);
  r.give_up = k > o.max_repairs_per_place + o.repair_tabu;
  return r;
}

namespace {

/// Deadlock repair (Section 10.2) of the non-fillable segment c around front node v: forbids
/// the panels at the segment, deletes those within k x b2 of its nodes (k-th failure in this
/// place) and returns true; or, after `max_repairs_per_place`, gives the segment's inner nodes
/// up (a hole, counted in open_places) and returns false.
bool repair_deadlock(Grower& g, const PanelOptions& o, const SegmentChoice& c, int v,
                     RepairPlaces& places, std::vector<char>& stuck, GrowOutcome& out, std::string& note) {
  const double longest = zome::kPhi * zome::kPhi;  // b2, the longest strut (Zome units)
  const auto& f = g.front();
  const auto p = g.position(v).to_double();
  const int k = places.count(p);
  std::vector<int> around;
  for (int j = 0; j <= c.inner + 1; ++j) around.push_back(f[(c.first + j) % f.size()]);
  auto give_up = [&](int u) {
    if (std::size_t(u) >= stuck.size()) stuck.resize(u + 1024, 0);
    stuck[u] = 1;
  };
  const RepairStep step = repair_step(k, o);
  if (step.give_up || out.fixes >= o.max_repairs) {
    // Repairs exhausted here: the segment's inner nodes are left as a hole in Z (reported:
    // open places, covered area < 1) instead of being retried.
    for (int j = 1; j <= c.inner; ++j) give_up(around[std::size_t(j)]);
    give_up(v);
    out.open_places += 1;
    return false;
  }
  // The panels at the non-fillable segment made the dead end: they may not be placed again,
  // so the re-fill grows a different configuration (growth is deterministic otherwise). A
  // repeated repair in this place forbids one more ring of panels around the segment for each
  // of its first repair_tabu repeats, and keeps the radius of the repair before.
  for (const PlacedPanel& q : g.panels_around(around, step.rings)) g.forbid(q);
  // Optionally the repair stays at the front: the radius grows with k only up to
  // repair_radius_steps, and with repair_band > 0 panels wholly behind the segment's earliest
  // node by more than k x repair_band panel depths (the spread of G over the panels at the
  // segment) are kept.
  double g_floor = 0;  // G >= 0: nothing is kept
  if (o.repair_band > 0) {
    double g_min = 1;
    for (int u : around) g_min = std::min(g_min, g.arrival_time(u));
    g_floor = g_min - k * o.repair_band * g.arrival_span(around);
  }
  const double radius = step.radius_steps * o.repair_radius * longest;
  places.refill(p, radius + longest, g.arrival_span(around), std::uint64_t(out.fixes + 1));
  const int before = g.face_count();
  const int removed = g.remove_around(around, radius, g_floor);
  out.fixes += 1;
  std::ostringstream s;
  s << "deadlock repaired (" << out.fixes << " fixes): repair " << k << " here, radius "
    << radius / longest << " b2, " << removed << " of " << before << " panels deleted, "
    << g.forbidden_count() << " forbidden";
  note = s.str();
  if (g.face_count() == 0) {
    // Z is grown again from the first panel: the places' repair counts start over (else the
    // places near the start, counted up by the repairs that deleted Z, are given up at once).
    g.start(out.initial);
    places.restart();
  }
  return true;
}

}  // namespace

GrowOutcome grow_front(Grower& g, const PanelOptions& o, Progress& progress,
                       const std::function<bool()>& stop) {
  GrowOutcome out;
  out.initial = g.faces().front();
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  std::vector<char> on_front, stuck;
  auto mark_front = [&] {
    std::fill(on_front.begin(), on_front.end(), 0);
    for (int v : g.front()) {
      if (std::size_t(v) >= on_front.size()) on_front.resize(v + 1024, 0);
      on_front[v] = 1;
    }
  };
  RepairPlaces places(o.seed, o.repair_shuffle, o.repair_lead);
  // Queue priority: G, reordered in the places re-filled after a repair.
  auto priority = [&](int u) {
    return places.reorders() ? places.priority(u, g.position(u).to_double(), g.arrival_time(u)) : g.arrival_time(u);
  };
  auto push_all = [&] {
    pq = {};
    for (std::size_t i = 0; i < g.front().size(); ++i)
      if (!g.finished(i)) pq.push({priority(g.front()[i]), g.front()[i]});
  };
  mark_front();
  push_all();
  // Z before the repairs, at its largest: returned if the growing ends unfinished with less
  // (repairs near the start can delete most of Z and the re-grown Z can end smaller).
  std::vector<PlacedPanel> largest;
  while (!pq.empty()) {
    if (stop()) {
      out.stopped = true;
      break;
    }
    const auto [gv, v] = pq.top();
    pq.pop();
    if (std::size_t(v) >= on_front.size() || !on_front[v]) continue;
    if (std::size_t(v) < stuck.size() && stuck[v]) continue;
    const auto& f = g.front();
    const std::size_t i = std::size_t(std::find(f.begin(), f.end(), v) - f.begin());
    if (g.finished(i)) continue;
    SegmentChoice c;
    if (g.on_plane(v)) c.first = (i + f.size() - 1) % f.size();  // an outer symmetry node
    else c = choose_segment(g, i, stuck);
    Filling fill = g.opt_fill(c.first, c.inner);
    out.fill_steps += fill.steps;
    // If the segment cannot be filled, try v alone, then v with its front neighbours (more
    // freedom near narrow angles) before repairing.
    const std::size_t m = f.size();
    const std::array<std::pair<long, int>, 4> fallbacks{{{-1, 1}, {-2, 2}, {-1, 2}, {-2, 3}}};
    for (const auto& [offset, inner] : fallbacks) {
      if (fill.found || g.on_plane(v) || std::size_t(inner) + 2 > m) break;
      const std::size_t first = std::size_t((long(i) + offset + 2 * long(m)) % long(m));
      if (first == c.first && inner == c.inner) continue;
      bool usable = true;
      for (int k = 1; k <= inner; ++k) {
        const int u = f[(first + k) % m];
        usable = usable && !g.outside(u) && !g.on_plane(u) && !(std::size_t(u) < stuck.size() && stuck[u]);
      }
      if (!usable) continue;
      c.first = first;
      c.inner = inner;
      fill = g.opt_fill(c.first, c.inner);
      out.fill_steps += fill.steps;
    }
    if (fill.found) {
      out.cases[c.kind - 1] += 1;
      out.fills += 1;
      g.commit(fill);
      mark_front();
      for (const PlacedPanel& p : fill.panels)
        for (int k = 0; k < p.sides; ++k) {
          const int u = p.nodes[k];
          if (std::size_t(u) < on_front.size() && on_front[u] && !g.outside(u))
            pq.push({priority(u), u});
        }
      if (on_front[v]) pq.push({gv, v});
      if (out.fills % 10 == 0) {
        std::ostringstream s;
        s << g.face_count() << " panels, front " << g.front().size() << ", fixes " << out.fixes;
        progress("grow", -1, s.str());
      }
      continue;
    }
    // Deadlock (Section 10.2, "Repairing Deadlocks").
    if (g.face_count() > int(largest.size())) largest = g.faces();
    std::string note;
    if (!repair_deadlock(g, o, c, v, places, stuck, out, note)) continue;
    mark_front();
    push_all();
    progress("grow", -1, note);
  }
  auto open_nodes = [&] {
    int n = 0;
    for (std::size_t i = 0; i < g.front().size(); ++i) n += !g.finished(i);
    return n;
  };
  out.open_front_nodes = open_nodes();
  if ((out.stopped || out.open_front_nodes > 0) && int(largest.size()) > g.face_count()) {
    progress("grow", -1, "unfinished with " + std::to_string(g.face_count()) +
                             " panels: the largest Z grown, " + std::to_string(largest.size()) +
                             " panels, is returned");
    g.restore(largest);
    out.open_front_nodes = open_nodes();
  }
  return out;
}

}  // namespace facet::zome_panel
