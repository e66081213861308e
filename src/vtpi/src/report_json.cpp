#include "facet/vtpi/report_json.h"

#include <cstdio>

namespace facet::vtpi {

json to_json(const SolveResult& s) {
  json j;
  j["solver"] = s.method == "newton" ? "Newton/SQP on the points-only form (MUMPS, exact Hessian)"
                : s.method == "sqp"  ? "SQP on the full VTPI problem (per-point condensed KKT, exact Hessian)"
                                     : "Ipopt 3.11 (MUMPS, exact Hessian)";
  j["method"] = s.method;
  if (!s.method_note.empty()) j["method_note"] = s.method_note;
  if (s.newton_iterations > 0) j["newton_iterations_before_ipopt"] = s.newton_iterations;
  j["status"] = s.status;
  j["status_code"] = s.status_code;
  j["iterations"] = s.iterations;
  j["variables"] = s.variables;
  j["constraints"] = s.constraints;
  j["jacobian_nonzeros"] = s.jacobian_nonzeros;
  j["hessian_nonzeros"] = s.hessian_nonzeros;
  j["objective"] = s.objective;
  j["max_constraint_violation"] = s.max_violation;
  j["seconds"] = s.seconds_total;
  j["seconds_function"] = s.seconds_function;
  j["seconds_optimizer"] = s.seconds_optimizer;
  return j;
}

json to_json(const EnergyWeights& w) {
  return {{"w_pos", w.pos}, {"w_norm", w.norm}, {"w_off", w.off}, {"w_fair", w.fair},
          {"w_smo", w.smo}, {"w_vec", w.vec}, {"w_len", w.len}};
}

bool judge_outcome(const SolveResult& solve, double worst, double tolerance, const char* what,
                   std::string& status) {
  if (!solve.success) {
    status = (solve.method == "newton" ? "Newton: " : "Ipopt: ") + solve.status;
    return false;
  }
  if (!(worst <= tolerance)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s planarity %.3g exceeds the tolerance %.3g", what, worst, tolerance);
    status = buf;
    return false;
  }
  status = "ok";
  return true;
}


}  // namespace facet::vtpi
