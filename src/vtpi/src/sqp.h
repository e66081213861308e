#pragma once
// The Newton/SQP solver behind solve_newton() (facet/vtpi/newton.h; private to the engine).
// One object per solve: the constructor lays out the KKT pattern of the problem's free
// variables and constraint rows, run() iterates in named phases:
//   initial_multipliers()   least-squares multipliers at the start (as Ipopt);
//   homotopy()              g(x) = s g(x_0), s from 1 to 0, one Newton step per s;
//   sqp_phase()             line-search SQP on the problem itself: per iteration the termination
//                           tests, the step (sqp_step: regularized full steps, the second-order
//                           correction, then filter_backtracking) and, where the line search
//                           fails, restore_feasibility().
// The KKT matrix is assembled from precomputed slots and factorized by KktSolver (condensed
// where the structure allows, MUMPS on the whole matrix otherwise) with Ipopt's inertia
// correction (Wachter & Biegler 2006, Sec. 3.1).
#include <Eigen/Core>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "condensed_kkt.h"
#include "facet/core/progress.h"
#include "facet/core/report.h"
#include "facet/vtpi/detail/augmented_cholesky.h"
#include "facet/vtpi/engine.h"
#include "kkt_mumps.h"

namespace facet::vtpi::detail {

/// Largest Levenberg-Marquardt regularization, relative to the energy's curvature.
constexpr double kMaxRegularization = 1e3;

/// Full steps tried with growing regularization before backtracking.
constexpr int kRegularizedRetries = 4;

/// The stall test (SolverOptions::stall_window): the lowest energy among nearly feasible
/// iterates (violation <= kStallFeasible) has not fallen by kStallDecrease for stall_window
/// iterations.
constexpr double kStallDecrease = 1e-3, kStallFeasible = 1e-3;

/// Ipopt's acceptable-level termination defaults.
constexpr double kAcceptableTol = 1e-6;
constexpr int kAcceptableIterations = 15;

/// Feasibility restorations (after a failed line search) before the SQP gives up.
constexpr int kRestorations = 5;

/// Smaller steps in s tried before the homotopy hands over to the plain SQP.
constexpr int kHomotopyRetries = 12;

/// Relative residual above which a Cholesky solve (AugmentedCholesky) counts as not meeting the
/// unperturbed system; the solve then continues with MUMPS.
constexpr double kCholeskyResidual = 1e-8;

/// The KKT solver of one solve: static condensation where the grouping applies (CondensedLdlt),
/// else the primal Schur complement by a supernodal Cholesky (AugmentedCholesky) or MUMPS on the
/// whole matrix (SolverOptions::kkt_factorization).
struct KktSolver {
  enum class Kind { Mumps, Condensed, Cholesky };
  Kind kind = Kind::Mumps;
  MumpsLdlt full;
  CondensedLdlt condensed;
  AugmentedCholesky cholesky;
  bool factorize(const double* K) {
    switch (kind) {
      case Kind::Condensed: return condensed.factorize(K);
      case Kind::Cholesky: return cholesky.factorize(K);
      default: return full.factorize(K);
    }
  }
  int negative_pivots() const {
    switch (kind) {
      case Kind::Condensed: return condensed.negative_pivots();
      case Kind::Cholesky: return cholesky.negative_pivots();
      default: return full.negative_pivots();
    }
  }
  int null_pivots() const {
    switch (kind) {
      case Kind::Condensed: return condensed.null_pivots();
      case Kind::Cholesky: return cholesky.null_pivots();
      default: return full.null_pivots();
    }
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) {
    switch (kind) {
      case Kind::Condensed: return condensed.solve(b);
      case Kind::Cholesky: return cholesky.solve(b);
      default: return full.solve(b);
    }
  }
};

/// Where one constraint block's rows, Jacobian and Hessian entries start.
struct Block {
  std::size_t jac_begin = 0, hess_begin = 0, hess_count = 0;
  int row = 0;
};

/// The Hessian entries of one constraint row (ConstraintBlock::hessian_entries_per_row), for
/// projecting that row's curvature lambda_r Hess g_r onto the PSD cone.
struct RowCurvature {
  std::size_t begin = 0;                      ///< first entry in hess_con_
  std::vector<int> vars;                      ///< free variables (local index -> free index)
  std::vector<std::array<signed char, 2>> at; ///< per entry: local (i, j), -1 if fixed
  std::vector<int> slots;                     ///< KKT slot of local lower pair (i, j), i >= j
};

class Sqp {
 public:
  /// Throws SolverError for bounds other than fixing, inequalities, or a constraint row with
  /// more than 12 variables.
  Sqp(const Problem& p, const SolverOptions& o, Progress& progress);
  SolveResult run();

 private:
  // ---- setup (sqp.cpp)
  void collect_blocks();
  void collect_row_curvatures();
  void build_kkt_pattern();
  /// Chooses and analyzes the KKT solver. False (res filled) where SolverMethod::Sqp finds no
  /// per-point structure.
  bool setup_kkt_solver(SolveResult& res);
  /// Scale of the energy's curvature: the mean diagonal of Hess E at the start.
  double curvature_scale();

