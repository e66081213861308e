// Acceptance: facet pointfold on real architectural triangle meshes with the constraint
// configurations of Table 7.1 (CP, CP+ISF, CP+CC; h = 20% of the mean edge, eps = 2% of h).
// Every output is checked independently from the written files by pointfold/verify.h (height
// band, CP planes, CC cylinder, ISF angle and the die's apex angles re-derived from the mesh
// and elements.csv / dies.csv, sharing no code with the algorithm), and the draw angle, the
// height column and the die sizes once more with formulas of the test's own. Larger runs are
// in the benchmark.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "facet/core/io.h"
#include "facet/core/stats.h"
#include "facet/pointfold/pyramid.h"
#include "facet/pointfold/validity.h"
#include "facet/pointfold/verify.h"
#include "test_support.h"

using namespace facet;

namespace {

std::vector<std::vector<double>> read_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(s, cell, ',')) v.push_back(std::stod(cell));
    rows.push_back(v);
  }
  return rows;
}

/// Draw angle of the trihedron with apex a over t: the production normal n has equal angles to
/// the three side planes, so n is orthogonal to m1 - m0 and m2 - m0 (m_i the sides' outward unit
/// normals); the angle is acos(n . m_i). (The library solves M n = 1 instead.)
double independent_draw_angle(const pointfold::BaseTriangle& t, const Vec3& a) {
  std::array<Vec3, 3> m;
  for (int i = 0; i < 3; ++i) m[i] = -(t.v[i] - a).cross(t.v[(i + 1) % 3] - a).normalized();
  Vec3 n = (m[1] - m[0]).cross(m[2] - m[0]).normalized();
  if (n.dot(m[0]) < 0) n = -n;
  return std::acos(std::clamp(n.dot(m[0]), -1.0, 1.0));
}

struct FoldRun {
  int faces = 0, dies = 0;
  double gain = 0, seconds = 0;
};

