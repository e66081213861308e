// Algorithm 9.1 end to end at a coarse scale on a generated torus: genus kept, zome check passes,
// no intersecting faces, energy and distance go down, one thread + seed is reproducible, and the
// two-thread tag-region version gives a valid model too.
#include <gtest/gtest.h>

#include <cmath>

#include "facet/core/errors.h"
#include "facet/core/generators.h"
#include "facet/zome/io.h"
#include "facet/zome_approx/approx.h"

using namespace facet;
using namespace facet::zome_approx;

namespace {
ApproxOptions coarse(int threads) {
  ApproxOptions o;
  o.b1 = 0.3;
  o.anneal.threads = threads;
  o.anneal.seed = 5;
  o.anneal.time_limit = 0;
  o.anneal.max_proposals = 300000;  // the Budget schedule cools down over these
  return o;
}
}  // namespace

TEST(ZomeApproxAnneal, CoarseTorusEndToEnd) {
  const PolyMesh torus = generate::torus(32, 16, 1.0, 0.4);
  const ApproxResult r = approximate(torus, coarse(1), Progress::none());
  EXPECT_EQ(r.input_genus, 1);
  EXPECT_EQ(r.output_genus, 1);
  EXPECT_TRUE(r.check.valid) << (r.check.issues.empty() ? "" : r.check.issues[0].message);
  EXPECT_TRUE(r.check.closed);
  EXPECT_EQ(r.intersections.face_pairs, 0);
  EXPECT_LT(r.anneal.end.total, 0.5 * r.anneal.start.total);
  EXPECT_LT(r.distance_final.rms, r.distance_initial.rms);
  EXPECT_LT(r.anneal.drift, 1e-6 * r.anneal.start.total);
  std::uint64_t accepted = 0;
  for (const auto& s : r.anneal.operators) {
    EXPECT_LE(s.accepted, s.valid);
    EXPECT_LE(s.valid, s.proposed);
    accepted += s.accepted;
  }
  EXPECT_EQ(accepted, r.anneal.accepted);
  ASSERT_GE(r.anneal.series.size(), 2u);
  // The written model reads back and checks.
  zome::ZomeModel back = zome::parse_zome_json(zome::format_zome_json(r.model));
  EXPECT_TRUE(zome::check_model(back).valid);
}

TEST(ZomeApproxAnneal, OneThreadAndASeedAreReproducible) {
  const PolyMesh torus = generate::torus(32, 16, 1.0, 0.4);
  ApproxOptions o = coarse(1);
  o.anneal.max_proposals = 60000;
  const ApproxResult a = approximate(torus, o, Progress::none());
  const ApproxResult b = approximate(torus, o, Progress::none());
  EXPECT_TRUE(a.model == b.model);
  o.anneal.seed = 6;
  const ApproxResult c = approximate(torus, o, Progress::none());
  EXPECT_FALSE(a.model == c.model);
}

TEST(ZomeApproxAnneal, TwoThreadsWithTagRegions) {
  const PolyMesh torus = generate::torus(32, 16, 1.0, 0.4);
  const ApproxResult r = approximate(torus, coarse(2), Progress::none());
  EXPECT_EQ(r.output_genus, 1);
  EXPECT_TRUE(r.check.valid) << (r.check.issues.empty() ? "" : r.check.issues[0].message);
  EXPECT_LT(r.anneal.drift, 1e-6 * r.anneal.start.total);
  EXPECT_LT(r.anneal.end.total, 0.5 * r.anneal.start.total);
}

TEST(ZomeApproxAnneal, OpenInputIsRejected) {
  ApproxOptions o = coarse(1);
  EXPECT_THROW(approximate(generate::hemisphere(6), o, Progress::none()), TopologyError);
}

