// src/view: the scene's encoding, mesh layers, report figures and series, the page's HTML, the
// small readers for the files written beside meshes, and Zome layers.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <set>

#include "../../src/view/src/readers.h"
#include "../../src/view/src/zome_layers.h"
#include "facet/core/generators.h"
#include "facet/core/io.h"
#include "facet/core/metrics.h"
#include "facet/view/page.h"
#include "facet/zome/system.h"
#include "test_support.h"

using namespace facet;
using namespace facet::view;
using facet::generate::icosphere;
using facet::generate::twisted_quad_grid;

namespace {

std::vector<unsigned char> unbase64(const std::string& s) {
  const std::string a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<unsigned char> out;
  unsigned buf = 0;
  int bits = 0;
  for (char c : s) {
    if (c == '=') break;
    buf = (buf << 6) | static_cast<unsigned>(a.find(c));
    bits += 6;
    if (bits >= 8) { bits -= 8; out.push_back(static_cast<unsigned char>((buf >> bits) & 255)); }
  }
  return out;
}

/// LEB128 varints of zigzag deltas back to the index list (the page's decoding, written again).
std::vector<long> undelta(const std::vector<unsigned char>& bytes) {
  std::vector<long> out;
  long previous = 0, z = 0;
  int shift = 0;
  for (unsigned char b : bytes) {
    z |= long(b & 127) << shift;
    shift += 7;
    if (b & 128) continue;
    previous += (z & 1) ? -((z + 1) / 2) : z / 2;
    out.push_back(previous);
    z = 0;
    shift = 0;
  }
  return out;
}

}  // namespace

TEST(ViewBase64, Rfc4648Vectors) {
  EXPECT_EQ(base64("", 0), "");
  EXPECT_EQ(base64("f", 1), "Zg==");
  EXPECT_EQ(base64("fo", 2), "Zm8=");
  EXPECT_EQ(base64("foo", 3), "Zm9v");
  EXPECT_EQ(base64("foobar", 6), "Zm9vYmFy");
  std::vector<unsigned char> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<unsigned char>(i);
  EXPECT_EQ(unbase64(base64(all.data(), all.size())), all);
}

TEST(ViewMeshLayer, TrianglesCoverEveryFaceAndPlanarityIsTheMetric) {
  const PolyMesh mesh = twisted_quad_grid(6, 0.6);
  const Layer l = mesh_layer(mesh, "grid", "output");
  EXPECT_EQ(l.face_count, static_cast<int>(mesh.n_faces()));
  EXPECT_EQ(l.triangles.size(), 2 * mesh.n_faces());  // a quad: two triangles
  ASSERT_EQ(l.triangle_face.size(), l.triangles.size());
  std::vector<int> per_face(mesh.n_faces(), 0);
  for (int f : l.triangle_face) ++per_face.at(f);
  for (int n : per_face) EXPECT_EQ(n, 2);
  ASSERT_EQ(l.fields.size(), 1u);
  EXPECT_EQ(l.fields[0].scale, "log");
  EXPECT_EQ(l.fields[0].values, face_polygon_planarity(mesh));
  const Layer tri = mesh_layer(icosphere(1), "ico", "input");
  EXPECT_TRUE(tri.fields.empty());  // triangles are planar: no planarity field
  EXPECT_EQ(tri.triangles.size(), 80u);
}

TEST(ViewScene, JsonArraysDecodeToTheLayer) {
  Scene s;
  s.layers.push_back(mesh_layer(twisted_quad_grid(3, 0.5), "g", "output"));
  const json j = s.to_json();
  const auto& l = j["layers"][0];
  const auto pos = unbase64(l["positions"].get<std::string>());
  ASSERT_EQ(pos.size(), 4 * 3 * s.layers[0].positions.size());
  float x0;
  std::memcpy(&x0, pos.data(), 4);
  EXPECT_FLOAT_EQ(x0, static_cast<float>(s.layers[0].positions[0][0]));
  const auto counts = unbase64(l["face_triangles"].get<std::string>());  // quads: 2 each
  EXPECT_EQ(counts, std::vector<unsigned char>(9, 2));
  EXPECT_FALSE(l.contains("triangle_face"));
  EXPECT_EQ(l["face_count"], 9);
  EXPECT_EQ(l["fields"][0]["range"], json(kPlanarityRange));
}

