#pragma once
// Parallel simulated annealing of Algorithm 9.1 (Sections 9.3, 9.5, defaults of Section 9.6).
//
// Each thread repeats: random operator, rand_entity, tag_region, valid, simulate, accept with
// the Metropolis rule (probability exp(-dE / T); Algorithm 9.1 prints the comparison the other
// way round), commit, untag_region; T decreases geometrically (Schedule).
// Reading (rand_entity .. simulate) happens under a shared lock, commit under the exclusive
// lock (the "critical" sections of Section 9.5); tags keep the regions of concurrent operators
// disjoint, so a committed delta is exact. With threads = 1 and a seed, a run is reproducible.
#include <atomic>
#include <cstdint>
#include <vector>

#include "facet/core/progress.h"
#include "facet/zome_approx/energy.h"
#include "facet/zome_approx/operators.h"

namespace facet::zome_approx {

/// Cooling schedule (Algorithm 9.1's T_i).
enum class Schedule {
  /// T = T0 (T_min / T0)^g, g = (share of the budget used) / (1 - quench_fraction), at most 1:
  /// the geometric decrease of Section 9.3 with the rate that reaches T_min when the budget
  /// (time_limit, max_proposals; whichever is used up first) is, less the quench share. Falls
  /// back to `Accepted` when there is no budget.
  Budget,
  /// T = T0 alpha^cnt, cnt = accepted moves (Section 9.6 as printed).
  Accepted,
};

struct AnnealOptions {
  double t0 = 0;              ///< initial temperature; 0: 0.1 Stdev(dE) of valid proposals (9.6)
  double t0_factor = 0.1;     ///< the 0.1 of T0 = 0.1 Stdev(dE)
  int t0_samples = 400;       ///< valid proposals sampled for Stdev(dE)
  /// T_min. Section 9.6 uses 1e-5 (kDissertationPreset, approx.h); below about 1e-3 almost
  /// nothing is accepted on the energy's scale, so 1e-3 leaves the budget where E still falls.
  double t_min = 1e-3;
  Schedule schedule = Schedule::Budget;
  double alpha = 0.999995;    ///< cooling factor per accepted move (Section 9.6; `Accepted`)
  double time_limit = 300;    ///< seconds; <= 0: none
  /// Share of the budget spent at T_min at the end: the `Budget` schedule gets there by then;
  /// the `Accepted` one is cut to T_min at this share of the time limit if it has not got
  /// there (a run cut by the clock otherwise ends hot, with fold-overs); 0: none.
  double quench_fraction = 0.1;
  std::uint64_t max_proposals = 0;  ///< 0: no limit (tests)
  int threads = 1;
  std::uint64_t seed = 1;
  /// Relative operator frequencies (INSNODE .. REMNODE); uniform by default.
  std::array<double, kOperatorCount> operator_weights{1, 1, 1, 1, 1, 1, 1};
  /// Reject accepted moves whose new faces intersect other faces (change_intersects), so that
  /// an intersection-free start stays intersection-free. Section 9.6 relies on the energy
  /// alone and admits fold-overs; false gives exactly that behaviour.
  bool reject_intersections = true;
  double series_interval = 0.5;  ///< seconds between samples of the energy series
  const std::atomic<bool>* stop = nullptr;  ///< set from outside (Ctrl-C): stop, keep the best
};

struct OperatorStats {
  std::uint64_t proposed = 0, valid = 0, accepted = 0;
  std::uint64_t intersecting = 0;  ///< accepted by Metropolis, then rejected as intersecting
};

struct SeriesPoint {
  double seconds = 0;
  std::uint64_t proposals = 0, accepted = 0;
  double temperature = 0;
  EnergyTerms energy;
  int nodes = 0;
};

struct AnnealResult {
  ZomeMesh best;               ///< lowest-energy model met (sampled at most every 0.25 s)
  EnergyTerms start, end;      ///< end = energy of `best`
  std::vector<SeriesPoint> series;
  std::array<OperatorStats, kOperatorCount> operators{};
  double t0 = 0, t_final = 0;
  double seconds = 0;
  std::uint64_t proposals = 0, accepted = 0;
  /// "converged" (T < T_min), "time_limit", "max_proposals", "interrupted"
  std::string status;
  /// max |E(sums kept by deltas) - E(full re-evaluation)| at the end (bookkeeping check)
  double drift = 0;
};

/// Anneals `mesh` in place (it ends as the last state; the result holds the best).
AnnealResult anneal(ZomeMesh& mesh, Energy& energy, const AnnealOptions& options,
                    Progress& progress);

}  // namespace facet::zome_approx
