// solve_ipopt() (engine.h): the Ipopt adapter. The problem's blocks become Ipopt's TNLP with
// the exact Hessian of the Lagrangian (Chapter 3: "the solver is given exact first and second
// derivatives"), MUMPS as its linear solver, the time cap as an intermediate callback, and
// warm starts from a previous solve's multipliers.
#include <IpIpoptApplication.hpp>
#include <IpRegOptions.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "facet/core/errors.h"
#include "facet/core/report.h"
#include "facet/vtpi/detail/stall.h"
#include "facet/vtpi/engine.h"
#include "heap_workspace.h"

namespace facet::vtpi {

namespace {

using Ipopt::Index;
using Ipopt::Number;

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "solved";
    case Ipopt::Solved_To_Acceptable_Level: return "solved to acceptable level";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible problem detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search direction became too small";
    case Ipopt::Diverging_Iterates: return "diverging iterates";
    case Ipopt::User_Requested_Stop: return "stopped (time limit)";
    case Ipopt::Feasible_Point_Found: return "feasible point found";
    case Ipopt::Maximum_Iterations_Exceeded: return "maximum number of iterations exceeded";
    case Ipopt::Restoration_Failed: return "restoration phase failed";
    case Ipopt::Error_In_Step_Computation: return "error in step computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "maximum CPU time exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "not enough degrees of freedom";
    case Ipopt::Invalid_Problem_Definition: return "invalid problem definition";
    case Ipopt::Invalid_Option: return "invalid option";
    case Ipopt::Invalid_Number_Detected: return "invalid number (NaN/Inf) detected";
    case Ipopt::Unrecoverable_Exception: return "unrecoverable exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "exception thrown";
    case Ipopt::Insufficient_Memory: return "insufficient memory";
    case Ipopt::Internal_Error: return "internal error";
  }
  return "unknown status";
}

class Adapter : public Ipopt::TNLP {
 public:
  Adapter(const Problem& p, const SolverOptions& o, Progress& progress)
      : p_(p), o_(o), progress_(progress) {
    n_ = p.layout.size();
    int row = 0;
    for (const auto& c : p.constraints) {
      row_offset_.push_back(row);
      const std::size_t before = jac_.size();
      c->jacobian_pattern(jac_);
      for (std::size_t k = before; k < jac_.size(); ++k) jac_[k].row += row;
      jac_count_.push_back(jac_.size() - before);
      row += c->rows();
    }
    m_ = row;
    for (const auto& t : p.terms) {
      const std::size_t before = hess_.size();
      t.term->hessian_pattern(hess_);
      hess_term_count_.push_back(hess_.size() - before);
    }
    for (const auto& c : p.constraints) {
      const std::size_t before = hess_.size();
      c->hessian_pattern(hess_);
      hess_con_count_.push_back(hess_.size() - before);
    }
    result.x = p.start;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_, m = m_;
    nnz_jac = static_cast<Index>(jac_.size());
    nnz_h = static_cast<Index>(hess_.size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl,
                       Number* gu) override {
    for (Index k = 0; k < n; ++k) {
      xl[k] = std::isfinite(p_.lower[k]) ? p_.lower[k] : -1e19;
      xu[k] = std::isfinite(p_.upper[k]) ? p_.upper[k] : 1e19;
    }
    for (std::size_t b = 0; b < p_.constraints.size(); ++b)
      p_.constraints[b]->bounds(gl + row_offset_[b], gu + row_offset_[b]);
    for (Index r = 0; r < m; ++r) {
      if (!std::isfinite(gl[r])) gl[r] = -1e19;
      if (!std::isfinite(gu[r])) gu[r] = 1e19;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_x) std::copy(p_.start.begin(), p_.start.end(), x);
    // Warm start: the given multipliers, 0 where none is given (new rows, free variables).
    auto fill = [](const std::vector<double>& from, Index count, Number* to) {
      for (Index k = 0; k < count; ++k)
        to[k] = k < static_cast<Index>(from.size()) ? from[k] : 0.0;
    };
    if (init_z) fill(o_.warm_z_lower, n, z_L), fill(o_.warm_z_upper, n, z_U);
    if (init_lambda) fill(o_.warm_lambda, m, lambda);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    Stopwatch w;
    f = p_.energy(x);
    fcn_ += w.seconds();
    return std::isfinite(f);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    Stopwatch w;
    std::fill(g, g + n, 0.0);
    for (const auto& t : p_.terms) t.term->add_gradient(x, t.weight, g);
    fcn_ += w.seconds();
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    Stopwatch w;
    for (std::size_t b = 0; b < p_.constraints.size(); ++b)
      p_.constraints[b]->eval(x, g + row_offset_[b]);
    fcn_ += w.seconds();
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    Stopwatch w;
    if (!values) {
      for (std::size_t k = 0; k < jac_.size(); ++k) rows[k] = jac_[k].row, cols[k] = jac_[k].col;
    } else {
      std::size_t off = 0;
      for (std::size_t b = 0; b < p_.constraints.size(); ++b) {
        p_.constraints[b]->jacobian_values(x, values + off);
        off += jac_count_[b];
      }
    }
    fcn_ += w.seconds();
    return true;
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index, Index* rows, Index* cols, Number* values) override {
    Stopwatch w;
    if (!values) {
      for (std::size_t k = 0; k < hess_.size(); ++k) rows[k] = hess_[k].row, cols[k] = hess_[k].col;
    } else {
      std::size_t off = 0;
      for (std::size_t t = 0; t < p_.terms.size(); ++t) {
        p_.terms[t].term->hessian_values(x, obj_factor * p_.terms[t].weight, values + off);
        off += hess_term_count_[t];
      }
      for (std::size_t b = 0; b < p_.constraints.size(); ++b) {
        if (o_.omit_constraint_hessians)
          std::fill(values + off, values + off + hess_con_count_[b], 0.0);
        else
          p_.constraints[b]->hessian_values(x, lambda + row_offset_[b], values + off);
        off += hess_con_count_[b];
      }
    }
    fcn_ += w.seconds();
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number*, const Number* lambda,
                         Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result.x.assign(x, x + n);
    result.objective = obj;
    if (z_L) result.z_lower.assign(z_L, z_L + n);
    if (z_U) result.z_upper.assign(z_U, z_U + n);
    if (lambda) result.lambda.assign(lambda, lambda + m);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj, Number inf_pr,
                             Number inf_du, Number mu, Number, Number, Number, Number, Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result.iterations = iter;
    std::ostringstream s;
    s.precision(3);
    s << "iteration " << iter << ": energy " << obj << ", violation " << inf_pr << ", dual "
      << inf_du << ", mu " << mu;
    progress_("optimize", -1, s.str());
    if (o_.time_limit > 0 && clock_.seconds() > o_.time_limit) {
      stopped_for_time = true;
      return false;
    }
    if (o_.ipopt_stall_window > 0 && mode == Ipopt::RegularMode && stall_.stalled(iter, obj, inf_pr, inf_du)) {
      stopped_stalled = true;
      return false;
    }
    return true;
  }

  int n_ = 0, m_ = 0;
  std::vector<int> row_offset_;
  std::vector<Entry> jac_, hess_;
  std::vector<std::size_t> jac_count_, hess_term_count_, hess_con_count_;
  SolveResult result;
  double fcn_ = 0;
  bool stopped_for_time = false, stopped_stalled = false;
  Stopwatch clock_;

 private:
  const Problem& p_;
  const SolverOptions& o_;
  Progress& progress_;
  detail::StallRule stall_{o_.ipopt_stall_window};
};

bool is_number(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && !s.empty();
}

}  // namespace

