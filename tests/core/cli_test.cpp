// The CLI's contract: exit codes, one-line errors, reports, no partial output.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <nlohmann/json.hpp>

#include "test_support.h"

using facet::test::run_cli;

namespace {
std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }
}  // namespace

TEST(Cli, GenerateThenInfoWithReport) {
  facet::test::TempDir dir;
  const auto mesh = (dir / "t.off").string();
  auto r = run_cli("generate torus --quads --resolution 12 -o '" + mesh + "' --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(r.output.empty()) << r.output;
  const auto report = (dir / "info.json").string();
  r = run_cli("info '" + mesh + "' --json --report '" + report + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["faces"], 72);
  EXPECT_EQ(j["genus"], 1);
  EXPECT_EQ(j["face_degrees"]["4"], 72);
  for (const char* key : {"vertices", "edges", "faces", "face_degrees", "boundary_loops", "components",
                          "euler_characteristic", "genus", "manifold", "degenerate_faces", "bbox_diagonal",
                          "mean_edge_length"})
    EXPECT_TRUE(j.contains(key)) << key;
  std::ifstream in(report);
  const auto rep = nlohmann::json::parse(in);
  EXPECT_EQ(rep["status"], "ok");
  EXPECT_EQ(rep["statistics"]["faces"], 72);
  EXPECT_TRUE(rep.contains("total_seconds"));
  EXPECT_TRUE(rep.contains("peak_memory_mib"));
}

TEST(Cli, GeneratedDecocubeIsTheSameInEveryRun) {
  // The same command gives the same file (CGAL's mesher and remeshing seeded; resolution 8,
  // where repeated calls inside one process differ, see facet/core/generators.h).
  facet::test::TempDir dir;
  std::string text[2];
  for (int k = 0; k < 2; ++k) {
    const auto path = dir / ("d" + std::to_string(k) + ".obj");
    const auto r = run_cli("generate decocube -r 8 -o '" + path.string() + "' --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(path);
    text[k].assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  EXPECT_GT(text[0].size(), 100000u);
  EXPECT_EQ(text[0], text[1]);
}

TEST(Cli, BadInputIsOneLineAndExitCode2) {
  facet::test::TempDir dir;
  auto r = run_cli("info '" + (dir / "missing.obj").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output.rfind("facet: error: ", 0), 0u) << r.output;
  EXPECT_EQ(lines(r.output), 1u) << r.output;
  EXPECT_NE(r.output.find("missing.obj"), std::string::npos);

  std::ofstream(dir / "bad.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n";
  r = run_cli("info '" + (dir / "bad.off").string() + "' --report '" + (dir / "r.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lines(r.output), 1u) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "r.json")) << "no partial output on bad input";
}

TEST(Cli, BadUsageIsExitCode2) {
  EXPECT_EQ(run_cli("").exit_code, 2);
  EXPECT_EQ(run_cli("no-such-command").exit_code, 2);
  EXPECT_EQ(run_cli("generate no-such-shape -o x.obj").exit_code, 2);
  EXPECT_EQ(run_cli("info").exit_code, 2);
  EXPECT_EQ(run_cli("--help").exit_code, 0);
  EXPECT_EQ(run_cli("info --help").exit_code, 0);
}

TEST(Cli, FailedWriteLeavesNothing) {
  facet::test::TempDir dir;
  auto r = run_cli("generate icosphere -o '" + (dir / "no/folder/s.obj").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(lines(r.output), 1u) << r.output;
  r = run_cli("generate icosphere -o '" + (dir / "s.unknown").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}
