// Zome model files: .zome.json (ours, exact), vZome VEF and Simple Mesh JSON (exact golden
// coordinates at vZome's scale), and the export-only OBJ and bill of materials.
#include "facet/zome/io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <sstream>

#include "facet/core/errors.h"
#include "facet/core/io.h"

namespace facet::zome {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw InputError(name + ": " + what);
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": read error");
  return s.str();
}

std::string fmt17(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// vZome scale

ZNumber from_vzome(const Golden& raw, bool* ok) {
  // ours = raw / (2 phi^3) = raw * phi^-3 / 2, phi^-3 = 2 phi - 3
  const Golden z = (raw * Golden(2, -3)).halved();
  ZNumber out;
  *ok = ZNumber::from_golden(z, &out);
  return out;
}

Golden to_vzome(const ZNumber& z) {
  // raw = 2 phi^3 * (a phi + b)/2 = (2 phi + 1)(a phi + b)
  return z.to_golden() * Golden(4, 2);
}

// ---------------------------------------------------------------------------------------------
// Formats

ModelFormat model_format_from_path(const std::filesystem::path& path) {
  const std::string n = lower(path.filename().string());
  auto ends = [&](const std::string& suffix) {
    return n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends(".zome.json")) return ModelFormat::ZomeJson;
  if (ends(".mesh.json")) return ModelFormat::MeshJson;
  if (ends(".vef")) return ModelFormat::Vef;
  if (ends(".obj")) return ModelFormat::Obj;
  if (ends(".csv")) return ModelFormat::BomCsv;
  if (ends(".ply")) return ModelFormat::PanelPly;
  if (ends(".off")) return ModelFormat::PanelOff;
  throw InputError(path.string() + ": unknown Zome model extension (use .zome.json, .vef, "
                                   ".mesh.json, .obj, .csv, .ply, .off)");
}

bool model_format_readable(ModelFormat f) {
  return f == ModelFormat::ZomeJson || f == ModelFormat::Vef || f == ModelFormat::MeshJson;
}

// ---------------------------------------------------------------------------------------------
// .zome.json

std::string format_zome_json(const ZomeModel& m) {
  // One node / strut / face per line: compact, diffable, still plain JSON.
  const ZomeSystem& sys = zome_system();
  auto list = [](const std::vector<std::string>& items) {
    std::string out = "[";
    for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ",\n  " : "\n  ") + items[i];
    return out + (items.empty() ? "]" : "\n ]");
  };
  json head;
  head["format"] = "facet.zome";
  head["version"] = 1;
  head["units"] = "b0 = 1 (short blue strut); node coordinates are the 6 integers [a0..a5] of "
                  "Eq. 8.2: x = (a0*phi + a1)/2, y = (a2*phi + a3)/2, z = (a4*phi + a5)/2";
  head["transform"] = {{"scale", m.transform.scale},
                       {"rotation", m.transform.rotation},
                       {"translation", m.transform.translation}};
  std::vector<std::string> nodes, struts, faces;
  for (const ZVec& p : m.nodes) nodes.push_back(json(p.integers()).dump());
  for (const ZomeStrut& s : m.struts) {
    json o;
    o["nodes"] = {s.a, s.b};
    o["slots"] = {s.slot_a, s.slot_b};
    if (s.vector >= 0) {
      const ZomeVector& z = sys.vector(s.vector);
      o["colour"] = colour_name(z.colour);
      o["length"] = z.length;
      o["part"] = z.part_code;
    } else {
      o["colour"] = nullptr;
      o["length"] = nullptr;
      o["part"] = nullptr;
    }
    struts.push_back(o.dump());
  }
  for (const auto& f : m.faces) faces.push_back(json(f).dump());
  // The panel of P of each face (PanelType and PanelShape codes, null outside P).
  json types = json::array(), shapes = json::array();
  for (const auto& [type, shape] : face_panels(m)) {
    types.push_back(type >= 0 ? json(sys.panel_types()[type].code) : json(nullptr));
    shapes.push_back(shape >= 0 ? json(sys.panel_shapes()[shape].code) : json(nullptr));
  }
  std::string out = "{";
  for (auto it = head.begin(); it != head.end(); ++it)
    out += "\n \"" + it.key() + "\": " + it.value().dump() + ",";
  out += "\n \"nodes\": " + list(nodes) + ",";
  out += "\n \"struts\": " + list(struts) + ",";
  out += "\n \"faces\": " + list(faces);
  if (!m.faces.empty())
    out += ",\n \"face_panel_types\": " + types.dump() + ",\n \"face_panel_shapes\": " + shapes.dump();
  return out + "\n}\n";
}

