// AugmentedCholesky (facet/vtpi/detail/augmented_cholesky.h): the primal Schur complement
// M = W + J^T D^-1 J of the regularized KKT matrix, factorized by CHOLMOD's supernodal Cholesky
// (symbolic analysis once), and the exact system met by GMRES-based iterative refinement.
#include "facet/vtpi/detail/augmented_cholesky.h"

#include <omp.h>
#if defined(__GLIBC__)
#include <dlfcn.h>
#endif

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <cmath>

namespace facet::vtpi::detail {

namespace {

/// D's floor relative to |J_r|^2 / (mean diagonal of W): small enough that the
/// refinement contracts by about this factor per step, large enough that M stays well
/// conditioned (its condition number grows like 1 / kRelativeShift).
constexpr double kRelativeShift = 1e-7;

/// Refinement steps at most, and the relative residual at which it stops.
constexpr int kMaxRefinements = 10;
constexpr double kRefinementTolerance = 1e-14;

}  // namespace
}  // namespace facet::vtpi::detail

// OpenBLAS's thread control where the BLAS is OpenBLAS (weak: absent with another BLAS).
extern "C" {
void openblas_set_num_threads(int) __attribute__((weak));
int openblas_get_num_threads(void) __attribute__((weak));
}

namespace facet::vtpi::detail {
namespace {

/// Set by SerialOpenMp: GOMP_parallel (below) runs a region's body directly on this thread.
thread_local bool t_inline_regions = false;

/// CHOLMOD's supernodal factorization opens OpenMP regions with a compiled-in 4 threads
/// (CHOLMOD_OMP_NUM_THREADS) around loops of a few hundred entries; on a 2-core machine their
/// wake-ups cost more than the loops (fertility: 2.6 s of system time in futex calls for a
/// 4.9 s solve). Inside this guard every OpenMP region of the calling thread runs serially
/// (max-active-levels 0), and so does OpenBLAS: the supernodes of these factors are too small
/// for its threads (sword: 41.7 s wall with two against 37.3 s with one). Even a serial region
/// costs libgomp a one-thread team and a futex wake-up at its closing barrier, one system call
/// per supernode (sword: 9 % of the solve's CPU time); inside the guard GOMP_parallel runs the
/// body directly instead, as an orphaned construct on one thread (the same work split).
class SerialOpenMp {
 public:
  SerialOpenMp() : levels_(omp_get_max_active_levels()), inline_(t_inline_regions) {
    omp_set_max_active_levels(0);
    // Only outside a team: a region body run directly inside one would split its loops over
    // the team's threads that never run them.
    t_inline_regions = omp_get_num_threads() == 1;
    if (openblas_get_num_threads && openblas_set_num_threads) {
      blas_threads_ = openblas_get_num_threads();
      if (blas_threads_ > 1) openblas_set_num_threads(1);
    }
  }
  ~SerialOpenMp() {
    t_inline_regions = inline_;
    omp_set_max_active_levels(levels_);
    if (blas_threads_ > 1) openblas_set_num_threads(blas_threads_);
  }
  SerialOpenMp(const SerialOpenMp&) = delete;
  SerialOpenMp& operator=(const SerialOpenMp&) = delete;

 private:
  int levels_;
  bool inline_;
  int blas_threads_ = 0;
};

}  // namespace
}  // namespace facet::vtpi::detail

#if defined(__GLIBC__)
// libgomp's entry of `#pragma omp parallel` (GCC's ABI, GOMP_4.0), interposed: CHOLMOD's calls
// resolve to this definition in the executable. Outside SerialOpenMp it forwards to libgomp's.
extern "C" void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags) {
  if (facet::vtpi::detail::t_inline_regions) {
    fn(data);
    return;
  }
  using Entry = void (*)(void (*)(void*), void*, unsigned, unsigned);
  static const Entry next = [] {
    void* f = dlvsym(RTLD_NEXT, "GOMP_parallel", "GOMP_4.0");
    return reinterpret_cast<Entry>(f ? f : dlsym(RTLD_NEXT, "GOMP_parallel"));
  }();
  next(fn, data, num_threads, flags);
}
#endif

