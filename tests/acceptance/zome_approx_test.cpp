// Acceptance: `zome approx` on closed meshes of genus 0-4 from ../shared/data/closed, at coarse
// scales and a short budget (60,000 proposals; the full schedule is the benchmark's job): the genus is
// kept, zome check passes, no faces intersect, and the model ends closer to the input.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "facet/core/errors.h"
#include "facet/core/io.h"
#include "facet/core/stats.h"
#include "facet/zome/io.h"
#include "facet/zome_approx/approx.h"
#include "test_support.h"

using namespace facet;
using namespace facet::zome_approx;

namespace {
struct Case {
  const char* file;
  double b1;   // 0: use nodes
  int nodes;
};

std::filesystem::path closed_mesh(const std::string& name) {
  const auto dir = facet::test::data_dir();
  if (dir.empty()) return {};
  const auto p = dir / "closed" / name;
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}
}  // namespace

class ZomeApproxClosed : public ::testing::TestWithParam<Case> {};

TEST_P(ZomeApproxClosed, GenusKeptValidNoIntersections) {
  const Case c = GetParam();
  const auto path = closed_mesh(c.file);
  if (path.empty()) GTEST_SKIP() << "../shared/data/closed/" << c.file << " not available";
  const PolyMesh mesh = read_mesh(path);
  ApproxOptions o;
  o.b1 = c.b1;
  o.nodes = c.b1 > 0 ? 0 : c.nodes;
  o.anneal.threads = 1;
  o.anneal.seed = 1;
  o.anneal.max_proposals = 60000;  // the Budget schedule cools from T0 to T_min over these
  o.anneal.time_limit = 30;
  const ApproxResult r = approximate(mesh, o, Progress::none());
  EXPECT_EQ(r.output_genus, compute_mesh_stats(mesh).genus);
  EXPECT_TRUE(r.check.valid) << (r.check.issues.empty() ? "" : r.check.issues[0].message);
  EXPECT_TRUE(r.check.closed);
  EXPECT_EQ(r.intersections.face_pairs, 0);
  EXPECT_EQ(r.intersections.unverified_triangles, 0);
  EXPECT_LT(r.distance_final.rms, r.distance_initial.rms);
  EXPECT_LT(r.anneal.end.total, r.anneal.start.total);
}

INSTANTIATE_TEST_SUITE_P(Closed, ZomeApproxClosed,
                         ::testing::Values(Case{"sphere.obj", 0, 300}, Case{"bob.ply", 0, 300},
                                           Case{"torus.obj", 0, 300}, Case{"eight.off", 0, 300},
                                           Case{"elk.off", 0, 300}, Case{"bunny.obj", 0, 400},
                                           Case{"anchor.off", 0, 1000},
                                           Case{"fertility_10k.off", 11.78, 0},
                                           // helmet (genus 3): its two narrowest handles close
                                           // above b1 ~ 0.008 (docs/zome_approx.md)
                                           Case{"helmet.off", 0.0072, 0}),
                         [](const auto& test_info) {
                           std::string n = test_info.param.file;
                           return n.substr(0, n.find('.'));
                         });

