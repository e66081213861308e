#pragma once
// The approximation energy of Section 9.4, in the Zome frame (b0 = 1):
//   E = w_d E_distance + w_o E_orientation + w_f E_fairing + w_c E_complexity
//   E_distance    = 1/(S b0^2) sum_i |p_i - pi(p_i)|^2 (1 + F(p_i)), samples at nodes, strut
//                   midpoints and face barycentres (S = #nodes + #struts + #faces)
//   F             = forbidden zone: 0 below d_min, quadratic from d_min to F_max at d_max, F_max
//                   beyond; separate inner and outer zones
//   E_orientation = 0.25 E_tangential + 0.75 E_normal
//     E_tangential = 1/#struts sum_s (d^T n_pi(m))^2 / |d|^2
//     E_normal     = 1/(2C) sum_corners (1 - n_pi(b)^T ((c - b) x (a - b)) / (|c - b| |a - b|))^2
//                    for the corner b between a (previous) and c (next) of an outward,
//                    counter-clockwise face. (The printed formula writes the vectors from a;
//                    the corner is b, and this sign makes the outward normal the zero-cost one.)
//   E_fairing     = 1/(N b0^2) sum_p |p - mean of its 1-ring|^2 (uniform Laplacian)
//   E_complexity  = (N - N_target)^2 / N_target
// The energy is kept as sums and counts (EnergySums); an operator's effect is the difference of
// the sums over its support region (delta()), so no evaluation ever touches the whole model
// except full(). Closest points are cached per exact sample position (Section 9.5).
#include <array>
#include <memory>
#include <mutex>
#include <unordered_map>

#include "facet/core/mesh.h"
#include "facet/zome_approx/zome_mesh.h"

namespace facet::zome_approx {

/// Forbidden zone parameters (Section 9.4), distances in b0.
struct ForbiddenZone {
  double d_min = 1.0 / 3.0;
  double d_max = 1.5;
  double f_max = 35;
  double operator()(double d) const;
};

struct EnergyWeights {
  /// w_d (Section 9.4). Section 9.6 uses 10 (kDissertationPreset, approx.h); 30 is measured
  /// closer to S at the same budget (docs/zome_approx.md).
  double w_distance = 30;
  double w_orientation = 100;  ///< w_o
  double w_fairing = 5;        ///< w_f
  double w_complexity = 1;     ///< w_c
  double tangential = 0.25;    ///< share of the tangential part in E_orientation
  double normal = 0.75;        ///< share of the normal part
  ForbiddenZone inner{1.0 / 3.0, 1.5, 35};  ///< inside S
  ForbiddenZone outer{1.0 / 3.0, 2.5, 15};  ///< outside S
  double n_target = 0;  ///< N_target (> 0; the annealer sets N0 when 0)
};

/// The input surface S in the Zome frame with the projection pi (core's SurfaceProjector, CGAL
/// AABB tree), an exact inside test (CGAL Side_of_triangle_mesh) and a thread-safe cache keyed
/// by the exact sample position (sum of k node positions, k).
class SurfaceField {
 public:
  /// `surface_zome`: S already mapped into the Zome frame (world -> zome by the inverse
  /// similarity).
  explicit SurfaceField(const PolyMesh& surface_zome);
  ~SurfaceField();

  struct Sample {
    double distance = 0;  ///< |p - pi(p)| in b0
    bool inside = false;
    Vec3 normal = Vec3::UnitZ();  ///< unit surface normal at pi(p)
  };
  /// Sample at the point sum / k (k = 1 node, 2 strut midpoint, 3 or 4 face barycentre).
  Sample at(const ZVec& sum, int k) const;
  std::size_t cache_size() const;
  std::size_t queries() const { return queries_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  mutable std::size_t queries_ = 0;
};

/// Sums and counts behind the energy.
struct EnergySums {
  double distance = 0;     ///< sum |p - pi(p)|^2 (1 + F)
  double tangential = 0;   ///< sum over struts
  double normal = 0;       ///< sum over corners
  double fairing = 0;      ///< sum over nodes
  long samples = 0, struts = 0, corners = 0, nodes = 0;
  EnergySums& operator+=(const EnergySums& o);
  EnergySums operator+(const EnergySums& o) const {
    EnergySums r = *this;
    return r += o;
  }
};

/// The four terms (unweighted) and the weighted total.
struct EnergyTerms {
  double distance = 0, orientation = 0, tangential = 0, normal = 0, fairing = 0, complexity = 0;
  double total = 0;
};

class Energy {
 public:
  Energy(const SurfaceField& field, const EnergyWeights& weights);
  const EnergyWeights& weights() const { return w_; }
  EnergyWeights& weights() { return w_; }

  /// Sums over the whole model.
  EnergySums full(const ZomeMesh& mesh) const;
  EnergyTerms terms(const EnergySums& sums) const;
  double value(const EnergySums& sums) const { return terms(sums).total; }
  /// Change of the sums caused by `change` (support region only; the mesh is not modified).
  EnergySums delta(const ZomeMesh& mesh, const Change& change) const;

  // Single contributions (exposed for tests).
  double distance_sample(const ZVec& sum, int k) const;
  double tangential(const ZVec& a, const ZVec& b) const;
  /// Normal part at corner b (previous a, next c).
  double corner(const ZVec& a, const ZVec& b, const ZVec& c) const;

 private:
  const SurfaceField& field_;
  EnergyWeights w_;
};

}  // namespace facet::zome_approx
