// The Zometool system (Section 8.1): slots, Zome vectors, the group Ih and the atomic tables
// (Section 9.5); the planes and the panel set P (Section 10.2) are in panels.cpp. Everything is
// derived from the slot coordinates with exact arithmetic; no count is hard-coded.
#include "facet/zome/system.h"

#include "system_internal.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace facet::zome {
namespace {

ZNumber half(std::int64_t a, std::int64_t b) { return ZNumber(a, b); }

// The numbers of the slot coordinates, as (a phi + b)/2.
const ZNumber kZero = half(0, 0);
const ZNumber kOne = half(0, 2);        // 1
const ZNumber kHalf = half(0, 1);       // 1/2
const ZNumber kHalfPhi = half(1, 0);    // phi/2
const ZNumber kHalfInvPhi = half(1, -1);  // 1/(2 phi) = (phi - 1)/2

std::vector<ZVec> cyclic_signed(const ZNumber& x, const ZNumber& y, const ZNumber& z) {
  std::vector<ZVec> out;
  for (int sx : {1, -1})
    for (int sy : {1, -1})
      for (int sz : {1, -1}) {
        if ((x.is_zero() && sx < 0) || (y.is_zero() && sy < 0) || (z.is_zero() && sz < 0)) continue;
        const ZNumber a = x * sx, b = y * sy, c = z * sz;
        out.emplace_back(a, b, c);
        out.emplace_back(b, c, a);
        out.emplace_back(c, a, b);
      }
  return out;
}

/// first nonzero coordinate positive
bool positive(const ZVec& v) {
  for (int i = 0; i < 3; ++i) {
    const int s = v[i].sign();
    if (s != 0) return s > 0;
  }
  return false;
}

bool to_zvec(const GVec& g, ZVec* out) {
  ZNumber c[3];
  for (int i = 0; i < 3; ++i)
    if (!ZNumber::from_golden(g[i], &c[i])) return false;
  *out = ZVec(c[0], c[1], c[2]);
  return true;
}

GVec apply_matrix(const std::array<Golden, 9>& m, const GVec& v) {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}

using Key6 = std::array<std::int64_t, 6>;

}  // namespace

const char* colour_name(Colour c) {
  switch (c) {
    case Colour::Blue: return "blue";
    case Colour::Yellow: return "yellow";
    case Colour::Red: return "red";
  }
  return "?";
}

bool parse_colour(const std::string& s, Colour* out) {
  if (s == "blue" || s == "b" || s == "B") *out = Colour::Blue;
  else if (s == "yellow" || s == "y" || s == "Y") *out = Colour::Yellow;
  else if (s == "red" || s == "r" || s == "R") *out = Colour::Red;
  else return false;
  return true;
}

std::string part_code(Colour c, int length) {
  static const char* letters = "BYR";
  return std::string(1, letters[int(c)]) + std::to_string(length + 1);
}

std::string part_name(Colour c, int length) {
  static const char* lengths[3] = {"short", "medium", "long"};
  return std::string(colour_name(c)) + " " + lengths[length];
}

// ---------------------------------------------------------------------------------------------

