// .zome.json carries the panel of P of each face (codes of PanelType and PanelShape, null
// outside P); the reader checks them against the faces' struts and still reads files without
// them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "facet/core/errors.h"
#include "facet/zome/io.h"
#include "facet/zome/model.h"
#include "cube_model.h"

using namespace facet::zome;

namespace {

using test::P;

/// The unit cube of b0 struts (six b0 squares) plus one skew quad 0-1-3-7, which is not planar.
ZomeModel cube_with_skew_face() {
  ZomeModel m = test::unit_cube();
  m.faces.push_back({0, 1, 3, 7});
  return m;
}

/// The code of the quad type made of four b0 struts, looked up by its strut symbols.
std::string b0_square_code() {
  for (const PanelType& t : zome_system().panel_types())
    if (t.sides == 4 && t.edges == std::vector<std::string>{"b0", "b0", "b0", "b0"}) return t.code;
  return {};
}

}  // namespace

TEST(ZomeJsonPanelCodes, WrittenPerFaceNullOutsideP) {
  const std::string square = b0_square_code();
  ASSERT_FALSE(square.empty());
  const auto j = nlohmann::json::parse(format_zome_json(cube_with_skew_face()));
  ASSERT_TRUE(j.contains("face_panel_types"));
  ASSERT_TRUE(j.contains("face_panel_shapes"));
  const auto& types = j["face_panel_types"];
  const auto& shapes = j["face_panel_shapes"];
  ASSERT_EQ(types.size(), 7u);
  ASSERT_EQ(shapes.size(), 7u);
  for (int f = 0; f < 6; ++f) {
    EXPECT_EQ(types[f], square) << f;
    // A shape code is its type's code, plus a letter when the type has several shapes.
    EXPECT_EQ(shapes[f].get<std::string>().rfind(square, 0), 0u) << f;
  }
  EXPECT_TRUE(types[6].is_null());
  EXPECT_TRUE(shapes[6].is_null());
}

TEST(ZomeJsonPanelCodes, ReadBackAndCheckedAgainstTheStruts) {
  const ZomeModel m = cube_with_skew_face();
  const std::string text = format_zome_json(m);
  EXPECT_TRUE(parse_zome_json(text) == m);
  // A wrong code (the skew face claimed to be a square) is refused.
  auto j = nlohmann::json::parse(text);
  j["face_panel_types"][6] = b0_square_code();
  try {
    parse_zome_json(j.dump(), "t.zome.json");
    ADD_FAILURE() << "a wrong panel code was accepted";
  } catch (const facet::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("face 6"), std::string::npos) << e.what();
  }
  // One code per face.
  j = nlohmann::json::parse(text);
  j["face_panel_shapes"].erase(0);
  EXPECT_THROW(parse_zome_json(j.dump()), facet::InputError);
  // Files written before the codes existed still read.
  j = nlohmann::json::parse(text);
  j.erase("face_panel_types");
  j.erase("face_panel_shapes");
  EXPECT_TRUE(parse_zome_json(j.dump()) == m);
}

TEST(ZomeJsonPanelCodes, NoFacesNoCodes) {
  ZomeModel m = cube_with_skew_face();
  m.faces.clear();
  const auto j = nlohmann::json::parse(format_zome_json(m));
  EXPECT_FALSE(j.contains("face_panel_types"));
  EXPECT_TRUE(parse_zome_json(format_zome_json(m)) == m);
}
