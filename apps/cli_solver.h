#pragma once
// The VTPI solver options of the `facet` commands that run the engine (planarize, dualize,
// spaceframe, vsa), parsed in one place: --solver, --trace, --tol, --constraint-tol, --max-iter,
// --time-limit, --mu-strategy, --gauss-newton, --ipopt NAME=VALUE (repeatable), --keep-partial;
// and the one rule for a failed solve: with --keep-partial the last iterate is written under a
// ".partial" name and recorded in the report, then the command fails (exit 1).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "facet/core/report.h"
#include "facet/vtpi/engine.h"

namespace facet::cli {

/// Which of the solver options a command offers, and its help texts where they differ.
struct SolverCliSpec {
  bool method = true;       ///< --solver auto|newton|sqp|ipopt
  bool trace = true;        ///< --trace
  bool mu_strategy = true;  ///< --mu-strategy
  std::string tol_help = "Overall NLP tolerance (Ipopt's scaled tolerance; Newton: dual residual)";
  std::string max_iter_help = "Iteration cap (per solver)";
  std::string time_limit_help = "Wall-clock cap in seconds (0: none)";
  std::string gauss_newton_help = "Experimental: omit the constraints' Hessians (Gauss-Newton-like steps)";
  std::string keep_partial_help =
      "On failure, write the last iterate to OUT's name with '.partial' before the extension";
};

struct SolverCli {
  /// The options as parsed; set it to the command's library defaults before add() (the help
  /// shows them).
  vtpi::SolverOptions solver;
  std::vector<std::string> ipopt;  ///< --ipopt NAME=VALUE as given
  std::string method = "auto";     ///< --solver (set before add() to change the default)
  std::string kkt = "auto";        ///< --kkt auto|mumps|cholesky (with --solver)
  bool keep_partial = false, trace = false;
  SolverCliSpec spec;

  /// Registers the options of `spec` on a subcommand.
  void add(CLI::App& sub, SolverCliSpec spec_ = {});
  /// After parsing: applies --solver and --trace to `solver` and parses the --ipopt pairs into
  /// solver.ipopt_options. Throws InputError for a pair without '=' or with an empty name.
  void finish();
  /// {"method", "tolerance", "constraint_tolerance", "max_iterations", "time_limit",
  /// "mu_strategy", "ipopt", "keep_partial"} (the options offered).
  json to_json() const;
};

/// OUT's name with ".partial" before the extension (out.obj -> out.partial.obj).
std::filesystem::path partial_path(const std::filesystem::path& out);

/// A failed solve: with --keep-partial, `write(partial)` writes the last iterate and the file is
/// recorded in the report; then throws SolverError(message).
[[noreturn]] void fail_keeping_partial(const SolverCli& solver, const std::filesystem::path& partial,
                                       const std::function<void(const std::filesystem::path&)>& write,
                                       json& report, const std::string& message);

}  // namespace facet::cli
