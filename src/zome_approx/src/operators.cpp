// The seven operators of Sections 9.3 / 9.5 (see operators.h).
#include "facet/zome_approx/operators.h"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include "facet/zome/system.h"
#include "facet/zome_approx/verify.h"

namespace facet::zome_approx {
namespace {

const zome::ZomeSystem& sys() { return zome::zome_system(); }

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

int uniform(Rng& rng, int n) { return int(std::uniform_int_distribution<int>(0, n - 1)(rng)); }

/// Zome vector id of node b - node a (-1 if none).
int vec_between(const ZVec& a, const ZVec& b) { return sys().find(b - a); }

}  // namespace

const char* operator_name(OpKind k) {
  static const char* names[] = {"INSNODE", "ADDDIAG", "SPLITSTRUT", "REMDIAG",
                                "FLIPDIAG", "MOVNODE", "REMNODE"};
  return names[int(k)];
}

bool TagSet::tag(const std::vector<int>& nodes, int owner) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (int n : nodes) {
    if (n >= int(owner_.size())) owner_.resize(std::size_t(n) * 2 + 16, 0);
    if (owner_[n] != 0) return false;
  }
  for (int n : nodes) owner_[n] = owner;
  return true;
}

void TagSet::untag(const std::vector<int>& nodes, int owner) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (int n : nodes)
    if (n < int(owner_.size()) && owner_[n] == owner) owner_[n] = 0;
}

bool region_link(const ZomeMesh& m, const std::vector<int>& faces, std::vector<int>* link,
                 std::vector<int>* interior) {
  std::unordered_map<int, int> next;  // boundary half-edge a -> b
  std::vector<int> nodes;
  std::size_t boundary = 0, edges2 = 0;
  for (int f : faces) {
    const ZFace& F = m.faces[f];
    for (int k = 0; k < F.n; ++k) {
      const int a = F.v[k], b = F.v[(k + 1) % F.n];
      if (!contains(nodes, a)) nodes.push_back(a);
      if (contains(faces, m.face_of(b, a))) {
        ++edges2;  // interior edge, seen from both sides
        continue;
      }
      if (!next.emplace(a, b).second) return false;  // a link node pointed to twice
      ++boundary;
    }
  }
  if (boundary < 3) return false;
  link->clear();
  int start = next.begin()->first, x = start;
  do {
    link->push_back(x);
    auto it = next.find(x);
    if (it == next.end() || link->size() > boundary) return false;
    x = it->second;
  } while (x != start);
  if (link->size() != boundary) return false;  // several loops
  const long V = long(nodes.size()), E = long(boundary + edges2 / 2), F = long(faces.size());
  if (V - E + F != 1) return false;
  interior->clear();
  for (int n : nodes)
    if (!contains(*link, n)) interior->push_back(n);
  return true;
}

