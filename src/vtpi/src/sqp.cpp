// The Newton/SQP solver (sqp.h): its setup (the KKT pattern, the choice of KKT solver), the
// evaluations of the problem's blocks, and the KKT matrix's assembly, factorization and inertia
// correction. The iteration's phases are in sqp_phases.cpp.
#include "sqp.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "facet/core/errors.h"

namespace facet::vtpi::detail {

// ---------------------------------------------------------------- setup

Sqp::Sqp(const Problem& p, const SolverOptions& o, Progress& progress) : p_(p), o_(o), progress_(progress) {
  N_ = p.layout.size();
  free_.assign(N_, -1);
  for (int k = 0; k < N_; ++k) {
    if (p.lower[k] == p.upper[k]) continue;
    if (std::isfinite(p.lower[k]) || std::isfinite(p.upper[k]))
      throw SolverError("newton: variable bounds other than fixing are not supported");
    free_[k] = n_++;
    vars_.push_back(k);
  }
  collect_blocks();
  collect_row_curvatures();
  build_kkt_pattern();
}

void Sqp::collect_blocks() {
  const Problem& p = p_;
  for (const auto& c : p.constraints) {
    std::vector<double> lo(c->rows()), up(c->rows());
    c->bounds(lo.data(), up.data());
    for (int r = 0; r < c->rows(); ++r)
      if (lo[r] != up[r]) throw SolverError("newton: inequality constraints are not supported");
    Block b;
    b.row = m_;
    b.jac_begin = jac_.size();
    c->jacobian_pattern(jac_);
    for (std::size_t k = b.jac_begin; k < jac_.size(); ++k) jac_[k].row += m_;
    b.hess_begin = hess_con_.size();
    c->hessian_pattern(hess_con_);
    b.hess_count = hess_con_.size() - b.hess_begin;
    blocks_.push_back(b);
    m_ += c->rows();
  }
  for (const auto& t : p.terms) {
    term_begin_.push_back(hess_term_.size());
    t.term->hessian_pattern(hess_term_);
  }
  term_begin_.push_back(hess_term_.size());
}

void Sqp::collect_row_curvatures() {
  const Problem& p = p_;
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const int k = p.constraints[b]->hessian_entries_per_row();
    if (k <= 0 || static_cast<std::size_t>(k) * p.constraints[b]->rows() != blocks_[b].hess_count) {
      for (std::size_t e = blocks_[b].hess_begin; e < blocks_[b].hess_begin + blocks_[b].hess_count; ++e)
        exact_con_.push_back(e);
      continue;
    }
    for (int r = 0; r < p.constraints[b]->rows(); ++r) {
      RowCurvature rc;
      rc.begin = blocks_[b].hess_begin + static_cast<std::size_t>(k) * r;
      auto local = [&](int var) -> signed char {
        const int f = free_[var];
        if (f < 0) return -1;
        auto it = std::find(rc.vars.begin(), rc.vars.end(), f);
        if (it != rc.vars.end()) return static_cast<signed char>(it - rc.vars.begin());
        rc.vars.push_back(f);
        return static_cast<signed char>(rc.vars.size() - 1);
      };
      for (int e = 0; e < k; ++e) {
        const Entry& en = hess_con_[rc.begin + e];
        rc.at.push_back({local(en.row), local(en.col)});
      }
      if (rc.vars.size() > 12) throw SolverError("newton: a constraint row couples more than 12 variables");
      rows_curv_.push_back(std::move(rc));
    }
  }
}

