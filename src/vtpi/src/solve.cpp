// solve() (engine.h): which solver runs a problem, and the hand-over to Ipopt when the
// Newton/SQP attempt fails; solve_newton() (newton.h) on top of the SQP of sqp.h.
#include <string>

#include "facet/vtpi/engine.h"
#include "facet/vtpi/newton.h"
#include "heap_workspace.h"
#include "sqp.h"

namespace facet::vtpi {

SolveResult solve_newton(const Problem& problem, const SolverOptions& options, Progress& progress) {
  // CHOLMOD's supernodal factorization allocates its update workspace for every call, and the
  // iteration's vectors are O(rows): kept on the heap (gear x1: docs/vtpi.md).
  const detail::HeapWorkspace heap;
  detail::Sqp sqp(problem, options, progress);
  return sqp.run();
}

namespace {

/// Ipopt after a failed Newton/SQP attempt: from `start` (the problem, or one with the attempt's
/// iterate as its start), within what is left of the time cap; the result carries the reason and
/// the attempt's iterations and times.
SolveResult ipopt_after(const Problem& start, const SolverOptions& options, const SolveResult& attempt,
                        const std::string& why, Progress& progress) {
  progress("optimize", -1, "Ipopt (" + why + ")");
  SolverOptions rest = options;
  if (options.time_limit > 0) rest.time_limit = options.time_limit - attempt.seconds_total;
  SolveResult r = solve_ipopt(start, rest, progress);
  r.method_note = why;
  r.newton_iterations = attempt.iterations;
  r.seconds_total += attempt.seconds_total;
  r.seconds_function += attempt.seconds_function;
  r.seconds_optimizer += attempt.seconds_optimizer;
  return r;
}

}  // namespace

SolveResult solve(const Problem& problem, const SolverOptions& options, Progress& progress) {
  if (options.method == SolverMethod::Ipopt) return solve_ipopt(problem, options, progress);
  if (options.method == SolverMethod::Sqp) {
    // Stopped where it stalls (SolverOptions::stall_window), so that a wandering SQP leaves
    // time for Ipopt.
    SolveResult sqp = solve_newton(problem, options, progress);
    const bool out_of_time = options.time_limit > 0 && sqp.seconds_total >= options.time_limit;
    if (sqp.success || out_of_time) return sqp;
    // Ipopt from the start: the SQP's last iterate is where it got stuck.
    const std::string why = sqp.iterations > 0 ? "SQP stopped: " + sqp.status + " after " +
                                                     std::to_string(sqp.iterations) + " iterations"
                                               : sqp.status;
    return ipopt_after(problem, options, sqp, why, progress);
  }
  std::string why;
  const auto reduced = eliminate_planes(problem, why);
  SolveResult newton;
  if (reduced) {
    newton = solve_newton(reduced->problem, options, progress);
    newton.x = restore_planes(problem, *reduced, newton.x);
    newton.max_violation = problem.max_violation(newton.x.data());
    newton.term_values.clear();
    for (const auto& t : problem.terms) newton.term_values.push_back({t.term->name(), t.term->value(newton.x.data())});
    // A time cap covers both attempts: no Ipopt once Newton used it up.
    const bool out_of_time = options.time_limit > 0 && newton.seconds_total >= options.time_limit;
    if (newton.success || options.method == SolverMethod::Newton || out_of_time) return newton;
    why = "Newton stopped: " + newton.status + " after " + std::to_string(newton.iterations) + " iterations";
  } else if (options.method == SolverMethod::Newton) {
    newton.x = problem.start;
    newton.method = "newton";
    newton.status = "Newton does not apply: " + why;
    newton.max_violation = problem.max_violation(newton.x.data());
    return newton;
  }
  // Ipopt continues from Newton's last iterate (planes restored) where that is closer to
  // feasibility than the start, since Newton's homotopy has then done part of the work
  // (sword_quad_dominant.obj: 146 -> 38 Ipopt iterations, a lower energy); else from the start.
  Problem from_newton;
  const bool warm = reduced && newton.max_violation < problem.max_violation(problem.start.data());
  if (warm) {
    from_newton = problem;
    from_newton.start = newton.x;
    why += "; Ipopt started from Newton's last iterate";
  }
  return ipopt_after(warm ? from_newton : problem, options, newton, why, progress);
}

}  // namespace facet::vtpi