bool valid_change(const ZomeMesh& m, const Change& ch) {
  auto pos = [&](int id) -> const ZVec& { return id >= 0 ? m.nodes[id].z : ch.new_nodes[-1 - id]; };
  auto removed = [&](int f) { return f >= 0 && contains(ch.removed_faces, f); };
  // No coincident nodes.
  for (std::size_t k = 0; k < ch.new_nodes.size(); ++k) {
    const int e = m.node_at(ch.new_nodes[k]);
    if (e >= 0 && !contains(ch.removed_nodes, e)) return false;
    for (std::size_t j = 0; j < k; ++j)
      if (ch.new_nodes[j] == ch.new_nodes[k]) return false;
  }
  // Faces: triangles and quads of Zome vectors, distinct nodes, no corner with parallel sides.
  std::unordered_set<std::uint64_t> halfedges;
  for (const auto& F : ch.new_faces) {
    if (F.n != 3 && F.n != 4) return false;
    int vid[4];
    for (int k = 0; k < F.n; ++k) {
      for (int j = 0; j < k; ++j)
        if (F.v[j] == F.v[k]) return false;
      vid[k] = vec_between(pos(F.v[k]), pos(F.v[(k + 1) % F.n]));
      if (vid[k] < 0) return false;
      if (!halfedges.insert(halfedge_key(F.v[k], F.v[(k + 1) % F.n])).second) return false;
    }
    for (int k = 0; k < F.n; ++k)
      if (zome::ZomeSystem::parallel(vid[k], vid[(k + 1) % F.n])) return false;
  }
  // New struts: both half-edges among the new faces; the others must be link half-edges.
  std::unordered_map<int, std::vector<int>> new_slots;  // node -> slots of its new struts
  for (const auto& F : ch.new_faces)
    for (int k = 0; k < F.n; ++k) {
      const int a = F.v[k], b = F.v[(k + 1) % F.n];
      if (!halfedges.count(halfedge_key(b, a))) {
        if (a < 0 || b < 0 || !removed(m.face_of(a, b))) return false;  // not a link edge
        continue;
      }
      if (a >= 0 && b >= 0) {  // doubly connected: the strut exists outside the region
        const int f1 = m.face_of(a, b), f2 = m.face_of(b, a);
        if ((f1 >= 0 && !removed(f1)) || (f2 >= 0 && !removed(f2))) return false;
      }
      new_slots[a].push_back(vec_between(pos(a), pos(b)) / 3);
    }
  // Slots and valence at every node of the patch.
  for (auto& [x, slots] : new_slots) {
    std::vector<int> all = slots;
    if (x >= 0)
      for (int y : m.neighbors(x)) {
        if (contains(ch.removed_nodes, y)) continue;
        if (removed(m.face_of(x, y)) && removed(m.face_of(y, x))) continue;  // strut removed
        all.push_back(vec_between(m.nodes[x].z, m.nodes[y].z) / 3);
      }
    std::sort(all.begin(), all.end());
    if (std::adjacent_find(all.begin(), all.end()) != all.end()) return false;
    if (all.size() < 3) return false;
  }
  // Valence of link nodes that get no new strut.
  for (int f : ch.removed_faces) {
    const ZFace& F = m.faces[f];
    for (int k = 0; k < F.n; ++k) {
      const int x = F.v[k];
      if (contains(ch.removed_nodes, x) || new_slots.count(x)) continue;
      int valence = 0;
      for (int y : m.neighbors(x))
        if (!contains(ch.removed_nodes, y) && !(removed(m.face_of(x, y)) && removed(m.face_of(y, x))))
          ++valence;
      if (valence < 3) return false;
    }
  }
  for (std::size_t k = 0; k < ch.new_nodes.size(); ++k)
    if (!new_slots.count(-1 - int(k))) return false;
  return true;
}