// Budget schedule: T falls from T0 to T_min over the share (1 - quench_fraction) of the proposal
// budget and stays there; Accepted schedule: T = T0 alpha^accepted, ending at T_min.
TEST(ZomeApproxAnneal, CoolingSchedules) {
  const PolyMesh torus = generate::torus(32, 16, 1.0, 0.4);
  ApproxOptions o = coarse(1);
  o.anneal.max_proposals = 40000;
  o.anneal.series_interval = 0;  // a sample every 64 proposals
  const ApproxResult b = approximate(torus, o, Progress::none());
  EXPECT_EQ(b.anneal.status, "max_proposals");
  EXPECT_NEAR(b.anneal.t_final, o.anneal.t_min, 1e-9 * o.anneal.t_min);
  const auto& series = b.anneal.series;
  ASSERT_GT(series.size(), 100u);
  const double log_ratio = std::log(o.anneal.t_min / b.anneal.t0);
  for (std::size_t i = 1; i < series.size(); ++i) {
    EXPECT_LE(series[i].temperature, series[i - 1].temperature * (1 + 1e-12));
    // The monitor's sample lags its proposal count by at most 64 proposals per thread.
    const double share = std::min(1.0, double(series[i].proposals) / (0.9 * 40000));
    EXPECT_NEAR(std::log(series[i].temperature / b.anneal.t0), share * log_ratio, 0.01 * std::abs(log_ratio))
        << "sample " << i;
  }
  o.anneal.schedule = Schedule::Accepted;
  o.anneal.alpha = 0.99;
  o.anneal.max_proposals = 0;
  const ApproxResult a = approximate(torus, o, Progress::none());
  EXPECT_EQ(a.anneal.status, "converged");
  EXPECT_NEAR(a.anneal.t_final, a.anneal.t0 * std::pow(0.99, double(a.anneal.accepted)), 1e-9 * a.anneal.t0);
  EXPECT_LT(a.anneal.t_final, o.anneal.t_min);
  EXPECT_GE(a.anneal.t_final, o.anneal.t_min * 0.99);
}

// The 3-step strategy of Section 9.6: three runs with falling w_o and tightening outer zone,
// each from the previous result with N_target = its node count; the result stays valid.
TEST(ZomeApproxAnneal, ThreeStepStrategy) {
  const PolyMesh torus = generate::torus(32, 16, 1.0, 0.4);
  ApproxOptions o = coarse(1);
  o.anneal.max_proposals = 90000;
  o.three_step = true;
  const ApproxResult r = approximate(torus, o, Progress::none());
  ASSERT_EQ(r.steps.size(), 3u);
  EXPECT_EQ(r.output_genus, 1);
  EXPECT_TRUE(r.check.valid) << (r.check.issues.empty() ? "" : r.check.issues[0].message);
  EXPECT_EQ(r.intersections.face_pairs, 0);
  EXPECT_EQ(r.steps[0].weights.n_target, double(r.initial.nodes.size()));
  std::uint64_t proposals = 0;
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(r.steps[k].weights.w_orientation, o.weights.w_orientation * o.three_step_orientation[k]);
    EXPECT_DOUBLE_EQ(r.steps[k].weights.outer.f_max, o.weights.outer.f_max * o.three_step_outer_fmax[k]);
    if (k > 0) {
      EXPECT_EQ(r.steps[k].weights.n_target, double(r.steps[k - 1].nodes));
    }
    EXPECT_NEAR(double(r.steps[k].proposals), 30000, 64);  // the stop test runs every 64 proposals
    proposals += r.steps[k].proposals;
  }
  EXPECT_EQ(r.anneal.proposals, proposals);
  EXPECT_EQ(int(r.model.nodes.size()), r.steps[2].nodes);
  EXPECT_LT(r.distance_final.rms, r.distance_initial.rms);
}

// A hole narrower than the cells closes in the voxelization: exit 1 (SolverError) naming the
// genus found and the largest finer b1 that keeps the input's genus (Section 9.2 gives no
// guarantee at a given scale).
TEST(ZomeApproxScale, ANarrowHoleNamesAFinerScale) {
  const PolyMesh torus = generate::torus(48, 24, 1.0, 0.88);  // hole 0.24 across
  ApproxOptions o = coarse(1);
  o.b1 = 0.6;
  std::string message;
  try {
    approximate(torus, o, Progress::none());
  } catch (const SolverError& e) {
    message = e.what();
  }
  ASSERT_FALSE(message.empty()) << "the hole did not close at b1 = 0.6";
  EXPECT_NE(message.find("genus 0"), std::string::npos) << message;
  const auto at = message.find("keeps genus 1 is ");
  ASSERT_NE(at, std::string::npos) << message;
  VoxelOptions vo;
  vo.b1 = std::stod(message.substr(at + 17));
  EXPECT_LT(vo.b1, 0.6 * 0.7);
  const Voxelization v = voxelize(torus, vo);
  EXPECT_TRUE(v.manifold);
  EXPECT_EQ(v.genus, 1);
}
