// Solver options of the VTPI commands, parsed once (see cli_solver.h).
#include "cli_solver.h"

#include "cli.h"
#include "facet/core/errors.h"

namespace facet::cli {

void SolverCli::add(CLI::App& sub, SolverCliSpec spec_) {
  spec = std::move(spec_);
  if (spec.method)
    sub.add_option("--solver", method,
                   "auto: Newton on the points-only form where it applies, Ipopt if it fails; "
                   "newton: Newton only; sqp: SQP on the full problem with the condensed KKT solver "
                   "(duals of triangle meshes), Ipopt if it fails or does not apply; "
                   "ipopt: Ipopt on the full VTPI problem (the reference)")
        ->capture_default_str()->check(CLI::IsMember({"auto", "newton", "sqp", "ipopt"}));
  if (spec.method)
    sub.add_option("--kkt", kkt,
                   "Newton/SQP: factorization of the KKT systems not condensed. cholesky: the "
                   "supernodal Cholesky of the primal Schur complement (CHOLMOD); mumps: MUMPS's LDL^T "
                   "of the whole matrix; auto: cholesky, then mumps from the first system it cannot "
                   "solve to 1e-8 (rank-deficient constraints); the SQP path's reference solve: mumps")
        ->capture_default_str()->check(CLI::IsMember({"auto", "mumps", "cholesky"}));
  if (spec.trace) sub.add_flag("--trace", trace, "Print the solver's iterations on stderr");
  sub.add_option("--tol", solver.tolerance, spec.tol_help)->capture_default_str()->check(CLI::PositiveNumber);
  sub.add_option("--constraint-tol", solver.constraint_tolerance,
                 "Largest constraint violation accepted (unit-box frame)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub.add_option("--max-iter", solver.max_iterations, spec.max_iter_help)
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub.add_option("--time-limit", solver.time_limit, spec.time_limit_help)
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  if (spec.mu_strategy)
    sub.add_option("--mu-strategy", solver.mu_strategy, "Ipopt barrier strategy")
        ->capture_default_str()->check(CLI::IsMember({"adaptive", "monotone"}));
  sub.add_flag("--gauss-newton", solver.omit_constraint_hessians, spec.gauss_newton_help);
  sub.add_option("--ipopt", ipopt, "Extra Ipopt option NAME=VALUE (repeat the flag for more)")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub.add_flag("--keep-partial", keep_partial, spec.keep_partial_help);
}

void SolverCli::finish() {
  if (spec.method)
    solver.method = method == "newton" ? vtpi::SolverMethod::Newton
                    : method == "sqp"   ? vtpi::SolverMethod::Sqp
                    : method == "ipopt" ? vtpi::SolverMethod::Ipopt
                                        : vtpi::SolverMethod::Auto;
  if (spec.method)
    solver.kkt_factorization = kkt == "mumps"      ? vtpi::KktFactorization::Mumps
                               : kkt == "cholesky" ? vtpi::KktFactorization::Cholesky
                                                   : vtpi::KktFactorization::Auto;
  if (trace) solver.print_level = 5;
  for (const auto& s : ipopt) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--ipopt: expected NAME=VALUE, got '" + s + "'");
    solver.ipopt_options.push_back({s.substr(0, eq), s.substr(eq + 1)});
  }
}

json SolverCli::to_json() const {
  json j;
  if (spec.method) j["method"] = method, j["kkt"] = kkt;
  j["tolerance"] = solver.tolerance;
  j["constraint_tolerance"] = solver.constraint_tolerance;
  j["max_iterations"] = solver.max_iterations;
  j["time_limit"] = solver.time_limit;
  if (spec.mu_strategy) j["mu_strategy"] = solver.mu_strategy;
  j["ipopt"] = ipopt;
  j["keep_partial"] = keep_partial;
  return j;
}

std::filesystem::path partial_path(const std::filesystem::path& out) {
  std::filesystem::path p = out;
  p.replace_filename(out.stem().string() + ".partial" + out.extension().string());
  return p;
}

void fail_keeping_partial(const SolverCli& solver, const std::filesystem::path& partial,
                          const std::function<void(const std::filesystem::path&)>& write, json& report,
                          const std::string& message) {
  if (solver.keep_partial) {
    write(partial);
    record_output(report, partial);
  }
  throw SolverError(message);
}

}  // namespace facet::cli
