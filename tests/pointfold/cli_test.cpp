// facet pointfold: outputs, verification in the report, exit codes.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "facet/core/io.h"
#include "test_support.h"

using facet::test::run_cli;

TEST(PointfoldCli, WritesVerifiedOutputs) {
  facet::test::TempDir dir;
  const std::string mesh = (dir / "roof.obj").string(), out = (dir / "out").string();
  ASSERT_EQ(run_cli("generate shell-roof -r 2 -o '" + mesh + "' -q").exit_code, 0);
  const auto r = run_cli("pointfold '" + mesh + "' -o '" + out + "' --prism-level 4 --max-level 8 --phase-one-level 3 -q --report '" +
                         out + "/report.json'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out + "/report.json");
  const auto report = nlohmann::json::parse(in);
  const int faces = report["input"]["statistics"]["faces"];
  EXPECT_EQ(report["result"]["elements"], faces);
  EXPECT_LE(report["verification"]["max_apex_angle_error_rad"].get<double>(), 1e-9);
  EXPECT_EQ(report["verification"]["valid_elements"], faces);
  // pyramids.obj: four faces per element; each element is a closed tetrahedron surface.
  const auto soup = facet::read_polygon_soup(out + "/pyramids.obj");
  EXPECT_EQ(soup.faces.size(), 4u * faces);
  const auto pyramids = facet::read_mesh(out + "/pyramids.ply");
  EXPECT_EQ(pyramids.n_faces(), 4u * faces);
  std::ifstream elements(out + "/elements.csv");
  std::string line;
  int rows = -1;
  while (std::getline(elements, line)) ++rows;
  EXPECT_EQ(rows, faces);
  std::ifstream dies(out + "/dies.csv");
  std::getline(dies, line);
  EXPECT_EQ(line, "die,alpha0_deg,alpha1_deg,alpha2_deg,elements");
  EXPECT_EQ(report["options"]["split_margin"].get<double>(), 0.0);  // in step with the octree by default
  EXPECT_EQ(report["options"]["dissolve_max"].get<int>(), 3);       // the post-pass is on by default
  ASSERT_TRUE(report["result"].contains("dissolved_dies"));
  EXPECT_TRUE(report["result"]["dissolved_dies"].is_number_integer());
  EXPECT_TRUE(report["timings"].contains("dissolve_s"));
  // --split-margin: recorded in the report, every element still verified.
  const std::string out2 = (dir / "out2").string();
  const auto r2 = run_cli("pointfold '" + mesh + "' -o '" + out2 + "' --prism-level 4 --max-level 8 --phase-one-level 3 " +
                          "--split-margin 0.0625 -q --report '" + out2 + "/report.json'");
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  std::ifstream in2(out2 + "/report.json");
  const auto report2 = nlohmann::json::parse(in2);
  EXPECT_EQ(report2["options"]["split_margin"].get<double>(), 0.0625);
  EXPECT_EQ(report2["verification"]["valid_elements"], faces);
  // --centricity-rel: the radius is that fraction of the mean edge length, every element valid.
  const std::string out3 = (dir / "out3").string();
  const auto r3 = run_cli("pointfold '" + mesh + "' -o '" + out3 + "' --prism-level 4 --max-level 8 --phase-one-level 3 " +
                          "--centricity-rel 0.1 -q --report '" + out3 + "/report.json'");
  ASSERT_EQ(r3.exit_code, 0) << r3.output;
  std::ifstream in3(out3 + "/report.json");
  const auto report3 = nlohmann::json::parse(in3);
  const double mean_edge = report3["input"]["statistics"]["mean_edge_length"].get<double>();
  EXPECT_NEAR(report3["options"]["centricity_radius"].get<double>(), 0.1 * mean_edge, 1e-12 * mean_edge);
  EXPECT_EQ(report3["verification"]["valid_elements"], faces);
}

TEST(PointfoldCli, RejectsNonTriangleMeshesAndBadOptions) {
  facet::test::TempDir dir;
  const std::string quads = (dir / "q.obj").string();
  ASSERT_EQ(run_cli("generate quad-grid -o '" + quads + "' -q").exit_code, 0);
  auto r = run_cli("pointfold '" + quads + "' -o '" + (dir / "o").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("triangle mesh"), std::string::npos);
  const std::string tri = (dir / "t.obj").string();
  ASSERT_EQ(run_cli("generate shell-roof -r 2 -o '" + tri + "' -q").exit_code, 0);
  EXPECT_EQ(run_cli("pointfold '" + tri + "' -o '" + (dir / "o2").string() + "' --isf 50,20").exit_code, 2);
  EXPECT_EQ(run_cli("pointfold '" + tri + "' -o '" + (dir / "o3").string() + "' --memory 5X").exit_code, 2);
  EXPECT_EQ(run_cli("pointfold '" + tri + "' -o '" + (dir / "o4").string() + "' --split-margin -1").exit_code, 2);
  EXPECT_EQ(run_cli("pointfold '" + tri + "' -o '" + (dir / "o5").string() + "' --centricity 0.1 --centricity-rel 0.1").exit_code, 2);
  EXPECT_EQ(run_cli("pointfold '" + tri + "' -o '" + (dir / "o6").string() + "' --dissolve -1").exit_code, 2);
  for (const char* name : {"o", "o2", "o3", "o4", "o5", "o6"}) EXPECT_FALSE(std::filesystem::exists(dir / name)) << "no partial output";
}
