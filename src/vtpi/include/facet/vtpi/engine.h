#pragma once
// The VTPI engine (Chapter 3, Eq. 3.4/3.5): a QCQP over intersection points x_j, plane normals
// n_i and plane offsets h_i, with intersection constraints n_i^T x_j - n_i^T v_i - h_i = 0 for
// every (plane, point) incidence and |n_i|^2 = 1, and an energy that is a weighted sum of
// pluggable terms (Section 3.2). Extra constraint blocks (equalities or inequalities, e.g. the
// inter-layer constraints of Section 5.1) and extra variables plug in the same way.
//
// Every block supplies its value, its gradient/Jacobian and its Hessian as lower-triangle
// triplets with a fixed sparsity pattern (after CoMISo's NProblemInterface); check_derivatives()
// compares them with central finite differences. solve() runs Ipopt (exact Hessian, MUMPS) or,
// where the planes carry no energy, the Newton path on the points-only form (newton.h).
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "facet/core/progress.h"

namespace facet::vtpi {

/// One structural nonzero of a sparse matrix (row, column), 0-based.
struct Entry {
  int row = 0, col = 0;
};

/// Where the unknowns live in the variable vector: points first (3 per point), then normals
/// (3 per plane), then offsets (1 per plane), then `extra` variables owned by plug-in blocks.
struct Layout {
  int points = 0, planes = 0, extra = 0;
  int point(int j) const { return 3 * j; }
  int normal(int i) const { return 3 * points + 3 * i; }
  int offset(int i) const { return 3 * points + 3 * planes + i; }
  int extra_var(int k) const { return 3 * points + 4 * planes + k; }
  int size() const { return 3 * points + 4 * planes + extra; }
};

/// An energy term E(x). Hessian: lower triangle (row >= col), duplicates allowed (summed).
class EnergyTerm {
 public:
  virtual ~EnergyTerm() = default;
  virtual std::string name() const = 0;
  virtual double value(const double* x) const = 0;
  /// grad += factor * dE/dx.
  virtual void add_gradient(const double* x, double factor, double* grad) const = 0;
  /// Appends the pattern; hessian_values writes exactly that many values in the same order.
  virtual void hessian_pattern(std::vector<Entry>& out) const = 0;
  virtual void hessian_values(const double* x, double factor, double* values) const = 0;
};

/// A block of constraint rows lower <= g(x) <= upper (equal bounds: equality).
class ConstraintBlock {
 public:
  virtual ~ConstraintBlock() = default;
  virtual std::string name() const = 0;
  virtual int rows() const = 0;
  virtual void bounds(double* lower, double* upper) const = 0;
  virtual void eval(const double* x, double* g) const = 0;
  /// Rows are local to the block (0 .. rows()-1).
  virtual void jacobian_pattern(std::vector<Entry>& out) const = 0;
  virtual void jacobian_values(const double* x, double* values) const = 0;
  /// Hessian of sum_r lambda_r g_r(x), lower triangle.
  virtual void hessian_pattern(std::vector<Entry>& out) const = 0;
  virtual void hessian_values(const double* x, const double* lambda, double* values) const = 0;
  /// If > 0, the Hessian pattern comes in consecutive groups of this many entries per row (row
  /// r owns entries [r k, (r + 1) k)), so a solver can treat each row's curvature on its own
  /// (the Newton solver projects it onto the PSD cone where the exact Hessian is not usable).
  virtual int hessian_entries_per_row() const { return 0; }
};

/// A weighted energy term as it sits in a problem.
struct WeightedTerm {
  std::shared_ptr<const EnergyTerm> term;
  double weight = 1;
};

/// The optimization problem: variables with start values and bounds, terms, constraints.
struct Problem {
  Layout layout;
  std::vector<double> start;              ///< layout.size() values
  std::vector<double> lower, upper;       ///< variable bounds (+-infinity when free)
  std::vector<WeightedTerm> terms;
  std::vector<std::shared_ptr<const ConstraintBlock>> constraints;