namespace {

/// The 62 slots (Section 8.1): blue, yellow, red, each in descending lexicographic order of
/// its positive representatives, both senses in turn (opposite(s) = s ^ 1).
std::vector<Slot> build_slots() {
  std::vector<Slot> slots_;
  std::vector<ZVec> blue = cyclic_signed(kOne, kZero, kZero);
  {
    auto more = cyclic_signed(kHalf, kHalfPhi, kHalfInvPhi);
    blue.insert(blue.end(), more.begin(), more.end());
  }
  std::vector<ZVec> yellow = cyclic_signed(kHalf, kHalf, kHalf);
  // (+-1,+-1,+-1)/2 appear three times each in the cyclic expansion: deduplicate below.
  {
    auto more = cyclic_signed(kZero, kHalfInvPhi, kHalfPhi);
    yellow.insert(yellow.end(), more.begin(), more.end());
  }
  std::vector<ZVec> red = cyclic_signed(kZero, kHalfPhi, kHalf);
  auto dedupe = [](std::vector<ZVec>& v) {
    std::sort(v.begin(), v.end(), [](const ZVec& a, const ZVec& b) { return a.lex_less(b); });
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  dedupe(blue);
  dedupe(yellow);
  dedupe(red);
  // The two (1,0,0)-style cyclic sets also produced (1,0,0),(0,1,0),(0,0,1) only once each.
  const std::pair<Colour, std::vector<ZVec>*> colours[3] = {
      {Colour::Blue, &blue}, {Colour::Yellow, &yellow}, {Colour::Red, &red}};
  for (const auto& [colour, list] : colours) {
    std::vector<ZVec> pos;
    for (const ZVec& v : *list)
      if (positive(v)) pos.push_back(v);
    // Descending lexicographic order on the doubles, so (1,0,0) is slot 0.
    std::sort(pos.begin(), pos.end(), [](const ZVec& a, const ZVec& b) {
      return b.to_double() < a.to_double();
    });
    for (const ZVec& v : pos) {
      for (int sense = 0; sense < 2; ++sense) {
        Slot s;
        s.index = int(slots_.size());
        s.colour = colour;
        s.opposite = s.index ^ 1;
        s.unit = sense == 0 ? v : -v;
        const auto d = s.unit.to_double();
        const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        s.direction = {d[0] / n, d[1] / n, d[2] / n};
        slots_.push_back(s);
      }
    }
  }
  if (slots_.size() != std::size_t(kSlotCount))
    throw std::logic_error("zome: slot construction gave " + std::to_string(slots_.size()));

  return slots_;
}

/// The 186 Zome vectors (slot x length) and the lookup table of their 6 integers.
void build_vectors(const std::vector<Slot>& slots_, std::vector<ZomeVector>& vectors_, std::vector<std::int16_t>& lookup_) {
  using V = ZomeSystem;
  static const double kColourScale[3] = {1.0, std::sqrt(3.0) / 2, std::sqrt(2 + kPhi) / 2};
  static const char kSymbol[3] = {'b', 'y', 'r'};
  for (const Slot& s : slots_) {
    ZVec v = s.unit;
    for (int l = 0; l < kLengthCount; ++l) {
      ZomeVector z;
      z.id = V::vector_id(s.index, l);
      z.slot = s.index;
      z.length = l;
      z.colour = s.colour;
      z.vector = v;
      z.length2 = v.norm2();
      z.norm = kColourScale[int(s.colour)] * std::pow(kPhi, l);
      z.symbol = std::string(1, kSymbol[int(s.colour)]) + std::to_string(l);
      z.name = part_name(s.colour, l);
      z.part_code = part_code(s.colour, l);
      vectors_.push_back(z);
      v = v.times_phi();
    }
  }
  lookup_.assign(531441, -1);  // 9^6
  for (const ZomeVector& z : vectors_) {
    std::size_t idx = 0;
    for (std::int64_t x : z.vector.integers()) {
      if (x < -4 || x > 4) throw std::logic_error("zome: vector coefficient outside [-4, 4]");
      idx = idx * 9 + std::size_t(x + 4);
    }
    lookup_[idx] = std::int16_t(z.id);
  }

}

/// Ih (Section 8.1): matrices whose columns are mutually orthogonal blue unit vectors (images
/// of the three axis slots) that map the slot set onto itself; rotations first, identity first.
std::vector<SymmetryElement> build_symmetry(const std::vector<Slot>& slots_, const ZomeSystem& sys) {
  std::vector<SymmetryElement> symmetry_;
  auto find = [&](const ZVec& v) { return sys.find(v); };

    std::vector<ZVec> units;
    for (const Slot& s : slots_)
      if (s.colour == Colour::Blue) units.push_back(s.unit);
    std::vector<SymmetryElement> rot, refl;
    for (const ZVec& c0 : units)
      for (const ZVec& c1 : units) {
        if (!c0.dot(c1).is_zero()) continue;
        ZVec c2;
        if (!to_zvec(c0.cross(c1), &c2)) continue;
        for (int sign : {1, -1}) {
          const ZVec c = c2 * sign;
          SymmetryElement e;
          for (int r = 0; r < 3; ++r) {
            e.matrix[3 * r + 0] = c0[r].to_golden();
            e.matrix[3 * r + 1] = c1[r].to_golden();
            e.matrix[3 * r + 2] = c[r].to_golden();
          }
          bool ok = true;
          for (const Slot& s : slots_) {
            ZVec img;
            if (!to_zvec(apply_matrix(e.matrix, s.unit.to_golden()), &img)) {
              ok = false;
              break;
            }
            const int id = find(img);
            if (id < 0 || id % 3 != 0) {
              ok = false;
              break;
            }
            e.slot_map[s.index] = std::uint8_t(id / 3);
          }
          if (!ok) continue;
          e.determinant = sign;  // det = c0 . (c0 x c1) * sign = sign (c0, c1 orthonormal)
          (sign > 0 ? rot : refl).push_back(e);
        }
      }
    // identity first
    auto is_identity = [](const SymmetryElement& e) {
      for (int i = 0; i < kSlotCount; ++i)
        if (e.slot_map[i] != i) return false;
      return true;
    };
    std::stable_partition(rot.begin(), rot.end(), is_identity);
    symmetry_ = rot;
    symmetry_.insert(symmetry_.end(), refl.begin(), refl.end());
  return symmetry_;
}

}  // namespace


ZomeSystem::ZomeSystem() {
  const auto t0 = std::chrono::steady_clock::now();
  slots_ = build_slots();
  build_vectors(slots_, vectors_, lookup_);
  symmetry_ = build_symmetry(slots_, *this);
  build_planes(slots_, symmetry_, planes_, plane_of_);
  build_seconds_ = seconds_since(t0);
}

int ZomeSystem::nearest_slot(const std::array<double, 3>& d, int colour_mask) const {
  int best = -1;
  double best_dot = -2;
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(n > 0)) return -1;
  for (const Slot& s : slots_) {
    if (!(colour_mask & (1 << int(s.colour)))) continue;
    const double c = (s.direction[0] * d[0] + s.direction[1] * d[1] + s.direction[2] * d[2]) / n;
    if (c > best_dot) best_dot = c, best = s.index;
  }
  return best;
}

