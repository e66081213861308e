// Acceptance of planarize and dualize on ../shared/data (index.json lists the meshes):
// every quad and quad-dominant mesh is planarized, every closed triangle mesh of up to 5000
// faces is dualized; each result is read back from its file and checked with the metrics
// module: planar to 1e-8, same connectivity (planarize) or one face per input vertex with the
// Euler characteristic kept (dualize), and within the stated surface distance of its input;
// planarize by the Newton path alone (no hand-over to Ipopt).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "facet/core/io.h"
#include "facet/core/self_intersections.h"
#include "facet/core/metrics.h"
#include "facet/core/stats.h"
#include "facet/planar/planarize.h"
#include "test_support.h"

using namespace facet;

namespace {

// Stated bounds (relative to the input's bounding-box diagonal).
constexpr double kPlanarity = 1e-8;
// Coarse control cages (spot/penguin) and strongly curved minimal-surface nets move most.
constexpr double kPlanarizeHausdorff = 0.10;
constexpr double kPlanarizeRms = 0.02;
// Pure E_pos duals of CAD parts with sharp features (anchor) deviate most.
constexpr double kDualizeHausdorff = 0.12;
constexpr double kDualizeRms = 0.03;

nlohmann::json index_json() {
  const auto data = test::data_dir();
  if (data.empty()) return {};
  std::ifstream in(data / "index.json");
  return nlohmann::json::parse(in)["meshes"];
}

std::vector<std::string> select(bool quads) {
  std::vector<std::string> out;
  const nlohmann::json index = index_json();
  for (auto& [name, m] : index.items()) {
    if (!m["faces"].is_number() || !m["face_degrees"].is_object() || !m["boundary_loops"].is_number()) continue;
    const auto& deg = m["face_degrees"];
    long faces = m["faces"].get<long>(), n4 = deg.contains("4") ? deg["4"].get<long>() : 0;
    if (quads && 2 * n4 > faces) out.push_back(name);
    if (!quads && deg.size() == 1 && deg.contains("3") && m["boundary_loops"] == 0 && faces <= 5000)
      out.push_back(name);
  }
  if (out.empty()) out.push_back("");  // keeps the suite instantiated; the test skips
  return out;
}

std::string test_name(const testing::TestParamInfo<std::string>& info) {
  std::string s = info.param.empty() ? "none" : info.param;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace

class PlanarizeData : public testing::TestWithParam<std::string> {};

TEST_P(PlanarizeData, PlanarAndClose) {
  const auto data = test::data_dir();
  if (data.empty() || GetParam().empty()) GTEST_SKIP() << "../shared/data is absent";
  test::TempDir dir;
  const auto in_path = data / GetParam();
  const auto out = dir / "out.obj";
  const auto r = test::run_cli("planarize '" + in_path.string() + "' -o '" + out.string() +
                               "' -q --ply none --time-limit 900 --report '" + (dir / "r.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const PolyMesh in = read_mesh(in_path), res = read_mesh(out);
  ASSERT_EQ(res.n_faces(), in.n_faces());
  ASSERT_EQ(res.n_vertices(), in.n_vertices());
  for (auto f : in.faces()) ASSERT_EQ(face_vertex_ids(in, f), face_vertex_ids(res, f));
  EXPECT_LT(planar::worst_planarity(planarity(res)), kPlanarity);
  const auto d = surface_distance(res, in);
  EXPECT_LT(d.hausdorff, kPlanarizeHausdorff);
  EXPECT_LT(d.rms, kPlanarizeRms);
  const auto rep = read_json(dir / "r.json");
  // The fast path (Newton on the points-only form) alone, without a hand-over to Ipopt.
  EXPECT_EQ(rep["solver"]["method"], "newton") << rep["solver"].dump();
  RecordProperty("iterations", rep["solver"]["iterations"].get<int>());
  RecordProperty("seconds", std::to_string(rep["total_seconds"].get<double>()));
}

INSTANTIATE_TEST_SUITE_P(Quads, PlanarizeData, testing::ValuesIn(select(true)), test_name);

class DualizeData : public testing::TestWithParam<std::string> {};

TEST_P(DualizeData, PlanarDual) {
  const auto data = test::data_dir();
  if (data.empty() || GetParam().empty()) GTEST_SKIP() << "../shared/data is absent";
  test::TempDir dir;
  const auto in_path = data / GetParam();
  const auto out = dir / "dual.obj";
  const auto r = test::run_cli("dualize '" + in_path.string() + "' -o '" + out.string() +
                               "' -q --time-limit 900 --repair-rounds 0 --allow-self-intersections --report '" +
                               (dir / "r.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const PolyMesh in = read_mesh(in_path), res = read_mesh(out);
  EXPECT_EQ(res.n_faces(), in.n_vertices());
  // The fabrication section counts what an independent recount of the written file finds, and
  // marks the defects accepted (the repair's effect on this set is measured in the docs).
  const SelfIntersections si = count_self_intersections(res);
  const auto fab = read_json(dir / "r.json")["fabrication"]["conditions"];
  ASSERT_EQ(fab.size(), 3u);
  EXPECT_EQ(fab[1]["name"], "simple_faces");
  EXPECT_EQ(fab[1]["count"].get<long>(), si.non_simple_faces);
  EXPECT_EQ(fab[2]["count"].get<long>(), si.face_pairs);
  EXPECT_EQ(fab[2]["allowed"].get<bool>(), true);
  EXPECT_EQ(compute_mesh_stats(res).euler_characteristic, compute_mesh_stats(in).euler_characteristic);
  EXPECT_LT(planarity(res).polygons.max, kPlanarity);
  const auto d = surface_distance(res, in);
  EXPECT_LT(d.hausdorff, kDualizeHausdorff);
  EXPECT_LT(d.rms, kDualizeRms);
  const auto rep = read_json(dir / "r.json");
  RecordProperty("self_intersecting_face_pairs",
                 std::to_string(rep["quality"]["self_intersecting_face_pairs"].get<long>()));
}

INSTANTIATE_TEST_SUITE_P(ClosedTriangles, DualizeData, testing::ValuesIn(select(false)), test_name);
