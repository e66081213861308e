// Algorithm 9.1 (see anneal.h).
#include "facet/zome_approx/anneal.h"

#include <omp.h>

#include <cmath>
#include <mutex>
#include <shared_mutex>
#include <sstream>
#include <thread>

#include "facet/core/report.h"

namespace facet::zome_approx {
namespace {

/// Readers-writer lock for Algorithm 9.1's critical sections: many operators read (rand_entity
/// .. simulate) at once, a commit writes alone. Writers go first (a waiting writer stops new
/// readers) and waiting spins with yield instead of sleeping: the sections are microseconds
/// long, and a futex sleep/wake per commit cost more than the work itself.
class SpinSharedMutex {
 public:
  void lock_shared() {
    for (;;) {
      while (writers_.load(std::memory_order_acquire) > 0) std::this_thread::yield();
      int s = state_.load(std::memory_order_relaxed);
      if (s >= 0 && state_.compare_exchange_weak(s, s + 1, std::memory_order_acquire)) return;
      std::this_thread::yield();
    }
  }
  void unlock_shared() { state_.fetch_sub(1, std::memory_order_release); }
  void lock() {
    writers_.fetch_add(1, std::memory_order_acq_rel);
    for (;;) {
      int zero = 0;
      if (state_.compare_exchange_weak(zero, -1, std::memory_order_acquire)) return;
      std::this_thread::yield();
    }
  }
  void unlock() {
    state_.store(0, std::memory_order_release);
    writers_.fetch_sub(1, std::memory_order_acq_rel);
  }

 private:
  std::atomic<int> state_{0};    // readers, or -1 while a writer holds it
  std::atomic<int> writers_{0};  // writers holding or waiting
};

/// T0 = factor * Stdev(dE) over valid proposals on the initial model (Section 9.6).
double initial_temperature(const ZomeMesh& mesh, const Energy& energy, const EnergySums& sums,
                           const AnnealOptions& o) {
  Rng rng(o.seed ^ 0x5bd1e995u);
  std::vector<double> de;
  std::vector<Operator> ops;
  for (int k = 0; k < kOperatorCount; ++k) ops.emplace_back(OpKind(k));
  for (int tries = 0; tries < 200 * o.t0_samples && int(de.size()) < o.t0_samples; ++tries) {
    Operator& op = ops[tries % kOperatorCount];
    if (!op.rand_entity(mesh, rng) || !op.valid(mesh, rng)) continue;
    de.push_back(op.simulate(mesh, energy, sums));
  }
  if (de.size() < 2) return 1e-3;
  double mean = 0, var = 0;
  for (double x : de) mean += x;
  mean /= double(de.size());
  for (double x : de) var += (x - mean) * (x - mean);
  const double sd = std::sqrt(var / double(de.size() - 1));
  return sd > 0 ? o.t0_factor * sd : 1e-3;
}

std::string format_detail(const SeriesPoint& p) {
  std::ostringstream s;
  s.precision(4);
  s << "T " << p.temperature << "  E " << p.energy.total << " (d " << p.energy.distance << ", o "
    << p.energy.orientation << ", f " << p.energy.fairing << ", c " << p.energy.complexity
    << ")  accepted " << p.accepted << "/" << p.proposals << "  nodes " << p.nodes;
  return s.str();
}

/// No alive node (other than one the change removes) sits at a new node's position.
bool positions_free(const ZomeMesh& mesh, const Change& ch) {
  for (const ZVec& z : ch.new_nodes) {
    const int e = mesh.node_at(z);
    if (e >= 0 && std::find(ch.removed_nodes.begin(), ch.removed_nodes.end(), e) == ch.removed_nodes.end())
      return false;
  }
  return true;
}

/// Why the annealing stops now ("" = go on).
std::string stop_reason(const AnnealOptions& o, bool converged, double seconds, std::uint64_t proposals) {
  if (converged) return "converged";
  if (o.time_limit > 0 && seconds >= o.time_limit) return "time_limit";
  if (o.stop && o.stop->load()) return "interrupted";
  if (o.max_proposals && proposals >= o.max_proposals) return "max_proposals";
  return "";
}

/// T_i of Algorithm 9.1 (AnnealOptions::schedule). The budget share is updated by the monitor
/// (thread 0, every 64 iterations), so one thread and a proposal budget without a time limit
/// stay reproducible.
class Cooling {
 public:
  Cooling(const AnnealOptions& o, double t0)
      : o_(o), t0_(t0), log_alpha_(std::log(o.alpha)), log_ratio_(std::log(o.t_min / t0)),
        budget_(o.schedule == Schedule::Budget && (o.time_limit > 0 || o.max_proposals > 0)) {}