int ZomeSystem::find(const ZVec& v) const {
  std::size_t idx = 0;
  for (int i = 0; i < 3; ++i) {
    const std::int64_t a = v[i].a(), b = v[i].b();
    if (a < -4 || a > 4 || b < -4 || b > 4) return -1;
    idx = idx * 81 + std::size_t(a + 4) * 9 + std::size_t(b + 4);
  }
  return lookup_[idx];
}

int ZomeSystem::planes_of_type(int t) const {
  int n = 0;
  for (const ZomePlane& p : planes_) n += p.type == t;
  return n;
}

// ---------------------------------------------------------------------------------------------
// Section 9.5 tables

struct ZomeSystem::Tables {
  std::vector<std::vector<VectorPair>> split;  // per vector
  std::vector<std::int16_t> merge;             // per ordered pair
  std::vector<int> change_class;               // per ordered pair, -1 if parallel
  std::vector<std::vector<VectorPair>> classes;
  Counts counts;
  double seconds = 0;
};

const ZomeSystem::Tables& ZomeSystem::table_data() const {
  static Tables data;
  static std::once_flag once;
  std::call_once(once, [this] {
    const auto t0 = std::chrono::steady_clock::now();
    Tables& T = data;
    Counts& C = T.counts;
    constexpr int N = kZomeVectorCount;
    T.split.assign(N, {});
    for (int v = 0; v < N; ++v)
      for (int a = 0; a < N; ++a) {
        const int b = find(vectors_[v].vector - vectors_[a].vector);
        if (b < 0) continue;
        T.split[v].push_back({std::uint8_t(a), std::uint8_t(b)});
        ++C.split_vectors;
        C.split_vectors_per_length[v % 3] += 1;
        if (!parallel(a, v)) ++C.split_vectors_non_collinear;
      }
    T.merge.assign(N * N, -1);
    T.change_class.assign(N * N, -1);
    std::unordered_map<ZVec, int, ZVecHash> class_of;
    for (int a = 0; a < N; ++a)
      for (int b = 0; b < N; ++b) {
        const ZVec s = vectors_[a].vector + vectors_[b].vector;
        if (s.is_zero()) continue;
        const int m = find(s);
        if (m >= 0) {
          T.merge[a * N + b] = std::int16_t(m);
          ++C.merge_vectors;
        }
        auto [it, fresh] = class_of.emplace(s, int(T.classes.size()));
        if (fresh) T.classes.emplace_back();
        T.classes[it->second].push_back({std::uint8_t(a), std::uint8_t(b)});
        T.change_class[a * N + b] = it->second;
      }
    for (const auto& cls : T.classes) {
      std::size_t non_collinear = 0;
      for (const VectorPair& p : cls) {
        const std::size_t others = cls.size() - 1;
        C.change_directions_all_keys += others;
        if (p.first != p.second) C.change_directions += others;
        if (!parallel(p.first, p.second)) ++non_collinear;
      }
      if (non_collinear > 0) C.change_directions_non_collinear += non_collinear * (non_collinear - 1);
    }
    T.seconds = seconds_since(t0);
  });
  return data;
}

std::span<const VectorPair> ZomeSystem::split_vector(int v) const { return table_data().split[v]; }
int ZomeSystem::merge_vectors(int a, int b) const {
  return table_data().merge[a * kZomeVectorCount + b];
}
std::span<const VectorPair> ZomeSystem::change_directions_class(int a, int b) const {
  const Tables& T = table_data();
  const int c = T.change_class[a * kZomeVectorCount + b];
  if (c < 0) return {};
  return T.classes[c];
}

