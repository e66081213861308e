// Acceptance: `facet zome panel` on the patches of ../shared/data/patches (Chapter 10), free
// mode, prepared almost-disk inputs (Section 10.5) and symmetry mode with planes of type 1, 2
// and 3 on the hemisphere and two masks; every result re-checked by
// `facet zome check` and by the command's independent check, the written files read back.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "facet/core/io.h"
#include "facet/zome/collisions.h"
#include "facet/zome/io.h"
#include "facet/zome_panel/check.h"
#include "test_support.h"

namespace facet::test {
namespace {

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::filesystem::path patch(const std::string& name) {
  const auto dir = data_dir();
  if (dir.empty()) return {};
  const auto p = dir / "patches" / name;
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

void expect_valid_paneling(const std::filesystem::path& model_path) {
  const auto check = run_cli("zome check '" + model_path.string() + "'");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  const zome::ZomeModel m = zome::read_model(model_path);
  const zome_panel::PanelingCheck c = zome_panel::check_paneling(m);
  EXPECT_TRUE(c.valid) << c.to_json().dump(1);
  EXPECT_TRUE(c.disk);
  EXPECT_EQ(c.not_in_p, 0);
  EXPECT_EQ(c.intersecting_pairs, 0);
}

/// `facet zome panel IN -o DIR/out.zome.json OPTIONS --quiet --report DIR/report.json`.
CliResult run_panel(const std::filesystem::path& in, const std::filesystem::path& dir, const std::string& options) {
  return run_cli("zome panel '" + in.string() + "' -o '" + (dir / "out.zome.json").string() + "' " + options +
                 " --quiet --report '" + (dir / "report.json").string() + "'");
}

class FreeMode : public ::testing::TestWithParam<std::string> {};

TEST_P(FreeMode, CompleteValidDiskPaneling) {
  const auto in = patch(GetParam());
  if (in.empty()) GTEST_SKIP() << "../shared/data/patches/" << GetParam() << " not found";
  TempDir tmp;
  const auto out = tmp / "out.zome.json";
  const auto rep = tmp / "report.json";
  const auto r = run_cli("zome panel '" + in.string() + "' -o '" + out.string() + "' -o '" +
                         (tmp / "out.vef").string() + "' -o '" + (tmp / "out.ply").string() +
                         "' -o '" + (tmp / "out.csv").string() +
                         "' --faces 40 --time-limit 120 --quiet --report '" + rep.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = read_json(rep);
  EXPECT_EQ(j["status"], "complete") << j.dump(1);
  EXPECT_TRUE(j["verification"]["paneling"]["valid"].get<bool>());
  EXPECT_TRUE(j["verification"]["zome_check"]["valid"].get<bool>());
  const auto& res = j["result"];
  EXPECT_GE(res["table_10_1"]["faces"].get<int>(), 15);
  EXPECT_GT(res["covered_area_fraction"].get<double>(), 0.9);
  EXPECT_LT(res["distance"]["rms_relative_to_diagonal"].get<double>(), 0.06);
  const double colours = res["table_10_1"]["percent_red"].get<double>() +
                         res["table_10_1"]["percent_blue"].get<double>() +
                         res["table_10_1"]["percent_yellow"].get<double>();
  EXPECT_NEAR(colours, 100.0, 1e-9);
  expect_valid_paneling(out);
  // The VEF reads back to the same nodes; the BOM lists panels by type code.
  const zome::ZomeModel a = zome::read_model(out), b = zome::read_model(tmp / "out.vef");
  EXPECT_EQ(a.nodes, b.nodes);
  std::ifstream bom(tmp / "out.csv");
  const std::string text((std::istreambuf_iterator<char>(bom)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("panel "), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(tmp / "out.ply"));
}

INSTANTIATE_TEST_SUITE_P(Patches, FreeMode,
                         ::testing::Values("hemisphere.off", "patch-20.off", "nefertiti.off",
                                           "cat_head.obj", "demosthenes.obj", "cube_no_bottom.obj",
                                           "minimal_surface.obj"),
                         [](const auto& test_info) {
                           std::string n = test_info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

/// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double den = 1 / (va + vb + vc);
  return a + ab * (vb * den) + ac * (vc * den);
}

/// Fraction of the area of S whose face centroids have their closest point on Z off the
/// boundary of Z and within `max_gap` of it (by brute force over Z's faces, fanned into
/// triangles): the part of S that Z spans (no bound: holes in Z only).
double covered_fraction(const PolyMesh& s, const zome::ZomeModel& z, double max_gap = 1e300) {
  std::vector<Eigen::Vector3d> w;
  for (const auto& n : z.nodes) {
    const auto p = z.transform.apply(n);
    w.emplace_back(p[0], p[1], p[2]);
  }
  std::map<std::pair<int, int>, int> edge_use;
  for (const auto& f : z.faces)
    for (std::size_t i = 0; i < f.size(); ++i)
      edge_use[{std::min(f[i], f[(i + 1) % f.size()]), std::max(f[i], f[(i + 1) % f.size()])}] += 1;
  double covered = 0, total = 0;
  for (auto f : s.faces()) {
    std::vector<Eigen::Vector3d> c;
    for (auto v : s.fv_range(f)) c.push_back(to_eigen(s.point(v)));
    const Eigen::Vector3d g = (c[0] + c[1] + c[2]) / 3;
    const double area = 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm();
    total += area;
    double best = 1e300;
    Eigen::Vector3d q = g;
    const std::vector<int>* face = nullptr;
    for (const auto& zf : z.faces)
      for (std::size_t k = 1; k + 1 < zf.size(); ++k) {
        const Eigen::Vector3d h = closest_on_triangle(g, w[zf[0]], w[zf[k]], w[zf[k + 1]]);
        if ((h - g).squaredNorm() < best) best = (h - g).squaredNorm(), q = h, face = &zf;
      }
    bool on_boundary = false;
    for (std::size_t i = 0; i < face->size(); ++i) {
      const int a = (*face)[i], b = (*face)[(i + 1) % face->size()];
      if (edge_use[{std::min(a, b), std::max(a, b)}] != 1) continue;
      const Eigen::Vector3d e = w[b] - w[a];
      const double t = std::clamp((q - w[a]).dot(e) / e.squaredNorm(), 0.0, 1.0);
      on_boundary = on_boundary || (w[a] + t * e - q).norm() < 1e-9 * (1 + w[a].norm());
    }
    if (!on_boundary && best <= max_gap * max_gap) covered += area;
  }
  return covered / total;
}

class CurvedPatch : public ::testing::TestWithParam<std::string> {};

TEST_P(CurvedPatch, CompleteWithoutHoles) {
  // Strongly curved patches at a coarse scale: deadlocks are repaired (Section 10.2) and the
  // front reaches the boundary everywhere, without open places.
  const auto in = patch(GetParam());
  if (in.empty()) GTEST_SKIP() << "../shared/data/patches/" << GetParam() << " not found";
  TempDir tmp;
  const auto out = tmp / "out.zome.json";
  const auto r = run_panel(in, tmp.path(), "--faces 40 --time-limit 600");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = read_json(tmp / "report.json");
  EXPECT_EQ(j["status"], "complete") << j.dump(1);
  EXPECT_EQ(j["result"]["growing"]["open_places"], 0);
  expect_valid_paneling(out);
  const zome::ZomeModel m = zome::read_model(out);  // also checks the panel codes per face
  const PolyMesh s = read_mesh(in);
  EXPECT_GE(covered_fraction(s, m), 0.95);  // no hole in Z
  // The report's figure: S within half the longest strut (0.5 b2) of Z's interior.
  const double b2 = zome::kPhi * zome::kPhi * m.transform.scale;
  EXPECT_NEAR(j["result"]["covered_area_fraction"].get<double>(), covered_fraction(s, m, 0.5 * b2), 0.01);
  // The panel code of every face is in the .zome.json; its counts are the report's.
  const auto file = read_json(out);
  ASSERT_EQ(file["face_panel_types"].size(), m.faces.size());
  std::map<std::string, int> counts;
  for (const auto& code : file["face_panel_types"]) {
    ASSERT_TRUE(code.is_string());
    counts[code.get<std::string>()] += 1;
  }
  EXPECT_EQ(counts, j["panels_by_type"].get<decltype(counts)>());
}

INSTANTIATE_TEST_SUITE_P(Patches, CurvedPatch,
                         ::testing::Values("three_peaks.off", "patch-01.off", "hand_open.obj", "lion-head.off",
                                           "mannequin-devil.off"),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(ZomePanelRepair, TabuRingsBreakRepeatedDeadlocks) {
  // patch-01 at 150 panels deadlocks repeatedly in the same places (Section 10.2, "Repairing
  // Deadlocks"). A repeated repair that forbids another ring of panels around the segment
  // before it deletes more (the default, --repair-tabu 2) completes with fewer repairs than
  // widening the radius at every repair (--repair-tabu 0), which re-fills into the same dead
  // end. The growing is deterministic without a time limit.
  const auto in = patch("patch-01.off");
  if (in.empty()) GTEST_SKIP() << "../shared/data/patches/patch-01.off not found";
  TempDir tmp;
  auto run = [&](const std::string& option) {
    const auto r = run_panel(in, tmp.path(), "--faces 150 --threads 1 " + option);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    if (option.empty()) expect_valid_paneling(tmp / "out.zome.json");
    return read_json(tmp / "report.json");
  };
  const auto tabu = run("");
  const auto widen = run("--repair-tabu 0");
  EXPECT_EQ(tabu["options"]["repair_tabu"], 2);
  EXPECT_EQ(tabu["status"], "complete");
  EXPECT_EQ(tabu["result"]["growing"]["open_places"], 0);
  const int fixes_widen = widen["result"]["growing"]["fixes"];
  ASSERT_GT(fixes_widen, 2) << "patch-01 at 150 no longer deadlocks repeatedly";
  EXPECT_LT(tabu["result"]["growing"]["fixes"].get<int>(), fixes_widen);
}

TEST(ZomePanelStatus, FrontClosedOverTheFingersIsNotComplete) {
  // Fillings can close the front across a part of S narrower than a panel (palm to back of a
  // hand): Z then ends on the boundary of S everywhere with the fingers never reached. The
  // status says so (low_coverage, not complete), by the coverage the test recomputes itself.
  const auto in = patch("hand_open.obj");
  if (in.empty()) GTEST_SKIP() << "../shared/data/patches/hand_open.obj not found";
  TempDir tmp;
  const auto out = tmp / "out.zome.json";
  const auto r = run_panel(in, tmp.path(), "--faces 400 --max-repairs-per-place 2 --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_valid_paneling(out);
  const auto j = read_json(tmp / "report.json");
  const zome::ZomeModel m = zome::read_model(out);
  const PolyMesh s = read_mesh(in);
  const double b2 = zome::kPhi * zome::kPhi * m.transform.scale;
  const double covered = covered_fraction(s, m, 0.5 * b2);
  ASSERT_LT(covered, 0.9) << "hand_open at 400 with 2 repairs per place no longer closes over the fingers";
  EXPECT_NEAR(j["result"]["covered_area_fraction"].get<double>(), covered, 0.01);
  EXPECT_GT(j["result"]["growing"]["fixes"].get<int>(), 0);
  EXPECT_EQ(j["status"], "low_coverage") << j["result"].dump(1);
  EXPECT_EQ(j["result"]["complete"], false);
}

struct SymmetryCase {
  std::string patch, plane, extra;
  int type;
  int faces = 40;
};
void PrintTo(const SymmetryCase& c, std::ostream* os) { *os << c.patch << " type " << c.type; }

class SymmetryMode : public ::testing::TestWithParam<SymmetryCase> {};

TEST_P(SymmetryMode, ExactlyMirrorSymmetric) {
  // Figure 10.12: planes of type 1, 2, 3 on the hemisphere patch (symmetric about x = 0) and
  // on masks: nefertiti (about x = 0.07), suzanne's face (about x = 1.2535, cut open at the
  // back, eye sockets filled) and lion-head (about x = 0).
  const SymmetryCase& c = GetParam();
  const auto in = patch(c.patch);
  if (in.empty()) GTEST_SKIP() << "../shared/data/patches/" << c.patch << " not found";
  TempDir tmp;
  const auto out = tmp / "sym.zome.json";
  const auto rep = tmp / "report.json";
  const auto r = run_cli("zome panel '" + in.string() + "' -o '" + out.string() +
                         "' --faces " + std::to_string(c.faces) + " --mode symmetry --plane " + c.plane + " --plane-type " +
                         std::to_string(c.type) + " " + c.extra + " --time-limit 120 --quiet --report '" +
                         rep.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = read_json(rep);
  EXPECT_EQ(j["status"], "complete") << j.dump(1);
  EXPECT_EQ(j["result"]["growing"]["open_places"], 0);
  EXPECT_TRUE(j["verification"]["mirror_symmetric"].get<bool>());
  EXPECT_EQ(j["mode_table_10_1"], "A/S" + std::to_string(c.type));
  expect_valid_paneling(out);  // includes `facet zome check` (ball clearance across Sigma)
  // Independently of the command: the written model is its own mirror image, and it has no
  // strut through a ball or crossing another one.
  const zome::ZomeModel m = zome::read_model(out);
  zome::GVec normal{};
  for (const auto& pl : zome::zome_system().planes())
    if (pl.type == c.type) {
      normal = pl.normal;
      break;
    }
  EXPECT_TRUE(zome_panel::is_mirror_symmetric(m, normal));
  EXPECT_TRUE(zome::find_collisions(m).collisions.empty());
  EXPECT_GE(j["result"]["table_10_1"]["faces"].get<int>(), 15);
  EXPECT_GE(j["result"]["covered_area_fraction"].get<double>(), 0.95);
}

std::vector<SymmetryCase> symmetry_cases() {
  std::vector<SymmetryCase> out;
  const std::string suzanne_face = "--cut-plane 0,0,0.3,0,0,1 --component largest --fill-holes";
  for (int t = 1; t <= 3; ++t) {
    out.push_back({"hemisphere.off", "0,0,0,1,0,0", "", t});
    out.push_back({"nefertiti.off", "0.07,0,0,1,0,0", "", t});
    out.push_back({"suzanne.obj", "1.2535,0,0,1,0,0", suzanne_face, t});
  }
  // lion-head at this scale: the half once grew onto its own struts in Sigma and closed onto
  // the plane (glued to a closed or non-manifold surface); now each strut in Sigma keeps one
  // panel of the half and the struts in Sigma on the front stay one run.
  out.push_back({"lion-head.off", "0,0,0,1,0,0", "", 1, 30});
  return out;
}

INSTANTIATE_TEST_SUITE_P(PlaneTypes, SymmetryMode, ::testing::ValuesIn(symmetry_cases()),
                         [](const auto& tp) {
                           std::string n = tp.param.patch.substr(0, tp.param.patch.find('.'));
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n + "_type" + std::to_string(tp.param.type) + "_faces" +
                                  std::to_string(tp.param.faces);
                         });

struct PreparedCase {
  std::string patch, options, field;
  int expected;
};
void PrintTo(const PreparedCase& c, std::ostream* os) { *os << c.patch << " " << c.options; }

class PreparedInput : public ::testing::TestWithParam<PreparedCase> {};

TEST_P(PreparedInput, CompleteValidDiskPaneling) {
  // Inputs that are almost disks (Section 10.5): suzanne (head and two eyes; the head a sphere
  // with two eye sockets) as its face, cut open behind the eyes with the sockets filled;
  // falconstatue_open (its boundary touches itself in one vertex) as its largest part.
  const PreparedCase& c = GetParam();
  const auto in = patch(c.patch);
  if (in.empty()) GTEST_SKIP() << "../shared/data/patches/" << c.patch << " not found";
  TempDir tmp;
  const auto out = tmp / "out.zome.json";
  const auto rep = tmp / "report.json";
  const std::string base = "zome panel '" + in.string() + "' -o '" + out.string() + "' --faces 40 --quiet";
  const auto refused = run_cli(base);
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--component largest"), std::string::npos) << refused.output;
  const auto r = run_cli(base + " " + c.options + " --time-limit 300 --report '" + rep.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = read_json(rep);
  EXPECT_EQ(j["status"], "complete") << j.dump(1);
  EXPECT_EQ(j["result"]["growing"]["open_places"], 0);
  EXPECT_EQ(j["preparation"][c.field].get<int>(), c.expected) << j["preparation"].dump();
  expect_valid_paneling(out);
  const zome::ZomeModel m = zome::read_model(out);
  EXPECT_GE(int(m.faces.size()), 15);
  // Covered against the prepared patch is the report's; against the whole input it is less
  // only by the parts that were removed.
  EXPECT_GE(j["result"]["covered_area_fraction"].get<double>(), 0.95);
}

INSTANTIATE_TEST_SUITE_P(
    Patches, PreparedInput,
    ::testing::Values(PreparedCase{"suzanne.obj", "--cut-plane 0,0,0.3,0,0,1 --component largest --fill-holes",
                                   "filled_holes", 2},
                      PreparedCase{"falconstatue_open.obj", "--component largest", "split_vertices", 1}),
    [](const auto& tp) { return tp.param.patch.substr(0, tp.param.patch.find('.')); });

TEST(ZomePanelInput, AnnulusIsRefusedWithTheHint) {
  // suzanne's head alone is a sphere with two eye sockets: two boundary loops.
  const auto in = patch("suzanne.obj");
  if (in.empty()) GTEST_SKIP() << "../shared/data/patches/suzanne.obj not found";
  TempDir tmp;
  const auto r = run_cli("zome panel '" + in.string() + "' -o '" + (tmp / "x.zome.json").string() +
                         "' --faces 40 --component largest");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("2 boundary loops"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--cut-seams"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(tmp / "x.zome.json"));
}

TEST(ZomePanelInput, ClosedMeshIsRefusedWithTheHint) {
  const auto dir = data_dir();
  if (dir.empty() || !std::filesystem::exists(dir / "closed" / "eight.off"))
    GTEST_SKIP() << "../shared/data/closed/eight.off not found";
  TempDir tmp;
  const auto out = tmp / "x.zome.json";
  const auto r = run_cli("zome panel '" + (dir / "closed" / "eight.off").string() + "' -o '" +
                         out.string() + "' --faces 50");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cut it open"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ZomePanelInput, MissingScaleIsBadUsage) {
  const auto in = patch("hemisphere.off");
  if (in.empty()) GTEST_SKIP() << "../shared/data/patches/hemisphere.off not found";
  TempDir tmp;
  const auto r = run_cli("zome panel '" + in.string() + "' -o '" + (tmp / "x.zome.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
}  // namespace facet::test
