// The phases of the Newton/SQP iteration (sqp.h): least-squares multipliers, the homotopy on the
// constraint residual, and the line-search SQP with its filter, second-order correction,
// Levenberg-Marquardt-like retries and feasibility restoration.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "sqp.h"

namespace facet::vtpi::detail {

SolveResult Sqp::run() {
  total_.restart();
  SolveResult res;
  res.method = o_.method == SolverMethod::Sqp ? "sqp" : "newton";
  res.variables = n_;
  res.constraints = m_;
  res.jacobian_nonzeros = static_cast<int>(jac_.size());
  res.hessian_nonzeros = static_cast<int>(hess_term_.size() + hess_con_.size());
  progress_("optimize", 0, "Newton with " + std::to_string(n_) + " variables, " + std::to_string(m_) +
                               " constraints");

  xfull_ = p_.start, trial_full_ = p_.start;
  x_.resize(n_);
  lambda_ = Eigen::VectorXd::Zero(m_);
  for (int k = 0; k < n_; ++k) x_[k] = p_.start[vars_[k]];
  if (!setup_kkt_solver(res)) return res;
  if (o_.print_level > 0)
    std::fprintf(stderr, "newton: KKT %d x %d, %ld nonzeros (lower triangle)\n", n_ + m_, n_ + m_,
                 static_cast<long>(kkt_.K.nonZeros()));
  base_.assign(kkt_.K.nonZeros(), 0.0);
  diag_scale_ = curvature_scale();

  E_ = energy(xfull_);
  constraints(xfull_, g_);
  g0_ = g_;
  initial_multipliers();
  homotopy();
  sqp_phase();
  return finish(std::move(res));
}

// Least-squares multipliers at the start (as Ipopt): [I J^T; J 0] [d; lambda] = [-grad; 0];
// zero at the input of planarize (grad E = 0 there), not at a warm start.
void Sqp::initial_multipliers() {
  gradient(xfull_, grad_);
  if (m_ > 0 && grad_.lpNorm<Eigen::Infinity>() > 0) {
    jacobian(xfull_);
    assemble_jacobian_only();
    Eigen::VectorXd d, y;
    if (factorize(1.0) >= 0 && kkt_solve(-grad_, Eigen::VectorXd::Zero(m_), d, y) &&
        y.lpNorm<Eigen::Infinity>() <= 1e3)
      lambda_ = y;
  }
}

// Phase 1, homotopy on the planarity residual (ours): the constraints g(x) = s g(x_0) with s
// going from 1 (solved by the start, multipliers 0, W = Hess E) to 0, one Newton step per
// value of s, the step in s adapted from the contraction of the simplified Newton
// correction (Deuflhard, "Newton Methods for Nonlinear Problems", Sec. 5.1).
void Sqp::homotopy() {
  double s = m_ > 0 && g0_.lpNorm<Eigen::Infinity>() > o_.constraint_tolerance ? 1.0 : 0.0;
  double ds = 0.25;
  while (s > 0 && iterations_ < o_.max_iterations) {
    if (out_of_time()) break;
    gradient(xfull_, grad_);
    jacobian(xfull_);
    double dw = 0;
    bool projected = false;
    if (!factorize_exact_or_projected(0.0, dw, projected, true)) break;
    bool moved = false;
    for (int retry = 0; retry < kHomotopyRetries && ds > 1e-8 && !out_of_time(); ++retry) {
      const double s_new = std::max(0.0, s - ds);
      Eigen::VectorXd dx, lp;
      if (!kkt_solve(-grad_, -(g_ - s_new * g0_), dx, lp)) break;
      Eigen::VectorXd x1 = x_ + dx;
      set_point(trial_full_, x1);
      Eigen::VectorXd grad1, g1;
      gradient(trial_full_, grad1);
      constraints(trial_full_, g1);
      jacobian(trial_full_);  // J(x) itself is not needed again: the factorization holds it
      const Eigen::VectorXd fx = grad1 + jt(lp);
      Eigen::VectorXd cx, cy;
      const bool finite = kkt_solve(-fx, -(g1 - s_new * g0_), cx, cy);
      const double theta = finite ? cx.norm() / std::max(dx.norm(), 1e-300) : HUGE_VAL;
      if (theta <= 0.5) {
        x_ = x1 + cx;
        lambda_ = lp + cy;
        set_point(xfull_, x_);
        E_ = energy(xfull_);
        constraints(xfull_, g_);
        s = s_new;
        ds = std::min(1.0, ds * std::clamp(std::sqrt(0.125 / std::max(theta, 1e-12)), 0.5, 4.0));
        moved = true;
        break;
      }
      ds *= std::clamp(0.5 * std::sqrt(0.125 / theta), 0.05, 0.5);
    }
    ++iterations_;
    trace("homotopy", E_, (g_ - s * g0_).lpNorm<Eigen::Infinity>(), 0, dw, 1 - s, projected);
    progress_("optimize", -1, "homotopy s = " + std::to_string(s));
    if (!moved) break;  // continue with the plain SQP from here
  }
}

// Phase 2, SQP on the problem itself (s = 0). No projected Hessians here: with them the
// iteration can converge to a saddle point (measured on a twisted 8 x 8 grid).
void Sqp::sqp_phase() {
  filter_.clear();
  record_energy_ = HUGE_VAL;
  record_iteration_ = iterations_;
  restorations_ = 0, acceptable_iterations_ = 0;
  theta_max_ = -1, theta_min_ = 0;
  for (;; ++iterations_) {
    gradient(xfull_, grad_);
    jacobian(xfull_);
    const Eigen::VectorXd dual = grad_ + jt(lambda_);
    const double primal_inf = m_ ? g_.lpNorm<Eigen::Infinity>() : 0.0;
    const double dual_inf = n_ ? dual.lpNorm<Eigen::Infinity>() : 0.0;
    const double lambda_max = m_ ? lambda_.lpNorm<Eigen::Infinity>() : 0.0;
    {
      std::ostringstream os;
      os.precision(3);
      os << "iteration " << iterations_ << ": energy " << E_ << ", violation " << primal_inf << ", dual " << dual_inf;
      progress_("optimize", -1, os.str());
    }
    if (should_stop(primal_inf, dual_inf, lambda_max)) break;
    double dw = 0;
    bool projected = false;
    // Where the inertia correction fails (J nearly rank deficient at a degenerate iterate), the
    // row-projected Hessian of the homotopy (the Hessians are evaluated) gives a descent step
    // instead of a hand-over.
    if (!factorize_exact_or_projected(mu_lm_, dw, projected, false)) {
      projected = !rows_curv_.empty();
      if (projected) assemble(true), dw = mu_lm_;
      if (timed_out_ || !projected || factorize(dw) != 1) {
        if (!timed_out_) status_ = "inertia correction failed";
        break;
      }
    }
    Step s;
    s.g1 = m_ ? g_.lpNorm<1>() : 0.0;
    if (theta_max_ < 0) theta_max_ = 1e4 * std::max(1.0, s.g1), theta_min_ = 1e-4 * std::max(1.0, s.g1);
    sqp_step(s, dw);
    if (s.failed) {
      status_ = "step computation failed";
      break;
    }
    if (s.accepted) mu_lm_ = mu_lm_ > 1e-8 ? mu_lm_ / 4 : 0;
    else filter_backtracking(s);
    if (s.accepted && !s.f_type) filter_.push_back({(1 - 1e-5) * s.g1, E_ - 1e-8 * s.g1});
    if (!s.accepted && timed_out_) break;
    if (!s.accepted && restorations_ < kRestorations && m_ > 0) {
      ++restorations_;
      if (restore_feasibility(primal_inf)) {
        // The filter and the regularization start afresh.
        filter_.clear();
        mu_lm_ = 0, delta_last_ = 0, theta_max_ = -1;
        continue;
      }
    }
    if (!s.accepted) {
      if (!timed_out_) status_ = "line search failed";  // else: the restoration ran out of time
      break;
    }
    trace("sqp", E_, primal_inf, dual_inf, dw, s.alpha, projected);
    x_ = s.xt;
    set_point(xfull_, x_);
    E_ = s.e_t;
    g_ = g_trial_;
    lambda_ += s.alpha * (s.lambda_plus - lambda_);
    if (s.alpha == 1) delta_c_ = 0;
  }
}

bool Sqp::should_stop(double primal_inf, double dual_inf, double lambda_max) {
  if (primal_inf <= o_.constraint_tolerance && dual_inf <= o_.tolerance * std::max(1.0, lambda_max)) {
    converged_ = true;
    status_ = "solved";
    return true;
  }
  // Ipopt's acceptable level (its defaults acceptable_tol 1e-6, acceptable_iter 15), with the
  // full feasibility still required: where the dual residual stalls at a degenerate minimum.
  if (primal_inf <= o_.constraint_tolerance && dual_inf <= kAcceptableTol * std::max(1.0, lambda_max)) {
    if (++acceptable_iterations_ >= kAcceptableIterations) {
      converged_ = true;
      status_ = "solved to acceptable level";
      return true;
    }
  } else {
    acceptable_iterations_ = 0;
  }
  if (iterations_ >= o_.max_iterations) return true;
  if (out_of_time()) return true;
  if (primal_inf <= kStallFeasible &&
      (std::isinf(record_energy_) || E_ < record_energy_ - kStallDecrease * std::abs(record_energy_)))
    record_energy_ = E_, record_iteration_ = iterations_;
  if (o_.stall_window > 0 && iterations_ - record_iteration_ >= o_.stall_window) {
    status_ = "stalled (no 0.1 % lower energy in " + std::to_string(o_.stall_window) + " iterations)";
    return true;
  }
  return false;
}

double Sqp::try_point(const Eigen::VectorXd& xp, double& e_p) {
  set_point(trial_full_, xp);
  e_p = energy(trial_full_);
  constraints(trial_full_, g_trial_);
  return m_ ? g_trial_.lpNorm<1>() : 0.0;
}

// Filter acceptance (Wachter & Biegler 2006, Sec. 2.3): a trial point must not be dominated by
// the filter, and either reduce the violation theta = |g|_1 or the energy enough; where the
// step is a descent direction for E and theta is small (the switching condition), Armijo on E
// instead.
bool Sqp::acceptable(Step& s, double e, double th, double a) const {
  if (!std::isfinite(e) || !std::isfinite(th) || th > theta_max_) return false;
  for (const auto& [fth, fe] : filter_)
    if (th >= fth && e >= fe) return false;
  s.f_type = s.slope_e < 0 && a * std::pow(-s.slope_e, 2.3) > std::pow(s.g1, 1.1) && s.g1 <= theta_min_;
  if (s.f_type) return e <= E_ + 1e-4 * a * s.slope_e;
  return th <= (1 - 1e-5) * s.g1 || e <= E_ - 1e-8 * s.g1;
}

// Full steps with growing regularization (Levenberg-Marquardt-like: a larger dw bends the step
// towards the projected gradient and shortens it); the caller backtracks on the last one.
void Sqp::sqp_step(Step& s, double& dw) {
  for (int attempt = 0;; ++attempt) {
    // Newton step and new multipliers: [W J^T; J 0] [dx; lambda+] = [-grad; -g].
    if (!kkt_solve(-grad_, -g_, s.dx, s.lambda_plus)) {
      s.failed = true;
      return;
    }
    s.slope_e = grad_.dot(s.dx);
    s.xt = x_ + s.dx;
    s.th_t = try_point(s.xt, s.e_t);
    if (acceptable(s, s.e_t, s.th_t, 1.0)) {
      s.accepted = true;
      return;
    }
    if (m_ > 0 && s.th_t >= s.g1) {
      // Second-order correction: the same matrix, constraint right-hand side g(x + dx).
      Eigen::VectorXd corr, unused;
      if (kkt_solve(Eigen::VectorXd::Zero(n_), -g_trial_, corr, unused)) {
        const Eigen::VectorXd xs = s.xt + corr;
        double e_s = 0;
        const double th_s = try_point(xs, e_s);
        if (acceptable(s, e_s, th_s, 1.0)) {
          s.xt = xs, s.e_t = e_s, s.th_t = th_s, s.accepted = true;
          return;
        }
      }
    }
    if (attempt >= kRegularizedRetries || out_of_time()) return;
    if (mu_lm_ >= kMaxRegularization * diag_scale_) return;  // then backtracking
    mu_lm_ = std::min(std::max(4 * mu_lm_, std::max(dw, 1e-4)), kMaxRegularization * diag_scale_);
    dw = std::max(dw, mu_lm_);
    if (factorize(dw) != 1) return;
  }
}

void Sqp::filter_backtracking(Step& s) {
  for (int ls = 0; ls < 60; ++ls) {
    s.alpha *= 0.5;
    s.xt = x_ + s.alpha * s.dx;
    s.th_t = try_point(s.xt, s.e_t);
    if (acceptable(s, s.e_t, s.th_t, s.alpha)) {
      s.accepted = true;
      return;
    }
    if (s.alpha * s.dx.lpNorm<Eigen::Infinity>() < 1e-16) return;
  }
}

// Feasibility restoration (ours, much simpler than Ipopt's): Gauss-Newton projection onto
// g = 0, d = -J^T (J J^T)^-1 g through [I, J^T; J, -dc I], until the violation has fallen
// 100-fold (or below the tolerance).
bool Sqp::restore_feasibility(double primal_inf) {
  const double target = std::max(o_.constraint_tolerance, 1e-2 * primal_inf);
  for (int k = 0; k < 30 && !out_of_time(); ++k) {
    jacobian(xfull_);
    assemble_jacobian_only();
    Eigen::VectorXd d, y;
    const double dc_keep = delta_c_;
    if (delta_c_ == 0) delta_c_ = 1e-10;
    const bool ok = factorize(1.0) >= 0 && kkt_solve(Eigen::VectorXd::Zero(n_), -g_, d, y);
    delta_c_ = dc_keep;
    if (!ok) return false;
    x_ += d;
    set_point(xfull_, x_);
    constraints(xfull_, g_);
    ++iterations_;
    E_ = energy(xfull_);
    trace("restore", E_, g_.lpNorm<Eigen::Infinity>(), 0, 1.0, 1, false);
    if (g_.lpNorm<Eigen::Infinity>() <= target) return true;
  }
  return false;
}

SolveResult Sqp::finish(SolveResult res) {
  res.iterations = iterations_;
  res.x = xfull_;
  res.success = converged_;
  res.status = status_;
  res.status_code = converged_ ? 0 : 1;
  res.objective = E_;
  res.max_violation = p_.max_violation(xfull_.data());
  res.seconds_total = total_.seconds();
  res.seconds_function = fcn_;
  res.seconds_optimizer = res.seconds_total - fcn_;
  for (const auto& t : p_.terms) res.term_values.push_back({t.term->name(), t.term->value(xfull_.data())});
  progress_("optimize", 1, status_ + " after " + std::to_string(res.iterations) + " Newton iterations");
  return res;
}

}  // namespace facet::vtpi::detail