namespace {
using EK = CGAL::Exact_predicates_inexact_constructions_kernel;

struct Tri {
  std::array<int, 3> id;
  std::array<EK::Point_3, 3> p;
};

void face_triangles(const int* ids, const Vec3* pos, int n, std::vector<Tri>* out) {
  auto P = [&](int k) { return EK::Point_3(pos[k][0], pos[k][1], pos[k][2]); };
  if (n == 3) {
    out->push_back({{ids[0], ids[1], ids[2]}, {P(0), P(1), P(2)}});
    return;
  }
  const int d = quad_split(pos[0], pos[1], pos[2], pos[3]);
  const int a = d, b = d + 1, c = (d + 2) % 4, e = (d + 3) % 4;
  out->push_back({{ids[a], ids[b], ids[c]}, {P(a), P(b), P(c)}});
  out->push_back({{ids[c], ids[e], ids[a]}, {P(c), P(e), P(a)}});
}

// Node positions are roundings of exact Zome coordinates, and Zome geometry is full of exact
// contacts (a node exactly on another face): a contact must count as an intersection whichever
// way the rounding goes, here and in the verification (world coordinates, other roundings).
// So the test is conservative: closer than kContact (b0 units) counts as touching.
constexpr double kContact2 = 1e-14;  // (1e-7 b0)^2

double segment_triangle_distance2(const EK::Segment_3& g, const EK::Triangle_3& t) {
  if (CGAL::do_intersect(g, t)) return 0;
  double d = std::min(CGAL::to_double(CGAL::squared_distance(g.source(), t)),
                      CGAL::to_double(CGAL::squared_distance(g.target(), t)));
  for (int i = 0; i < 3; ++i)
    d = std::min(d, CGAL::to_double(CGAL::squared_distance(g, EK::Segment_3(t[i], t[(i + 1) % 3]))));
  return d;
}

bool triangles_meet(const Tri& s, const Tri& t) {
  int shared = 0, sa = -1, sb = -1;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (s.id[i] == t.id[j]) ++shared, sa = i, sb = j;
  const EK::Triangle_3 ts(s.p[0], s.p[1], s.p[2]), tt(t.p[0], t.p[1], t.p[2]);
  if (shared == 0)
    return CGAL::do_intersect(ts, tt) || CGAL::to_double(CGAL::squared_distance(ts, tt)) < kContact2;
  if (shared == 1)
    return segment_triangle_distance2(EK::Segment_3(s.p[(sa + 1) % 3], s.p[(sa + 2) % 3]), tt) < kContact2 ||
           segment_triangle_distance2(EK::Segment_3(t.p[(sb + 1) % 3], t.p[(sb + 2) % 3]), ts) < kContact2;
  if (shared == 2) {  // folded onto each other: (almost) coplanar, apexes on the same side
    int rs = 0, rt = 0, p = -1;
    for (int i = 0; i < 3; ++i) {
      bool in_t = false;
      for (int j = 0; j < 3; ++j) in_t = in_t || s.id[i] == t.id[j];
      if (!in_t) rs = i;
      else if (p < 0) p = i;
    }
    for (int j = 0; j < 3; ++j) {
      bool in_s = false;
      for (int i = 0; i < 3; ++i) in_s = in_s || s.id[i] == t.id[j];
      if (!in_s) rt = j;
    }
    const int q = 3 - p - rs;
    const Vec3 P(s.p[p].x(), s.p[p].y(), s.p[p].z()), Q(s.p[q].x(), s.p[q].y(), s.p[q].z());
    const Vec3 R(s.p[rs].x(), s.p[rs].y(), s.p[rs].z()), S(t.p[rt].x(), t.p[rt].y(), t.p[rt].z());
    const Vec3 u = (Q - P).normalized();
    Vec3 r = (R - P) - (R - P).dot(u) * u, w = (S - P) - (S - P).dot(u) * u;
    r.normalize();
    w.normalize();
    return r.dot(w) > 1 - 1e-12;
  }
  return true;
}
}  // namespace

