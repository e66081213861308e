// MumpsLdlt (kkt_mumps.h): MUMPS, sequential, the same library Ipopt uses, with METIS's
// nested dissection (through CHOLMOD) as its pivot order.
#include <cholmod.h>

#include <cmath>
#include <string>

#include "kkt_mumps.h"

namespace facet::vtpi::detail {

namespace {

constexpr int kMetisMinRows = 10000;

/// METIS_NodeND through CHOLMOD on the symmetric matrix of lower triangle `lower`: the
/// position (1-based, MUMPS's PERM_IN) of each index in the pivot order; empty if CHOLMOD fails.
std::vector<MUMPS_INT> metis_positions(SpMat lower) {
  lower.makeCompressed();
  cholmod_common cc;
  cholmod_start(&cc);
  cc.print = 0;
  cholmod_sparse A{};
  A.nrow = A.ncol = static_cast<std::size_t>(lower.rows());
  A.nzmax = static_cast<std::size_t>(lower.nonZeros());
  A.p = lower.outerIndexPtr(), A.i = lower.innerIndexPtr(), A.x = lower.valuePtr();
  A.stype = -1;  // the lower triangle of a symmetric matrix
  A.itype = CHOLMOD_INT, A.xtype = CHOLMOD_REAL, A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1, A.packed = 1;
  std::vector<int> order(lower.rows());
  const bool ok = cholmod_metis(&A, nullptr, 0, 1, order.data(), &cc);
  cholmod_finish(&cc);
  std::vector<MUMPS_INT> pos;
  if (!ok) return pos;
  pos.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) pos[order[k]] = static_cast<MUMPS_INT>(k + 1);
  return pos;
}

}  // namespace

void MumpsLdlt::analyze(const SpMat& lower, bool amd) {
  id_ = DMUMPS_STRUC_C{};
  id_.job = -1, id_.par = 1, id_.sym = 2, id_.comm_fortran = -987654;
  dmumps_c(&id_);
  init_ = true;
  id_.icntl[0] = -1, id_.icntl[1] = -1, id_.icntl[2] = -1, id_.icntl[3] = 0;
  id_.icntl[13] = 100;  // ICNTL(14): workspace margin (%)
  id_.cntl[0] = 1e-2;   // CNTL(1): threshold pivoting (MUMPS default for symmetric indefinite)
  if (amd) id_.icntl[6] = 0, id_.icntl[7] = 0;
  // METIS's order (ICNTL(7) = 1, a user permutation) from 10000 rows up: on the points-only KKT
  // matrix of the gear after one Catmull-Clark step 15.9 M factor entries and 4.8 GFlop per
  // factorization against 19.7 M and 9.6 GFlop for MUMPS's own choice there (AMF); below, AMF
  // is faster (fandisk, about 3000 rows: 0.30 against 0.35 s CPU for the solve). Debian's
  // sequential MUMPS has no METIS of its own. Where CHOLMOD fails, MUMPS orders by itself.
  if (!amd && lower.rows() >= kMetisMinRows &&
      (perm_in_ = metis_positions(lower)).size() == static_cast<std::size_t>(lower.rows()))
    id_.icntl[6] = 1, id_.perm_in = perm_in_.data();
  n_ = lower.rows();
  irn_.clear(), jcn_.clear();
  for (int c = 0; c < lower.outerSize(); ++c)
    for (SpMat::InnerIterator it(lower, c); it; ++it) irn_.push_back(it.row() + 1), jcn_.push_back(c + 1);
  values_.assign(irn_.size(), 0.0);
  id_.n = n_;
  id_.nnz = static_cast<MUMPS_INT8>(irn_.size());
  id_.irn = irn_.data(), id_.jcn = jcn_.data(), id_.a = values_.data();
  id_.job = 1;
  dmumps_c(&id_);
  if (id_.info[0] < 0) throw SolverError("newton: MUMPS analysis failed (INFO(1) = " + std::to_string(id_.info[0]) + ")");
}

bool MumpsLdlt::factorize(const double* values) {
  std::copy(values, values + values_.size(), values_.begin());
  // Where MUMPS runs out of workspace (INFO(1) = -8, -9) the workspace grows 4x and the
  // factorization is retried, at most 3 times, below kMetisMinRows rows only (small meshes need
  // it: quads/dos_helical-minimal.obj stops the Newton path after 5 iterations without it). On
  // large matrices it runs out under masses of delayed pivots, where a retry runs for minutes in
  // one factorization (the generated 160 x 160 twisted grid); there the caller treats the failure
  // like a wrong inertia (more regularization, or the row-projected Hessian).
  for (int attempt = 0;; ++attempt) {
    id_.job = 2;
    dmumps_c(&id_);
    if (id_.info[0] != -8 && id_.info[0] != -9) break;
    ++workspace_failures_;
    if (n_ >= kMetisMinRows || attempt == 3) break;
    id_.icntl[13] *= 4;
  }
  return id_.info[0] >= 0;
}

Eigen::VectorXd MumpsLdlt::solve(const Eigen::VectorXd& b) {
  Eigen::VectorXd x = b;
  id_.rhs = x.data();
  id_.nrhs = 1, id_.lrhs = n_;
  id_.job = 3;
  dmumps_c(&id_);
  if (id_.info[0] < 0) x.setConstant(std::nan(""));
  return x;
}

}  // namespace facet::vtpi::detail
