// Acceptance: dual-layer space frames (Chapter 5) on the architectural triangle meshes of
// ../shared/data/arch, through the CLI, checked from the written files: exit 0, dual faces
// planar, every Section 5.1 family satisfied, zero inter-layer intersections (CGAL exact
// predicates). Times are printed for the record; they are measured in bench/, not asserted.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "facet/core/io.h"
#include "facet/core/mesh.h"
#include "test_support.h"

using namespace facet;

namespace {

struct FrameRun {
  test::CliResult res;
  std::filesystem::path out;
  std::size_t faces = 0;
  double offset = 0;
};

/// Runs `facet spaceframe` on ../shared/data/arch/NAME at an offset of `offset_in_edges` mean
/// edge lengths, into `dir`.
FrameRun run_frame(const std::string& name, double offset_in_edges, const test::TempDir& dir,
                   const std::string& extra = "") {
  FrameRun run;
  const auto in = test::data_dir() / "arch" / name;
  const PolyMesh mesh = read_mesh(in);
  run.faces = mesh.n_faces();
  run.offset = offset_in_edges * mean_edge_length(mesh);
  run.out = dir / "frame";
  // One BLAS / OpenMP thread, as in the measurements of docs/spaceframe.md: the iterates of the
  // Boonie designs depend on rounding (a threaded BLAS in MUMPS changes the path of the repair).
  setenv("OPENBLAS_NUM_THREADS", "1", 1);
  setenv("OMP_NUM_THREADS", "1", 1);
  char args[64];
  std::snprintf(args, sizeof args, " --offset %.6g --quiet", run.offset);
  run.res = test::run_cli("spaceframe '" + in.string() + "' -o '" + run.out.string() + "'" + args + extra);
  return run;
}

#define SKIP_WITHOUT(name)                                                                   \
  if (test::data_dir().empty()) GTEST_SKIP() << "../shared/data is absent: no architectural meshes"; \
  if (!std::filesystem::exists(test::data_dir() / "arch" / (name))) GTEST_SKIP() << (name) << " is absent"

/// `known_dual_self_pairs`: pairs of dual faces that intersect each other (intra-layer) that the
/// repair leaves; the run accepts them knowingly (--allow-self-intersections) and the test pins
/// their number, so a change updates it knowingly. Every other fabrication condition must hold.
void check_frame(const std::string& name, double offset_in_edges, long known_dual_self_pairs = 0) {
  SKIP_WITHOUT(name);
  test::TempDir dir;
  const FrameRun run = run_frame(name, offset_in_edges, dir,
                                 known_dual_self_pairs > 0 ? " --allow-self-intersections" : "");
  const auto& res = run.res;
  const auto& out = run.out;
  const double H = run.offset;
  std::ifstream rf(out / "report.json");
  ASSERT_TRUE(rf.good()) << res.output;
  const auto report = nlohmann::json::parse(rf);
  ASSERT_EQ(res.exit_code, 0) << name << ": " << res.output;
  const auto& v = report["quality"]["verification_from_files"];
  EXPECT_LT(v["dual_face_planarity"]["max"].get<double>(), 1e-9) << name;
  for (const char* fam : {"vertex_intersection", "face_intersection", "edge_intersection"}) {
    EXPECT_TRUE(v["inequalities"][fam]["satisfied"].get<bool>()) << name << " " << fam;
    EXPECT_GE(v["inequalities"][fam]["min_value"].get<double>(), -1e-9) << name << " " << fam;
  }
  // Every fabrication condition holds (layers apart, struts clear, simple dual faces, distinct
  // nodes, no short strut), recomputed from the written files.
  EXPECT_TRUE(report["fabrication"]["buildable"].get<bool>()) << name;
  for (const auto& c : report["fabrication"]["conditions"]) {
    const bool intra = c["name"] == "no_dual_self_intersections";
    EXPECT_EQ(c["count"].get<long>(), intra ? known_dual_self_pairs : 0) << name << " " << c["name"];
  }
  EXPECT_EQ(report["separation"]["intersecting_pairs_after_last_solve"].get<long>(), 0) << name;
  const double t = report["times"]["optimize"].get<double>();
  std::printf("[ spaceframe ] %s: %zu faces, H = %.4g, %d iterations, %d separation re-solves, "
              "optimize %.2f s, total %.2f s\n",
              name.c_str(), run.faces, H, report["solver"]["iterations"].get<int>(),
              report["separation"]["re_solves"].get<int>(), t, report["total_seconds"].get<double>());
  // The dissertation: under 30 s per frame of 368-468 faces; the goal is 10x better.
  // Times depend on the machine's load, so none is asserted: they are printed here and
  // measured in bench/ (iteration counts and CPU time in docs/spaceframe.md).
}

/// Without the separation loop (`--separation-rounds 0`, the dissertation's formulation alone)
/// the dual layer of the Boonie designs folds over struts near the border (issue 4): the command
/// must then fail cleanly: exit 1, a report saying why, and the place named.
void check_frame_fails_cleanly(const std::string& name, double offset_in_edges, const std::string& extra) {
  SKIP_WITHOUT(name);
  test::TempDir dir;
  const FrameRun run = run_frame(name, offset_in_edges, dir, extra);
  const auto& res = run.res;
  const auto& out = run.out;
  ASSERT_EQ(res.exit_code, 1) << name << ": " << res.output;
  EXPECT_NE(res.output.find("facet: error: "), std::string::npos) << res.output;
  EXPECT_TRUE(res.output.find("struts_clear (") != std::string::npos ||
              res.output.find("layers_apart (") != std::string::npos)
      << "the elements must be named: " << res.output;
  std::ifstream rf(out / "report.json");
  ASSERT_TRUE(rf.good());
  const auto report = nlohmann::json::parse(rf);
  EXPECT_EQ(report["status"], "failed");
  EXPECT_FALSE(std::filesystem::exists(out / "dual.obj")) << "a rejected result must not be left as a result";
}

}  // namespace