/// Runs `facet pointfold FILE -o OUT ARGS` and verifies the outputs (see the file comment).
FoldRun run_and_verify(const std::string& file, const std::string& args, double centricity_rel, bool isf) {
  const auto data = test::data_dir();
  FoldRun run;
  const auto input = data / file;
  test::TempDir dir;
  const auto out = dir / "out";
  const PolyMesh mesh = read_mesh(input);
  const double mean_edge = compute_mesh_stats(mesh).mean_edge_length;
  std::string extra = args;
  if (centricity_rel > 0) {
    std::ostringstream s;
    s << std::setprecision(17) << " --centricity " << centricity_rel * mean_edge;
    extra += s.str();
  }
  const auto r = test::run_cli("pointfold '" + input.string() + "' -o '" + out.string() + "' -q --report '" +
                               (dir / "report.json").string() + "'" + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code != 0) return run;
  std::ifstream in(dir / "report.json");
  const auto report = nlohmann::json::parse(in);
  run.faces = static_cast<int>(mesh.n_faces());
  run.dies = report["result"]["unique_dies"].get<int>();
  run.gain = report["result"]["rationalization_gain"].get<double>();
  run.seconds = report["total_seconds"].get<double>();
  EXPECT_EQ(report["result"]["elements"], mesh.n_faces());

  pointfold::VerifyOptions vo;
  auto& o = vo.validity;
  o.height = report["options"]["height"];
  o.tolerance = report["options"]["tolerance"];
  EXPECT_NEAR(o.height, 0.2 * mean_edge, 1e-12 * mean_edge);
  EXPECT_NEAR(o.tolerance, 0.02 * o.height, 1e-12 * o.height);
  if (centricity_rel > 0) o.centricity_radius = report["options"]["centricity_radius"];
  if (isf) {
    o.isf = true;
    o.isf_min_degrees = 20;
    o.isf_max_degrees = 50;
  }
  // The independent check (verify.cpp: no code shared with the algorithm) on the written files.
  std::ifstream elements_in(out / "elements.csv"), dies_in(out / "dies.csv");
  const auto elements = pointfold::read_elements_csv(elements_in);
  const auto dies = pointfold::read_dies_csv(dies_in);
  EXPECT_EQ(static_cast<int>(dies.size()), run.dies);
  EXPECT_EQ(elements.size(), mesh.n_faces());
  const auto v = pointfold::verify_pointfold(mesh, elements, dies, vo);
  EXPECT_TRUE(v.invalid.empty()) << v.to_json().dump();
  EXPECT_TRUE(v.die_mismatch.empty());
  EXPECT_TRUE(v.structure.empty());
  EXPECT_LE(v.max_angle_error, 1e-9);
  // And of the test's own: the draw angle by another formula, the rows in input order, the
  // apex height column, the prescribed heights, the die sizes of dies.csv.
  const auto dies_rows = read_csv(out / "dies.csv");
  std::vector<int> die_count(dies_rows.size(), 0);
  for (std::size_t row = 0; row < elements.size(); ++row) {
    const auto& e = elements[row];
    EXPECT_EQ(e.face, static_cast<long>(row)) << "input order";
    if (e.die < 0 || e.die >= run.dies || e.face < 0 || e.face >= static_cast<long>(mesh.n_faces())) continue;
    ++die_count[e.die];
    const auto c = face_corners(mesh, mesh.face_handle(static_cast<int>(e.face)));
    const auto base = pointfold::BaseTriangle::from_corners(c[0], c[1], c[2]);
    EXPECT_NEAR(base.normal.dot(e.apex - base.v[0]), e.height, 1e-9 * o.height) << "face " << e.face;
    if (!isf) {
      EXPECT_EQ(e.prescribed_height, o.height) << "face " << e.face;
    }
    if (isf) {
      const double angle = independent_draw_angle(base, e.apex) * 180 / M_PI;
      EXPECT_GE(angle, 20 - 1e-7) << "face " << e.face;
      EXPECT_LE(angle, 50 + 1e-7) << "face " << e.face;
    }
  }
  for (std::size_t d = 0; d < dies_rows.size(); ++d) EXPECT_EQ(die_count[d], static_cast<int>(dies_rows[d][4])) << "die " << d;
  EXPECT_TRUE(report["result"]["empty_validity_volumes"].empty());
  EXPECT_TRUE(report["fabrication"]["buildable"].get<bool>());
  EXPECT_DOUBLE_EQ(run.gain, double(run.faces - run.dies) / run.faces);
  std::printf("%s%s: %d faces, %d dies, gain %.1f%%, %.1f s\n", file.c_str(), extra.c_str(), run.faces, run.dies,
              100 * run.gain, run.seconds);
  return run;
}

}  // namespace

// Table 7.1 reports 95-96% gain with CP, 96-97% with CP+ISF and 87-92% with CP+CC on
// architect-made meshes of 249-1038 triangles; these meshes are smaller, the bars the same.
TEST(AcceptancePointfold, DomeWithCollisionPrevention) {
  if (test::data_dir().empty()) GTEST_SKIP() << "../shared/data is absent";
  const FoldRun r = run_and_verify("arch/dos_tri_dome.obj", "", 0, false);
  EXPECT_GE(r.gain, 0.95);
}

TEST(AcceptancePointfold, DomeWithCollisionPreventionAndIsf) {
  if (test::data_dir().empty()) GTEST_SKIP() << "../shared/data is absent";
  const FoldRun r = run_and_verify("arch/dos_tri_dome.obj", " --isf 20,50", 0, true);
  EXPECT_GE(r.gain, 0.96);  // Table 7.1's CP+ISF level (95.6% before the height field's fix)
}

TEST(AcceptancePointfold, DomeWithCollisionPreventionAndCentricity) {
  if (test::data_dir().empty()) GTEST_SKIP() << "../shared/data is absent";
  const FoldRun r = run_and_verify("arch/dos_tri_dome.obj", "", 0.05, false);
  EXPECT_GE(r.gain, 0.87);
}

