#pragma once
// Zometool shape approximation of a closed surface (Chapter 9), `facet zome approx`:
// initial approximation by voxelization (Section 9.2) or a given Zome mesh, then the parallel
// simulated annealing of Algorithm 9.1 with the Section 9.4 energy and the seven operators of
// Section 9.5. Topology is preserved by construction; the result is checked afterwards
// (zome::check_model, genus, exact self-intersections, distance to the input).
#include <array>
#include <optional>
#include <string>

#include "facet/core/mesh.h"
#include "facet/core/progress.h"
#include "facet/zome/model.h"
#include "facet/zome_approx/anneal.h"
#include "facet/zome_approx/energy.h"
#include "facet/zome_approx/verify.h"
#include "facet/zome_approx/voxel.h"

namespace facet::zome_approx {

struct ApproxOptions {
  double b1 = 0;   ///< medium blue strut in input units (voxel size); or
  int nodes = 0;   ///< pick b1 so that the initial model has about this many nodes
  /// Start from this valid closed Zome mesh instead of the voxelization (its transform relates
  /// it to the input).
  std::optional<zome::ZomeModel> init;
  EnergyWeights weights;  ///< Section 9.6's but w_d 30 (kClosePreset); n_target 0 = N0
  AnnealOptions anneal;
  /// The "3-step" strategy of Section 9.6 (thin parts; Figure 9.8): three annealing runs, each
  /// from the previous result with N_target = its node count, the budget split evenly, the
  /// orientation weight falling (w_o times `three_step_orientation`) while the outer forbidden
  /// zone tightens (outer F_max times `three_step_outer_fmax`).
  bool three_step = false;
  std::array<double, 3> three_step_orientation{5, 2.5, 1};
  std::array<double, 3> three_step_outer_fmax{1, 3, 10};
  int strut_samples = 5;  ///< distance samples per strut for the report
};

/// The values `--preset` sets: w_d (EnergyWeights::w_distance) and T_min (AnnealOptions::t_min).
struct Preset {
  double w_distance;
  double t_min;
};
/// `--preset close`, the defaults: a distance weight three times Section 9.6's and a T_min where
/// the energy still falls, measured closer to S at the same budget (docs/zome_approx.md).
inline constexpr Preset kClosePreset{30, 1e-3};
/// `--preset dissertation`: Section 9.6's w_d 10 and T_min 1e-5.
inline constexpr Preset kDissertationPreset{10, 1e-5};
static_assert(EnergyWeights{}.w_distance == kClosePreset.w_distance && AnnealOptions{}.t_min == kClosePreset.t_min,
              "the library's defaults are the close preset");

/// One run of the 3-step strategy (ApproxOptions::three_step).
struct StepReport {
  EnergyWeights weights;  ///< as used (n_target set)
  EnergyTerms start, end;
  int nodes = 0;  ///< of the step's best model
  std::uint64_t proposals = 0, accepted = 0;
  double seconds = 0;
  std::string status;
};

struct ApproxResult {
  zome::ZomeModel initial;  ///< the model the annealing started from
  zome::ZomeModel model;    ///< the best model found
  std::optional<Voxelization> voxels;
  double b1 = 0;            ///< in input units
  int input_genus = 0, output_genus = -1, initial_genus = -1;
  AnnealResult anneal;      ///< (anneal.best is left empty; see `model`); with three_step the
                            ///< runs merged, start and end under `weights`
  std::vector<StepReport> steps;  ///< three_step only
  zome::CheckResult check;  ///< check_model of `model`
  Intersections intersections;
  DistanceReport distance_initial, distance_final;
  double seconds_init = 0, seconds_anneal = 0, seconds_verify = 0;
};

/// Genus of a closed model from its Euler characteristic (-1 if not one closed component).
int model_genus(const zome::ZomeModel& model);
/// Connected components of a model's strut graph.
int model_components(const zome::ZomeModel& model);

/// Throws TopologyError if `input` is not a closed, 2-manifold, connected mesh; SolverError if
/// the voxelization at this scale has no manifold boundary of the input's genus (naming the
/// genus found and nearby b1 values that work).
ApproxResult approximate(const PolyMesh& input, const ApproxOptions& options, Progress& progress);

}  // namespace facet::zome_approx