const ZomeSystem::Counts& ZomeSystem::counts() const {
  static Counts c;
  static std::once_flag once;
  std::call_once(once, [this] {
    const auto t0 = std::chrono::steady_clock::now();
    const Panels& P = panel_data();
    const Tables& T = table_data();
    c = P.counts;
    const Counts& t = T.counts;
    c.split_vectors = t.split_vectors;
    c.merge_vectors = t.merge_vectors;
    c.change_directions = t.change_directions;
    c.split_vectors_non_collinear = t.split_vectors_non_collinear;
    c.change_directions_all_keys = t.change_directions_all_keys;
    c.change_directions_non_collinear = t.change_directions_non_collinear;
    c.split_vectors_per_length = t.split_vectors_per_length;
    for (const Slot& s : slots_) {
      if (s.colour == Colour::Blue) ++c.slots_blue;
      if (s.colour == Colour::Yellow) ++c.slots_yellow;
      if (s.colour == Colour::Red) ++c.slots_red;
    }
    c.zome_vectors = int(vectors_.size());
    c.planes = int(planes_.size());
    for (const ZomePlane& p : planes_) {
      c.plane_types[p.type] += 1;
      c.plane_type_slots[p.type] = int(p.slots.size());
    }
    c.symmetry_elements = int(symmetry_.size());
    for (const SymmetryElement& e : symmetry_) c.rotations += e.determinant > 0;
    c.triangles = P.triangles;
    c.quads = P.quads;
    c.panels_seconds = P.seconds;
    c.tables_seconds = T.seconds;
    c.system_seconds = build_seconds_;
    (void)t0;
  });
  return c;
}

const ZomeSystem& zome_system() {
  static const ZomeSystem sys;
  return sys;
}

// ---------------------------------------------------------------------------------------------
// NodeOrientation

std::array<double, 3> NodeOrientation::apply(const std::array<double, 3>& v) const {
  const auto& R = rotation;
  return {R[0] * v[0] + R[1] * v[1] + R[2] * v[2], R[3] * v[0] + R[4] * v[1] + R[5] * v[2],
          R[6] * v[0] + R[7] * v[1] + R[8] * v[2]};
}

std::array<double, 3> NodeOrientation::apply_inverse(const std::array<double, 3>& v) const {
  const auto& R = rotation;
  return {R[0] * v[0] + R[3] * v[1] + R[6] * v[2], R[1] * v[0] + R[4] * v[1] + R[7] * v[2],
          R[2] * v[0] + R[5] * v[1] + R[8] * v[2]};
}

NodeOrientation NodeOrientation::align_plane(int plane, const std::array<double, 3>& normal,
                                             double angle) {
  const ZomeSystem& sys = zome_system();
  if (plane < 0 || plane >= int(sys.planes().size()))
    throw std::out_of_range("zome: plane index out of range");
  auto n0 = to_double(sys.planes()[plane].normal);
  auto normalize = [](std::array<double, 3> v) {
    const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(l > 0)) throw std::invalid_argument("zome: zero normal");
    return std::array<double, 3>{v[0] / l, v[1] / l, v[2] / l};
  };
  const auto a = normalize(n0), b = normalize(normal);
  // Rodrigues: rotation taking a to b, then rotation by `angle` about b.
  auto rodrigues = [](const std::array<double, 3>& k, double c, double s) {
    std::array<double, 9> R{};
    const double t = 1 - c;
    R[0] = c + k[0] * k[0] * t;
    R[1] = k[0] * k[1] * t - k[2] * s;
    R[2] = k[0] * k[2] * t + k[1] * s;
    R[3] = k[1] * k[0] * t + k[2] * s;
    R[4] = c + k[1] * k[1] * t;
    R[5] = k[1] * k[2] * t - k[0] * s;
    R[6] = k[2] * k[0] * t - k[1] * s;
    R[7] = k[2] * k[1] * t + k[0] * s;
    R[8] = c + k[2] * k[2] * t;
    return R;
  };
  std::array<double, 3> axis{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                             a[0] * b[1] - a[1] * b[0]};
  const double s = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  const double c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  std::array<double, 9> R1;
  if (s < 1e-15) {
    if (c > 0) {
      R1 = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    } else {  // 180 degrees about any axis orthogonal to a
      std::array<double, 3> t = std::abs(a[0]) < 0.9 ? std::array<double, 3>{1, 0, 0}
                                                     : std::array<double, 3>{0, 1, 0};
      std::array<double, 3> k{a[1] * t[2] - a[2] * t[1], a[2] * t[0] - a[0] * t[2],
                              a[0] * t[1] - a[1] * t[0]};
      R1 = rodrigues(normalize(k), -1, 0);
    }
  } else {
    R1 = rodrigues({axis[0] / s, axis[1] / s, axis[2] / s}, c, s);
  }
  const auto R2 = rodrigues(b, std::cos(angle), std::sin(angle));
  NodeOrientation o;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double x = 0;
      for (int k = 0; k < 3; ++k) x += R2[3 * i + k] * R1[3 * k + j];
      o.rotation[3 * i + j] = x;
    }
  return o;
}

}  // namespace facet::zome