TEST(AcceptanceSpaceFrame, DosTriDome) { check_frame("dos_tri_dome.obj", 0.5); }
TEST(AcceptanceSpaceFrame, RgsRuled) { check_frame("rgs_Ruled.ply", 0.5); }
// rgs_Taut's first solve has one pair of intersecting dual faces (at the border), which the
// repair removes (local fairing, two re-solves).
TEST(AcceptanceSpaceFrame, RgsTaut) { check_frame("rgs_Taut.ply", 0.4); }
// The Boonie designs need the separation loop (struts through dual faces near the border) and
// the repair of the dual layer (BoonieChaotic: one non-simple dual face after the first solve).
TEST(AcceptanceSpaceFrame, GdlBoonieChaotic) { check_frame("gdl_BoonieChaotic.ply", 0.4); }
// Pins a limit: on gdl_BoonieBraced the repaired layer has a small dual face of a valence-4
// vertex whose nodes come together; merging them all would leave no panel, so some stay closer
// than the merge threshold or the face collapses: the command refuses the frame with exit 1 and
// names the place (a close node pair or the collapsed face). An improvement turns this into a
// check_frame run.
TEST(AcceptanceSpaceFrame, GdlBoonieBracedIsRefusedNamingThePlace) {
  SKIP_WITHOUT("gdl_BoonieBraced.ply");
  test::TempDir dir;
  const FrameRun run = run_frame("gdl_BoonieBraced.ply", 0.4, dir);
  EXPECT_EQ(run.res.exit_code, 1) << run.res.output;
  EXPECT_TRUE(run.res.output.find("distinct_nodes (") != std::string::npos ||
              run.res.output.find("simple_dual_faces (") != std::string::npos ||
              run.res.output.find("dual face of vertex ") != std::string::npos)
      << run.res.output;
  EXPECT_FALSE(std::filesystem::exists(run.out / "dual.obj"));
}
// Pins a known failure: without the separation re-solves, struts of gdl_BoonieBraced pass through
// dual faces near the border, and the command must exit 1 naming the place and writing nothing.
// If the first solve ever separates the layers by itself, this test fails and must be updated.
TEST(AcceptanceSpaceFrame, GdlBoonieBracedNeedsSeparationRoundsOrExitsOneNamingThePlace) {
  check_frame_fails_cleanly("gdl_BoonieBraced.ply", 0.4, " --separation-rounds 0");
}
