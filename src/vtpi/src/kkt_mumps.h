#pragma once
// The KKT matrix of the Newton/SQP solver (sqp.h) and its general factorization by MUMPS
// (private to the engine). Kkt holds the pattern of [W + dw I, J^T; J, -dc I] (lower triangle)
// with the slot of every diagonal entry; MumpsLdlt factorizes any symmetric matrix given by its
// lower triangle and reports its inertia.
#include <Eigen/SparseCore>
#include <algorithm>
#include <utility>
#include <vector>

#include <dmumps_c.h>

#include "facet/core/errors.h"

namespace facet::vtpi::detail {

using SpMat = Eigen::SparseMatrix<double>;

/// The KKT matrix [W + dw I, J^T; J, -dc I] (lower triangle), with the slot of every
/// contribution precomputed, so each iteration only adds values.
class Kkt {
 public:
  int n = 0, m = 0;
  SpMat K;
  std::vector<int> diag;  ///< slot of each diagonal entry

  /// pairs: lower-triangle entries (row, column) of the KKT index space (free variables, then
  /// constraint rows); MUMPS orders and pivots itself.
  void build(int n_, int m_, const std::vector<std::pair<int, int>>& pairs) {
    n = n_, m = m_;
    std::vector<Eigen::Triplet<double>> e;
    e.reserve(pairs.size() + n + m);
    for (const auto& [a, b] : pairs) e.emplace_back(std::max(a, b), std::min(a, b), 0.0);
    for (int k = 0; k < n + m; ++k) e.emplace_back(k, k, 0.0);
    K.resize(n + m, n + m);
    K.setFromTriplets(e.begin(), e.end());
    K.makeCompressed();
    diag.resize(n + m);
    for (int k = 0; k < n + m; ++k) diag[k] = slot_at(k, k);
  }

  /// Slot of KKT entry (a, b) (either order).
  int slot(int a, int b) const { return slot_at(std::max(a, b), std::min(a, b)); }

 private:
  int slot_at(int r, int c) const {
    const int* begin = K.innerIndexPtr() + K.outerIndexPtr()[c];
    const int* end = K.innerIndexPtr() + K.outerIndexPtr()[c + 1];
    const int* it = std::lower_bound(begin, end, r);
    if (it == end || *it != r) throw SolverError("newton: KKT pattern misses an entry");
    return static_cast<int>(it - K.innerIndexPtr());
  }
};

/// MUMPS (sequential, the same library Ipopt uses) on a symmetric matrix given by its lower
/// triangle: analysis once (pivot order: from 10000 rows up METIS's nested dissection, computed
/// through CHOLMOD; below, MUMPS's own),
/// then numerical factorization with threshold pivoting (1x1 and 2x2) and the number of
/// negative pivots (the inertia).
class MumpsLdlt {
 public:
  ~MumpsLdlt() {
    if (init_) {
      id_.job = -2;
      dmumps_c(&id_);
    }
  }
  /// amd: MUMPS's AMD ordering and no scaling (ICNTL(7) = 0, ICNTL(8) = 0), cheaper on small
  /// systems; otherwise METIS's order from 10000 rows up (MUMPS's own choice below, or where
  /// CHOLMOD's METIS fails).
  void analyze(const SpMat& lower, bool amd = false);
  /// Values in the order of the analyzed lower triangle. Returns false if MUMPS failed.
  bool factorize(const double* values);
  int negative_pivots() const { return id_.infog[11]; }
  int null_pivots() const { return id_.infog[27]; }
  /// Factorizations that ran out of MUMPS's workspace (ICNTL(14) = 100 %, grown 4x and retried below 10000 rows).
  int workspace_failures() const { return workspace_failures_; }
  /// INFOG(13): pivots delayed by the threshold test in the last factorization.
  int delayed_pivots() const { return id_.infog[12]; }
  Eigen::VectorXd solve(const Eigen::VectorXd& b);

 private:
  DMUMPS_STRUC_C id_{};
  bool init_ = false;
  int n_ = 0, workspace_failures_ = 0;
  std::vector<MUMPS_INT> irn_, jcn_, perm_in_;
  std::vector<double> values_;
};

}  // namespace facet::vtpi::detail