ZomeModel parse_zome_json(const std::string& text, const std::string& name) {
  json j;
  try {
    j = json::parse(text);
  } catch (const std::exception& e) {
    fail(name, std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object() || j.value("format", "") != "facet.zome")
    fail(name, "not a facet Zome model (missing \"format\": \"facet.zome\")");
  if (j.value("version", 0) != 1) fail(name, "unsupported version (this facet reads version 1)");
  ZomeModel m;
  try {
    if (j.contains("transform")) {
      const json& t = j["transform"];
      m.transform.scale = t.at("scale").get<double>();
      m.transform.rotation = t.at("rotation").get<std::array<double, 9>>();
      m.transform.translation = t.at("translation").get<std::array<double, 3>>();
      if (!(m.transform.scale > 0) || !std::isfinite(m.transform.scale))
        fail(name, "transform.scale must be a positive number");
    }
    const json& nodes = j.at("nodes");
    if (!nodes.is_array()) fail(name, "\"nodes\" must be an array");
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const json& n = nodes[i];
      if (!n.is_array() || n.size() != 6)
        fail(name, "node " + std::to_string(i) + ": expected 6 integers [a0..a5]");
      std::array<std::int64_t, 6> a{};
      for (int k = 0; k < 6; ++k) {
        if (!n[k].is_number_integer())
          fail(name, "node " + std::to_string(i) + ": coordinate " + std::to_string(k) +
                         " is not an integer");
        a[k] = n[k].get<std::int64_t>();
      }
      try {
        m.nodes.push_back(ZVec::from_integers(a));
      } catch (const OverflowError&) {
        fail(name, "node " + std::to_string(i) + ": coordinate out of range (|a| > 2^62)");
      }
    }
    const int nn = int(m.nodes.size());
    const json& struts = j.at("struts");
    if (!struts.is_array()) fail(name, "\"struts\" must be an array");
    for (std::size_t i = 0; i < struts.size(); ++i) {
      const json& s = struts[i];
      const std::string where = "strut " + std::to_string(i);
      if (!s.is_object() || !s.contains("nodes") || !s["nodes"].is_array() || s["nodes"].size() != 2)
        fail(name, where + ": expected {\"nodes\": [a, b], ...}");
      ZomeStrut st;
      st.a = s["nodes"][0].get<int>();
      st.b = s["nodes"][1].get<int>();
      if (st.a < 0 || st.a >= nn || st.b < 0 || st.b >= nn)
        fail(name, where + ": node index out of range");
      if (s.contains("slots") && s["slots"].is_array() && s["slots"].size() == 2) {
        st.slot_a = s["slots"][0].get<int>();
        st.slot_b = s["slots"][1].get<int>();
      }
      const int v = zome_system().find(m.nodes[st.b] - m.nodes[st.a]);
      if (!s.contains("slots") && v >= 0) {
        st.slot_a = v / 3;
        st.slot_b = ZomeSystem::opposite(v / 3);
      }
      // The stored slots are kept as written; `vector` is recomputed from the positions so
      // that check_model can report disagreements.
      st.vector = v;
      m.struts.push_back(st);
    }
    if (j.contains("faces")) {
      for (std::size_t i = 0; i < j["faces"].size(); ++i) {
        std::vector<int> f = j["faces"][i].get<std::vector<int>>();
        for (int v : f)
          if (v < 0 || v >= nn) fail(name, "face " + std::to_string(i) + ": node index out of range");
        m.faces.push_back(f);
      }
    }
    // Optional panel codes per face: they must name the panel the face's struts make.
    const auto panels = face_panels(m);
    for (const char* key : {"face_panel_types", "face_panel_shapes"}) {
      if (!j.contains(key)) continue;
      const json& codes = j[key];
      if (!codes.is_array() || codes.size() != m.faces.size())
        fail(name, std::string("\"") + key + "\" must list one code per face");
      const bool shape = std::string(key) == "face_panel_shapes";
      for (std::size_t i = 0; i < codes.size(); ++i) {
        const int id = shape ? panels[i].second : panels[i].first;
        const std::string want = id < 0 ? "null"
                                 : shape ? zome_system().panel_shapes()[id].code
                                         : zome_system().panel_types()[id].code;
        const std::string got = codes[i].is_null() ? "null" : codes[i].get<std::string>();
        if (got != want)
          fail(name, "face " + std::to_string(i) + ": " + key + " says " + got + ", its struts make " + want);
      }
    }
  } catch (const json::exception& e) {
    fail(name, std::string("malformed model (") + e.what() + ")");
  }
  return m;
}