TEST(ZomeApproxCli, WritesAModelThatZomeCheckAccepts) {
  const auto path = closed_mesh("sphere.obj");
  if (path.empty()) GTEST_SKIP() << "../shared/data/closed/sphere.obj not available";
  facet::test::TempDir dir;
  const auto out = dir / "s.zome.json";
  const auto run = facet::test::run_cli("zome approx '" + path.string() + "' -o '" + out.string() +
                                        "' --nodes 200 --threads 1 --alpha 0.999 --max-proposals 30000 "
                                        "--vef '" + (dir / "s.vef").string() + "' --report '" +
                                        (dir / "r.json").string() + "' --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto check = facet::test::run_cli("zome check '" + out.string() + "'");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "s.vef"));
  // Open input: exit 2 with a one-line reason and a hint.
  const auto open = facet::test::run_cli("zome approx '" + (facet::test::data_dir() / "patches").string() +
                                         "/cube_no_bottom.obj' -o '" + (dir / "x.zome.json").string() + "' --b1 1");
  EXPECT_EQ(open.exit_code, 2) << open.output;
  EXPECT_NE(open.output.find("zome panel"), std::string::npos) << open.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.zome.json"));
}

// The default preset (close) gives w_d 30 and T_min 1e-3, `--preset dissertation` Section 9.6's
// 10 and 1e-5; an explicit --w-distance wins over the preset.
TEST(ZomeApproxCli, PresetSetsItsWeightsUnlessGiven) {
  const auto path = closed_mesh("sphere.obj");
  if (path.empty()) GTEST_SKIP() << "../shared/data/closed/sphere.obj not available";
  facet::test::TempDir dir;
  auto options = [&](const std::string& extra) {
    const auto report = dir / "r.json";
    const auto run = facet::test::run_cli("zome approx '" + path.string() + "' -o '" + (dir / "s.zome.json").string() +
                                          "' --nodes 100 --threads 1 --time-limit 0 --max-proposals 2000 --report '" +
                                          report.string() + "' --quiet " + extra);
    EXPECT_EQ(run.exit_code, 0) << run.output;
    std::ifstream in(report);
    return nlohmann::json::parse(in)["options"];
  };
  const auto plain = options("");
  EXPECT_DOUBLE_EQ(plain["w_d"].get<double>(), 30);
  EXPECT_DOUBLE_EQ(plain["t_min"].get<double>(), 1e-3);
  const auto dissertation = options("--preset dissertation");
  EXPECT_DOUBLE_EQ(dissertation["w_d"].get<double>(), 10);
  EXPECT_DOUBLE_EQ(dissertation["t_min"].get<double>(), 1e-5);
  const auto mixed = options("--preset dissertation --w-distance 12");
  EXPECT_DOUBLE_EQ(mixed["w_d"].get<double>(), 12);
  EXPECT_DOUBLE_EQ(mixed["t_min"].get<double>(), 1e-5);
  const auto close = options("--preset close --t-min 1e-4");
  EXPECT_DOUBLE_EQ(close["w_d"].get<double>(), 30);
  EXPECT_DOUBLE_EQ(close["t_min"].get<double>(), 1e-4);
}

// Where the voxelization cannot keep the genus at the asked scale: exit 1 (SolverError) naming
// the genus found and the largest finer b1 that keeps it. helmet.off's narrow slits close at
// 2500 nodes; b1 <= 0.008 keeps genus 3.
TEST(ZomeApproxScale, NamesAFinerScaleWhenTheGenusIsLost) {
  const auto path = closed_mesh("helmet.off");
  if (path.empty()) GTEST_SKIP() << "../shared/data/closed/helmet.off not available";
  const PolyMesh mesh = read_mesh(path);
  ApproxOptions o;
  o.nodes = 2500;
  o.anneal.threads = 1;
  o.anneal.max_proposals = 1;
  std::string message;
  try {
    approximate(mesh, o, Progress::none());
  } catch (const SolverError& e) {
    message = e.what();
  }
  ASSERT_FALSE(message.empty()) << "expected a SolverError";
  EXPECT_NE(message.find("the input has genus 3"), std::string::npos) << message;
  const auto at = message.find("keeps genus 3 is ");
  ASSERT_NE(at, std::string::npos) << message;
  // The named scale works: its voxelization is manifold of genus 3.
  VoxelOptions vo;
  vo.b1 = std::stod(message.substr(at + 17));
  EXPECT_GT(vo.b1, 0.005);
  EXPECT_LT(vo.b1, 0.0363 * 0.7);
  const Voxelization v = voxelize(mesh, vo);
  EXPECT_TRUE(v.manifold);
  EXPECT_EQ(v.genus, 3);
}
