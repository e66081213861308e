// The SQP phase's inertia correction by clamped row curvatures (sqp.h; ours). On the
// points-only path a coplanarity row's curvature lambda_r Hess g_r is indefinite (the volume is
// trilinear in the points); where |lambda_r| is large it outweighs the energy's curvature and
// the Hessian of the Lagrangian lacks the inertia of a minimizer. Ipopt's correction adds dw I
// to every variable (Wachter & Biegler 2006, Sec. 3.1); once dw is far above the energy's
// curvature that turns the whole step into a short gradient step. Here, past that point, only
// the most negative eigenvalues of the rows' curvatures are raised, to -c, with c as large as
// the inertia allows: the step stays Newton's where the rows are not the cause.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sqp.h"

namespace facet::vtpi::detail {

void Sqp::decompose_rows() {
  Stopwatch pw;
  base_exact_ = base_;
  const int rows = static_cast<int>(rows_curv_.size());
  row_eval_.assign(static_cast<std::size_t>(rows) * 12, 0.0);
  row_evec_.resize(static_cast<std::size_t>(rows) * 144);
#pragma omp parallel for schedule(static) if (rows > 2000)
  for (int r = 0; r < rows; ++r) {
    const RowCurvature& rc = rows_curv_[r];
    Eigen::Matrix<double, 12, 12> H = Eigen::Matrix<double, 12, 12>::Zero();  // zero-padded
    for (std::size_t e = 0; e < rc.at.size(); ++e) {
      const auto [i, j] = rc.at[e];
      if (i < 0 || j < 0) continue;
      const double v = con_values_[rc.begin + e];
      H(i, j) += v;
      if (i != j) H(j, i) += v;
    }
    Eigen::SelfAdjointEigenSolver<decltype(H)> es(H);
    std::copy(es.eigenvalues().data(), es.eigenvalues().data() + 12, row_eval_.data() + 12 * r);
    std::copy(es.eigenvectors().data(), es.eigenvectors().data() + 144, row_evec_.data() + 144 * r);
  }
  row_ev_min_ = 0;
  for (int r = 0; r < rows; ++r) row_ev_min_ = std::min(row_ev_min_, row_eval_[12 * r]);
  t_project_ += pw.seconds();
}

void Sqp::assemble_clamped(double c) {
  Stopwatch pw;
  base_ = base_exact_;
  const int rows = static_cast<int>(rows_curv_.size());
  for (int r = 0; r < rows; ++r) {
    const double* ev = row_eval_.data() + 12 * r;
    if (ev[0] >= -c) continue;
    const RowCurvature& rc = rows_curv_[r];
    const int nv = static_cast<int>(rc.vars.size());
    const Eigen::Map<const Eigen::Matrix<double, 12, 12>> V(row_evec_.data() + 144 * r);
    Eigen::Matrix<double, 12, 12> A = Eigen::Matrix<double, 12, 12>::Zero();
    for (int k = 0; k < 12 && ev[k] < -c; ++k) A.noalias() += (-c - ev[k]) * V.col(k) * V.col(k).transpose();
    std::size_t s = 0;
    for (int i = 0; i < nv; ++i)
      for (int j = 0; j <= i; ++j) base_[rc.slots[s++]] += A(i, j);
  }
  t_project_ += pw.seconds();
}

bool Sqp::clamp_search(double floor) {
  decompose_rows();
  const double worst = -row_ev_min_;
  if (!(worst > 0)) return false;
  double c = clamp_last_ > 0 ? std::min(3 * clamp_last_, 0.5 * worst) : 0.5 * worst;
  for (;;) {
    if (out_of_time()) break;
    assemble_clamped(c);
    const int ok = factorize(floor);
    if (o_.print_level > 5) std::fprintf(stderr, "  clamp %.2e of %.2e: %d\n", c, worst, ok);
    if (ok == 1) {
      clamp_last_ = c;
      clamped_ = true;
      return true;
    }
    if (ok < 0 || c == 0) break;
    c = c / 4 < 1e-6 * worst ? 0 : c / 4;
  }
  base_ = base_exact_;
  clamp_last_ = 0;
  return false;
}

}  // namespace facet::vtpi::detail