// ---------------------------------------------------------------------------------------------
// VEF

namespace {

struct Tokens {
  std::vector<std::pair<std::string, int>> list;  // token, line
  std::size_t pos = 0;
  std::string name;
  explicit Tokens(const std::string& text, std::string n) : name(std::move(n)) {
    int line = 1;
    std::string cur;
    for (char c : text) {
      if (std::isspace(static_cast<unsigned char>(c))) {
        if (!cur.empty()) list.emplace_back(cur, line), cur.clear();
        if (c == '\n') ++line;
      } else {
        cur += c;
      }
    }
    if (!cur.empty()) list.emplace_back(cur, line);
  }
  bool more() const { return pos < list.size(); }
  int line() const { return pos < list.size() ? list[pos].second : (list.empty() ? 1 : list.back().second); }
  const std::string& next(const char* what) {
    if (!more()) fail(name, std::string("unexpected end of file, expected ") + what);
    return list[pos++].first;
  }
  const std::string& peek() const { return list[pos].first; }
  [[noreturn]] void error(const std::string& what) const {
    fail(name, what + " (line " + std::to_string(line()) + ")");
  }
};

std::int64_t parse_int(Tokens& t, const std::string& s, const char* what) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(s, &used);
  } catch (const std::exception&) {
    t.error(std::string(what) + " \"" + s + "\" is not an integer");
  }
  if (used != s.size()) t.error(std::string(what) + " \"" + s + "\" is not an integer");
  return v;
}

/// "(a,b)" = a*phi + b, or "n", or "n/d" (d a power of two).
Golden parse_golden(Tokens& t, const std::string& s) {
  auto rational = [&](const std::string& x) {
    const auto slash = x.find('/');
    if (slash == std::string::npos) return Golden(parse_int(t, x, "number"));
    const std::int64_t num = parse_int(t, x.substr(0, slash), "numerator");
    std::int64_t den = parse_int(t, x.substr(slash + 1), "denominator");
    int k = 0;
    while (den > 1 && den % 2 == 0) den /= 2, ++k;
    if (den != 1) t.error("denominator in \"" + x + "\" is not a power of two (not a Zome coordinate)");
    return Golden(0, num, k);
  };
  try {
    if (!s.empty() && s.front() == '(') {
      if (s.back() != ')') t.error("malformed number \"" + s + "\"");
      const std::string inner = s.substr(1, s.size() - 2);
      std::vector<std::string> parts;
      std::string cur;
      for (char c : inner) {
        if (c == ',') parts.push_back(cur), cur.clear();
        else cur += c;
      }
      parts.push_back(cur);
      if (parts.size() == 1) return rational(parts[0]);
      if (parts.size() != 2) t.error("\"" + s + "\" has more than two factors (golden field has two)");
      // vZome writes (phis, ones): the last factor is the rational part.
      return rational(parts[0]) * Golden::phi() + rational(parts[1]);
    }
    return rational(s);
  } catch (const OverflowError&) {
    t.error("number \"" + s + "\" is out of range");
  }
}