void Sqp::build_kkt_pattern() {
  // KKT pattern and slots.
  std::vector<std::pair<int, int>> pairs;
  auto add_pair = [&](int a, int b) { pairs.emplace_back(std::max(a, b), std::min(a, b)); };
  for (const auto& rc : rows_curv_)
    for (std::size_t i = 0; i < rc.vars.size(); ++i)
      for (std::size_t j = 0; j <= i; ++j) add_pair(rc.vars[i], rc.vars[j]);
  for (const auto& e : hess_term_)
    if (free_[e.row] >= 0 && free_[e.col] >= 0) add_pair(free_[e.row], free_[e.col]);
  for (const auto& e : hess_con_)
    if (free_[e.row] >= 0 && free_[e.col] >= 0) add_pair(free_[e.row], free_[e.col]);
  for (const auto& e : jac_)
    if (free_[e.col] >= 0) add_pair(n_ + e.row, free_[e.col]);
  kkt_.build(n_, m_, pairs);
  auto slot_of = [&](const Entry& e, int offset_row) {
    const int a = offset_row >= 0 ? offset_row + e.row : free_[e.row];
    const int b = free_[e.col];
    return (a < 0 || b < 0) ? -1 : kkt_.slot(a, b);
  };
  for (const auto& e : hess_term_) term_slot_.push_back(slot_of(e, -1));
  for (const auto& e : hess_con_) con_slot_.push_back(slot_of(e, -1));
  for (const auto& e : jac_) jac_slot_.push_back(slot_of(e, n_));
  for (auto& rc : rows_curv_)
    for (std::size_t i = 0; i < rc.vars.size(); ++i)
      for (std::size_t j = 0; j <= i; ++j) rc.slots.push_back(kkt_.slot(rc.vars[i], rc.vars[j]));
  term_values_.resize(hess_term_.size());
  con_values_.resize(hess_con_.size());
  jac_values_.resize(jac_.size());
}

bool Sqp::setup_kkt_solver(SolveResult& res) {
  std::vector<int> group_of(n_ + m_, -1);
  // The structure is analyzed either way (the SQP path needs it); condense_kkt decides
  // whether the condensation solves the KKT systems.
  bool grouped = p_.layout.points > 0;
  if (grouped) {
    for (int k = 0; k < n_; ++k)
      if (vars_[k] < 3 * p_.layout.points) group_of[k] = vars_[k] / 3;
    std::vector<int> point_of_row(m_, -2);  // -2: no point yet, -1: several
    for (const auto& e : jac_) {
      const int f = free_[e.col];
      if (f < 0 || group_of[f] < 0) continue;
      int& pr = point_of_row[e.row];
      pr = pr == -2 ? group_of[f] : (pr == group_of[f] ? pr : -1);
    }
    for (int r = 0; r < m_; ++r) group_of[n_ + r] = point_of_row[r] >= 0 ? point_of_row[r] : -1;
    // The planes of the global system: free normal and offset variables, and the rows that
    // touch exactly one plane's normal (C_norm).
    const Layout& l = p_.layout;
    std::vector<TangentCholesky::Plane> planes(l.planes);
    for (int i = 0; i < l.planes; ++i) {
      for (int k = 0; k < 3; ++k) planes[i].n[k] = free_[l.normal(i) + k];
      planes[i].h = free_[l.offset(i)];
    }
    std::vector<int> plane_of_row(m_, -2);
    for (const auto& e : jac_) {
      const int v = e.col;
      const int plane = v >= l.normal(0) && v < l.offset(0) ? (v - l.normal(0)) / 3 : -1;
      int& pr = plane_of_row[e.row];
      pr = (plane < 0 || (pr != -2 && pr != plane)) ? -1 : plane;
    }
    bool ok_planes = l.extra == 0;
    for (int r = 0; r < m_ && ok_planes; ++r) {
      if (group_of[n_ + r] >= 0) continue;
      const int plane = plane_of_row[r];
      if (plane < 0 || planes[plane].row >= 0) ok_planes = false;
      else planes[plane].row = n_ + r;
    }
    if (!ok_planes) planes.clear();
    grouped = kkt_solver_.condensed.analyze(kkt_.K, n_, group_of, planes);
  }
  using Kind = KktSolver::Kind;
  if (grouped && o_.condense_kkt) kkt_solver_.kind = Kind::Condensed;
  if (o_.method == SolverMethod::Sqp && !(grouped && kkt_solver_.condensed.max_group_rows() <= 3)) {
    // The SQP path is meant for the structure the condensation serves; elsewhere Ipopt.
    res.x = p_.start;
    res.status = "sqp: the KKT system has no per-point structure (points on at most 3 planes, no point couplings)";
    res.max_violation = p_.max_violation(res.x.data());
    res.seconds_total = total_.seconds();
    return false;
  }
  if (kkt_solver_.kind != Kind::Condensed) {
    // The Cholesky of the primal Schur complement where the rows do not couple with each other
    // (Auto on the points-only path: with MUMPS from the first system it cannot meet;
    // docs/vtpi.md measures both). The SQP's whole-matrix reference solve stays MUMPS.
    const bool cholesky = o_.kkt_factorization == KktFactorization::Cholesky ||
                          (o_.kkt_factorization == KktFactorization::Auto && o_.method != SolverMethod::Sqp);
    if (cholesky && kkt_solver_.cholesky.analyze(kkt_.K, n_)) kkt_solver_.kind = Kind::Cholesky;
    else kkt_solver_.full.analyze(kkt_.K);
  }
  if (o_.print_level > 0)
    std::fprintf(stderr, "newton: KKT solver %s\n",
                 kkt_solver_.kind == Kind::Mumps      ? "MUMPS on the whole matrix"
                 : kkt_solver_.kind == Kind::Cholesky ? "Cholesky of the primal Schur complement (CHOLMOD)"
                 : kkt_solver_.condensed.tangent()    ? "condensed (per-point groups), tangent Cholesky"
                                                      : "condensed (per-point groups), MUMPS");
  return true;
}

