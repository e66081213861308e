#pragma once
// The KKT solver of the points-only Newton path (planarization, facet/vtpi/newton.h) by a
// supernodal Cholesky (CHOLMOD, SuiteSparse; an engine internal, public for its tests;
// `--kkt cholesky`). The regularized KKT matrix K_D = [W, J^T; J, -D] with D > 0 diagonal is
// congruent to diag(M, -D) with the primal Schur complement M = W + J^T D^-1 J, so K_D has the
// inertia of a minimizer (n positive, m negative pivots) exactly when M is positive definite:
// one Cholesky of M factorizes the system and tests the inertia. M has the pattern of W plus
// each constraint row's variable pairs (for the coplanarity rows the pairs of one face's
// corners, which W's constraint curvature already couples), 3 unknowns per point instead of 3
// per point plus one per row, and it is SPD, so the supernodal factorization runs on BLAS-3
// kernels without pivoting. D is the KKT matrix's own -delta_c where that is larger, else a
// small multiple of each row's scale (kRelativeShift); the exact system (D = delta_c, possibly
// 0) is then met by GMRES-based iterative refinement on the unperturbed matrix (FGMRES
// right-preconditioned by the perturbed solve).
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>


namespace facet::vtpi::detail {

using SpMat = Eigen::SparseMatrix<double>;

class AugmentedCholesky {
 public:
  AugmentedCholesky();
  ~AugmentedCholesky();
  AugmentedCholesky(const AugmentedCholesky&) = delete;
  AugmentedCholesky& operator=(const AugmentedCholesky&) = delete;

  /// K: the lower triangle of the KKT pattern (n primal unknowns, then the rows; Kkt). False
  /// where the pattern has entries between two different rows (no primal Schur complement).
  bool analyze(const SpMat& K, int n);

  /// Values in K's slot order. True if the factorization succeeded; then positive_definite()
  /// says whether the inertia is that of a minimizer.
  bool factorize(const double* K);
  bool positive_definite() const { return positive_definite_; }
  /// The inertia in the terms of MumpsLdlt: m negative pivots when M is positive definite, else
  /// m + 1 (wrong inertia; the exact count is not computed).
  int negative_pivots() const { return positive_definite_ ? m_ : m_ + 1; }
  int null_pivots() const { return 0; }

  /// K [x; y] = b for the factorized values (D = the matrix's own delta_c), by the Cholesky of M
  /// and GMRES-based iterative refinement.
  Eigen::VectorXd solve(const Eigen::VectorXd& b);

  /// GMRES steps (perturbed solves after the first) of the last solve(), for the trace.
  int last_refinements() const { return last_refinements_; }
  /// The last solve's residual |b - K x|_inf / |b|_inf: near rounding where the refinement
  /// converged; large where the unperturbed K is singular (J rank deficient and delta_c = 0),
  /// which the perturbed Cholesky cannot see.
  double last_relative_residual() const { return last_residual_; }

 private:
  /// r = b - K x for the symmetric K given by its lower triangle values_.
  void residual(const Eigen::VectorXd& b, const Eigen::VectorXd& x, Eigen::VectorXd& r) const;
  /// y = K x.
  void product(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;
  /// The perturbed solve (D = shift_) of K_D z = b.
  void solve_perturbed(const Eigen::VectorXd& b, Eigen::VectorXd& z);

  struct Cholmod;                     ///< CHOLMOD's state (augmented_cholesky.cpp)
  std::unique_ptr<Cholmod> chol_;
  int n_ = 0, m_ = 0;
  SpMat lowerK_;                      ///< the KKT pattern (for the refinement's products)
  std::vector<double> values_;        ///< K's values of the last factorization
  std::vector<int> full_begin_;       ///< K by rows over both triangles, columns ascending:
  std::vector<int> full_col_;         ///< per row its entries' columns,
  std::vector<int> full_slot_;        ///< their slots in K's lower triangle,
  std::vector<double> full_values_;   ///< and their values of the last factorization
  SpMat M_;                           ///< lower triangle of W + J^T D^-1 J
  std::vector<std::pair<int, int>> w_slots_;   ///< (K slot, M slot) of W's entries
  std::vector<int> row_begin_;        ///< per row: its J entries in j_slot_/j_col_
  std::vector<int> j_slot_, j_col_;   ///< K slot and primal column of each J entry
  std::vector<int> jt_begin_;         ///< J by columns: per primal column its entries
  std::vector<int> jt_entry_, jt_row_;  ///< (index into j_slot_/j_col_, row), rows ascending
  Eigen::VectorXd t_, rhs_;           ///< solve_perturbed()'s D^-1 c and M's right-hand side
  Eigen::MatrixXd V_, Z_, H_;         ///< solve()'s Krylov basis, its preconditioned directions
                                      ///< and Hessenberg matrix (kept between solves)
  Eigen::VectorXd r_, rt_, vj_;       ///< solve()'s residuals and current basis vector
  std::vector<int> pair_begin_;       ///< per row: its (a, b) pair slots in pair_slot_
  std::vector<int> pair_slot_;        ///< M slot of J entry pair (a >= b) of a row, row-major
  std::vector<int> row_diag_;         ///< K slot of each row's diagonal (-delta_c)
  std::vector<double> shift_;         ///< D of the last factorization
  bool positive_definite_ = false;
  int last_refinements_ = 0;
  double last_residual_ = 0;
};

}  // namespace facet::vtpi::detail