std::string vzome_token(const ZNumber& z) {
  const Golden g = to_vzome(z);  // always integral
  return "(" + std::to_string(g.phi_coefficient()) + "," + std::to_string(g.integer_coefficient()) + ")";
}

}  // namespace

ZomeModel parse_vef(const std::string& text, const std::string& name) {
  Tokens t(text, name);
  if (!t.more()) fail(name, "empty file");
  int version = 0;
  std::string tok = t.next("header");
  if (tok == "vZome") {
    if (t.next("\"VEF\"") != "VEF") t.error("expected \"VEF\" after \"vZome\"");
    version = int(parse_int(t, t.next("version"), "VEF version"));
    tok = t.next("vertex count");
  }
  if (version > 0 && version < 4)
    t.error("VEF version " + std::to_string(version) + " (before W-first coordinates) is not supported");
  if (tok == "field") {
    const std::string f = t.next("field name");
    if (f != "golden" && f != "rational")
      t.error("field \"" + f + "\" is not supported (Zome models use \"golden\")");
    tok = t.next("vertex count");
  }
  if (tok == "actual") tok = t.next("vertex count");
  Golden scale(1);
  if (tok == "scale") {
    const std::string s = t.next("scale");
    if (s == "vector") t.error("per-coordinate scale vectors are not supported");
    scale = parse_golden(t, s);
    tok = t.next("vertex count");
  }
  const std::int64_t nv = parse_int(t, tok, "vertex count");
  if (nv < 0 || std::size_t(nv) > t.list.size()) t.error("implausible vertex count " + tok);
  ZomeModel m;
  for (std::int64_t i = 0; i < nv; ++i) {
    Golden c[4];
    for (int k = 0; k < 4; ++k) c[k] = parse_golden(t, t.next("vertex coordinate")) * scale;
    if (!c[0].is_zero())
      t.error("vertex " + std::to_string(i) + " has W = " + c[0].to_string() +
              " (4D models are not supported)");
    ZNumber z[3];
    for (int k = 0; k < 3; ++k) {
      bool ok = false;
      z[k] = from_vzome(c[k + 1], &ok);
      if (!ok) t.error("vertex " + std::to_string(i) + " is not a Zome lattice point");
    }
    m.nodes.emplace_back(z[0], z[1], z[2]);
  }
  const int n = int(m.nodes.size());
  auto index = [&](const char* what) {
    const std::int64_t v = parse_int(t, t.next(what), what);
    if (v < 0 || v >= n) t.error(std::string(what) + " " + std::to_string(v) + " out of range");
    return int(v);
  };
  if (t.more()) {
    const std::int64_t ne = parse_int(t, t.next("edge count"), "edge count");
    if (ne < 0 || std::size_t(ne) > t.list.size()) t.error("implausible edge count");
    for (std::int64_t i = 0; i < ne; ++i) {
      const int a = index("edge vertex");
      const int b = index("edge vertex");
      ZomeStrut s;
      s.a = a;
      s.b = b;
      m.struts.push_back(s);
    }
  }
  if (t.more()) {
    const std::int64_t nf = parse_int(t, t.next("face count"), "face count");
    if (nf < 0 || std::size_t(nf) > t.list.size()) t.error("implausible face count");
    for (std::int64_t i = 0; i < nf; ++i) {
      const std::int64_t k = parse_int(t, t.next("face order"), "face order");
      if (k < 3 || std::size_t(k) > t.list.size()) t.error("face with " + std::to_string(k) + " vertices");
      std::vector<int> f;
      for (std::int64_t j = 0; j < k; ++j) f.push_back(index("face vertex"));
      m.faces.push_back(f);
    }
  }
  if (t.more()) {
    const std::int64_t nb = parse_int(t, t.next("ball count"), "ball count");
    if (nb < 0 || std::size_t(nb) > t.list.size()) t.error("implausible ball count");
    for (std::int64_t i = 0; i < nb; ++i) (void)index("ball vertex");
  }
  if (t.more()) t.error("unexpected data after the ball list: \"" + t.peek() + "\"");
  resolve_struts(m);
  return m;
}