bool change_intersects(const ZomeMesh& m, const Change& ch) {
  auto pos = [&](int id) -> Vec3 {
    if (id >= 0) return m.nodes[id].p;
    const auto d = ch.new_nodes[-1 - id].to_double();
    return {d[0], d[1], d[2]};
  };
  std::vector<Tri> fresh;
  std::vector<int> owner;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (std::size_t f = 0; f < ch.new_faces.size(); ++f) {
    const auto& F = ch.new_faces[f];
    Vec3 p[4];
    for (int k = 0; k < F.n; ++k) {
      p[k] = pos(F.v[k]);
      lo = lo.cwiseMin(p[k]);
      hi = hi.cwiseMax(p[k]);
    }
    const std::size_t before = fresh.size();
    face_triangles(F.v.data(), p, F.n, &fresh);
    owner.resize(fresh.size(), int(f));
    (void)before;
  }
  for (std::size_t i = 0; i < fresh.size(); ++i)
    for (std::size_t j = i + 1; j < fresh.size(); ++j)
      if (owner[i] != owner[j] && triangles_meet(fresh[i], fresh[j])) return true;
  // A quad whose splitting diagonal is a strut lies on that strut (and its triangulation would
  // not be 2-manifold): counted as an intersection, both for new quads and for new struts
  // that are the diagonal of an existing quad.
  auto new_halfedge = [&](int a, int b) {
    for (const auto& F : ch.new_faces)
      for (int k = 0; k < F.n; ++k)
        if (F.v[k] == a && F.v[(k + 1) % F.n] == b) return true;
    return false;
  };
  auto strut_after = [&](int a, int b) {
    if (new_halfedge(a, b) || new_halfedge(b, a)) return true;
    const int f1 = m.face_of(a, b), f2 = m.face_of(b, a);
    return (f1 >= 0 && !contains(ch.removed_faces, f1)) || (f2 >= 0 && !contains(ch.removed_faces, f2));
  };
  auto split_diagonal = [&](const std::array<int, 4>& v, auto&& position) {
    const int d = quad_split(position(v[0]), position(v[1]), position(v[2]), position(v[3]));
    return std::make_pair(v[d], v[d + 2]);
  };
  std::vector<std::pair<int, int>> diagonals;
  for (const auto& F : ch.new_faces) {
    if (F.n != 4) continue;
    const auto [a, c] = split_diagonal(F.v, pos);
    if (strut_after(a, c)) return true;
    // Two quads split along the same diagonal meet along it.
    for (const auto& [x, y] : diagonals)
      if ((x == a && y == c) || (x == c && y == a)) return true;
    diagonals.emplace_back(a, c);
    if (a < 0 || c < 0) continue;
    for (int f : m.nodes[a].faces) {
      if (m.faces[f].n != 4 || contains(ch.removed_faces, f)) continue;
      const auto [x, y] = split_diagonal(m.faces[f].v, pos);
      if ((x == a && y == c) || (x == c && y == a)) return true;
    }
  }
  for (const auto& F : ch.new_faces)
    for (int k = 0; k < F.n; ++k) {
      const int a = F.v[k], b = F.v[(k + 1) % F.n];
      if (a < 0 || b < 0 || a > b || !new_halfedge(b, a)) continue;  // new struts between old nodes
      for (int f : m.nodes[a].faces) {
        if (m.faces[f].n != 4 || contains(ch.removed_faces, f)) continue;
        const auto [x, y] = split_diagonal(m.faces[f].v, pos);
        if ((x == a && y == b) || (x == b && y == a)) return true;
      }
    }
  std::vector<int> near;
  m.faces_near(lo, hi, &near);
  std::vector<Tri> old;
  for (int f : near) {
    if (!m.faces[f].alive || contains(ch.removed_faces, f)) continue;
    const ZFace& F = m.faces[f];
    Vec3 p[4];
    for (int k = 0; k < F.n; ++k) p[k] = m.nodes[F.v[k]].p;
    old.clear();
    face_triangles(F.v.data(), p, F.n, &old);
    for (const Tri& t : old)
      for (const Tri& s : fresh)
        if (triangles_meet(s, t)) return true;
  }
  return false;
}

bool Operator::build_region(const ZomeMesh& m) {
  region_faces_.clear();
  switch (kind_) {
    case OpKind::InsNode:
    case OpKind::AddDiag:
      if (!m.faces[a_].alive || m.faces[a_].n != 4) return false;
      region_faces_.push_back(a_);
      break;
    case OpKind::SplitStrut:
    case OpKind::RemDiag:
    case OpKind::FlipDiag: {
      const int f1 = m.face_of(a_, b_), f2 = m.face_of(b_, a_);
      if (f1 < 0 || f2 < 0 || f1 == f2) return false;
      if (kind_ != OpKind::SplitStrut && (m.faces[f1].n != 3 || m.faces[f2].n != 3)) return false;
      region_faces_ = {f1, f2};
      break;
    }
    case OpKind::MovNode:
    case OpKind::RemNode:
      if (!m.nodes[a_].alive) return false;
      region_faces_ = m.nodes[a_].faces;
      break;
  }
  if (!region_link(m, region_faces_, &link_, &interior_)) return false;
  const bool node_op = kind_ == OpKind::MovNode || kind_ == OpKind::RemNode;
  if (node_op ? (interior_.size() != 1 || interior_[0] != a_) : !interior_.empty()) return false;
  tag_nodes_ = link_;
  tag_nodes_.insert(tag_nodes_.end(), interior_.begin(), interior_.end());
  return true;
}

