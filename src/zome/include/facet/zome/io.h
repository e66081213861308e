#pragma once
// Zome model files (see docs/zome.md):
//   .zome.json  facet's exact format (6-integer coordinates, struts with slots, faces, transform;
//               optional "face_panel_types" / "face_panel_shapes": the panel code of each face,
//               null outside P, checked against the face's struts when read)
//   .vef        vZome VEF ("vZome VEF 6 field golden", W X Y Z, coordinates "(a,b)" = a*phi + b)
//   .mesh.json  vZome Simple Mesh JSON (vertices as [ones, phis, divisor] triples)
//   .obj        export only: faces, struts as `l` lines, one material per colour (+ .mtl)
//   .csv        export only: bill of materials with Zometool part codes, then the build order
//   .ply, .off  export only: the faces (panels) in world coordinates with the panel type per face
//               (PLY: face properties panel_type = PanelType index + 1 and panel_shape =
//               PanelShape index + 1, 0 for faces outside P; OFF: the panel type as the face's
//               colour-map index, same numbering)
//
// vZome's scale: a vZome coordinate is 2 phi^3 times ours (b0 = 1): the short blue strut is
// 2 phi^3 long in vZome's units (its blue "unit" is 2, "short" is phi^3 units of raw length).
// The mapping is exact: raw a*phi + b  <->  ours ((2b - a) phi + (2a - 3b)) / 2.
#include <filesystem>
#include <string>

#include "facet/zome/model.h"

namespace facet::zome {

enum class ModelFormat { ZomeJson, Vef, MeshJson, Obj, BomCsv, PanelPly, PanelOff };

/// Format from the file name (".zome.json", ".vef", ".mesh.json", ".obj", ".csv", ".ply",
/// ".off"); throws
/// InputError for anything else.
ModelFormat model_format_from_path(const std::filesystem::path& path);
bool model_format_readable(ModelFormat f);

/// Reads a model (.zome.json, .vef, .mesh.json). Strict: InputError "FILE: what (line N)".
ZomeModel read_model(const std::filesystem::path& path);
/// Writes a model atomically in the format of the extension. Returns extra files written
/// (the .mtl of an .obj).
std::vector<std::filesystem::path> write_model(const std::filesystem::path& path,
                                               const ZomeModel& model);

// Format-level functions (text in, text out), used by the above and by tests.
ZomeModel parse_zome_json(const std::string& text, const std::string& name = "input");
std::string format_zome_json(const ZomeModel& model);
ZomeModel parse_vef(const std::string& text, const std::string& name = "input");
std::string format_vef(const ZomeModel& model);
ZomeModel parse_mesh_json(const std::string& text, const std::string& name = "input");
std::string format_mesh_json(const ZomeModel& model);
std::string format_obj(const ZomeModel& model, const std::string& mtl_name);
std::string format_mtl();
std::string format_bom_csv(const ZomeModel& model);
std::string format_panels_off(const ZomeModel& model);
/// Panel type and shape of each face (PanelType / PanelShape index, -1 outside P).
std::vector<std::pair<int, int>> face_panels(const ZomeModel& model);

/// vZome raw coordinate (a*phi + b) -> Zome coordinate (exact), and back.
ZNumber from_vzome(const Golden& raw, bool* ok);
Golden to_vzome(const ZNumber& z);

}  // namespace facet::zome