  double temperature(std::uint64_t accepted) const {
    if (budget_) return t0_ * std::exp(log_ratio_ * ramp_.load(std::memory_order_relaxed));
    if (quench_.load(std::memory_order_relaxed)) return o_.t_min;
    return t0_ * std::exp(log_alpha_ * double(accepted));
  }
  /// T < T_min (the `Budget` schedule ends with its budget instead).
  bool converged(std::uint64_t accepted) const { return !budget_ && temperature(accepted) < o_.t_min; }
  void update(double seconds, std::uint64_t proposals) {
    double share = 0;
    if (o_.time_limit > 0) share = seconds / o_.time_limit;
    if (o_.max_proposals > 0) share = std::max(share, double(proposals) / double(o_.max_proposals));
    if (budget_) ramp_.store(std::min(1.0, share / std::max(1e-9, 1 - o_.quench_fraction)));
    else if (o_.time_limit > 0 && o_.quench_fraction > 0 && seconds >= (1 - o_.quench_fraction) * o_.time_limit)
      quench_.store(true);
  }

 private:
  const AnnealOptions& o_;
  double t0_, log_alpha_, log_ratio_;
  bool budget_;
  std::atomic<double> ramp_{0};
  std::atomic<bool> quench_{false};
};

/// The "shared vars." of Algorithm 9.1 and what the monitor records.
struct Shared {
  Shared(ZomeMesh& m, Energy& e, const AnnealOptions& opt, Progress& p, AnnealResult& res, double t0)
      : mesh(m), energy(e), o(opt), progress(p), r(res), cooling(opt, t0) {}
  ZomeMesh& mesh;
  Energy& energy;
  const AnnealOptions& o;
  Progress& progress;
  AnnealResult& r;
  Cooling cooling;
  EnergySums sums;
  SpinSharedMutex lock;
  TagSet tags;
  std::atomic<std::uint64_t> accepted{0}, proposals{0};
  std::atomic<bool> done{false};
  std::string status = "converged";
  Stopwatch clock;
  double best_e = 0;
  std::uint64_t best_at = 0, snapshot_every = 0;
  double next_series = 0, next_progress = 0;

