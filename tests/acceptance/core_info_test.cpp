// Acceptance: `facet info` agrees with ../shared/data/index.json on every mesh there.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "facet/core/io.h"
#include "facet/core/report.h"
#include "facet/core/stats.h"
#include "test_support.h"

using namespace facet;

namespace {
nlohmann::json load_index(const std::filesystem::path& data) {
  std::ifstream in(data / "index.json");
  return nlohmann::json::parse(in)["meshes"];
}
}  // namespace

TEST(AcceptanceInfo, EveryMeshAgreesWithTheIndex) {
  const auto data = test::data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: no real meshes to check";
  const auto index = load_index(data);
  ASSERT_GT(index.size(), 0u);
  for (auto& [name, expected] : index.items()) {
    SCOPED_TRACE(name);
    PolyMesh mesh;
    ASSERT_NO_THROW(mesh = read_mesh(data / name)) << name;
    const json got = to_json(compute_mesh_stats(mesh));
    for (const char* key : {"vertices", "edges", "faces", "boundary_loops", "components", "euler_characteristic"}) {
      EXPECT_EQ(got[key].get<long>(), expected[key].get<long>()) << name << ": " << key;
    }
    if (!expected["genus"].is_null()) {
      EXPECT_EQ(got["genus"].get<long>(), expected["genus"].get<long>()) << name;
    }
    for (auto& [degree, count] : expected["face_degrees"].items()) {
      EXPECT_EQ(got["face_degrees"][degree].get<long>(), count.get<long>()) << name << ": degree " << degree;
    }
  }
}

TEST(AcceptanceInfo, CliJsonOnEveryFormat) {
  const auto data = test::data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent";
  const auto index = load_index(data);
  // One file per format the folder holds: OBJ, OFF, ASCII PLY and binary PLY (bob.ply).
  for (const std::string name : {"closed/spot.obj", "quads/fandisk_quads.off", "arch/gdl_Tent.ply", "closed/bob.ply"}) {
    SCOPED_TRACE(name);
    if (!index.contains(name)) continue;
    const auto r = test::run_cli("info --json '" + (data / name).string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto got = nlohmann::json::parse(r.output);
    EXPECT_EQ(got["faces"], index[name]["faces"]);
    EXPECT_EQ(got["genus"], index[name]["genus"]);
  }
}

TEST(AcceptanceInfo, RoundTripOfRealMeshesIsExact) {
  const auto data = test::data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent";
  test::TempDir dir;
  for (const std::string name : {"quads/fandisk_quads.off", "closed/bob.ply", "patches/suzanne.obj"}) {
    const PolygonSoup a = read_polygon_soup(data / name);
    for (const std::string ext : {".obj", ".off", ".ply"}) {
      write_polygon_soup(dir / ("x" + ext), a);
      const PolygonSoup b = read_polygon_soup(dir / ("x" + ext));
      ASSERT_EQ(a.points.size(), b.points.size());
      EXPECT_EQ(a.faces, b.faces) << name << ext;
      for (std::size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]) << name << ext;
    }
  }
}