  static constexpr double inf = std::numeric_limits<double>::infinity();
  /// Sizes start/lower/upper for `layout` (start 0, bounds free).
  void allocate(const Layout& l);
  void add_term(std::shared_ptr<const EnergyTerm> term, double weight);
  void add_constraint(std::shared_ptr<const ConstraintBlock> block);
  /// Fixes variable k to its start value (Ipopt treats it as a parameter).
  void fix(int k);
  int constraint_rows() const;

  double energy(const double* x) const;
  /// Largest |violation| of any constraint row at x.
  double max_violation(const double* x) const;
};

/// Which solver runs a problem (see solve()).
enum class SolverMethod {
  Auto,    ///< Newton on the points-only form where it applies, Ipopt otherwise or if it fails
  Newton,  ///< Newton on the points-only form only (fails where it does not apply)
  /// This module's SQP on the full problem with the condensed KKT solver (facet/vtpi/newton.h)
  /// where the problem has its structure (every point on at most 3 planes, point terms without
  /// couplings between points: duals of triangle meshes under E_pos, E_norm, E_off, E_smo);
  /// Ipopt where it has not, or if the SQP fails.
  Sqp,
  Ipopt,   ///< Ipopt on the full problem: the reference path
};

/// The factorization of the Newton/SQP path's KKT systems (SolverOptions::kkt_factorization).
enum class KktFactorization { Auto, Mumps, Cholesky };

struct SolverOptions {
  SolverMethod method = SolverMethod::Auto;
  /// Ipopt's overall (scaled) NLP tolerance; Newton: the dual residual relative to
  /// max(1, max |lambda|).
  double tolerance = 1e-9;
  /// Absolute constraint violation accepted at the solution (the model is normalized to a unit
  /// bounding box by the applications, so this is relative to the model's size).
  double constraint_tolerance = 1e-10;
  int max_iterations = 3000;
  /// Wall-clock cap in seconds (<= 0: none); the Newton/SQP path checks it between KKT
  /// factorizations (one factorization is not interrupted), Ipopt after every iteration.
  double time_limit = 0;
  /// Ipopt's barrier strategy: "monotone" or "adaptive".
  std::string mu_strategy = "adaptive";
  /// Ipopt's print level (0: silent).
  int print_level = 0;
  /// Newton/SQP: eliminate per-point groups from the KKT matrix before factorizing it
  /// (CondensedLdlt, src/vtpi/src/condensed_kkt.h) where the structure allows; false: MUMPS on the whole KKT
  /// matrix (the same steps up to rounding, slower; for comparisons and tests).
  bool condense_kkt = true;
  /// Newton/SQP: how a KKT system that is not condensed is factorized. Cholesky: the supernodal
  /// Cholesky of the primal Schur complement W + J^T D^-1 J (CHOLMOD;
  /// facet/vtpi/detail/augmented_cholesky.h) where no two constraint rows couple; Mumps: MUMPS's
  /// LDL^T of the whole matrix; Auto: Cholesky, and MUMPS for the rest of the solve from the
  /// first system whose unperturbed residual the Cholesky's refinement cannot bring below
  /// kCholeskyResidual (J rank deficient), or where rows couple.
  KktFactorization kkt_factorization = KktFactorization::Auto;
  /// Newton/SQP: stop ("stalled") when for `stall_window` iterations of the SQP phase no nearly
  /// feasible iterate (violation <= 1e-3) lowered the best energy by 0.1 % (0: never). Auto and
  /// Sqp then hand over to Ipopt. No fixed iteration cap before the hand-over: a 12k-triangle
  /// decocube dual needs more than 500 SQP iterations at steady progress (solved after 678, where
  /// Ipopt from the start takes about 500 iterations and 500 s).
  int stall_window = 250;
  /// Ipopt: stop ("stalled") when for `ipopt_stall_window` iterations of the regular phase no
  /// nearly feasible iterate (violation <= 1e-3) lowered the best energy by 0.1 % nor the best
  /// dual infeasibility 10-fold (0: never). For a solve with a fallback after it: a pure E_pos
  /// elk.off dual sits at energy 0.152 and dual 0.0437 from iteration 7 until Ipopt's
  /// restoration fails at 156.
  int ipopt_stall_window = 0;
  /// Drop the constraints' curvature from the Lagrangian Hessian (a Gauss-Newton-like SQP
  /// step: slower locally, but no inertia corrections far from the solution). Used for a first
  /// phase by the applications; the reference path keeps it false.
  bool omit_constraint_hessians = false;
  /// Extra Ipopt options as name=value pairs (numbers are detected), for experiments.
  std::vector<std::pair<std::string, std::string>> ipopt_options;
  /// Adds name=value to ipopt_options unless the user already gave that option (an
  /// application's default that --ipopt can override).
  void default_ipopt_option(const std::string& name, const std::string& value) {
    for (const auto& kv : ipopt_options)
      if (kv.first == name) return;
    ipopt_options.push_back({name, value});
  }
  /// Ipopt warm start (optional; empty: cold start, the default). Multipliers of a previous
  /// solve, e.g. SolveResult::lambda mapped onto this problem's rows (new rows 0): one per
  /// constraint row, and (optionally, empty: 0) one per variable for the lower / upper bound
  /// multipliers. Non-empty `warm_lambda` sets Ipopt's warm_start_init_point=yes with the
  /// primal point Problem::start, unless ipopt_options set it.
  std::vector<double> warm_lambda, warm_z_lower, warm_z_upper;
};

struct SolveResult {
  std::vector<double> x;           ///< final (or best) iterate
  bool success = false;            ///< Ipopt reported an (acceptable) optimum
  std::string status;              ///< Ipopt's status in words
  int status_code = 0;             ///< Ipopt's ApplicationReturnStatus
  int iterations = 0;
  double objective = 0;
  double max_violation = 0;        ///< recomputed at x by the engine
  double seconds_total = 0;
  double seconds_function = 0;     ///< in eval_f/grad/g/jac/h (Table 4.1's t_fcn)
  double seconds_optimizer = 0;    ///< total - function (Table 4.1's t_opt)
  int variables = 0, constraints = 0, jacobian_nonzeros = 0, hessian_nonzeros = 0;
  std::vector<std::pair<std::string, double>> term_values;  ///< unweighted, at x
  /// "newton" (points-only SQP, facet/vtpi/newton.h) or "ipopt".
  std::string method = "ipopt";
  /// Why Newton did not run or did not finish when Ipopt produced the result ("" otherwise).
  std::string method_note;
  int newton_iterations = 0;       ///< of a failed Newton attempt before Ipopt (0 if none)
  /// Ipopt's final multipliers (empty for the Newton path): constraint rows, variable bounds.
  std::vector<double> lambda, z_lower, z_upper;
};

/// Solves `problem` by options.method. Auto: if the problem has a points-only form
/// (eliminate_planes in facet/vtpi/newton.h), solve_newton() on it, and Ipopt on the full
/// problem if that fails; otherwise Ipopt. The times and iterations of a failed Newton attempt
/// are included in the result. Never throws for solver failure (see `success`).
SolveResult solve(const Problem& problem, const SolverOptions& options, Progress& progress);

/// Runs Ipopt on `problem`. Never throws for solver failure (see `success`); throws SolverError
/// only if Ipopt cannot be set up at all.
SolveResult solve_ipopt(const Problem& problem, const SolverOptions& options, Progress& progress);

/// Finite-difference check of one term or block at x: the largest relative error of the
/// gradient/Jacobian and of the Hessian (relative to max(1, |exact|)).
struct DerivativeError {
  double gradient = 0;
  double hessian = 0;
};
DerivativeError check_term(const EnergyTerm& term, const std::vector<double>& x, double h = 1e-6);
DerivativeError check_block(const ConstraintBlock& block, const std::vector<double>& x,
                            double h = 1e-6);

}  // namespace facet::vtpi