bool Operator::rand_entity(const ZomeMesh& m, Rng& rng) {
  const bool node_op = kind_ == OpKind::MovNode || kind_ == OpKind::RemNode;
  for (int tries = 0; tries < 64; ++tries) {
    if (node_op) {
      const int n = uniform(rng, int(m.nodes.size()));
      if (!m.nodes[n].alive) continue;
      return set_entity(m, n);
    }
    const int f = uniform(rng, int(m.faces.size()));
    if (!m.faces[f].alive) continue;
    if (kind_ == OpKind::InsNode || kind_ == OpKind::AddDiag) return set_entity(m, f);
    const ZFace& F = m.faces[f];
    const int k = uniform(rng, F.n);
    return set_entity(m, F.v[k], F.v[(k + 1) % F.n]);
  }
  return false;
}

bool Operator::set_entity(const ZomeMesh& m, int a, int b) {
  a_ = a;
  b_ = b;
  change_.clear();
  return build_region(m);
}

bool Operator::tag_region(TagSet& tags, int owner) { return tags.tag(tag_nodes_, owner); }
void Operator::untag_region(TagSet& tags, int owner) { tags.untag(tag_nodes_, owner); }

bool Operator::random_link_position(const ZomeMesh& m, Rng& rng, ZVec* out) const {
  const int k = int(link_.size());
  const int i = uniform(rng, k);
  const ZVec& prev = m.nodes[link_[(i + k - 1) % k]].z;
  const ZVec& cur = m.nodes[link_[i]].z;
  const ZVec& next = m.nodes[link_[(i + 1) % k]].z;
  if (rng() & 1) {  // SPLITVECTOR on the link edge cur -> next
    const auto splits = sys().split_vector(vec_between(cur, next));
    if (splits.empty()) return false;
    *out = cur + sys().vector(splits[uniform(rng, int(splits.size()))].first).vector;
    return true;
  }
  // CHANGEDIRECTIONS on the link edges prev -> cur -> next
  const int va = vec_between(prev, cur), vb = vec_between(cur, next);
  const auto cls = sys().change_directions_class(va, vb);
  if (cls.size() < 2) return false;
  *out = prev + sys().vector(cls[uniform(rng, int(cls.size()))].first).vector;
  return *out != cur;
}

bool Operator::fan_fill(const ZomeMesh& m, const ZVec& c, int required_a, int required_b) {
  const int k = int(link_.size());
  std::vector<int> vid(k, -1);
  auto removed = [&](int f) { return contains(region_faces_, f); };
  for (int i = 0; i < k; ++i) {
    const int l = link_[i];
    const int v = vec_between(c, m.nodes[l].z);
    if (v < 0) continue;
    const int slot_at_l = zome::ZomeSystem::opposite(v / 3);
    bool free = true;
    for (int y : m.neighbors(l)) {
      if (contains(interior_, y) || (removed(m.face_of(l, y)) && removed(m.face_of(y, l)))) continue;
      if (vec_between(m.nodes[l].z, m.nodes[y].z) / 3 == slot_at_l) free = false;
    }
    if (free) vid[i] = v;
  }
  // A slot at c reaching two link nodes: keep the shorter strut.
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      if (i != j && vid[i] >= 0 && vid[j] >= 0 && vid[i] / 3 == vid[j] / 3 &&
          (vid[i] % 3 > vid[j] % 3 || (vid[i] % 3 == vid[j] % 3 && i > j)))
        vid[i] = -1;
  std::vector<int> conn;
  for (int i = 0; i < k; ++i)
    if (vid[i] >= 0) conn.push_back(i);
    else if (link_[i] == required_a || link_[i] == required_b) return false;
  if (conn.size() < 3) return false;
  change_.clear();
  change_.removed_faces = region_faces_;
  change_.link = link_;
  change_.new_nodes.push_back(c);
  for (std::size_t q = 0; q < conn.size(); ++q) {
    const int i = conn[q], j = conn[(q + 1) % conn.size()];
    const int span = (j - i + k) % k;
    if (span < 1 || span > 2) return false;
    Change::Face F;
    F.v[0] = -1;
    for (int s = 0; s <= span; ++s) F.v[1 + s] = link_[(i + s) % k];
    F.n = span + 2;
    change_.new_faces.push_back(F);
  }
  return true;
}