SolveResult solve_ipopt(const Problem& problem, const SolverOptions& options, Progress& progress) {
  Stopwatch total;
  Ipopt::SmartPtr<Adapter> nlp = new Adapter(problem, options, progress);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto& opt = *app->Options();
  opt.SetIntegerValue("print_level", options.print_level);
  opt.SetStringValue("sb", "yes");
  opt.SetStringValue("hessian_approximation", "exact");
  opt.SetStringValue("linear_solver", "mumps");
  opt.SetNumericValue("tol", options.tolerance);
  opt.SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  opt.SetNumericValue("acceptable_constr_viol_tol", options.constraint_tolerance);
  opt.SetIntegerValue("max_iter", options.max_iterations);
  opt.SetStringValue("mu_strategy", options.mu_strategy);
  if (!options.warm_lambda.empty()) opt.SetStringValue("warm_start_init_point", "yes");
  for (const auto& [name, value] : options.ipopt_options) {
    double v = 0;
    bool ok = false;
    Ipopt::SmartPtr<const Ipopt::RegisteredOption> reg = app->RegOptions()->GetOption(name);
    if (IsValid(reg)) {
      if (reg->Type() == Ipopt::OT_Integer)
        ok = is_number(value, v) && opt.SetIntegerValue(name, static_cast<int>(v));
      else if (reg->Type() == Ipopt::OT_Number)
        ok = is_number(value, v) && opt.SetNumericValue(name, v);
      else
        ok = opt.SetStringValue(name, value);
    }
    if (!ok) throw InputError("--ipopt: unknown option or bad value '" + name + "=" + value + "'");
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded)
    throw SolverError("Ipopt could not be initialized");
  progress("optimize", 0, "Ipopt with " + std::to_string(nlp->n_) + " variables, " +
                              std::to_string(nlp->m_) + " constraints");
  Ipopt::ApplicationReturnStatus status;
  {
    const detail::HeapWorkspace heap;
    status = app->OptimizeTNLP(nlp);
  }
  SolveResult r = std::move(nlp->result);
  r.status_code = static_cast<int>(status);
  r.status = nlp->stopped_stalled ? "stalled (no 0.1 % lower energy, no 10-fold lower dual infeasibility in " +
                                        std::to_string(options.ipopt_stall_window) + " iterations)"
                                  : status_name(status);
  r.success = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  r.seconds_total = total.seconds();
  r.seconds_function = nlp->fcn_;
  r.seconds_optimizer = r.seconds_total - r.seconds_function;
  r.variables = nlp->n_;
  r.constraints = nlp->m_;
  r.jacobian_nonzeros = static_cast<int>(nlp->jac_.size());
  r.hessian_nonzeros = static_cast<int>(nlp->hess_.size());
  if (r.x.size() != static_cast<std::size_t>(problem.layout.size())) r.x = problem.start;
  r.max_violation = problem.max_violation(r.x.data());
  for (const auto& t : problem.terms) r.term_values.push_back({t.term->name(), t.term->value(r.x.data())});
  progress("optimize", 1, r.status + " after " + std::to_string(r.iterations) + " iterations");
  return r;
}

}  // namespace facet::vtpi