std::string format_vef(const ZomeModel& m) {
  std::ostringstream s;
  s << "vZome VEF 6 field golden\n\n" << m.nodes.size() << "\n";
  for (const ZVec& p : m.nodes)
    s << "(0,0) " << vzome_token(p[0]) << " " << vzome_token(p[1]) << " " << vzome_token(p[2]) << "\n";
  s << "\n\n" << m.struts.size() << "\n";
  for (const ZomeStrut& st : m.struts) s << st.a << " " << st.b << "\n";
  s << "\n\n" << m.faces.size() << "\n";
  for (const auto& f : m.faces) {
    s << f.size();
    for (int v : f) s << " " << v;
    s << "\n";
  }
  s << "\n\n" << m.nodes.size() << "\n";
  for (std::size_t i = 0; i < m.nodes.size(); ++i) s << i << ((i % 10 == 9) ? "\n" : " ");
  s << "\n";
  return s.str();
}

// ---------------------------------------------------------------------------------------------
// vZome Simple Mesh JSON: {"field": "golden", "vertices": [[[ones, phis, divisor] x3]...],
// "edges": [[i, j]...], "faces": [[i, j, k...]...]} at vZome's raw scale.

std::string format_mesh_json(const ZomeModel& m) {
  json j;
  j["field"] = "golden";
  json vs = json::array();
  for (const ZVec& p : m.nodes) {
    json v = json::array();
    for (int k = 0; k < 3; ++k) {
      const Golden g = to_vzome(p[k]);
      v.push_back({g.integer_coefficient(), g.phi_coefficient(), 1});
    }
    vs.push_back(v);
  }
  j["vertices"] = vs;
  json es = json::array();
  for (const ZomeStrut& s : m.struts) es.push_back({s.a, s.b});
  j["edges"] = es;
  j["faces"] = m.faces;
  return j.dump(1) + "\n";
}