double Sqp::curvature_scale() {
  double diag_scale = 0;
  hessians(xfull_, lambda_);
  std::vector<double> d(n_, 0.0);
  for (std::size_t k = 0; k < hess_term_.size(); ++k)
    if (hess_term_[k].row == hess_term_[k].col && free_[hess_term_[k].row] >= 0)
      d[free_[hess_term_[k].row]] += term_values_[k];
  for (double v : d) diag_scale += std::abs(v);
  diag_scale = n_ ? std::max(diag_scale / n_, 1e-12) : 1.0;
  return diag_scale;
}

// ---------------------------------------------------------------- evaluations

double Sqp::energy(const std::vector<double>& x) {
  Stopwatch w;
  const double e = p_.energy(x.data());
  fcn_ += w.seconds();
  return e;
}

void Sqp::constraints(const std::vector<double>& x, Eigen::VectorXd& g) {
  Stopwatch w;
  g.resize(m_);
  for (std::size_t b = 0; b < blocks_.size(); ++b) p_.constraints[b]->eval(x.data(), g.data() + blocks_[b].row);
  fcn_ += w.seconds();
}

void Sqp::gradient(const std::vector<double>& x, Eigen::VectorXd& grad) {
  Stopwatch w;
  std::vector<double> full(N_, 0.0);
  for (const auto& t : p_.terms) t.term->add_gradient(x.data(), t.weight, full.data());
  grad.resize(n_);
  for (int k = 0; k < n_; ++k) grad[k] = full[vars_[k]];
  fcn_ += w.seconds();
}

void Sqp::jacobian(const std::vector<double>& x) {
  Stopwatch w;
  for (std::size_t b = 0; b < blocks_.size(); ++b)
    p_.constraints[b]->jacobian_values(x.data(), jac_values_.data() + blocks_[b].jac_begin);
  fcn_ += w.seconds();
}

void Sqp::hessians(const std::vector<double>& x, const Eigen::VectorXd& lambda) {
  Stopwatch w;
  for (std::size_t t = 0; t < p_.terms.size(); ++t)
    p_.terms[t].term->hessian_values(x.data(), p_.terms[t].weight, term_values_.data() + term_begin_[t]);
  for (std::size_t b = 0; b < blocks_.size(); ++b)
    p_.constraints[b]->hessian_values(x.data(), lambda.data() + blocks_[b].row,
                                      con_values_.data() + blocks_[b].hess_begin);
  fcn_ += w.seconds();
}

Eigen::VectorXd Sqp::jt(const Eigen::VectorXd& v) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(n_);
  for (std::size_t k = 0; k < jac_.size(); ++k)
    if (const int c = free_[jac_[k].col]; c >= 0) out[c] += jac_values_[k] * v[jac_[k].row];
  return out;
}

void Sqp::set_point(std::vector<double>& full, const Eigen::VectorXd& x) const {
  for (int k = 0; k < n_; ++k) full[vars_[k]] = x[k];
}

// ---------------------------------------------------------------- the KKT system

