#pragma once
// The stall rule of Ipopt solves that have a fallback after them
// (SolverOptions::ipopt_stall_window).

namespace facet::vtpi::detail {

/// Fed one iterate at a time (iteration, energy, constraint violation, dual infeasibility),
/// `stalled()` is true once `window` iterations have passed since the last nearly feasible
/// iterate (violation <= kFeasible) that lowered the best energy by kDecrease (relative) or the
/// best dual infeasibility by the factor kDualFactor. A converging solve lowers its dual
/// infeasibility at a constant energy and so does not stall; iterates that are far from
/// feasible neither count as progress nor start the window (no stall before the first nearly
/// feasible iterate).
class StallRule {
 public:
  static constexpr double kFeasible = 1e-3, kDecrease = 1e-3, kDualFactor = 0.1;
  explicit StallRule(int window) : window_(window) {}
  bool stalled(int iteration, double energy, double violation, double dual) {
    if (window_ <= 0) return false;
    if (violation <= kFeasible) {
      const bool lower = !have_ || energy < energy_ - kDecrease * (energy_ < 0 ? -energy_ : energy_);
      const bool dual_lower = !have_ || dual < kDualFactor * dual_;
      if (lower || dual_lower) record_iteration_ = iteration;
      if (lower) energy_ = energy;
      if (dual_lower) dual_ = dual;
      have_ = true;
    }
    return have_ && iteration - record_iteration_ >= window_;
  }

 private:
  int window_;
  int record_iteration_ = 0;
  bool have_ = false;
  double energy_ = 0, dual_ = 0;
};

}  // namespace facet::vtpi::detail