namespace {

/// REMNODE's re-tiling of a link of k nodes by triangles and quads whose other sides are new
/// struts between link nodes (a sub-polygon of 3 or 4 nodes is one face). The face on the side link[j] -> link[i] of the sub-polygon
/// link[i..j] is a triangle (i, m, j) or a quad (i, m1, m2, j), which leaves sub-polygons that
/// are again intervals of the link; the choices are tried in random order and an interval that
/// has no tiling is remembered, so the search is polynomial in k (a plain backtracking over
/// diagonals is exponential on long links).
class LinkTiling {
 public:
  LinkTiling(const ZomeMesh& m, const std::vector<int>& link, Rng& rng)
      : m_(m), link_(link), k_(int(link.size())), rng_(rng), ok_(std::size_t(k_ * k_), -1),
        failed_(std::size_t(k_ * k_), 0) {}

  bool fill(std::vector<Change::Face>* out) { return interval(0, k_ - 1, out); }

 private:
  /// link[i] - link[j] can be a new strut (adjacent link nodes are joined by the link already).
  bool side(int i, int j) {
    if (j == i + 1) return true;
    signed char& c = ok_[std::size_t(i * k_ + j)];
    if (c < 0) {
      const int a = link_[i], b = link_[j];
      c = vec_between(m_.nodes[a].z, m_.nodes[b].z) >= 0 && m_.face_of(a, b) < 0 && m_.face_of(b, a) < 0;
    }
    return c != 0;
  }
  bool interval(int i, int j, std::vector<Change::Face>* out) {
    if (j - i < 2) return true;
    if (j - i <= 3) {  // a triangle or quad is one face
      Change::Face F;
      for (int q = i; q <= j; ++q) F.v[q - i] = link_[q];
      F.n = j - i + 1;
      out->push_back(F);
      return true;
    }
    if (failed_[std::size_t(i * k_ + j)]) return false;
    std::vector<std::array<int, 2>> splits;  // (m1, m2): triangle if m1 == m2
    for (int m1 = i + 1; m1 < j; ++m1)
      for (int m2 = m1; m2 < j; ++m2)
        if (side(i, m1) && side(m2, j) && (m1 == m2 || side(m1, m2))) splits.push_back({m1, m2});
    std::shuffle(splits.begin(), splits.end(), rng_);
    const std::size_t mark = out->size();
    for (const auto& [m1, m2] : splits) {
      Change::Face F;
      if (m1 == m2) {
        F.v = {link_[i], link_[m1], link_[j], -1};
        F.n = 3;
      } else {
        F.v = {link_[i], link_[m1], link_[m2], link_[j]};
        F.n = 4;
      }
      out->push_back(F);
      if (interval(i, m1, out) && interval(m1, m2, out) && interval(m2, j, out)) return true;
      out->resize(mark);
    }
    failed_[std::size_t(i * k_ + j)] = 1;
    return false;
  }

  const ZomeMesh& m_;
  const std::vector<int>& link_;
  int k_;
  Rng& rng_;
  std::vector<signed char> ok_;
  std::vector<char> failed_;
};

}  // namespace