void Sqp::assemble(bool projected) {
  std::fill(base_.begin(), base_.end(), 0.0);
  for (std::size_t k = 0; k < term_slot_.size(); ++k)
    if (term_slot_[k] >= 0) base_[term_slot_[k]] += term_values_[k];
  if (!projected) {
    for (std::size_t k = 0; k < con_slot_.size(); ++k)
      if (con_slot_[k] >= 0) base_[con_slot_[k]] += con_values_[k];
  } else {
    for (std::size_t k : exact_con_)
      if (con_slot_[k] >= 0) base_[con_slot_[k]] += con_values_[k];
    Stopwatch pw;
    const int rows = static_cast<int>(rows_curv_.size());
    std::vector<double> packed(rows_curv_.size() * 78);
#pragma omp parallel for schedule(static) if (rows > 2000)
    for (int r = 0; r < rows; ++r) {
      const RowCurvature& rc = rows_curv_[r];
      const int nv = static_cast<int>(rc.vars.size());
      Eigen::Matrix<double, 12, 12> H = Eigen::Matrix<double, 12, 12>::Zero();  // zero-padded
      for (std::size_t e = 0; e < rc.at.size(); ++e) {
        const auto [i, j] = rc.at[e];
        if (i < 0 || j < 0) continue;
        const double v = con_values_[rc.begin + e];
        H(i, j) += v;
        if (i != j) H(j, i) += v;
      }
      Eigen::SelfAdjointEigenSolver<decltype(H)> es(H);
      const auto D = es.eigenvalues().cwiseMax(0.0).eval();
      const auto P = (es.eigenvectors() * D.asDiagonal() * es.eigenvectors().transpose()).eval();
      double* out = packed.data() + 78 * r;
      for (int i = 0; i < nv; ++i)
        for (int j = 0; j <= i; ++j) *out++ = P(i, j);
    }
    for (int r = 0; r < rows; ++r) {
      const double* in = packed.data() + 78 * r;
      for (int slot : rows_curv_[r].slots) base_[slot] += *in++;
    }
    t_project_ += pw.seconds();
  }
  for (std::size_t k = 0; k < jac_slot_.size(); ++k)
    if (jac_slot_[k] >= 0) base_[jac_slot_[k]] += jac_values_[k];
}

void Sqp::assemble_jacobian_only() {
  std::fill(base_.begin(), base_.end(), 0.0);
  for (std::size_t k = 0; k < jac_slot_.size(); ++k)
    if (jac_slot_[k] >= 0) base_[jac_slot_[k]] += jac_values_[k];
}

int Sqp::factorize(double dw) {
  double* K = kkt_.K.valuePtr();
  Stopwatch fw;
  std::copy(base_.begin(), base_.end(), K);
  for (int k = 0; k < n_; ++k) K[kkt_.diag[k]] += dw;
  for (int r = 0; r < m_; ++r) K[kkt_.diag[n_ + r]] -= delta_c_;
  const bool ok = kkt_solver_.factorize(K);
  ++factorizations_;
  t_factor_ += fw.seconds();
  if (o_.print_level > 5)
    std::fprintf(stderr, "  factorize dw %.2e dc %.1e: ok %d, negative pivots %d (want %d), null %d, delayed %d, %.2f s\n",
                 dw, delta_c_, ok, kkt_solver_.negative_pivots(), m_, kkt_solver_.null_pivots(),
                 kkt_solver_.kind == KktSolver::Kind::Mumps ? kkt_solver_.full.delayed_pivots() : 0, fw.seconds());
  if (!ok || kkt_solver_.null_pivots() > 0) return -1;
  return kkt_solver_.negative_pivots() == m_ ? 1 : 0;
}

// Ipopt's rule: dw = max(floor, delta_last / 3), then x8 (x100 the first time) until the inertia
// is that of a minimizer. A dw far above the energy's curvature that still fails means that
// J is (nearly) rank deficient: then the constraint block is regularized too (dc up to 1e-4).
double Sqp::inertia_search(double floor) {
  for (;;) {
    double dw = std::max(floor, delta_last_ == 0 ? 1e-4 : std::max(1e-20, delta_last_ / 3));
    int ok = 0;
    for (int tries = 0; (ok = factorize(dw)) != 1; ++tries) {
      if (out_of_time()) return -1.0;
      if (dw > 1e6 * diag_scale_ || tries > 40) break;
      dw *= delta_last_ == 0 ? 100 : 8;
    }
    if (ok == 1) {
      delta_last_ = dw;
      return dw;
    }
    if (delta_c_ >= 1e-4 || out_of_time()) return -1.0;
    delta_c_ = delta_c_ == 0 ? 1e-8 : 100 * delta_c_;
  }
}

