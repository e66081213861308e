// Zome models: a hand-made valid model passes the check, each kind of defect fails it with a
// clear message; exact round trips through every readable format; exports; the CLI.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "facet/zome/io.h"
#include "facet/zome/model.h"
#include "cube_model.h"
#include "test_support.h"

using namespace facet::zome;

namespace {

using test::P;

/// The unit cube of b0 struts with outward-oriented quad faces: a closed oriented 2-manifold.
ZomeModel cube() {
  ZomeModel m = test::unit_cube();
  m.transform.scale = 0.123456789012345678;
  m.transform.translation = {1.0 / 3, -2.5, 1e-7};
  return m;
}

bool has_issue(const CheckResult& r, const std::string& kind) {
  for (const auto& i : r.issues)
    if (i.kind == kind) return true;
  return false;
}

std::string write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST(ZomeModel, HandMadeCubeIsValid) {
  ZomeModel m = cube();
  const CheckResult r = check_model(m);
  EXPECT_TRUE(r.valid) << (r.issues.empty() ? "" : r.issues[0].message);
  EXPECT_TRUE(r.faces_checked);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.planar_faces, 6);
  EXPECT_EQ(r.convex_faces, 6);
  EXPECT_EQ(r.panel_faces, 6);
  EXPECT_EQ(r.struts_by_part[0][0], 12);
}

TEST(ZomeModel, ModelWithoutFacesIsCheckedWithoutFaceConditions) {
  ZomeModel m = cube();
  m.faces.clear();
  const CheckResult r = check_model(m);
  EXPECT_TRUE(r.valid);
  EXPECT_FALSE(r.faces_checked);
  EXPECT_TRUE(r.to_json().contains("note"));
  CheckOptions o;
  o.recover_faces = true;
  ZomeModel rec = cube();
  rec.faces.clear();
  const CheckResult r2 = check_model(rec, o);
  EXPECT_EQ(r2.recovered_faces, 6);
  EXPECT_TRUE(r2.valid) << (r2.issues.empty() ? "" : r2.issues[0].message);
  EXPECT_TRUE(r2.closed);
}