ZomeModel parse_mesh_json(const std::string& text, const std::string& name) {
  json j;
  try {
    j = json::parse(text);
  } catch (const std::exception& e) {
    fail(name, std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object() || !j.contains("vertices") || !j.contains("edges") || !j.contains("faces"))
    fail(name, "not a vZome Simple Mesh JSON (needs \"vertices\", \"edges\", \"faces\")");
  if (j.contains("field") && j["field"] != "golden")
    fail(name, "field " + j["field"].dump() + " is not supported (Zome models use \"golden\")");
  ZomeModel m;
  try {
    for (std::size_t i = 0; i < j["vertices"].size(); ++i) {
      const json& v = j["vertices"][i];
      if (!v.is_array() || v.size() != 3) fail(name, "vertex " + std::to_string(i) + ": expected 3 coordinates");
      ZNumber z[3];
      for (int k = 0; k < 3; ++k) {
        const json& c = v[k];
        if (!c.is_array() || c.size() != 3)
          fail(name, "vertex " + std::to_string(i) + ": expected [ones, phis, divisor]");
        const std::int64_t ones = c[0].get<std::int64_t>(), phis = c[1].get<std::int64_t>();
        std::int64_t den = c[2].get<std::int64_t>();
        int e = 0;
        while (den > 1 && den % 2 == 0) den /= 2, ++e;
        if (den != 1) fail(name, "vertex " + std::to_string(i) + ": divisor is not a power of two");
        bool ok = false;
        z[k] = from_vzome(Golden(phis, ones, e), &ok);
        if (!ok) fail(name, "vertex " + std::to_string(i) + " is not a Zome lattice point");
      }
      m.nodes.emplace_back(z[0], z[1], z[2]);
    }
    const int n = int(m.nodes.size());
    for (std::size_t i = 0; i < j["edges"].size(); ++i) {
      const auto e = j["edges"][i].get<std::vector<int>>();
      if (e.size() != 2 || e[0] < 0 || e[0] >= n || e[1] < 0 || e[1] >= n)
        fail(name, "edge " + std::to_string(i) + ": expected two valid vertex indices");
      ZomeStrut s;
      s.a = e[0];
      s.b = e[1];
      m.struts.push_back(s);
    }
    for (std::size_t i = 0; i < j["faces"].size(); ++i) {
      const auto f = j["faces"][i].get<std::vector<int>>();
      for (int v : f)
        if (v < 0 || v >= n) fail(name, "face " + std::to_string(i) + ": vertex index out of range");
      m.faces.push_back(f);
    }
  } catch (const json::exception& e) {
    fail(name, std::string("malformed mesh (") + e.what() + ")");
  } catch (const OverflowError&) {
    fail(name, "coordinate out of range");
  }
  resolve_struts(m);
  return m;
}

// ---------------------------------------------------------------------------------------------
// OBJ (+ MTL) and bill of materials

std::string format_mtl() {
  return "# facet Zome materials\n"
         "newmtl zome_blue\nKd 0.0 0.35 0.8\n\n"
         "newmtl zome_yellow\nKd 1.0 0.8 0.0\n\n"
         "newmtl zome_red\nKd 0.8 0.05 0.05\n\n"
         "newmtl zome_other\nKd 0.3 0.3 0.3\n\n"
         "newmtl zome_panel\nKd 0.85 0.85 0.85\n";
}

std::string format_obj(const ZomeModel& m, const std::string& mtl_name) {
  const ZomeSystem& sys = zome_system();
  std::ostringstream s;
  s << "# facet Zome model: " << m.nodes.size() << " nodes, " << m.struts.size() << " struts, "
    << m.faces.size() << " faces (world coordinates)\n";
  if (!mtl_name.empty()) s << "mtllib " << mtl_name << "\n";
  for (const ZVec& p : m.nodes) {
    const auto w = m.transform.apply(p);
    s << "v " << fmt17(w[0]) << " " << fmt17(w[1]) << " " << fmt17(w[2]) << "\n";
  }
  for (int c = -1; c < 3; ++c) {
    bool header = false;
    for (const ZomeStrut& st : m.struts) {
      const int colour = st.vector >= 0 ? int(sys.vector(st.vector).colour) : -1;
      if (colour != c) continue;
      if (!header) {
        s << "g struts_" << (c < 0 ? "other" : colour_name(Colour(c))) << "\nusemtl zome_"
          << (c < 0 ? "other" : colour_name(Colour(c))) << "\n";
        header = true;
      }
      s << "l " << st.a + 1 << " " << st.b + 1 << "\n";
    }
  }
  if (!m.faces.empty()) {
    s << "g panels\nusemtl zome_panel\n";
    for (const auto& f : m.faces) {
      s << "f";
      for (int v : f) s << " " << v + 1;
      s << "\n";
    }
  }
  return s.str();
}

std::string format_bom_csv(const ZomeModel& m) {
  const ZomeSystem& sys = zome_system();
  std::ostringstream s;
  s << "section,step,part_code,description,quantity,node_a,slot_a,node_b,slot_b\n";
  s << "bom,," << kBallPartCode << ",node (ball)," << m.nodes.size() << ",,,,\n";
  std::map<int, int> by_vector_part;  // colour*3+length -> count
  int other = 0;
  for (const ZomeStrut& st : m.struts) {
    if (st.vector < 0) {
      ++other;
      continue;
    }
    const ZomeVector& z = sys.vector(st.vector);
    by_vector_part[int(z.colour) * 3 + z.length] += 1;
  }
  for (auto [k, n] : by_vector_part)
    s << "bom,," << part_code(Colour(k / 3), k % 3) << "," << part_name(Colour(k / 3), k % 3)
      << " strut," << n << ",,,,\n";
  if (other) s << "bom,,NONE,not a Zome strut (cannot be built)," << other << ",,,,\n";
  // Panels by congruence class.
  std::map<std::string, int> panels;
  int nonpanel = 0;
  std::vector<std::string> face_code(m.faces.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& F = m.faces[f];
    std::vector<int> edges;
    for (std::size_t i = 0; i < F.size(); ++i)
      edges.push_back(sys.find(m.nodes[F[(i + 1) % F.size()]] - m.nodes[F[i]]));
    int shape = -1;
    if (sys.panel_type_of(edges, &shape) >= 0) {
      face_code[f] = sys.panel_shapes()[shape].code;
      panels[face_code[f]] += 1;
    } else {
      face_code[f] = "CUSTOM";
      ++nonpanel;
    }
  }
  for (auto& [code, n] : panels) {
    const auto shapes = sys.panel_shapes();
    std::string edges;
    for (const PanelShape& sh : shapes)
      if (sh.code == code) {
        for (const auto& e : sh.edges) edges += (edges.empty() ? "" : "-") + e;
        if (!sh.diagonals.empty()) {
          char buf[64];
          std::snprintf(buf, sizeof buf, " (diagonals %.4f and %.4f b0)", sh.diagonals[0], sh.diagonals[1]);
          edges += buf;
        }
        break;
      }
    s << "bom,," << code << ",panel " << edges << "," << n << ",,,,\n";
  }
  if (nonpanel) s << "bom,,CUSTOM,face not in the panel set P (non-planar or non-convex)," << nonpanel << ",,,,\n";
  // Build order: start at the lowest node (world z) and add struts in order of the height of the
  // node they reach, so the model grows upward from one ball.
  if (!m.nodes.empty()) {
    const int n = int(m.nodes.size());
    std::vector<std::vector<int>> inc(n);
    for (int i = 0; i < int(m.struts.size()); ++i) {
      inc[m.struts[i].a].push_back(i);
      inc[m.struts[i].b].push_back(i);
    }
    std::vector<double> height(n);
    for (int i = 0; i < n; ++i) height[i] = m.transform.apply(m.nodes[i])[2];
    std::vector<char> placed(n, 0), used(m.struts.size(), 0);
    int step = 0;
    for (int root = 0; root < n; ++root) {
      // next component: its lowest unplaced node
      int start = -1;
      for (int i = 0; i < n; ++i)
        if (!placed[i] && (start < 0 || height[i] < height[start])) start = i;
      if (start < 0) break;
      placed[start] = 1;
      s << "step," << ++step << "," << kBallPartCode << ",place a ball,1,," << ",," << start << ",\n";
      using Item = std::pair<double, int>;  // (height of far node, strut)
      std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
      auto push = [&](int v) {
        for (int e : inc[v])
          if (!used[e]) {
            const int w = m.struts[e].a == v ? m.struts[e].b : m.struts[e].a;
            q.push({std::max(height[v], height[w]), e});
          }
      };
      push(start);
      while (!q.empty()) {
        const int e = q.top().second;
        q.pop();
        if (used[e]) continue;
        used[e] = 1;
        const ZomeStrut& st = m.struts[e];
        const bool from_a = placed[st.a];
        const int u = from_a ? st.a : st.b, w = from_a ? st.b : st.a;
        const int su = from_a ? st.slot_a : st.slot_b, sw = from_a ? st.slot_b : st.slot_a;
        const std::string code = st.vector >= 0 ? sys.vector(st.vector).part_code : "NONE";
        const std::string what = placed[w] ? "close the strut between two balls"
                                           : "insert the strut and a new ball at its end";
        s << "step," << ++step << "," << code << "," << what << ",1," << u << "," << su << "," << w
          << "," << sw << "\n";
        if (!placed[w]) {
          placed[w] = 1;
          push(w);
        }
      }
    }
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      s << "step," << ++step << "," << face_code[f] << ",attach panel to face " << f << ",1";
      const auto& F = m.faces[f];
      s << "," << F[0] << ",," << F[F.size() > 2 ? 2 : 0] << ",\n";
    }
  }
  return s.str();
}