// Like Ipopt once it has found the Hessian degenerate: where the last SQP step needed a
// regularization, start the inertia search at once instead of trying dw = floor first (SQP
// path: 30-50 % fewer factorizations on the duals, the same minima; planarize's Newton path:
// 144 instead of 195 on fertility, the same minimum).
bool Sqp::factorize_exact_or_projected(double floor, double& dw, bool& projected, bool allow_projection) {
  projected = false;
  dw = floor;
  hessians(xfull_, lambda_);
  assemble(false);
  if (!allow_projection && regularized_last_) {
    dw = inertia_search(floor);
    regularized_last_ = dw > floor;
    return dw >= 0;
  }
  int ok = factorize(floor);
  if (ok < 0 && delta_c_ == 0) delta_c_ = 1e-8, ok = factorize(floor);
  if (ok == 1) {
    regularized_last_ = false;
    return true;
  }
  if (!rows_curv_.empty() && allow_projection) {
    projected = true;
    assemble(true);
    if (factorize(floor) == 1) return true;
  }
  dw = inertia_search(floor);
  regularized_last_ = dw > floor;
  return dw >= 0;
}

bool Sqp::out_of_time() {
  if (o_.time_limit > 0 && total_.seconds() > o_.time_limit && !timed_out_) {
    timed_out_ = true;
    status_ = "stopped (time limit)";
  }
  return timed_out_;
}

bool Sqp::kkt_solve(const Eigen::VectorXd& rx, const Eigen::VectorXd& rc, Eigen::VectorXd& dx,
                    Eigen::VectorXd& y) {
  Eigen::VectorXd rhs(n_ + m_);
  for (int k = 0; k < n_; ++k) rhs[k] = rx[k];
  for (int r = 0; r < m_; ++r) rhs[n_ + r] = rc[r];
  Eigen::VectorXd sol = kkt_solver_.solve(rhs);
  if (kkt_solver_.kind == KktSolver::Kind::Cholesky) {
    const double res = kkt_solver_.cholesky.last_relative_residual();
    if (o_.print_level > 5)
      std::fprintf(stderr, "  cholesky solve: %d refinements, residual %.1e\n", kkt_solver_.cholesky.last_refinements(), res);
    if (!(res <= kCholeskyResidual) && o_.kkt_factorization == KktFactorization::Auto) {
      // The unperturbed matrix is (nearly) singular here (J rank deficient and delta_c = 0),
      // which the refinement cannot reach: MUMPS's LDL^T of the same values solves it, and
      // factorizes the rest of this solve.
      if (o_.print_level > 0)
        std::fprintf(stderr, "newton: Cholesky solve residual %.1e, MUMPS from here\n", res);
      kkt_solver_.kind = KktSolver::Kind::Mumps;
      kkt_solver_.full.analyze(kkt_.K);
      if (!kkt_solver_.full.factorize(kkt_.K.valuePtr())) return false;
      ++factorizations_;
      sol = kkt_solver_.solve(rhs);
    }
  }
  dx.resize(n_), y.resize(m_);
  for (int k = 0; k < n_; ++k) dx[k] = sol[k];
  for (int r = 0; r < m_; ++r) y[r] = sol[n_ + r];
  return dx.allFinite() && y.allFinite();
}

void Sqp::trace(const char* phase, double E, double primal, double dual, double dw, double step,
                bool proj) const {
  if (o_.print_level > 0)
    std::fprintf(stderr, "newton %-8s %4d  E %.6e  |g| %.2e  dual %.2e  dw %.1e %s step %.3g  t %.2f (factor %.2f, %d; project %.2f)\n",
                 phase, iterations_, E, primal, dual, dw, proj ? "P" : "-", step, total_.seconds(), t_factor_, factorizations_, t_project_);
}

}  // namespace facet::vtpi::detail