namespace facet::vtpi::detail {

struct AugmentedCholesky::Cholmod {
  Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> llt;
  Cholmod() { llt.cholmod().print = 0; }  // "not positive definite" is an answer, not a warning
};

AugmentedCholesky::AugmentedCholesky() : chol_(std::make_unique<Cholmod>()) {}
AugmentedCholesky::~AugmentedCholesky() = default;

bool AugmentedCholesky::analyze(const SpMat& K, int n) {
  n_ = n, m_ = static_cast<int>(K.rows()) - n;
  lowerK_ = K;
  // J's entries per row, W's entries, the rows' diagonals.
  std::vector<std::vector<std::pair<int, int>>> rows(m_);  // per row: (column, K slot)
  std::vector<Eigen::Triplet<double>> pattern;
  row_diag_.assign(m_, -1);
  w_slots_.clear();
  for (int c = 0; c < K.outerSize(); ++c) {
    for (int k = K.outerIndexPtr()[c]; k < K.outerIndexPtr()[c + 1]; ++k) {
      const int r = K.innerIndexPtr()[k];
      if (c < n_ && r < n_) {
        pattern.emplace_back(r, c, 0.0);
        w_slots_.push_back({k, -1});
      } else if (c < n_) {
        rows[r - n_].push_back({c, k});
      } else if (r == c) {
        row_diag_[r - n_] = k;
      } else {
        return false;  // two rows coupled: no primal Schur complement of this shape
      }
    }
  }
  row_begin_.assign(1, 0);
  pair_begin_.assign(1, 0);
  j_slot_.clear(), j_col_.clear();
  for (auto& row : rows) {
    std::sort(row.begin(), row.end());
    for (std::size_t a = 0; a < row.size(); ++a) {
      j_col_.push_back(row[a].first), j_slot_.push_back(row[a].second);
      for (std::size_t b = 0; b <= a; ++b) pattern.emplace_back(row[a].first, row[b].first, 0.0);
    }
    row_begin_.push_back(static_cast<int>(j_slot_.size()));
    pair_begin_.push_back(pair_begin_.back() + static_cast<int>(row.size() * (row.size() + 1) / 2));
  }
  for (int k = 0; k < n_; ++k) pattern.emplace_back(k, k, 0.0);
  M_.resize(n_, n_);
  M_.setFromTriplets(pattern.begin(), pattern.end());
  M_.makeCompressed();
  auto slot = [&](int r, int c) {
    if (r < c) std::swap(r, c);
    const int* begin = M_.innerIndexPtr() + M_.outerIndexPtr()[c];
    const int* end = M_.innerIndexPtr() + M_.outerIndexPtr()[c + 1];
    return static_cast<int>(std::lower_bound(begin, end, r) - M_.innerIndexPtr());
  };
  std::size_t w = 0;
  for (int c = 0; c < n_; ++c)
    for (int k = K.outerIndexPtr()[c]; k < K.outerIndexPtr()[c + 1]; ++k)
      if (K.innerIndexPtr()[k] < n_) w_slots_[w++].second = slot(K.innerIndexPtr()[k], c);
  pair_slot_.clear();
  pair_slot_.reserve(pair_begin_.back());
  for (int r = 0; r < m_; ++r)
    for (int a = row_begin_[r]; a < row_begin_[r + 1]; ++a)
      for (int b = row_begin_[r]; b <= a; ++b) pair_slot_.push_back(slot(j_col_[a], j_col_[b]));
  // J by columns (solve_perturbed()): each column's entries, rows ascending.
  jt_begin_.assign(n_ + 1, 0);
  for (int c : j_col_) ++jt_begin_[c + 1];
  for (int c = 0; c < n_; ++c) jt_begin_[c + 1] += jt_begin_[c];
  jt_entry_.resize(j_col_.size()), jt_row_.resize(j_col_.size());
  {
    std::vector<int> next(jt_begin_.begin(), jt_begin_.end() - 1);
    for (int r = 0; r < m_; ++r)
      for (int e = row_begin_[r]; e < row_begin_[r + 1]; ++e) {
        const int k = next[j_col_[e]]++;
        jt_entry_[k] = e, jt_row_[k] = r;
      }
  }
  // K's rows over both triangles (residual()): one pass over the columns appends each lower
  // entry (i, c) to row i and, mirrored, to row c, so every row's columns come out ascending.
  const int N = static_cast<int>(K.rows());
  full_begin_.assign(N + 1, 0);
  for (int c = 0; c < N; ++c)
    for (int k = K.outerIndexPtr()[c]; k < K.outerIndexPtr()[c + 1]; ++k) {
      ++full_begin_[K.innerIndexPtr()[k] + 1];
      if (K.innerIndexPtr()[k] != c) ++full_begin_[c + 1];
    }
  for (int i = 0; i < N; ++i) full_begin_[i + 1] += full_begin_[i];
  full_col_.resize(full_begin_[N]), full_slot_.resize(full_begin_[N]);
  std::vector<int> fill(full_begin_.begin(), full_begin_.end() - 1);
  for (int c = 0; c < N; ++c)
    for (int k = K.outerIndexPtr()[c]; k < K.outerIndexPtr()[c + 1]; ++k) {
      const int i = K.innerIndexPtr()[k];
      full_col_[fill[i]] = c, full_slot_[fill[i]++] = k;
      if (i != c) full_col_[fill[c]] = i, full_slot_[fill[c]++] = k;
    }
  full_values_.resize(full_begin_[N]);
  SerialOpenMp serial;
  chol_->llt.analyzePattern(M_);
  shift_.assign(m_, 0.0);
  return chol_->llt.info() == Eigen::Success;
}

bool AugmentedCholesky::factorize(const double* K) {
  values_.assign(K, K + lowerK_.nonZeros());
  for (std::size_t e = 0; e < full_slot_.size(); ++e) full_values_[e] = K[full_slot_[e]];
  double* M = M_.valuePtr();
  std::fill(M, M + M_.nonZeros(), 0.0);
  for (const auto& [k, s] : w_slots_) M[s] += K[k];
  // D's floor per row from its own norm and W's mean diagonal, so that every row's part of the
  // refinement contracts alike however the rows are scaled.
  double w_scale = 0;
  for (int c = 0; c < n_; ++c) w_scale += std::abs(K[lowerK_.outerIndexPtr()[c]]);  // diagonal first
  w_scale = std::max(w_scale / std::max(n_, 1), 1e-300);
  for (int r = 0; r < m_; ++r) {
    double row_norm2 = 0;
    for (int a = row_begin_[r]; a < row_begin_[r + 1]; ++a) row_norm2 += K[j_slot_[a]] * K[j_slot_[a]];
    shift_[r] = std::max(-K[row_diag_[r]], kRelativeShift * row_norm2 / w_scale);
    const double inv = shift_[r] > 0 ? 1 / shift_[r] : 0;
    int p = pair_begin_[r];
    for (int a = row_begin_[r]; a < row_begin_[r + 1]; ++a) {
      const double ja = K[j_slot_[a]] * inv;
      for (int b = row_begin_[r]; b <= a; ++b) M[pair_slot_[p++]] += ja * K[j_slot_[b]];
    }
  }
  {
    SerialOpenMp serial;
    chol_->llt.factorize(M_);
  }
  positive_definite_ = chol_->llt.info() == Eigen::Success;
  return true;
}

namespace {

/// Row by row over K's both triangles, columns ascending (contiguous reads, no scattered
/// writes): out_i = base_i - sum (kSubtract) or sum_k K_ik x_k, the terms taken one by one in
/// column order, so each out_i is the same sequence of operations as a pass over the lower
/// triangle's columns. Serial: on two threads the second one spins between these short loops
/// (docs/vtpi.md).
template <bool kSubtract>
void row_products(const std::vector<int>& begin, const std::vector<int>& col,
                  const std::vector<double>& values, const Eigen::VectorXd* base,
                  const Eigen::VectorXd& x, Eigen::VectorXd& out) {
  const int N = static_cast<int>(x.size());
  out.resize(N);
  for (int i = 0; i < N; ++i) {
    double acc = base ? (*base)[i] : 0.0;
    for (int k = begin[i]; k < begin[i + 1]; ++k) {
      if constexpr (kSubtract) acc -= values[k] * x[col[k]];
      else acc += values[k] * x[col[k]];
    }
    out[i] = acc;
  }
}

}  // namespace

void AugmentedCholesky::residual(const Eigen::VectorXd& b, const Eigen::VectorXd& x,
                                 Eigen::VectorXd& r) const {
  row_products<true>(full_begin_, full_col_, full_values_, &b, x, r);
}

void AugmentedCholesky::solve_perturbed(const Eigen::VectorXd& b, Eigen::VectorXd& z) {
  // [W, J^T; J, -D] [x; y] = [a; c]:  M x = a + J^T D^-1 c,  y = D^-1 (J x - c). J^T's
  // product by columns of J, rows ascending: the same additions per entry in the same order as
  // a pass over J's rows.
  t_.resize(m_);
  for (int r = 0; r < m_; ++r) t_[r] = b[n_ + r] / shift_[r];
  rhs_.resize(n_);
  for (int c = 0; c < n_; ++c) {
    double acc = b[c];
    for (int k = jt_begin_[c]; k < jt_begin_[c + 1]; ++k) acc += values_[j_slot_[jt_entry_[k]]] * t_[jt_row_[k]];
    rhs_[c] = acc;
  }
  z.resize(n_ + m_);
  {
    SerialOpenMp serial;
    z.head(n_) = chol_->llt.solve(rhs_);
  }
  for (int r = 0; r < m_; ++r) {
    double jx = 0;
    for (int e = row_begin_[r]; e < row_begin_[r + 1]; ++e) jx += values_[j_slot_[e]] * z[j_col_[e]];
    z[n_ + r] = (jx - b[n_ + r]) / shift_[r];
  }
}

// Flexible GMRES on the unperturbed K, right-preconditioned by the perturbed solve (Saad,
// "A flexible inner-outer preconditioned GMRES algorithm", 1993; GMRES-based iterative
// refinement as in Carson & Higham 2017). The stationary refinement z += K_D^-1 (b - K z)
// contracts by the largest eigenvalue of D (D + J W^-1 J^T)^-1, which nearly dependent
// coplanarity rows push towards 1 (gear x1: 0.15-0.3 per step; 10 steps end at relative
// residuals 1e-12 to 1e-14); GMRES minimizes the residual over all combinations of the same
// products. A step costs one perturbed solve and one product with K, as a refinement step does;
// the cycle keeps the preconditioned directions Z_j = K_D^-1 V_j.
Eigen::VectorXd AugmentedCholesky::solve(const Eigen::VectorXd& b) {
  const int N = n_ + m_;
  const double bnorm = std::max(b.lpNorm<Eigen::Infinity>(), 1e-300);
  const double target = kRefinementTolerance * bnorm;
  Eigen::VectorXd z;
  solve_perturbed(b, z);
  residual(b, z, r_);
  double norm = r_.lpNorm<Eigen::Infinity>();
  last_refinements_ = 0;
  constexpr int k_max = kMaxRefinements;
  V_.resize(N, k_max + 1), Z_.resize(N, k_max);
  H_.setZero(k_max + 1, k_max);
  Eigen::VectorXd g(k_max + 1), cs(k_max), sn(k_max), w(N), zj;
  while (norm > target && last_refinements_ < k_max && std::isfinite(norm)) {
    const double beta = r_.norm();
    // The cycle stops where the residual's largest entry would meet the target, estimated
    // from the ratio of its two norms at the cycle's start.
    const double inner_target = target * beta / norm;
    V_.col(0) = r_ / beta;
    g.setZero(), g[0] = beta;
    int j = 0;
    while (last_refinements_ < k_max) {
      vj_ = V_.col(j);
      solve_perturbed(vj_, zj);
      Z_.col(j) = zj;
      ++last_refinements_;
      product(zj, w);
      for (int i = 0; i <= j; ++i) {  // modified Gram-Schmidt
        const double h = V_.col(i).dot(w);
        H_(i, j) = h;
        w -= h * V_.col(i);
      }
      const double h_next = w.norm();
      H_(j + 1, j) = h_next;
      if (h_next > 0) V_.col(j + 1) = w / h_next;
      for (int i = 0; i < j; ++i) {  // the earlier Givens rotations, then this column's own
        const double t = cs[i] * H_(i, j) + sn[i] * H_(i + 1, j);
        H_(i + 1, j) = -sn[i] * H_(i, j) + cs[i] * H_(i + 1, j);
        H_(i, j) = t;
      }
      const double rho = std::hypot(H_(j, j), h_next);
      cs[j] = rho > 0 ? H_(j, j) / rho : 1, sn[j] = rho > 0 ? h_next / rho : 0;
      H_(j, j) = rho, H_(j + 1, j) = 0;
      g[j + 1] = -sn[j] * g[j], g[j] *= cs[j];
      ++j;
      if (!(std::abs(g[j]) > inner_target) || rho == 0 || h_next == 0) break;
    }
    // y = R^-1 g on the rotated j x j triangle; the trial point z + Z y.
    Eigen::VectorXd y = g.head(j);
    for (int i = j - 1; i >= 0; --i) {
      for (int c = i + 1; c < j; ++c) y[i] -= H_(i, c) * y[c];
      y[i] = H_(i, i) != 0 ? y[i] / H_(i, i) : 0;
    }
    const Eigen::VectorXd trial = z + Z_.leftCols(j) * y;
    residual(b, trial, rt_);
    const double nt = rt_.lpNorm<Eigen::Infinity>();
    if (!(nt < norm)) break;  // rounding: no better combination
    const bool stalled = !(nt < 0.5 * norm);
    z = trial, r_.swap(rt_), norm = nt;
    if (stalled) break;
  }
  last_residual_ = norm / bnorm;
  return z;
}

void AugmentedCholesky::product(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  row_products<false>(full_begin_, full_col_, full_values_, nullptr, x, y);
}

}  // namespace facet::vtpi::detail