bool Operator::valid(const ZomeMesh& m, Rng& rng) {
  change_.clear();
  switch (kind_) {
    case OpKind::InsNode: {
      ZVec c;
      if (!random_link_position(m, rng, &c) || !fan_fill(m, c, -1, -1)) return false;
      break;
    }
    case OpKind::AddDiag: {
      const ZFace& F = m.faces[a_];
      const int d = int(rng() & 1);
      const int v0 = F.v[d], v1 = F.v[d + 1], v2 = F.v[(d + 2) % 4], v3 = F.v[(d + 3) % 4];
      // MERGEVECTORS of the two sides v0 -> v1 -> v2.
      const int s0 = vec_between(m.nodes[v0].z, m.nodes[v1].z), s1 = vec_between(m.nodes[v1].z, m.nodes[v2].z);
      if (sys().merge_vectors(s0, s1) < 0) return false;
      change_.removed_faces = {a_};
      change_.new_faces = {{{v0, v1, v2, -1}, 3}, {{v2, v3, v0, -1}, 3}};
      break;
    }
    case OpKind::SplitStrut: {
      const auto splits = sys().split_vector(vec_between(m.nodes[a_].z, m.nodes[b_].z));
      if (splits.empty()) return false;
      const ZVec c = m.nodes[a_].z + sys().vector(splits[uniform(rng, int(splits.size()))].first).vector;
      if (!fan_fill(m, c, a_, b_)) return false;
      break;
    }
    case OpKind::RemDiag:
    case OpKind::FlipDiag: {
      // Triangles (a, b, x) and (b, a, y); the link is a -> y -> b -> x.
      const ZFace& F1 = m.faces[region_faces_[0]];
      const ZFace& F2 = m.faces[region_faces_[1]];
      const int x = F1.v[(m.corner(region_faces_[0], b_) + 1) % 3];
      const int y = F2.v[(m.corner(region_faces_[1], a_) + 1) % 3];
      change_.removed_faces = region_faces_;
      if (kind_ == OpKind::RemDiag) {
        change_.new_faces = {{{a_, y, b_, x}, 4}};
      } else {
        change_.new_faces = {{{a_, y, x, -1}, 3}, {{y, b_, x, -1}, 3}};
      }
      break;
    }
    case OpKind::MovNode: {
      ZVec c;
      const std::vector<int> nb = m.neighbors(a_);
      if (uniform(rng, 3) == 0 && nb.size() >= 2) {  // CHANGEDIRECTIONS on two struts of n
        const int i = uniform(rng, int(nb.size()));
        int j = uniform(rng, int(nb.size()) - 1);
        if (j >= i) ++j;
        const ZVec& n = m.nodes[a_].z;
        const auto cls = sys().change_directions_class(vec_between(m.nodes[nb[i]].z, n),
                                                       vec_between(n, m.nodes[nb[j]].z));
        if (cls.size() < 2) return false;
        c = m.nodes[nb[i]].z + sys().vector(cls[uniform(rng, int(cls.size()))].first).vector;
      } else if (!random_link_position(m, rng, &c)) {
        return false;
      }
      if (c == m.nodes[a_].z || !fan_fill(m, c, -1, -1)) return false;
      change_.removed_nodes = {a_};
      break;
    }
    case OpKind::RemNode:
      change_.removed_faces = region_faces_;
      change_.removed_nodes = {a_};
      if (!LinkTiling(m, link_, rng).fill(&change_.new_faces)) return false;
      break;
  }
  change_.link = link_;
  return valid_change(m, change_);
}

double Operator::simulate(const ZomeMesh& m, const Energy& energy, const EnergySums& current) {
  delta_ = energy.delta(m, change_);
  return energy.value(current + delta_) - energy.value(current);
}

void Operator::commit(ZomeMesh& m, EnergySums& sums) {
  m.apply(change_);
  sums += delta_;
}

}  // namespace facet::zome_approx