TEST(ViewReport, FiguresSkipOptionsAndSeriesFindArrays) {
  const json report = {
      {"command", "x"},        {"status", "ok"},
      {"options", {{"w", 1}}}, {"quality", {{"after", {{"max", 1e-12}}}}},
      {"history", {1.0, 0.5, 0.25, 0.125}},
      {"rounds", {{{"covered", 3}, {"n", "a"}}, {{"covered", 5}, {"n", "b"}}}},
      {"bbox", {0, 1, 2}}};
  const auto figures = report_figures(report, 100);
  bool has_quality = false, has_option = false;
  for (const auto& f : figures) {
    has_quality |= f.section == "quality" && f.key == "after.max" && f.value == 1e-12;
    has_option |= f.section == "options";
  }
  EXPECT_TRUE(has_quality);
  EXPECT_FALSE(has_option);
  EXPECT_EQ(report_figures(report, 1).size(), 1u);
  const auto series = report_series(report);
  ASSERT_EQ(series.size(), 2u);  // bbox (3 numbers) is no series
  EXPECT_EQ(series[0].name, "history");
  EXPECT_EQ(series[0].y, (std::vector<double>{1.0, 0.5, 0.25, 0.125}));
  EXPECT_EQ(series[1].name, "rounds.covered");
  EXPECT_EQ(series[1].y, (std::vector<double>{3, 5}));
}

