// The planes of the Zometool system (Section 8.1, Fig. 8.2) and the panel set P (Section 10.2):
// the planes spanned by two slots and their six types, and the 29 triangle and 118 quad panel
// types enumerated, identified under Ih and classified, all with exact arithmetic.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <numeric>

#include "facet/zome/system.h"
#include "system_internal.h"

namespace facet::zome {
namespace {

/// The planes spanned by two slots (Section 8.1, Fig. 8.2): plane_of_ for every slot pair and
/// each plane's normal (exact, any length).
std::vector<GVec> plane_normals(const std::vector<Slot>& slots_, std::vector<int>& plane_of_) {
  plane_of_.assign(kSlotCount * kSlotCount, -1);
    std::vector<GVec> normals;
    for (int i = 0; i < kSlotCount; ++i)
      for (int j = i + 1; j < kSlotCount; ++j) {
        if (j == (i ^ 1)) continue;
        const GVec n = slots_[i].unit.cross(slots_[j].unit);
        int found = -1;
        for (std::size_t p = 0; p < normals.size(); ++p)
          if (zome::parallel(normals[p], n)) {
            found = int(p);
            break;
          }
        if (found < 0) {
          found = int(normals.size());
          normals.push_back(n);
        }
        plane_of_[i * kSlotCount + j] = plane_of_[j * kSlotCount + i] = found;
      }
    return normals;
}

/// Each plane's slots, its normal slot and type 1-3 (orthogonal to a blue, red, yellow slot).
std::vector<ZomePlane> planes_from_normals(const std::vector<Slot>& slots_, const std::vector<GVec>& normals) {
    std::vector<ZomePlane> planes(normals.size());
    for (std::size_t p = 0; p < normals.size(); ++p) {
      ZomePlane& pl = planes[p];
      pl.normal = normals[p];
      for (const Slot& s : slots_) {
        if (dot(normals[p], s.unit.to_golden()).is_zero()) pl.slots.push_back(s.index);
        if (pl.normal_slot < 0 && zome::parallel(normals[p], s.unit.to_golden()))
          pl.normal_slot = s.index;
      }
      if (pl.normal_slot >= 0) {
        pl.normal = slots_[pl.normal_slot].unit.to_golden();
        const Colour c = slots_[pl.normal_slot].colour;
        pl.type = c == Colour::Blue ? 1 : c == Colour::Red ? 2 : 3;
      }
    }
    return planes;
}

/// Types 4..6 of the planes orthogonal to no slot: their orbits under Ih.
void assign_orbit_types(std::vector<ZomePlane>& planes, const std::vector<Slot>& slots_,
                        const std::vector<SymmetryElement>& symmetry_, const std::vector<int>& plane_of_) {
    // Types 4..6: orbits of Ih among the planes orthogonal to no slot.
    auto image = [&](const ZomePlane& pl, const SymmetryElement& g) {
      const int a = pl.slots[0];
      int b = -1;
      for (int s : pl.slots)
        if (s != a && s != (a ^ 1)) {
          b = s;
          break;
        }
      return plane_of_[g.slot_map[a] * kSlotCount + g.slot_map[b]];
    };
    std::vector<int> orbit(planes.size(), -1);
    std::vector<std::vector<int>> orbits;
    for (std::size_t p = 0; p < planes.size(); ++p) {
      if (planes[p].type != 0 || orbit[p] >= 0) continue;
      std::vector<int> members;
      for (const SymmetryElement& g : symmetry_) {
        const int q = image(planes[p], g);
        if (orbit[q] < 0) {
          orbit[q] = int(orbits.size());
          members.push_back(q);
        }
      }
      orbits.push_back(members);
    }
    // Fig. 8.2 / Section 8.1: types 4 and 6 contain only two strut axes (quads only), type 5
    // three. The two two-axis orbits are told apart by their second axis: yellow -> 4, red -> 6
    // (our convention; the text does not say which is which).
    auto orbit_type = [&](const std::vector<int>& members) {
      const ZomePlane& pl = planes[members[0]];
      if (pl.slots.size() != 4) return 5;
      for (int sl : pl.slots)
        if (slots_[sl].colour == Colour::Red) return 6;
      return 4;
    };
    for (const auto& members : orbits) {
      const int t = orbit_type(members);
      for (int q : members) planes[q].type = t;
    }
}

/// The planes ordered by type, then by slot list; plane_of_ renumbered to match.
void order_planes(std::vector<ZomePlane>& planes, std::vector<ZomePlane>& planes_, std::vector<int>& plane_of_) {
    // Final order: by type, then by slot list.
    std::vector<int> perm(planes.size());
    std::iota(perm.begin(), perm.end(), 0);
    std::sort(perm.begin(), perm.end(), [&](int x, int y) {
      if (planes[x].type != planes[y].type) return planes[x].type < planes[y].type;
      return planes[x].slots < planes[y].slots;
    });
    std::vector<int> inv(planes.size());
    for (std::size_t r = 0; r < perm.size(); ++r) {
      inv[perm[r]] = int(r);
      planes_.push_back(planes[perm[r]]);
      planes_.back().index = int(r);
    }
    for (int& p : plane_of_)
      if (p >= 0) p = inv[p];
}

}  // namespace

void build_planes(const std::vector<Slot>& slots, const std::vector<SymmetryElement>& symmetry,
                  std::vector<ZomePlane>& planes_out, std::vector<int>& plane_of) {
  const std::vector<GVec> normals = plane_normals(slots, plane_of);
  std::vector<ZomePlane> planes = planes_from_normals(slots, normals);
  assign_orbit_types(planes, slots, symmetry, plane_of);
  order_planes(planes, planes_out, plane_of);
}

// ---------------------------------------------------------------------------------------------
// Panels

namespace {

struct PlaneOrder {
  std::array<int, kSlotCount> pos;  // -1 if not in plane
  int m = 0;                        // number of slots in the plane
};

/// Cyclic order of the plane's slots around its normal (exact predicates).
PlaneOrder plane_order(const ZomeSystem& sys, const ZomePlane& pl) {
  PlaneOrder o;
  o.pos.fill(-1);
  const GVec& n = pl.normal;
  const GVec u = sys.slot(pl.slots[0]).unit.to_golden();
  auto side = [&](int s) {  // 0: u, 1: upper half, 2: -u, 3: lower half
    const GVec v = sys.slot(s).unit.to_golden();
    const int sg = dot(n, cross(u, v)).sign();
    if (sg > 0) return 1;
    if (sg < 0) return 3;
    return dot(u, v).sign() > 0 ? 0 : 2;
  };
  std::vector<int> s = pl.slots;
  std::sort(s.begin(), s.end(), [&](int a, int b) {
    const int sa = side(a), sb = side(b);
    if (sa != sb) return sa < sb;
    if (sa == 0 || sa == 2) return false;
    const GVec va = sys.slot(a).unit.to_golden(), vb = sys.slot(b).unit.to_golden();
    return dot(n, cross(va, vb)).sign() > 0;
  });
  o.m = int(s.size());
  for (int i = 0; i < o.m; ++i) o.pos[s[i]] = i;
  return o;
}

/// +1 left turn (ccw about the normal), -1 right, 0 parallel.
inline int turn(const PlaneOrder& o, int slot_a, int slot_b) {
  const int d = ((o.pos[slot_b] - o.pos[slot_a]) % o.m + o.m) % o.m;
  if (d == 0 || 2 * d == o.m) return 0;
  return 2 * d < o.m ? 1 : -1;
}

std::array<std::int64_t, 3> gkey(const Golden& g) {
  return {g.phi_coefficient(), g.integer_coefficient(), g.exponent()};
}


/// Every panel loop (Section 10.2) starting with each Zome vector v1: triangles and strictly
/// convex planar quads, each placed panel once per Panels(v1).
std::vector<std::vector<PanelLoop>> enumerate_loops(const ZomeSystem& sys) {
  const auto planes_ = sys.planes();
  std::vector<std::vector<PanelLoop>> by_vector(kZomeVectorCount);
  std::vector<PlaneOrder> orders;
  std::vector<std::vector<int>> plane_vectors(planes_.size());
  for (const ZomePlane& pl : planes_) {
    orders.push_back(plane_order(sys, pl));
    for (int s : pl.slots)
      for (int l = 0; l < kLengthCount; ++l) plane_vectors[pl.index].push_back(ZomeSystem::vector_id(s, l));
  }
  auto find = [&](const ZVec& v) { return sys.find(v); };
  for (int v1 = 0; v1 < kZomeVectorCount; ++v1) {
    const int s1 = v1 / 3;
    for (int v2 = 0; v2 < kZomeVectorCount; ++v2) {
      const int s2 = v2 / 3;
      if (s2 == s1 || s2 == (s1 ^ 1)) continue;
      const int p = sys.plane_of(s1, s2);
      const PlaneOrder& o = orders[p];
      const int t12 = turn(o, s1, s2);
      const ZVec sum12 = sys.vector(v1).vector + sys.vector(v2).vector;
      // triangle
      {
        const int v3 = find(-sum12);
        if (v3 >= 0) {
          PanelLoop L;
          L.edges = {std::uint8_t(v1), std::uint8_t(v2), std::uint8_t(v3), 0};
          L.sides = 3;
          L.plane = std::uint8_t(p);
          by_vector[v1].push_back(L);
        }
      }
      // convex quads
      for (int v3 : plane_vectors[p]) {
        const int s3 = v3 / 3;
        if (turn(o, s2, s3) != t12) continue;
        const int v4 = find(-(sum12 + sys.vector(v3).vector));
        if (v4 < 0) continue;
        const int s4 = v4 / 3;
        if (turn(o, s3, s4) != t12 || turn(o, s4, s1) != t12) continue;
        PanelLoop L;
        L.edges = {std::uint8_t(v1), std::uint8_t(v2), std::uint8_t(v3), std::uint8_t(v4)};
        L.sides = 4;
        L.plane = std::uint8_t(p);
        by_vector[v1].push_back(L);
      }
    }
  }
  return by_vector;
}

/// Canonical loop keys: up to cyclic rotation; up to rotation and reversal; the image under g.
std::array<int, 4> rotate_min(std::array<int, 4> e, int n) {
  std::array<int, 4> best = e;
  for (int r = 1; r < n; ++r) {
    std::array<int, 4> c{};
    for (int i = 0; i < n; ++i) c[i] = e[(i + r) % n];
    if (c < best) best = c;
  }
  return best;
}
std::array<int, 4> reversed(const std::array<int, 4>& e, int n) {
  std::array<int, 4> r{};
  for (int i = 0; i < n; ++i) r[i] = ZomeSystem::negated(e[n - 1 - i]);
  return r;
}
std::array<int, 4> unoriented(const std::array<int, 4>& e, int n) {
  return std::min(rotate_min(e, n), rotate_min(reversed(e, n), n));
}
std::array<int, 4> apply_g(const SymmetryElement& g, const std::array<int, 4>& e, int n) {
  std::array<int, 4> r{};
  for (int i = 0; i < n; ++i) r[i] = ZomeSystem::vector_id(g.slot_map[e[i] / 3], e[i] % 3);
  return r;
}

/// The alternative identifications of the loops (docs/zome.md): oriented loops, unoriented
/// up to translation, orbits under the 60 rotations and under Ih.
void count_identifications(const std::vector<std::vector<PanelLoop>>& by_vector, std::span<const SymmetryElement> symmetry_,
                           ZomeSystem::Counts& C) {
  for (int n : {3, 4}) {
    std::map<std::array<int, 4>, int> oriented, unor;
    for (const auto& list : by_vector)
      for (const PanelLoop& L : list) {
        if (L.sides != n) continue;
        std::array<int, 4> e{L.edges[0], L.edges[1], L.edges[2], L.edges[3]};
        if (n == 3) e[3] = 0;
        oriented.emplace(rotate_min(e, n), 0);
        unor.emplace(unoriented(e, n), 0);
      }
    // orbits under the rotations (first 60) and under all of Ih
    auto orbits = [&](std::size_t group_size) {
      std::map<std::array<int, 4>, int> seen;
      std::size_t count = 0;
      for (const auto& [key, unused] : unor) {
        if (seen.count(key)) continue;
        ++count;
        for (std::size_t gi = 0; gi < group_size; ++gi)
          seen.emplace(unoriented(apply_g(symmetry_[gi], key, n), n), 0);
      }
      return count;
    };
    const std::size_t rot = orbits(60), ih = orbits(symmetry_.size());
    if (n == 3) {
      C.triangle_loops = oriented.size();
      C.triangles_up_to_translation = unor.size();
      C.triangles_up_to_rotation = rot;
      C.triangles_up_to_ih = ih;
    } else {
      C.quad_loops = oriented.size();
      C.quads_up_to_translation = unor.size();
      C.quads_up_to_rotation = rot;
      C.quads_up_to_ih = ih;
    }
  }
}

using ShapeKey = std::vector<std::int64_t>;

/// A loop's type key (the cyclic sequence of strut types up to shift and reversal) and shape
/// key (side lengths in order plus both diagonals, up to the same symmetries).
void panel_keys(const ZomeSystem& sys, const PanelLoop& L, ShapeKey* type_key, ShapeKey* shape_key) {
  auto type_of = [](int v) { return std::int64_t((v / 3 < 30 ? 0 : v / 3 < 50 ? 1 : 2) * 3 + v % 3); };
  const int n = L.sides;
  std::array<int, 4> e{L.edges[0], L.edges[1], L.edges[2], L.edges[3]};
  type_key->clear();
  shape_key->clear();
  for (int rev = 0; rev < 2; ++rev) {
    const std::array<int, 4> f = rev ? reversed(e, n) : e;
    for (int r = 0; r < n; ++r) {
      std::array<int, 4> g{};
      for (int i = 0; i < n; ++i) g[i] = f[(i + r) % n];
      ShapeKey t;
      for (int i = 0; i < n; ++i) t.push_back(type_of(g[i]));
      ShapeKey k = t;
      if (n == 4) {
        const Golden d02 = (sys.vector(g[0]).vector + sys.vector(g[1]).vector).norm2();
        const Golden d13 = (sys.vector(g[1]).vector + sys.vector(g[2]).vector).norm2();
        for (const Golden& d : {d02, d13})
          for (std::int64_t x : gkey(d)) k.push_back(x);
      }
      if (type_key->empty() || t < *type_key) *type_key = t;
      if (shape_key->empty() || k < *shape_key) *shape_key = k;
    }
  }
}

/// Panel types T01.., Q001.. and congruence classes (Sections 8.1, 10.2) of the loops, and
/// each loop's type and class.
void classify_panels(const ZomeSystem& sys, std::vector<std::vector<PanelLoop>>& by_vector, std::vector<PanelType>& types,
                     std::vector<PanelShape>& shapes, ZomeSystem::Counts& C, int& triangles, int& quads) {
  const auto planes_ = sys.planes();
  auto keys = [&](const PanelLoop& L, ShapeKey* t, ShapeKey* k) { panel_keys(sys, L, t, k); };
  std::map<ShapeKey, std::vector<int>> type_planes[2];
  std::map<ShapeKey, std::size_t> type_count[2];
  std::map<ShapeKey, std::pair<ShapeKey, std::size_t>> shape_info[2];  // shape -> (type, count)
  for (auto& list : by_vector)
    for (PanelLoop& L : list) {
      ShapeKey tk, sk;
      keys(L, &tk, &sk);
      const int n = L.sides - 3;
      auto& pt = type_planes[n][tk];
      const int t = planes_[L.plane].type;
      if (std::find(pt.begin(), pt.end(), t) == pt.end()) pt.push_back(t);
      type_count[n][tk] += 1;
      auto& si = shape_info[n][sk];
      si.first = tk;
      si.second += 1;
    }
  static const char* kSym[9] = {"b0", "b1", "b2", "y0", "y1", "y2", "r0", "r1", "r2"};
  std::map<ShapeKey, int> type_index[2], shape_index[2];
  for (int n = 0; n < 2; ++n) {
    int idx = 0;
    for (auto& [k, pt] : type_planes[n]) {
      PanelType t;
      t.index = int(types.size());
      t.sides = n + 3;
      for (int i = 0; i < t.sides; ++i) t.edges.push_back(kSym[k[i]]);
      std::sort(pt.begin(), pt.end());
      t.plane_types = pt;
      t.placements = type_count[n][k] / std::size_t(t.sides);  // each loop starts at each edge
      char buf[16];
      std::snprintf(buf, sizeof buf, n == 0 ? "T%02d" : "Q%03d", ++idx);
      t.code = buf;
      type_index[n][k] = t.index;
      types.push_back(t);
    }
  }
  for (int n = 0; n < 2; ++n)
    for (auto& [k, info] : shape_info[n]) {
      PanelShape sh;
      sh.index = int(shapes.size());
      sh.type = type_index[n][info.first];
      sh.sides = n + 3;
      sh.edges = types[sh.type].edges;
      if (n == 1) {
        const Golden d02(k[4], k[5], int(k[6])), d13(k[7], k[8], int(k[9]));
        sh.diagonals = {std::sqrt(d02.to_double()), std::sqrt(d13.to_double())};
        std::sort(sh.diagonals.begin(), sh.diagonals.end());
      }
      sh.placements = info.second / std::size_t(sh.sides);
      types[sh.type].shapes.push_back(sh.index);
      shape_index[n][k] = sh.index;
      shapes.push_back(sh);
    }
  for (PanelType& t : types) {
    std::sort(t.shapes.begin(), t.shapes.end(), [&](int x, int y) {
      return shapes[x].diagonals < shapes[y].diagonals;
    });
    for (std::size_t i = 0; i < t.shapes.size(); ++i)
      shapes[t.shapes[i]].code = t.code + (t.shapes.size() > 1 ? std::string(1, char('a' + i)) : "");
  }
  triangles = int(type_planes[0].size());
  quads = int(type_planes[1].size());
  C.triangles_by_edge_lengths = shape_info[0].size();
  C.quads_congruent = shape_info[1].size();
  for (auto& list : by_vector)
    for (PanelLoop& L : list) {
      ShapeKey tk, sk;
      keys(L, &tk, &sk);
      L.type = std::uint16_t(type_index[L.sides - 3][tk]);
      L.congruence = std::uint16_t(shape_index[L.sides - 3][sk]);
    }
}

/// Panels(d, l) statistics.
void panel_statistics(const std::vector<std::vector<PanelLoop>>& by_vector, ZomeSystem::Counts& C) {
  std::size_t mn = SIZE_MAX, mx = 0, total = 0, tri = 0, quad = 0;
  for (const auto& list : by_vector) {
    mn = std::min(mn, list.size());
    mx = std::max(mx, list.size());
    total += list.size();
    for (const PanelLoop& L : list) (L.sides == 3 ? tri : quad) += 1;
  }
  C.panels_min = mn;
  C.panels_max = mx;
  C.panels_mean = double(total) / kZomeVectorCount;
  C.triangles_per_strut = double(tri) / kZomeVectorCount;
  C.quads_per_strut = double(quad) / kZomeVectorCount;
  C.triangles_per_direction = double(tri) / kSlotCount;
  C.quads_per_direction = double(quad) / kSlotCount;
}

}  // namespace

const ZomeSystem::Panels& ZomeSystem::panel_data() const {
  static Panels data;
  static std::once_flag once;
  std::call_once(once, [this] {
    const auto t0 = std::chrono::steady_clock::now();
    Panels& P = data;
    P.by_vector = enumerate_loops(*this);
    count_identifications(P.by_vector, symmetry_, P.counts);
    classify_panels(*this, P.by_vector, P.types, P.shapes, P.counts, P.triangles, P.quads);
    panel_statistics(P.by_vector, P.counts);
    P.seconds = seconds_since(t0);
  });
  return data;
}

std::span<const PanelType> ZomeSystem::panel_types() const { return panel_data().types; }
std::span<const PanelShape> ZomeSystem::panel_shapes() const { return panel_data().shapes; }

std::array<ZVec, 4> ZomeSystem::panel_corners(const PanelLoop& loop, const ZVec& origin) const {
  std::array<ZVec, 4> c{};
  c[0] = origin;
  for (int i = 1; i < loop.sides; ++i) c[i] = c[i - 1] + vectors_[loop.edges[i - 1]].vector;
  return c;
}

int ZomeSystem::panel_type_of(std::span<const int> edges, int* congruence) const {
  const int n = int(edges.size());
  if (n != 3 && n != 4) return -1;
  for (int e : edges)
    if (e < 0 || e >= kZomeVectorCount) return -1;
  for (const PanelLoop& L : panel_data().by_vector[edges[0]]) {
    if (L.sides != n) continue;
    bool same = true;
    for (int i = 0; i < n && same; ++i) same = L.edges[i] == edges[i];
    if (same) {
      if (congruence) *congruence = L.congruence;
      return L.type;
    }
  }
  return -1;
}
int ZomeSystem::triangle_count() const { return panel_data().triangles; }
int ZomeSystem::quad_count() const { return panel_data().quads; }
std::span<const PanelLoop> ZomeSystem::panels(int slot, int length) const {
  return panel_data().by_vector[vector_id(slot, length)];
}

}  // namespace facet::zome