std::vector<std::pair<int, int>> face_panels(const ZomeModel& m) {
  const ZomeSystem& sys = zome_system();
  std::vector<std::pair<int, int>> out;
  for (const auto& F : m.faces) {
    std::vector<int> edges;
    for (std::size_t i = 0; i < F.size(); ++i)
      edges.push_back(sys.find(m.nodes[F[(i + 1) % F.size()]] - m.nodes[F[i]]));
    int shape = -1;
    const int type = sys.panel_type_of(edges, &shape);
    out.emplace_back(type, type >= 0 ? shape : -1);
  }
  return out;
}

std::string format_panels_off(const ZomeModel& m) {
  const auto panels = face_panels(m);
  std::ostringstream s;
  s << "OFF\n# facet Zome panels: the last number of a face is its panel type (PanelType index + 1,"
       " 0 = not in P)\n"
    << m.nodes.size() << " " << m.faces.size() << " 0\n";
  for (const ZVec& p : m.nodes) {
    const auto w = m.transform.apply(p);
    s << fmt17(w[0]) << " " << fmt17(w[1]) << " " << fmt17(w[2]) << "\n";
  }
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    s << m.faces[f].size();
    for (int v : m.faces[f]) s << " " << v;
    s << " " << panels[f].first + 1 << "\n";
  }
  return s.str();
}

