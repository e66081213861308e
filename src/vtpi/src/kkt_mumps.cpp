// MumpsLdlt (kkt_mumps.h): MUMPS, sequential, the same library Ipopt uses.
#include <cmath>
#include <string>

#include "kkt_mumps.h"

namespace facet::vtpi::detail {

void MumpsLdlt::analyze(const SpMat& lower, bool amd) {
  id_ = DMUMPS_STRUC_C{};
  id_.job = -1, id_.par = 1, id_.sym = 2, id_.comm_fortran = -987654;
  dmumps_c(&id_);
  init_ = true;
  id_.icntl[0] = -1, id_.icntl[1] = -1, id_.icntl[2] = -1, id_.icntl[3] = 0;
  id_.icntl[13] = 100;  // ICNTL(14): workspace margin (%)
  id_.cntl[0] = 1e-2;   // CNTL(1): threshold pivoting (MUMPS default for symmetric indefinite)
  if (amd) id_.icntl[6] = 0, id_.icntl[7] = 0;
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
  // No retry with a larger workspace where MUMPS runs out of it (INFO(1) = -8, -9): that only
  // happens with masses of delayed pivots, where a retry runs for minutes in one factorization
  // (the generated 160 x 160 twisted grid); the caller treats the failure like a wrong inertia
  // (more regularization, or the row-projected Hessian).
  id_.job = 2;
  dmumps_c(&id_);
  if (id_.info[0] == -8 || id_.info[0] == -9) ++workspace_failures_;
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
