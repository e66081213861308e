#pragma once
// The report of `facet zome approx` (Chapter 9), built from an ApproxResult: one source for the
// CLI's --report and the Python API's report dict. The CLI adds what is about files (input
// path, files written, command, version, total time).
#include <string>

#include "facet/core/report.h"
#include "facet/zome/model.h"
#include "facet/zome_approx/approx.h"

namespace facet::zome_approx {

/// Weighted terms and their shares of E, in the layout of Section 9.6's ROCKERARM table.
json terms_json(const EnergyTerms& terms, const EnergyWeights& weights);

/// Counts of a model: nodes, struts (by part), faces (triangles, quads, planar, panels of P).
json model_json(const zome::ZomeModel& model, const zome::CheckResult& check);

/// "options" (as run; `init` names the start model, "" for the voxelization), "similarity",
/// "genus", "voxelization", "initial_model", "model", "energy", "energy_series", "operators",
/// "annealing", "distance", "intersections", "check", "timings" (seconds), "status".
json report_json(const ApproxResult& result, const ApproxOptions& options, const std::string& init = "");

}  // namespace facet::zome_approx
