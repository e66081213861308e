// Algorithm 10.1 (OptFill): the optimal filling of a front segment, structured from left to
// right along the active strut, with pruning by cost and by arrival time, the local
// intersection tests and the pointy-filling penalty (Section 10.2).
#include <algorithm>
#include <cmath>
#include <queue>

#include "facet/zome/collisions.h"
#include "grower_internal.h"

namespace facet::zome_panel {

using zome::ZVec;

namespace {

/// Panels(d, l) as placed loops with corner 0 at the origin: corner offsets, unit normal (Zome
/// frame) and type. Built once.
struct Candidate {
  int sides = 0;
  int type = 0;
  std::array<ZVec, 4> offset{};
  std::array<int, 4> struts{-1, -1, -1, -1};  ///< Zome vector of the strut corner k -> k + 1
  std::array<int, 4> offset_id{-1, -1, -1, -1};  ///< offset[k]'s index among all tables' offsets
  Vec3 normal;
};

struct CandidateTable {
  std::vector<std::vector<Candidate>> by_vector;  ///< Panels(d, l) by Zome vector id
  int offsets = 0;                                ///< distinct offsets of corners 2 and 3
};

const CandidateTable& candidate_table() {
  static const CandidateTable table = [] {
    const zome::ZomeSystem& sys = zome::zome_system();
    CandidateTable t;
    t.by_vector.resize(zome::kZomeVectorCount);
    std::unordered_map<ZVec, int, zome::ZVecHash> ids;
    for (int v = 0; v < zome::kZomeVectorCount; ++v)
      for (const zome::PanelLoop& L : sys.panels(v / 3, v % 3)) {
        Candidate c;
        c.sides = L.sides;
        c.type = L.type;
        const auto corners = sys.panel_corners(L);
        for (int i = 0; i < L.sides; ++i) c.offset[i] = corners[i], c.struts[i] = L.edges[i];
        for (int i = 2; i < L.sides; ++i) c.offset_id[i] = ids.emplace(corners[i], int(ids.size())).first->second;
        const auto n = zome::to_double(sys.vector(L.edges[0]).vector.cross(sys.vector(L.edges[1]).vector));
        c.normal = Vec3(n[0], n[1], n[2]).normalized();
        t.by_vector[v].push_back(c);
      }
    t.offsets = int(ids.size());
    return t;
  }();
  return table;
}

/// Removes spikes A, B, A -> A (the struts A-B now shared by two panels) until none is left.
void cancel_spikes(std::vector<int>& f) {
  bool changed = true;
  while (changed && f.size() >= 3) {
    changed = false;
    const std::size_t m = f.size();
    for (std::size_t i = 0; i < m; ++i) {
      if (f[i] != f[(i + 2) % m]) continue;
      std::size_t j1 = (i + 1) % m, j2 = (i + 2) % m;
      if (j1 < j2) std::swap(j1, j2);
      f.erase(f.begin() + j1);
      f.erase(f.begin() + j2);
      changed = true;
      break;
    }
  }
}

Vec3 rotate(const std::array<double, 9>& R, const Vec3& v) {
  return {R[0] * v[0] + R[1] * v[1] + R[2] * v[2], R[3] * v[0] + R[4] * v[1] + R[5] * v[2],
          R[6] * v[0] + R[7] * v[1] + R[8] * v[2]};
}

}  // namespace

bool Grower::edge_free(const State& st, int a, int b, int v) const {
  // A half-edge a -> b of Z needs the strut a - b, which takes a's slot v / 3.
  if (slot_at(a, v / 3) == b && halfedges_.count(edge_key(a, b))) return false;
  for (const PlacedPanel& p : st.panels)
    for (int i = 0; i < p.sides; ++i)
      if (p.nodes[i] == a && p.nodes[(i + 1) % p.sides] == b) return false;
  return true;
}

bool Grower::slot_free(int a, int b, int v) const {
  // v: the Zome vector b - a. A node's slot holds one strut: the slots of a and b this strut
  // takes are free, or hold this very strut (tentative panels' struts are in the slots too).
  const int at_a = slot_at(a, v / 3), at_b = slot_at(b, zome::ZomeSystem::opposite(v / 3));
  return (at_a < 0 || at_a == b) && (at_b < 0 || at_b == a);
}

void Grower::place_tentative(const PlacedPanel& p, std::vector<std::array<int, 3>>& undo) {
  for (int i = 0; i < p.sides; ++i) {
    const int a = p.nodes[i], b = p.nodes[(i + 1) % p.sides], slot = p.struts[i] / 3;
    nodes_[a].tentative += 1;
    for (const auto& [u, su, w] : {std::array<int, 3>{a, slot, b}, {b, zome::ZomeSystem::opposite(slot), a}}) {
      const int was = slot_at(u, su);
      if (was == w) continue;
      undo.push_back({u, su, was});
      set_slot(u, su, w);
    }
  }
}

void Grower::remove_tentative(const PlacedPanel& p, const std::vector<std::array<int, 3>>& undo) {
  for (int i = 0; i < p.sides; ++i) nodes_[p.nodes[i]].tentative -= 1;
  for (auto it = undo.rbegin(); it != undo.rend(); ++it) set_slot((*it)[0], (*it)[1], (*it)[2]);
}

std::vector<int> Grower::faces_near(const detail::PanelGeom& g, double margin) const {
  detail::PanelGeom reach = g;  // the box grown by the margin selects the grid cells
  for (int k = 0; k < 3; ++k) reach.lo[k] -= margin, reach.hi[k] += margin;
  std::vector<int> out;
  for (const auto key : grid_cells(reach)) {
    auto it = grid_.find(key);
    if (it == grid_.end()) continue;
    for (int f : it->second)
      if (faces_[f].alive && std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  }
  return out;
}

bool Grower::intersects(const State& st, const detail::PanelGeom& g) const {
  // Panel-panel intersections (Section 10.2) and the Zome balls' clearance from struts (the
  // strut-ball condition of `facet zome check`, ball radius of the default part sizes).
  static const double ball = zome::CollisionOptions{}.ball_radius_b0();
  if (detail::ball_clash(g, nullptr, ball)) return true;
  for (int f : faces_near(g, ball))
    if (detail::panels_intersect(g, faces_[f].geom) || detail::ball_clash(g, &faces_[f].geom, ball)) return true;
  for (const auto& t : st.geoms)
    if (detail::panels_intersect(g, t) || detail::ball_clash(g, &t, ball)) return true;
  return symmetric_ && mirror_clash(st, g, ball);
}

detail::PanelGeom Grower::mirrored(const detail::PanelGeom& g) const {
  detail::PanelGeom m = g;
  m.lo = {1e300, 1e300, 1e300};
  m.hi = {-1e300, -1e300, -1e300};
  const auto& n = plane_unit_;
  for (int i = 0; i < g.sides; ++i) {
    const auto& d = g.d[i];
    const double t = 2 * (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]);
    if (nodes_[g.ids[i]].side != 0) {
      m.ids[i] = -2 - g.ids[i];
      for (int k = 0; k < 3; ++k) m.d[i][k] = d[k] - t * n[k];
    }
    for (int k = 0; k < 3; ++k) {
      m.lo[k] = std::min(m.lo[k], m.d[i][k]);
      m.hi[k] = std::max(m.hi[k], m.d[i][k]);
    }
  }
  return m;
}

bool Grower::mirror_clash(const State& st, const detail::PanelGeom& g, double ball) const {
  // Symmetry mode (Section 10.3): only the positive half is grown, so the ball clearance
  // against the mirrored half is tested by mirroring the candidate (g against the image of a
  // panel f is f against the image of g). Panels cannot intersect their images except in
  // Sigma, where both halves share the nodes and struts. Only corners closer than the ball
  // radius to Sigma can clash.
  const auto& n = plane_unit_;
  double nearest = 1e300;
  for (int i = 0; i < g.sides; ++i)
    nearest = std::min(nearest, g.d[i][0] * n[0] + g.d[i][1] * n[1] + g.d[i][2] * n[2]);
  if (nearest > ball + 1e-6) return false;
  const detail::PanelGeom m = mirrored(g);
  if (detail::ball_clash(g, &m, ball)) return true;
  for (int f : faces_near(m, ball))
    if (detail::ball_clash(m, &faces_[f].geom, ball)) return true;
  for (const auto& t : st.geoms)
    if (detail::ball_clash(m, &t, ball)) return true;
  return false;
}

double Grower::penalty(const State& st) const {
  // Angles below 90 and above 270 degrees on the new front are penalized, once each
  // (the factor 1.2 at 55 degrees of Section 10.2).
  double lo = 180, hi = 180;
  const std::size_t m = st.front.size();
  for (std::size_t i = 0; i < m; ++i) {
    const int v = st.front[i];
    bool touched = false;
    for (const PlacedPanel& p : st.panels)
      for (int k = 0; k < p.sides; ++k) touched = touched || p.nodes[k] == v;
    if (!touched || nodes_[v].outside) continue;
    const double a = front_angle(st.front[(i + m - 1) % m], v, st.front[(i + 1) % m]);
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  double f = 1;
  if (lo < 90) f *= 1 + (90 - lo) / 175;
  if (hi > 270) f *= 1 + (hi - 270) / 175;
  return f;
}

Filling Grower::opt_fill(std::size_t first, int inner) {
  Search s;
  const std::size_t m = front_.size();
  s.min_g = 1e300;
  for (int i = 0; i <= inner + 1; ++i) {
    const int v = front_[(first + i) % m];
    if (i >= 1 && i <= inner) s.inner.push_back(v);
    s.min_g = std::min(s.min_g, nodes_[v].G);
  }
  State st;
  st.front = front_;
  // Iterative deepening over maxdepth (an implementation choice; the optimum over fillings of
  // up to maxdepth panels is the same): fillings with few panels are found first and their
  // cost then prunes the deeper searches, which the step budget alone would cut off blindly.
  for (s.depth_limit = 1; s.depth_limit <= options_.max_depth; ++s.depth_limit) {
    recurse(s, st, 0);
    if (s.steps > options_.fill_budget) break;
  }
  s.best.steps = s.steps;
  return s.best;
}

int Grower::node_near(int y, int offset_id, const ZVec& offset) {
  // Front nodes ask for the same corners many times: a table per node, by the offset's index.
  if (near_.size() <= std::size_t(y)) near_.resize(nodes_.size());
  std::vector<int>& t = near_[std::size_t(y)];
  if (t.empty()) t.assign(std::size_t(candidate_table().offsets), -1);
  int& v = t[std::size_t(offset_id)];
  if (v < 0) v = node(nodes_[y].z + offset);  // node() does not touch near_
  return v;
}

bool Grower::used(int v) const { return nodes_[v].faces > 0 || nodes_[v].tentative > 0; }

std::vector<PlacedPanel> Grower::candidates(const Search& s, const State& st, int x, int y) {
  const zome::ZomeSystem& sys = zome::zome_system();
  const int vid = sys.find(nodes_[x].z - nodes_[y].z);
  if (vid < 0) return {};
  const double min_dot = std::cos(options_.max_normal_deviation_deg * M_PI / 180);
  auto in_use = [&](int v) { return used(v); };
  // Panels(s) on the active strut (x -> y): the loops y -> x -> c2 (-> c3).
  std::vector<PlacedPanel> cands;
  std::vector<int> table_index;  // of each candidate in Panels(s)
  const Vec3 ny = nodes_[y].normal, nx = nodes_[x].normal;
  const std::vector<Candidate>& panels = candidate_table().by_vector[vid];
  for (std::size_t ci = 0; ci < panels.size(); ++ci) {
    const Candidate& c = panels[ci];
    // The panel's normal near the surface normal at either end of the active strut (one end
    // may project onto another sheet of a strongly curved S).
    const Vec3 cn = rotate(frame_.rotation, c.normal);
    if (std::max(cn.dot(ny), cn.dot(nx)) < min_dot) continue;
    PlacedPanel p;
    p.sides = c.sides;
    p.type = c.type;
    p.struts = c.struts;
    p.nodes[0] = y;
    p.nodes[1] = x;
    bool ok = true;
    for (int k = 2; k < c.sides && ok; ++k) {
      const int v = node_near(y, c.offset_id[k], c.offset[k]);
      p.nodes[k] = v;
      if (in_use(v)) ok = std::find(st.front.begin(), st.front.end(), v) != st.front.end();
      else ok = nodes_[v].G > s.min_g;  // pruning of "inward" panels by arrival time
    }
    for (int k = 0; k < c.sides && ok; ++k) {
      const int a = p.nodes[k], b = p.nodes[(k + 1) % c.sides];
      ok = edge_free(st, a, b, c.struts[k]) && slot_free(a, b, c.struts[k]);
      // Symmetry mode: a strut in Sigma has one panel in the half (the other is its mirror
      // image), so it is never grown onto from the half's side again.
      if (ok && symmetric_ && on_plane(a) && on_plane(b)) ok = edge_free(st, b, a, zome::ZomeSystem::negated(c.struts[k]));
    }
    if (ok && !forbidden_.empty() && forbidden_.count(loop_key(p.sides, p.nodes))) ok = false;
    if (ok && symmetry_ok(p)) {
      cands.push_back(p);
      table_index.push_back(int(ci));
    }
  }
  std::vector<char> closes(cands.size(), 0);
  for (std::size_t i = 0; i < cands.size(); ++i)
    for (int k = 2; k < cands[i].sides; ++k) closes[i] = closes[i] || in_use(cands[i].nodes[k]);
  keep_cheapest(cands, closes, strut_costs(y, vid, panels.size()), table_index);
  return cands;
}

std::vector<double>& Grower::strut_costs(int y, int vid, std::size_t panels) {
  // A pure accelerator (the costs stay in cost_cache_): emptied when it holds more than
  // 2^23 numbers (64 MB), which bounds its memory on long runs.
  const std::uint64_t key = std::uint64_t(y) * zome::kZomeVectorCount + std::uint64_t(vid);
  auto it = strut_costs_.find(key);
  if (it != strut_costs_.end()) return it->second;
  if (strut_cost_numbers_ + 2 * panels > (std::size_t(1) << 23)) {
    strut_costs_.clear();
    strut_cost_numbers_ = 0;
  }
  strut_cost_numbers_ += 2 * panels;
  return strut_costs_.emplace(key, std::vector<double>(2 * panels, -1)).first->second;
}

void Grower::keep_cheapest(std::vector<PlacedPanel>& cands, const std::vector<char>& closes,
                           std::vector<double>& known, const std::vector<int>& table_index) {
  // recurse() tries the `branching` cheapest panels and every panel that reaches a node of Z.
  // A panel of the others whose lower bound exceeds the branching-th cheapest cost computed so
  // far cannot be among the cheapest: it is dropped without computing its samples' projections
  // (most of the growing's time). The panels kept are those recurse() would keep of all.
  const std::size_t keep = std::size_t(options_.branching);
  std::vector<char> take(cands.size(), 0);
  std::priority_queue<double> cheapest;  // the `keep` smallest costs so far (max on top)
  // known[2 j] a lower bound of panel j of Panels(s) on this strut, known[2 j + 1] its cost
  // (-1 until computed): one lookup per strut instead of one per panel.
  auto computed = [&](std::size_t i) {
    double& c = known[2 * std::size_t(table_index[i]) + 1];
    if (c < 0) c = cost(cands[i].sides, cands[i].nodes);  // also cached per panel
    cands[i].cost = c;
    take[i] = 1;
    cheapest.push(cands[i].cost);
    if (cheapest.size() > keep) cheapest.pop();
  };
  std::vector<std::pair<double, std::size_t>> open;  // (lower bound, index) of the others
  for (std::size_t i = 0; i < cands.size(); ++i) {
    if (closes[i]) computed(i);
    else {
      const std::size_t j = 2 * std::size_t(table_index[i]);
      // A bound once computed stays a bound (the cost does not change); the cost is one too.
      if (known[j + 1] >= 0) known[j] = known[j + 1];
      else if (known[j] < 0) known[j] = cost_lower_bound(cands[i].sides, cands[i].nodes);
      open.push_back({known[j], i});
    }
  }
  std::sort(open.begin(), open.end());
  for (const auto& [bound, i] : open) {
    if (cheapest.size() == keep && bound > cheapest.top()) break;  // sorted: so are the rest
    computed(i);
  }
  std::size_t n = 0;
  for (std::size_t i = 0; i < cands.size(); ++i)
    if (take[i]) cands[n++] = cands[i];
  cands.resize(n);
}

double Grower::cost_lower_bound(int sides, const std::array<int, 4>& ids) const {
  auto it = cost_cache_.find(loop_key(sides, ids));
  if (it != cost_cache_.end()) return it->second;
  std::array<Vec3, 4> c;
  std::array<SurfaceProjector::Hit, 4> hits;
  std::array<EdgeHits, 4> flipped;
  std::array<const EdgeHits*, 4> edge{};  // the edges whose samples are projected already
  for (int i = 0; i < sides; ++i) {
    c[i] = nodes_[ids[i]].w, hits[i] = nodes_[ids[i]].hit;
    const int a = ids[i], b = ids[(i + 1) % sides];
    auto e = edge_samples_.find(edge_key(std::min(a, b), std::max(a, b)));
    if (e == edge_samples_.end()) continue;
    if (a < b) {
      edge[i] = &e->second;
    } else {
      flipped[i] = {e->second[1], e->second[0]};
      edge[i] = &flipped[i];
    }
  }
  // The terms of panel_cost at the corners and those edges, less a rounding margin (the cost
  // sums them in another order).
  return (1 - 1e-9) * panel_cost_lower_bound(sides, c, frame_.scale, options_.alpha, hits, edge);
}

bool Grower::one_chain(const std::vector<int>& front) const {
  // Symmetry mode: the front struts in Sigma (both ends on it) form one run that is not the
  // whole front, so that the half glued to its mirror image along them is a disk (two runs
  // would glue to an annulus, the whole front to a closed surface).
  const std::size_t m = front.size();
  std::size_t in = 0, starts = 0;
  auto chain = [&](std::size_t i) { return on_plane(front[i % m]) && on_plane(front[(i + 1) % m]); };
  for (std::size_t i = 0; i < m; ++i) {
    in += chain(i);
    starts += chain(i) && !chain(i + m - 1);
  }
  return in < m && starts <= 1;
}

bool Grower::covered(const State& st, std::size_t pos) const {
  const int v = st.front[pos];
  if (!on_plane(v)) return false;
  const std::size_t m = st.front.size();
  return on_plane(st.front[(pos + m - 1) % m]) && on_plane(st.front[(pos + 1) % m]);
}

void Grower::recurse(Search& s, State& st, int depth) {
  if (++s.steps > options_.fill_budget) return;
  std::size_t pos = st.front.size();
  for (int v : s.inner) {
    auto it = std::find(st.front.begin(), st.front.end(), v);
    if (it != st.front.end() && !covered(st, std::size_t(it - st.front.begin()))) {
      pos = std::size_t(it - st.front.begin());
      break;
    }
  }
  if (pos == st.front.size()) {  // S is empty: the filling is complete and valid
    if (symmetric_ && !one_chain(st.front)) return;
    const double pen = penalty(st);
    const double total = st.cost * pen;
    if (total < s.best_cost) {
      s.best_cost = total;
      s.best.found = true;
      s.best.panels = st.panels;
      s.best.cost = total;
      s.best.penalty = pen;
      s.best.front = st.front;
    }
    return;
  }
  if (depth >= s.depth_limit) return;
  // At the last level only a panel reaching a node of Z can close the ring around the inner
  // node (in symmetry mode a new node on Sigma can also complete it).
  const bool last = depth + 1 == s.depth_limit && !symmetric_;
  const std::size_t m = st.front.size();
  // The active strut points into the first uncovered inner node (left to right); at a symmetry
  // node whose left neighbour is on Sigma it leaves the node instead (Figure 10.9).
  std::size_t xpos = (pos + m - 1) % m;
  if (on_plane(st.front[pos]) && on_plane(st.front[xpos])) xpos = pos;
  const int x = st.front[xpos], y = st.front[(xpos + 1) % m];
  std::vector<PlacedPanel> cands = candidates(s, st, x, y);
  if (cands.empty()) return;
  auto in_use = [&](int v) { return used(v); };
  // By cost, ties by the loop (an order independent of which panels candidates() dropped).
  std::sort(cands.begin(), cands.end(), [](const PlacedPanel& a, const PlacedPanel& b) {
    if (a.cost != b.cost) return a.cost < b.cost;
    return loop_key(a.sides, a.nodes).n < loop_key(b.sides, b.nodes).n;
  });
  if (int(cands.size()) > options_.branching) {
    // Beyond the `branching` cheapest panels, keep every panel that reaches an existing front
    // node: only such panels can close the ring around the inner node.
    std::vector<PlacedPanel> kept(cands.begin(), cands.begin() + options_.branching);
    for (std::size_t i = std::size_t(options_.branching); i < cands.size(); ++i) {
      bool closes = false;
      for (int k = 2; k < cands[i].sides; ++k) closes = closes || in_use(cands[i].nodes[k]);
      if (closes) kept.push_back(cands[i]);
    }
    cands.swap(kept);
  }
  for (const PlacedPanel& p : cands) {
    if (st.cost + p.cost >= s.best_cost) break;  // sorted: no later panel can do better
    if (last) {
      bool closes = false;
      for (int k = 2; k < p.sides; ++k) closes = closes || in_use(p.nodes[k]);
      if (!closes) continue;
    }
    if (s.steps > options_.fill_budget) return;
    std::vector<int> f = st.front;
    std::vector<int> inserted(p.nodes.begin() + 2, p.nodes.begin() + p.sides);
    f.insert(f.begin() + std::ptrdiff_t(xpos + 1), inserted.begin(), inserted.end());
    cancel_spikes(f);
    if (f.size() < 3) continue;
    bool ok = true;
    for (int v : inserted)
      ok = ok && std::count(f.begin(), f.end(), v) <= 1;
    if (!ok) continue;
    std::array<ZVec, 4> z{};
    for (int k = 0; k < p.sides; ++k) z[k] = nodes_[p.nodes[k]].z;
    const detail::PanelGeom g = detail::make_geom(p.sides, p.nodes, z);
    if (intersects(st, g)) continue;
    std::vector<int> saved;
    saved.swap(st.front);
    st.front = std::move(f);
    std::vector<std::array<int, 3>> undo;
    place_tentative(p, undo);
    st.panels.push_back(p);
    st.geoms.push_back(g);
    st.cost += p.cost;
    recurse(s, st, depth + 1);
    st.cost -= p.cost;
    st.geoms.pop_back();
    st.panels.pop_back();
    remove_tentative(p, undo);
    st.front.swap(saved);
  }
}

}  // namespace facet::zome_panel
