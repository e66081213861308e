#pragma once
// The results of build_space_frame() as the JSON its report holds (the CLI's --report and the
// Python API's report dict are built from these): the options, the solves, the separation
// rounds, the close and merged nodes of Section 5.2, the frame's counts and the time split.
#include <vector>

#include "facet/core/report.h"
#include "facet/spaceframe/fabrication.h"
#include "facet/spaceframe/spaceframe.h"

namespace facet::spaceframe {

/// The options of the library: offset, boundary, the weights (vtpi::to_json), the Section 5.1
/// families, the close / merge thresholds, the separation rounds, the tolerances, and the
/// part sizes of the cutting list.
json options_json(const SpaceFrameOptions& options, const CuttingOptions& cutting);

/// {family: {rows, min_value, argmin, where, satisfied}} per Section 5.1 family.
json inequalities_json(const std::vector<InequalityMinimum>& minima);

/// {"options", "solver" (with active_set_rounds, edge_rows_in_last_solve), "solver_after_merge"
///  (when nodes were merged), "energies", "normalization_scale", "separation",
///  "solver_accepted_without_optimality", "polish", "quality": {inequalities_solver,
///  close_node_pairs, close_distance, merged_nodes, merge_distance, plane_offsets}, "frame" (a
///  successful result: node, face and strut counts, the strut lengths, the cutting list's
///  allowance and length classes), "times": {setup, optimize}}. `cuts`: cutting_list() of the
///  result with `cutting`.
json report_json(const SpaceFrameResult& result, const SpaceFrameOptions& options,
                 const CuttingOptions& cutting, const CuttingList& cuts);

}  // namespace facet::spaceframe