namespace {

void write_panels_ply(const std::filesystem::path& path, const ZomeModel& m) {
  PolygonSoup soup;
  for (const ZVec& p : m.nodes) {
    const auto w = m.transform.apply(p);
    soup.points.emplace_back(w[0], w[1], w[2]);
  }
  soup.faces = m.faces;
  WriteOptions o;
  MeshAttributes::Scalars type{"panel_type", {}}, shape{"panel_shape", {}};
  for (const auto& [t, sh] : face_panels(m)) {
    type.values.push_back(t + 1);
    shape.values.push_back(sh + 1);
  }
  o.attributes.face_scalars = {type, shape};
  write_polygon_soup(path, soup, o);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Files

ZomeModel read_model(const std::filesystem::path& path) {
  const ModelFormat f = model_format_from_path(path);
  if (!model_format_readable(f))
    throw InputError(path.string() + ": this format is export-only (read .zome.json, .vef or .mesh.json)");
  const std::string text = read_text(path);
  const std::string name = path.string();
  switch (f) {
    case ModelFormat::ZomeJson: return parse_zome_json(text, name);
    case ModelFormat::Vef: return parse_vef(text, name);
    case ModelFormat::MeshJson: return parse_mesh_json(text, name);
    default: break;
  }
  throw InputError(name + ": unsupported format");
}

std::vector<std::filesystem::path> write_model(const std::filesystem::path& path, const ZomeModel& m) {
  const ModelFormat f = model_format_from_path(path);
  std::vector<std::filesystem::path> extra;
  std::string text;
  switch (f) {
    case ModelFormat::ZomeJson: text = format_zome_json(m); break;
    case ModelFormat::Vef: text = format_vef(m); break;
    case ModelFormat::MeshJson: text = format_mesh_json(m); break;
    case ModelFormat::BomCsv: text = format_bom_csv(m); break;
    case ModelFormat::PanelOff:
      if (m.faces.empty()) throw InputError(path.string() + ": the model has no faces (try --faces)");
      text = format_panels_off(m);
      break;
    case ModelFormat::PanelPly:
      if (m.faces.empty()) throw InputError(path.string() + ": the model has no faces (try --faces)");
      write_panels_ply(path, m);
      return extra;
    case ModelFormat::Obj: {
      std::filesystem::path mtl = path;
      mtl.replace_extension(".mtl");
      text = format_obj(m, mtl.filename().string());
      write_file_atomically(mtl, [&](std::ostream& out) { out << format_mtl(); });
      extra.push_back(mtl);
      break;
    }
  }
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
  return extra;
}

}  // namespace facet::zome