TEST(AcceptancePointfold, RuledShellWithCollisionPrevention) {
  if (test::data_dir().empty()) GTEST_SKIP() << "../shared/data is absent";
  const FoldRun r = run_and_verify("arch/rgs_Ruled.ply", "", 0, false);
  EXPECT_GE(r.gain, 0.95);
}

// Meshes in Table 7.1's size range (249-1038 triangles) and above it (the dissertation's code
// was limited to about 2000 elements); each run takes 10-40 s of CPU (the benchmark has more).
TEST(AcceptancePointfold, TautWithCollisionPrevention) {
  if (test::data_dir().empty()) GTEST_SKIP() << "../shared/data is absent";
  const FoldRun r = run_and_verify("arch/rgs_Taut.ply", "", 0, false);
  EXPECT_GE(r.gain, 0.95);
}

TEST(AcceptancePointfold, TautWithCollisionPreventionAndCentricity) {
  if (test::data_dir().empty()) GTEST_SKIP() << "../shared/data is absent";
  const FoldRun r = run_and_verify("arch/rgs_Taut.ply", "", 0.05, false);
  EXPECT_GE(r.gain, 0.87);
}

TEST(AcceptancePointfold, CreaseShellWithCollisionPreventionAndIsf) {
  if (test::data_dir().empty()) GTEST_SKIP() << "../shared/data is absent";
  const FoldRun r = run_and_verify("arch/gdl_CreaseShell.ply", " --isf 20,50", 0, true);
  EXPECT_GE(r.gain, 0.96);
}

TEST(AcceptancePointfold, BlobWithCollisionPreventionAndCentricity) {
  if (test::data_dir().empty()) GTEST_SKIP() << "../shared/data is absent";
  const FoldRun r = run_and_verify("arch/rgs_Blob.ply", "", 0.05, false);  // 1409 triangles
  EXPECT_GE(r.gain, 0.87);
}

// Section 7.5: under CP+CC one triangle of this shell has an empty validity volume. Without
// --allow-custom the run fails naming it and writes nothing but the --keep-partial outputs, in
// which the independent check finds exactly that element invalid.
TEST(AcceptancePointfold, BooniePlusCentricityFailsOnItsCustomElement) {
  if (test::data_dir().empty()) GTEST_SKIP() << "../shared/data is absent";
  const auto input = test::data_dir() / "arch/gdl_BoonieBraced.ply";
  const PolyMesh mesh = read_mesh(input);
  test::TempDir dir;
  std::ostringstream radius;
  radius << std::setprecision(17) << 0.05 * compute_mesh_stats(mesh).mean_edge_length;
  const auto r = test::run_cli("pointfold '" + input.string() + "' -o '" + (dir / "out").string() + "' -q --keep-partial --report '" +
                               (dir / "report.json").string() + "' --centricity " + radius.str() +
                               " --prism-level 4 --max-level 8 --phase-one-level 3");  // the empty VV does not depend on the levels
  EXPECT_EQ(r.exit_code, 1) << r.output;
  std::ifstream in(dir / "report.json");
  const auto report = nlohmann::json::parse(in);
  const auto custom = report["result"]["empty_validity_volumes"].get<std::vector<long>>();
  ASSERT_FALSE(custom.empty());
  EXPECT_NE(r.output.find("custom_elements (" + std::to_string(custom.size())), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(std::to_string(custom[0])), std::string::npos) << r.output;
  pointfold::VerifyOptions vo;
  vo.validity.tolerance = report["options"]["tolerance"];
  vo.validity.centricity_radius = report["options"]["centricity_radius"];
  std::ifstream elements_in(dir / "out" / "elements.csv"), dies_in(dir / "out" / "dies.csv");
  const auto v = pointfold::verify_pointfold(mesh, pointfold::read_elements_csv(elements_in), pointfold::read_dies_csv(dies_in), vo);
  std::vector<long> invalid;
  for (const auto& i : v.invalid) invalid.push_back(i.face);
  EXPECT_EQ(invalid, custom);
  EXPECT_TRUE(v.die_mismatch.empty());
}
