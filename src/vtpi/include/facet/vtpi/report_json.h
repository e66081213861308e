#pragma once
// JSON form of the engine's results, shared by every VTPI command's report.
#include <string>

#include "facet/core/report.h"
#include "facet/vtpi/engine.h"
#include "facet/vtpi/weights.h"

namespace facet::vtpi {

/// Solver status, iterations, problem size, objective, recomputed violation and the time split
/// (total, function evaluations t_fcn, optimizer t_opt as in Table 4.1).
json to_json(const SolveResult& result);

/// The weights as the commands' option dumps state them: {"w_pos", "w_norm", "w_off", "w_fair",
/// "w_smo", "w_vec", "w_len"}.
json to_json(const EnergyWeights& weights);

/// The outcome of an application's solve, judged from the written geometry: the solver's
/// failure, else planarity `worst` above `tolerance` ("<what> planarity ... exceeds ..."), else
/// "ok". Returns whether it succeeded and sets `status`.
bool judge_outcome(const SolveResult& solve, double worst, double tolerance, const char* what,
                   std::string& status);

}  // namespace facet::vtpi
