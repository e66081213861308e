// Acceptance: facet pointfold on real architectural triangle meshes with the constraint
// configurations of Table 7.1 (CP, CP+ISF, CP+CC; h = 20% of the mean edge, eps = 2% of h).
// Every output is checked independently from the written files: each face appears once, each
// element's apex angles equal its die's in some cyclic order of its base corners to 1e-9 rad,
// valid(T, a) holds with freshly built validity volumes, and the height, centricity and draw
// angle are recomputed here with formulas of the test's own. Larger runs are in the benchmark.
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

Vec3 independent_incenter(const pointfold::BaseTriangle& t) {
  const double a = (t.v[1] - t.v[2]).norm(), b = (t.v[2] - t.v[0]).norm(), c = (t.v[0] - t.v[1]).norm();
  return (a * t.v[0] + b * t.v[1] + c * t.v[2]) / (a + b + c);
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

  pointfold::ValidityOptions o;
  o.height = report["options"]["height"];
  o.tolerance = report["options"]["tolerance"];
  EXPECT_NEAR(o.height, 0.2 * mean_edge, 1e-12 * mean_edge);
  EXPECT_NEAR(o.tolerance, 0.02 * o.height, 1e-12 * o.height);
  if (centricity_rel > 0) o.centricity_radius = report["options"]["centricity_radius"];
  std::vector<double> heights(mesh.n_faces(), o.height);
  if (isf) {
    o.isf = true;
    o.isf_min_degrees = 20;
    o.isf_max_degrees = 50;
    heights = pointfold::isf_height_field(mesh, o).heights;
  }
  const auto volumes = pointfold::validity_volumes(mesh, o, heights);
  const auto dies_rows = read_csv(out / "dies.csv");
  EXPECT_EQ(static_cast<int>(dies_rows.size()), run.dies);
  std::vector<pointfold::AngleTriplet> dies;
  std::vector<int> die_count(dies_rows.size(), 0);
  for (const auto& v : dies_rows) dies.push_back({v[1] * M_PI / 180, v[2] * M_PI / 180, v[3] * M_PI / 180});
  const auto elements = read_csv(out / "elements.csv");
  EXPECT_EQ(elements.size(), mesh.n_faces());
  std::vector<int> seen(mesh.n_faces(), 0);
  const int empty = static_cast<int>(report["result"]["empty_validity_volumes"].size());
  int invalid = 0;
  for (std::size_t row = 0; row < elements.size(); ++row) {
    const auto& v = elements[row];
    const int face = static_cast<int>(v[0]), die = static_cast<int>(v[1]);
    EXPECT_EQ(face, static_cast<int>(row)) << "input order";
    if (face < 0 || face >= static_cast<int>(mesh.n_faces()) || die < 0 || die >= run.dies) {
      ADD_FAILURE() << "row " << row << " out of range";
      continue;
    }
    ++seen[face];
    ++die_count[die];
    const Vec3 apex(v[2], v[3], v[4]);
    const auto& base = volumes[face].base;
    const bool ok = volumes[face].valid(apex);
    invalid += !ok;
    if (!ok) continue;  // a custom element of an empty VV (counted against the report below)
    // Constraints recomputed here: height band, centricity, draw angle.
    const double h = base.normal.dot(apex - base.v[0]);
    EXPECT_LE(std::abs(h - heights[face]), o.tolerance * (1 + 1e-9)) << "face " << face;
    EXPECT_NEAR(h, v[5], 1e-9 * o.height) << "face " << face;
    if (centricity_rel > 0) {
      const Vec3 d = apex - independent_incenter(base);
      EXPECT_LE((d - d.dot(base.normal) * base.normal).norm(), o.centricity_radius * (1 + 1e-9)) << "face " << face;
    }
    if (isf) {
      const double angle = independent_draw_angle(base, apex) * 180 / M_PI;
      EXPECT_GE(angle, 20 - 1e-7) << "face " << face;
      EXPECT_LE(angle, 50 + 1e-7) << "face " << face;
    }
    // The die's angles in some cyclic order of the base corners (angles from the CSV: 1e-9 rad
    // after the degree round trip at 17 digits).
    bool match = false;
    for (int k = 0; k < 3 && !match; ++k) {
      const auto a = pointfold::apex_angles(base.rotated(k), apex);
      match = std::abs(a[0] - dies[die][0]) < 1e-9 && std::abs(a[1] - dies[die][1]) < 1e-9 &&
              std::abs(a[2] - dies[die][2]) < 1e-9;
    }
    EXPECT_TRUE(match) << "face " << face << " die " << die;
  }
  for (int f = 0; f < static_cast<int>(mesh.n_faces()); ++f) EXPECT_EQ(seen[f], 1) << "face " << f;
  for (std::size_t d = 0; d < dies_rows.size(); ++d) EXPECT_EQ(die_count[d], static_cast<int>(dies_rows[d][4])) << "die " << d;
  EXPECT_EQ(invalid, empty) << "only empty validity volumes may get invalid custom elements";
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
