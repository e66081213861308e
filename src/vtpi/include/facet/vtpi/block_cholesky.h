#pragma once
// Sparse Cholesky factorization A = L L^T of a symmetric positive definite matrix made of 3 x 3
// blocks (ours; the linear solver of the condensed SQP, docs/vtpi.md "Session 9"). The planes'
// reduced system of a planar dual has 3 unknowns per plane and couples planes that share a
// point, so every nonzero comes in a dense 3 x 3 block; working on blocks (fixed-size 3 x 3
// products, one index per 9 values) is several times faster than a scalar simplicial Cholesky
// on the same matrix. Fill-reducing ordering: Eigen's AMD on the block graph; numerical
// factorization: left-looking, column by column, stopping at the first block whose pivot is
// not positive definite (so a failed inertia test costs less than a factorization).
#include <Eigen/Core>
#include <utility>
#include <vector>

namespace facet::vtpi {

class BlockCholesky3 {
 public:
  /// Where block (p, q) of A is stored, in values(): the stored block is A_pq, or A_pq^T when
  /// `transposed` (the ordering decides which of the two lies in the lower triangle).
  struct Slot {
    int index = -1;
    bool transposed = false;
  };

  /// blocks: block rows (= block columns) of A; pattern: the (p, q) pairs of its nonzero blocks
  /// (either order, duplicates allowed; the diagonal blocks are always part of it). Orders the
  /// blocks (AMD) and computes the pattern of L.
  void analyze(int blocks, const std::vector<std::pair<int, int>>& pattern);

  /// Slot of block (p, q) of A; (p, q) must be a diagonal block or in the analyzed pattern.
  Slot slot(int p, int q) const;

  /// The block storage: A goes in before factorize() (every slot, fill slots zero: clear()),
  /// L comes out. A diagonal block must be given as the full symmetric 3 x 3 block.
  Eigen::Matrix3d* values() { return values_.data(); }
  void clear();

  /// L L^T = A in place. False if A is not positive definite (the values are then unusable).
  bool factorize();

  /// A^-1 b after a successful factorize().
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;

  int blocks() const { return n_; }
  /// Nonzero blocks of L (the diagonal included).
  int factor_blocks() const { return static_cast<int>(row_.size()); }

 private:
  int n_ = 0;
  std::vector<int> perm_;                 ///< new index of block p
  std::vector<int> col_ptr_, row_;        ///< pattern of L by columns, the diagonal first
  std::vector<int> rows_ptr_;             ///< per column j: [rows_ptr_[j], rows_ptr_[j+1]) in rows_
  std::vector<std::pair<int, int>> rows_; ///< (column k < j, position of L_jk) for each row j
  std::vector<Eigen::Matrix3d> values_;
  std::vector<Eigen::Matrix3d> diag_inv_; ///< L_jj^-1
  std::vector<int> pos_;                  ///< workspace: position of row i in the current column
};

}  // namespace facet::vtpi