  // ---- evaluations (timed as function time; sqp.cpp)
  double energy(const std::vector<double>& x);
  void constraints(const std::vector<double>& x, Eigen::VectorXd& g);
  void gradient(const std::vector<double>& x, Eigen::VectorXd& grad);
  void jacobian(const std::vector<double>& x);
  void hessians(const std::vector<double>& x, const Eigen::VectorXd& lambda);
  /// J^T v over the free variables.
  Eigen::VectorXd jt(const Eigen::VectorXd& v) const;
  void set_point(std::vector<double>& full, const Eigen::VectorXd& x) const;

  // ---- the KKT system (sqp.cpp)
  /// [W, J^T; J, 0] at the current point and multipliers, unregularized, into base_. projected:
  /// each grouped constraint row's lambda_r Hess g_r replaced by its PSD part (eigenvalues
  /// clamped at 0), which makes W positive definite (a convexified model) where the exact one
  /// lacks the inertia of a minimizer. The Hessians must have been evaluated (hessians()).
  void assemble(bool projected);
  /// base_ = [I-free pattern: 0, J^T; J, 0] (only the Jacobian), for the least-squares systems.
  void assemble_jacobian_only();
  /// 1: n positive and m negative pivots; 0: wrong inertia; -1: a (nearly) zero pivot.
  int factorize(double dw);
  /// SolverOptions::time_limit passed (then status_ says so): checked between factorizations,
  /// so that no loop of them (inertia correction, homotopy retries, restoration) overruns it.
  bool out_of_time();
  /// Inertia correction once dw = floor has failed (Ipopt's rule, Wachter & Biegler 2006,
  /// Alg. IC); returns dw, or -1.
  double inertia_search(double floor);
  /// The exact Hessian with dw = floor if it has the inertia of a minimizer, else (homotopy
  /// only) the row-projected one, else inertia correction.
  bool factorize_exact_or_projected(double floor, double& dw, bool& projected, bool allow_projection);
  /// K [dx; y] = [rx; rc] with the current factorization; false if not finite.
  bool kkt_solve(const Eigen::VectorXd& rx, const Eigen::VectorXd& rc, Eigen::VectorXd& dx, Eigen::VectorXd& y);
  void trace(const char* phase, double E, double primal, double dual, double dw, double step, bool proj) const;

  // ---- the phases (sqp_phases.cpp)
  void initial_multipliers();
  void homotopy();
  void sqp_phase();
  /// The termination and stop tests of one SQP iteration; true: stop (status_ set).
  bool should_stop(double primal_inf, double dual_inf, double lambda_max);
  /// One trial step of the SQP phase and its acceptance.
  struct Step {
    Eigen::VectorXd dx, lambda_plus, xt;
    double alpha = 1, e_t = 0, th_t = 0, slope_e = 0, g1 = 0;
    bool accepted = false, failed = false, f_type = false;
  };
  /// Full steps with growing regularization, then backtracking (the filter line search).
  void sqp_step(Step& s, double& dw);
  void filter_backtracking(Step& s);
  /// Filter acceptance of (e, th) at step length a (Wachter & Biegler 2006, Sec. 2.3).
  bool acceptable(Step& s, double e, double th, double a) const;
  double try_point(const Eigen::VectorXd& xp, double& e_p);
  /// Gauss-Newton projection onto g = 0; true if the violation fell 100-fold.
  bool restore_feasibility(double primal_inf);
  SolveResult finish(SolveResult res);

  const Problem& p_;
  const SolverOptions& o_;
  Progress& progress_;
  int N_ = 0, n_ = 0, m_ = 0;
  std::vector<int> free_, vars_;
  std::vector<Block> blocks_;
  std::vector<Entry> jac_, hess_con_, hess_term_;
  std::vector<std::size_t> term_begin_;
  std::vector<int> term_slot_, con_slot_, jac_slot_;
  std::vector<std::size_t> exact_con_;   ///< constraint Hessian entries without row groups
  std::vector<RowCurvature> rows_curv_;
  std::vector<double> term_values_, con_values_, jac_values_;
  Kkt kkt_;
  double fcn_ = 0;

  // ---- the iteration's state (run())
  Stopwatch total_;
  KktSolver kkt_solver_;
  std::vector<double> base_;             ///< the unregularized KKT values (assemble())
  double delta_last_ = 0, delta_c_ = 0, mu_lm_ = 0, t_factor_ = 0, t_project_ = 0, diag_scale_ = 0;
  int factorizations_ = 0, iterations_ = 0;
  bool converged_ = false, regularized_last_ = false, timed_out_ = false;
  std::string status_ = "maximum number of iterations exceeded";
  std::vector<double> xfull_, trial_full_;
  Eigen::VectorXd x_, lambda_, grad_, g_, g_trial_, g0_;
  double E_ = 0;
  // SQP phase: the filter, the stall test and the restorations.
  std::vector<std::pair<double, double>> filter_;  ///< (theta, E) pairs
  double record_energy_ = 0;                       ///< the best nearly feasible E
  int record_iteration_ = 0;                       ///< where it last fell by kStallDecrease
  int restorations_ = 0, acceptable_iterations_ = 0;
  double theta_max_ = -1, theta_min_ = 0;
};

}  // namespace facet::vtpi::detail