TEST(ViewPage, OneFileWithTheSceneAndNoEarlyScriptEnd) {
  if (!viewer_available()) GTEST_SKIP() << "facet was built without npm: no viewer script";
  Scene s;
  s.title = "a </script> <b>title</b>";
  s.layers.push_back(mesh_layer(twisted_quad_grid(3, 0.5), "</script><script>alert(1)", "output"));
  const std::string html = page_html(s);
  std::size_t closes = 0;
  for (auto p = html.find("</script"); p != std::string::npos; p = html.find("</script", p + 1)) ++closes;
  EXPECT_EQ(closes, 2u);  // the scene's and the viewer's
  EXPECT_NE(html.find("&lt;b&gt;title"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_NE(html.find("id=\"facet-scene\""), std::string::npos);
  EXPECT_GT(html.size(), 100000u);  // three.js is inside
}

TEST(ViewReaders, PlyFaceScalarsObjGroupsCsv) {
  test::TempDir dir;
  const PolyMesh mesh = twisted_quad_grid(2, 0.5);
  WriteOptions w;
  w.attributes.face_scalars = {{"planarity_after", {0.5, 1.5, 2.5, 3.5}}};
  w.attributes.face_colors = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {1, 1, 1}};
  write_mesh(dir / "m.ply", mesh, w);
  const auto fields = detail::read_ply_face_scalars(dir / "m.ply");
  ASSERT_EQ(fields.size(), 1u);  // the colours are left out
  EXPECT_EQ(fields.at("planarity_after"), (std::vector<double>{0.5, 1.5, 2.5, 3.5}));
  w.binary = true;
  write_mesh(dir / "b.ply", mesh, w);
  EXPECT_TRUE(detail::read_ply_face_scalars(dir / "b.ply").empty());
  {
    std::ofstream obj(dir / "g.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\ng die_4\nf 1 3 2\nf 2 3 1\n";
    std::ofstream csv(dir / "t.csv");
    csv << "a,b\n1,x\n2.5,\"y,z\"\n";
    std::ofstream bad(dir / "bad.csv");
    bad << "a,b\n1\n";
  }
  EXPECT_EQ(detail::read_obj_face_groups(dir / "g.obj"), (std::vector<std::string>{"", "die_4", "die_4"}));
  const auto t = detail::read_csv(dir / "t.csv");
  EXPECT_EQ(detail::csv_numbers(t, "a", dir / "t.csv"), (std::vector<double>{1, 2.5}));
  EXPECT_EQ(t.at("b")[1], "y,z");
  EXPECT_THROW(detail::csv_numbers(t, "b", dir / "t.csv"), InputError);
  EXPECT_THROW(detail::csv_numbers(t, "c", dir / "t.csv"), InputError);
  EXPECT_THROW(detail::read_csv(dir / "bad.csv"), InputError);
}

TEST(ViewZome, StrutColoursAreTheSystemsAndPanelsHaveTypes) {
  // The first triangle of Panels(d = 0, l = 0) as a model: its face is a panel of P.
  const auto& sys = zome::zome_system();
  const auto& loops = sys.panels(0, 0);
  const zome::PanelLoop* tri = nullptr;
  for (const auto& p : loops) if (p.sides == 3) { tri = &p; break; }
  ASSERT_NE(tri, nullptr);
  const auto corners = sys.panel_corners(*tri);
  zome::ZomeModel m;
  for (int k = 0; k < 3; ++k) m.add_node(corners[k]);
  for (int k = 0; k < 3; ++k) m.add_strut(k, (k + 1) % 3);
  m.faces.push_back({0, 1, 2});
  const auto layers = detail::zome_layers(m, "t", "output");
  ASSERT_EQ(layers.size(), 3u);
  const Layer& struts = layers[0];
  ASSERT_EQ(struts.segments.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_GE(m.struts[i].vector, 0);
    EXPECT_EQ(struts.fields[0].values[i], static_cast<int>(sys.vector(m.struts[i].vector).colour));
    EXPECT_EQ(struts.fields[1].values[i], sys.vector(m.struts[i].vector).length);
  }
  EXPECT_EQ(struts.fields[0].categories[0].name, "blue");
  EXPECT_EQ(layers[1].positions.size(), 3u);
  EXPECT_EQ(layers[2].fields[0].values[0], tri->type);  // the type in P the system's table gives
}

TEST(ViewScene, TrianglesAsDeltasEdgesOnceAndTheInputSharesTheOutputsTriangles) {
  const PolyMesh grid = twisted_quad_grid(4, 0.5);
  Scene s;
  s.layers.push_back(mesh_layer(grid, "out", "output"));
  s.layers.push_back(mesh_layer(twisted_quad_grid(4, 0.0), "in", "input"));  // same faces
  s.layers.push_back(mesh_layer(icosphere(1), "ico", "output"));
  const json j = s.to_json();
  const auto& out = j["layers"][0];
  const auto tris = undelta(unbase64(out["triangles"].get<std::string>()));
  ASSERT_EQ(tris.size(), 3 * s.layers[0].triangles.size());
  for (std::size_t t = 0; t < s.layers[0].triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(tris[3 * t + k], s.layers[0].triangles[t][k]);
  // The edges drawn are the mesh's edges, each once (no quad diagonal).
  const auto mask = unbase64(out["edge_mask"].get<std::string>());
  ASSERT_EQ(mask.size(), s.layers[0].triangles.size());
  std::set<std::pair<long, long>> drawn;
  std::size_t bits = 0;
  for (std::size_t t = 0; t < mask.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mask[t] & (1 << k)) {
        const long a = tris[3 * t + k], b = tris[3 * t + (k + 1) % 3];
        drawn.insert({std::min(a, b), std::max(a, b)});
        ++bits;
      }
  EXPECT_EQ(bits, grid.n_edges());
  std::set<std::pair<long, long>> edges;
  for (auto e : grid.edges()) {
    const long a = grid.from_vertex_handle(grid.halfedge_handle(e, 0)).idx();
    const long b = grid.to_vertex_handle(grid.halfedge_handle(e, 0)).idx();
    edges.insert({std::min(a, b), std::max(a, b)});
  }
  EXPECT_EQ(drawn, edges);
  const auto& in = j["layers"][1];
  EXPECT_EQ(in["topology_of"], 0);
  EXPECT_FALSE(in.contains("triangles"));
  EXPECT_EQ(in["face_count"], out["face_count"]);
  EXPECT_FALSE(j["layers"][2].contains("topology_of"));  // other faces: its own triangles
  EXPECT_EQ(undelta(unbase64(j["layers"][2]["triangles"].get<std::string>())).size(), 3u * 80u);
}