  SeriesPoint sample(double t) const {
    SeriesPoint p;
    p.seconds = t;
    p.proposals = proposals.load();
    p.accepted = accepted.load();
    p.temperature = cooling.temperature(p.accepted);
    p.energy = energy.terms(sums);
    p.nodes = mesh.node_count();
    return p;
  }
};

/// rand_entity, tag_region, valid, simulate and the Metropolis test, under the shared lock.
/// Returns true if the move is accepted; *tagged says whether the region must be untagged.
bool propose(Shared& s, Operator& op, int owner, Rng& rng, OperatorStats& st, bool* tagged) {
  std::shared_lock<SpinSharedMutex> read(s.lock);
  ++st.proposed;
  *tagged = false;
  if (!op.rand_entity(s.mesh, rng) || !(*tagged = op.tag_region(s.tags, owner)) || !op.valid(s.mesh, rng))
    return false;
  ++st.valid;
  const double de = op.simulate(s.mesh, s.energy, s.sums);
  if (de <= 0) return true;
  const double temperature = s.cooling.temperature(s.accepted.load());
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng) < std::exp(-de / temperature);
}

/// commit() under the exclusive lock, unless another thread has put a node at a new position
/// meanwhile or the new faces intersect others; keeps a snapshot of the best model.
void commit_move(Shared& s, Operator& op, OperatorStats& st) {
  std::unique_lock<SpinSharedMutex> write(s.lock);
  if (!positions_free(s.mesh, op.change())) return;
  // Checked here, under the exclusive lock, so that two concurrent moves cannot both pass.
  if (s.o.reject_intersections && change_intersects(s.mesh, op.change())) {
    ++st.intersecting;
    return;
  }
  op.commit(s.mesh, s.sums);
  ++st.accepted;
  const std::uint64_t cnt = s.accepted.fetch_add(1) + 1;
  const double e = s.energy.value(s.sums);
  if (e < s.best_e && cnt - s.best_at >= s.snapshot_every) {
    s.r.best = s.mesh;
    s.best_e = e;
    s.best_at = cnt;
  }
}

/// Thread 0, every 64 iterations: the schedule, the energy series, progress, the stop test.
void monitor(Shared& s, std::uint64_t proposals) {
  const double t = s.clock.seconds();
  s.cooling.update(t, proposals);
  const std::string why = stop_reason(s.o, s.cooling.converged(s.accepted.load()), t, proposals);
  if (t >= s.next_series || !why.empty()) {
    std::shared_lock<SpinSharedMutex> read(s.lock);
    s.r.series.push_back(s.sample(t));
    s.next_series = t + s.o.series_interval;
  }
  if (t >= s.next_progress) {
    s.progress("anneal", s.o.time_limit > 0 ? std::min(1.0, t / s.o.time_limit) : -1,
               format_detail(s.r.series.back()));
    s.next_progress = t + 1.0;
  }
  if (!why.empty()) {
    s.status = why;
    s.done.store(true);
  }
}

/// The loop of Algorithm 9.1 for one thread; its operator counts are added to the result.
void worker(Shared& s, int tid) {
  Rng rng(s.o.seed + 0x9E3779B97F4A7C15ull * std::uint64_t(tid));
  std::discrete_distribution<int> pick(s.o.operator_weights.begin(), s.o.operator_weights.end());
  std::vector<Operator> ops;
  for (int k = 0; k < kOperatorCount; ++k) ops.emplace_back(OpKind(k));
  std::array<OperatorStats, kOperatorCount> stats{};
  std::uint64_t iter = 0;
  while (!s.done.load(std::memory_order_relaxed)) {
    const int k = pick(rng);
    Operator& op = ops[k];
    bool tagged = false;
    if (propose(s, op, tid + 1, rng, stats[k], &tagged)) commit_move(s, op, stats[k]);
    if (tagged) op.untag_region(s.tags, tid + 1);
    const std::uint64_t n = s.proposals.fetch_add(1) + 1;
    if ((++iter & 63) == 0 && tid == 0) monitor(s, n);
  }
#pragma omp critical(facet_zome_approx_stats)
  for (int q = 0; q < kOperatorCount; ++q) {
    s.r.operators[q].proposed += stats[q].proposed;
    s.r.operators[q].valid += stats[q].valid;
    s.r.operators[q].accepted += stats[q].accepted;
    s.r.operators[q].intersecting += stats[q].intersecting;
  }
}

}  // namespace

AnnealResult anneal(ZomeMesh& mesh, Energy& energy, const AnnealOptions& o, Progress& progress) {
  AnnealResult r;
  if (energy.weights().n_target <= 0) energy.weights().n_target = mesh.node_count();
  const EnergySums start = energy.full(mesh);
  r.start = energy.terms(start);
  r.t0 = o.t0 > 0 ? o.t0 : initial_temperature(mesh, energy, start, o);
  Shared s(mesh, energy, o, progress, r, r.t0);
  s.sums = start;
  r.best = mesh;
  s.best_e = r.start.total;
  s.snapshot_every = std::max<std::uint64_t>(2000, 4 * std::uint64_t(mesh.node_count()));
  r.series.push_back(s.sample(0));

#pragma omp parallel num_threads(std::max(1, o.threads))
  worker(s, omp_get_thread_num());

  r.status = s.status;
  r.seconds = s.clock.seconds();
  r.proposals = s.proposals.load();
  r.accepted = s.accepted.load();
  r.t_final = s.cooling.temperature(r.accepted);
  const EnergySums full = energy.full(mesh);
  r.drift = std::abs(energy.value(full) - energy.value(s.sums));
  if (energy.value(full) <= s.best_e) r.best = mesh;
  r.end = energy.terms(energy.full(r.best));
  return r;
}

}  // namespace facet::zome_approx