TEST(ZomeModel, EachDefectFails) {
  {  // a strut that is no Zome vector: the space diagonal (1,1,1) = 2 y0
    ZomeModel m = cube();
    m.add_strut(0, 7);
    const CheckResult r = check_model(m);
    EXPECT_FALSE(r.valid);
    EXPECT_TRUE(has_issue(r, "not_zome_vector"));
  }
  {  // two nodes at the same position
    ZomeModel m = cube();
    m.add_node(P(1, 1, 1));
    const CheckResult r = check_model(m);
    EXPECT_FALSE(r.valid);
    ASSERT_TRUE(has_issue(r, "coincident_nodes"));
    EXPECT_NE(r.issues[0].message.find("nodes 7 and 8"), std::string::npos) << r.issues[0].message;
  }
  {  // a slot used twice: a b1 strut along +x from node 0 (b0 along +x is there already)
    ZomeModel m = cube();
    const int n = m.add_node(ZVec(ZNumber(2, 0), ZNumber(0, 0), ZNumber(0, 0)));
    m.add_strut(0, n);
    const CheckResult r = check_model(m);
    EXPECT_FALSE(r.valid);
    EXPECT_TRUE(has_issue(r, "slot_conflict"));
  }
  {  // a face that is not a loop of struts
    ZomeModel m = cube();
    m.faces[0] = {0, 3, 2, 1};
    const CheckResult r = check_model(m);
    EXPECT_FALSE(r.valid);
    EXPECT_TRUE(has_issue(r, "face_not_strut_loop"));
  }
  {  // inconsistent orientation
    ZomeModel m = cube();
    std::reverse(m.faces[3].begin(), m.faces[3].end());
    const CheckResult r = check_model(m);
    EXPECT_FALSE(r.valid);
    EXPECT_TRUE(has_issue(r, "not_oriented"));
  }
  {  // a pentagon
    ZomeModel m = cube();
    m.faces.push_back({0, 1, 3, 7, 6});
    const CheckResult r = check_model(m);
    EXPECT_FALSE(r.valid);
    EXPECT_TRUE(has_issue(r, "face_degree"));
  }
  {  // an edge shared by three faces
    ZomeModel m = cube();
    m.faces.push_back({0, 2, 6, 4});
    m.faces.push_back({0, 4, 6, 2});
    const CheckResult r = check_model(m);
    EXPECT_FALSE(r.valid);
    EXPECT_TRUE(has_issue(r, "nonmanifold_edge") || has_issue(r, "not_oriented"));
  }
  {  // a transform that is not a similarity
    ZomeModel m = cube();
    m.transform.rotation = {1, 0, 0, 0, 1, 0, 0, 0, -1};
    const CheckResult r = check_model(m);
    EXPECT_FALSE(r.valid);
    EXPECT_TRUE(has_issue(r, "transform_not_rotation"));
  }
  {  // stored slots that disagree with the positions
    ZomeModel m = cube();
    m.struts[0].slot_a = 5;
    const CheckResult r = check_model(m);
    EXPECT_FALSE(r.valid);
    EXPECT_TRUE(has_issue(r, "strut_mismatch"));
  }
  {  // two cubes sharing only a node: not a manifold vertex
    ZomeModel m = cube();
    const int base = int(m.nodes.size());
    for (int i = 1; i < 8; ++i) m.add_node(P(1 + (i & 1), 1 + ((i >> 1) & 1), 1 + ((i >> 2) & 1)));
    auto id = [&](int i) { return i == 0 ? 7 : base + i - 1; };
    const int e[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                          {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    for (auto& s : e) m.add_strut(id(s[0]), id(s[1]));
    const std::vector<std::vector<int>> f = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& F : f) {
      std::vector<int> g;
      for (int v : F) g.push_back(id(v));
      m.faces.push_back(g);
    }
    const CheckResult r = check_model(m);
    EXPECT_FALSE(r.valid);
    EXPECT_TRUE(has_issue(r, "nonmanifold_vertex"));
  }
}

TEST(ZomeModel, ExactRoundTrips) {
  const ZomeModel m = cube();
  // .zome.json keeps everything, including the transform's doubles bit for bit
  const ZomeModel j = parse_zome_json(format_zome_json(m));
  EXPECT_TRUE(j == m);
  // VEF and Simple Mesh JSON keep nodes, struts and faces (no transform in those formats)
  for (const ZomeModel& back : {parse_vef(format_vef(m)), parse_mesh_json(format_mesh_json(m))}) {
    EXPECT_EQ(back.nodes, m.nodes);
    EXPECT_EQ(back.faces, m.faces);
    ASSERT_EQ(back.struts.size(), m.struts.size());
    for (std::size_t i = 0; i < m.struts.size(); ++i) {
      EXPECT_EQ(back.struts[i].a, m.struts[i].a);
      EXPECT_EQ(back.struts[i].vector, m.struts[i].vector);
    }
  }
  // irrational coordinates survive too
  ZomeModel g;
  g.add_node(ZVec());
  for (int v = 0; v < kZomeVectorCount; v += 7) g.add_node(zome_system().vector(v).vector * 3);
  EXPECT_EQ(parse_vef(format_vef(g)).nodes, g.nodes);
  EXPECT_EQ(parse_mesh_json(format_mesh_json(g)).nodes, g.nodes);
  EXPECT_TRUE(parse_zome_json(format_zome_json(g)) == g);
}

TEST(ZomeModel, VZomeScaleOnKnownStruts) {
  // vZome's short blue strut along x is 2 phi^3 = 4 phi + 2 long, written "(4,2)".
  bool ok = false;
  EXPECT_EQ(to_vzome(ZNumber::integer(1)), Golden(4, 2));
  EXPECT_EQ(from_vzome(Golden(4, 2), &ok), ZNumber::integer(1));
  EXPECT_TRUE(ok);
  const std::string vef =
      "vZome VEF 6 field golden\n2\n(0,0) (0,0) (0,0) (0,0)\n(0,0) (4,2) (0,0) (0,0)\n1\n0 1\n0\n2\n0 1\n";
  const ZomeModel m = parse_vef(vef);
  ASSERT_EQ(m.struts.size(), 1u);
  EXPECT_EQ(zome_system().vector(m.struts[0].vector).part_code, "B1");
  // vZome's medium yellow (phi * y0 = phi (1,1,1)/2): raw phi^4 (1,1,1) = (3,2) each
  const ZomeModel y = parse_vef(
      "vZome VEF 6 field golden 2 (0,0) (0,0) (0,0) (0,0) (0,0) (3,2) (3,2) (3,2) 1 0 1");
  ASSERT_EQ(y.struts.size(), 1u);
  ASSERT_GE(y.struts[0].vector, 0);
  EXPECT_EQ(zome_system().vector(y.struts[0].vector).symbol, "y1");
  for (std::int64_t a = -20; a <= 20; a += 3)
    for (std::int64_t b = -20; b <= 20; b += 5) {
      const ZNumber z(a, b);
      EXPECT_EQ(from_vzome(to_vzome(z), &ok), z);
    }
}

TEST(ZomeModel, StrictReaders) {
  EXPECT_THROW(parse_vef("vZome VEF 6 field golden 1 (0,0) (1,0)"), facet::InputError);
  EXPECT_THROW(parse_vef("vZome VEF 6 field golden 1 (1,0) (0,0) (0,0) (0,0)"), facet::InputError);
  EXPECT_THROW(parse_vef("vZome VEF 6 field snubDodec 1 (0,0) (0,0) (0,0) (0,0)"), facet::InputError);
  EXPECT_THROW(parse_vef("vZome VEF 6 field golden 1 (0,0) (0,0) (0,0) (0,0) 1 0 3"), facet::InputError);
  EXPECT_THROW(parse_vef("vZome VEF 6 field golden 1 (0,0) (1/3,0) (0,0) (0,0)"), facet::InputError);
  EXPECT_THROW(parse_zome_json("{}"), facet::InputError);
  EXPECT_THROW(parse_zome_json("{\"format\":\"facet.zome\",\"version\":1,\"nodes\":[[1,2,3]],\"struts\":[]}"),
               facet::InputError);
  EXPECT_THROW(parse_mesh_json("[1,2]"), facet::InputError);
  try {
    parse_vef("vZome VEF 6 field golden\n1\n(0,0) (0,0) (0,0) (x,0)\n", "f.vef");
    FAIL();
  } catch (const facet::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("f.vef"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

TEST(ZomeModel, Exports) {
  const ZomeModel m = cube();
  const std::string obj = format_obj(m, "cube.mtl");
  EXPECT_NE(obj.find("mtllib cube.mtl"), std::string::npos);
  EXPECT_NE(obj.find("usemtl zome_blue"), std::string::npos);
  EXPECT_NE(obj.find("\nl 1 2\n"), std::string::npos);
  EXPECT_NE(obj.find("\nf 1 3 4 2\n"), std::string::npos);
  const std::string csv = format_bom_csv(m);
  EXPECT_NE(csv.find("bom,,BALL,node (ball),8"), std::string::npos) << csv;
  EXPECT_NE(csv.find("bom,,B1,blue short strut,12"), std::string::npos) << csv;
  EXPECT_NE(csv.find("panel b0-b0-b0-b0 (diagonals 1.4142 and 1.4142 b0),6"), std::string::npos) << csv;
  int steps = 0;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) steps += line.rfind("step,", 0) == 0;
  EXPECT_EQ(steps, 1 + 12 + 6);  // first ball, one strut per step, one panel per step
}

TEST(ZomeCli, InfoJsonHasTheCounts) {
  const auto r = facet::test::run_cli("zome info --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = facet::json::parse(r.output);
  for (const char* k : {"slots", "zome_vectors", "planes", "plane_types", "triangles", "quads",
                        "split_vectors", "merge_vectors", "change_directions"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["slots"]["blue"], 30);
  EXPECT_EQ(j["zome_vectors"], 186);
  EXPECT_EQ(j["planes"], 121);
  EXPECT_EQ(j["triangles"], 29);
  EXPECT_EQ(j["quads"], 118);
  EXPECT_EQ(j["split_vectors"], 8472);
  EXPECT_EQ(j["change_directions"], 686184);
}

TEST(ZomeCli, CheckAndConvert) {
  facet::test::TempDir dir;
  const std::string good = write_text(dir / "cube.zome.json", format_zome_json(cube()));
  auto r = facet::test::run_cli("zome check '" + good + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("VALID"), std::string::npos);
  ZomeModel bad = cube();
  bad.add_node(P(0, 0, 0));
  const std::string badp = write_text(dir / "bad.zome.json", format_zome_json(bad));
  r = facet::test::run_cli("zome check '" + badp + "'");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("same position"), std::string::npos) << r.output;
  r = facet::test::run_cli("zome check '" + (dir / "missing.vef").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const char* ext : {".vef", ".mesh.json", ".zome.json", ".obj", ".csv"}) {
    const std::string out = (dir / (std::string("out") + ext)).string();
    const std::string report = (dir / "report.json").string();
    r = facet::test::run_cli("zome convert '" + good + "' -o '" + out + "' --report '" + report + "'");
    ASSERT_EQ(r.exit_code, 0) << ext << ": " << r.output;
    ASSERT_TRUE(std::filesystem::exists(out)) << ext;
    std::ifstream rep(report);
    const auto j = facet::json::parse(rep);
    EXPECT_EQ(j["status"], "ok");
    if (std::string(ext) != ".obj" && std::string(ext) != ".csv") {
      EXPECT_EQ(j["verification"]["exact"], true) << ext;
      const ZomeModel back = read_model(out);
      EXPECT_EQ(back.nodes, cube().nodes);
      EXPECT_EQ(back.faces, cube().faces);
    }
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "out.mtl"));
}
