// facet/scene/load_obj.cpp — Wavefront OBJ + MTL, read by facet's own strict parser (below): the
// files come from anywhere, and tinyobjloader's number parsing has undefined behaviour on
// hostile input (signed overflow in exponents, float → int on joint ids; issue 18). Every number
// goes through std::from_chars and must be finite; every index is checked; an error names the
// file and line. Faces are fan-triangulated (exact for the convex polygons exporters write);
// one Mesh per material; vertices are shared where position, normal and UV indices agree.
// MTL → Disney (docs/scene-format.md, "OBJ"): Kd → baseColor (1 when only map_Kd is given, else
// 0.8 by default); the PBR extension (Pr, Pm, Ps, Pc, Pcr, aniso) where present, otherwise
// roughness from the Phong exponent Ns by the Blinn–Phong ↔ Beckmann equivalence
// α² = 2/(Ns + 2); Ke → emission; map_Kd, map_Ke and norm textures.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <string_view>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "facet/bsdf/conversions.h"
#include "facet/error.h"
#include "facet/file.h"
#include "facet/scene/load.h"

namespace facet {

namespace {

// One file's lines, split into whitespace-separated tokens; fail() names the file and line.
struct LineReader {
  const std::string& path;
  std::string_view text;
  size_t pos = 0;
  int64_t line_no = 0;
  std::vector<std::string_view> tokens;

  bool next() {
    while (pos < text.size()) {
      size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      std::string_view line = text.substr(pos, end - pos);
      pos = end + 1;
      ++line_no;
      if (const size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
      tokens.clear();
      size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && is_space(line[i])) ++i;
        size_t j = i;
        while (j < line.size() && !is_space(line[j])) ++j;
        if (j > i) tokens.push_back(line.substr(i, j - i));
        i = j;
      }
      if (!tokens.empty()) return true;
    }
    return false;
  }
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

  [[noreturn]] void fail(const std::string& what) const { throw InputError(fmt::format("{}:{}: {}", path, line_no, what)); }

  // The whole token as a float, or nothing (not a number, out of range, trailing characters).
  static std::optional<float> parse_float(std::string_view t) {
    float v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size()) return std::nullopt;
    return v;
  }
  float number(size_t i) const {
    if (i >= tokens.size()) fail(fmt::format("'{}' needs {} numbers", tokens[0], i));
    const std::optional<float> v = parse_float(tokens[i]);
    if (!v || !std::isfinite(*v)) fail(fmt::format("'{}' is not a finite number", tokens[i]));
    return *v;
  }
  Vec3 vec3(size_t first) const { return {number(first), number(first + 1), number(first + 2)}; }
  // Everything after token `first` (a name or a file name with spaces).
  std::string rest(size_t first) const {
    if (first >= tokens.size()) fail(fmt::format("'{}' needs a name", tokens[0]));
    const char* b = tokens[first].data();
    const char* e = tokens.back().data() + tokens.back().size();
    return std::string(b, size_t(e - b));
  }
};

struct ObjMaterial {
  std::string name;
  std::optional<Vec3> kd, ks, ke;
  std::optional<float> ns, pr, pm, ps, pc, pcr, aniso;
  std::string map_kd, map_ke, norm;
  int64_t line = 0;
  std::string file;  // the MTL file
};

// A texture statement's file: the tokens after its options (-bm 1, -o u v w, -clamp on, ...).
std::string texture_file(const LineReader& r) {
  size_t i = 1;
  while (i < r.tokens.size() && r.tokens[i].size() > 1 && r.tokens[i][0] == '-') {
    const std::string_view opt = r.tokens[i++];
    if (opt == "-blendu" || opt == "-blendv" || opt == "-cc" || opt == "-clamp" || opt == "-imfchan" || opt == "-type" ||
        opt == "-bm" || opt == "-boost" || opt == "-texres") {
      ++i;
    } else if (opt == "-mm") {
      i += 2;
    } else if (opt == "-o" || opt == "-s" || opt == "-t") {  // 1 to 3 numbers
      for (int k = 0; k < 3 && i < r.tokens.size() && LineReader::parse_float(r.tokens[i]); ++k) ++i;
    } else {
      r.fail(fmt::format("unknown texture option '{}'", opt));
    }
  }
  return r.rest(i);
}

void read_mtl(const std::string& path, std::vector<ObjMaterial>& out) {
  const std::string text = read_input_file(path, "MTL file", kMaxTextBytes);
  LineReader r{path, text, 0, 0, {}};
  ObjMaterial* m = nullptr;
  while (r.next()) {
    const std::string_view k = r.tokens[0];
    if (k == "newmtl") {
      out.push_back({});
      m = &out.back();
      m->name = r.rest(1);
      m->line = r.line_no;
      m->file = path;
      continue;
    }
    if (!m) {
      if (k == "Kd" || k == "Ks" || k == "Ke" || k == "Ns" || k.rfind("map_", 0) == 0) r.fail(fmt::format("'{}' before any newmtl", k));
      continue;
    }
    if (k == "Kd") m->kd = r.vec3(1);
    else if (k == "Ks") m->ks = r.vec3(1);
    else if (k == "Ke") m->ke = r.vec3(1);
    else if (k == "Ns") m->ns = r.number(1);
    else if (k == "Pr") m->pr = r.number(1);
    else if (k == "Pm") m->pm = r.number(1);
    else if (k == "Ps") m->ps = r.number(1);
    else if (k == "Pc") m->pc = r.number(1);
    else if (k == "Pcr") m->pcr = r.number(1);
    else if (k == "aniso") m->aniso = r.number(1);
    else if (k == "map_Kd") m->map_kd = texture_file(r);
    else if (k == "map_Ke") m->map_ke = texture_file(r);
    else if (k == "norm") m->norm = texture_file(r);
    // Everything else (Ka, d, Tr, Ni, illum, bump maps, ...) does not map onto the model.
  }
}

}  // namespace

void append_obj(const std::string& path, const Affine& to_world, Scene& scene) {
  const std::string text = read_input_file(path, "OBJ file");
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::vector<Vec3> positions, normals;
  std::vector<Vec2> texcoords;
  std::vector<ObjMaterial> mtls;
  struct Corner {
    int64_t v, t, n;  // 0-based; −1: absent
  };
  struct Face {
    Corner c[3];
    int material;
  };
  std::vector<Face> faces;
  int current = -1;
  std::vector<Corner> corners;
  LineReader r{path, text, 0, 0, {}};
  // A face corner's index: 1-based, or negative relative to the elements read so far.
  const auto index = [&](std::string_view t, size_t count, const char* what) -> int64_t {
    long long i = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), i);
    if (ec != std::errc() || end != t.data() + t.size()) r.fail(fmt::format("{} index '{}' is not an integer", what, t));
    const long long n = static_cast<long long>(count);
    const long long k = i > 0 ? i - 1 : n + i;
    if (i == 0 || k < 0 || k >= n) r.fail(fmt::format("{} index {} is out of range (1..{})", what, i, n));
    return k;
  };
  while (r.next()) {
    const std::string_view k = r.tokens[0];
    if (k == "v") {
      positions.push_back(r.vec3(1));
    } else if (k == "vn") {
      normals.push_back(r.vec3(1));
    } else if (k == "vt") {
      texcoords.push_back({r.number(1), r.tokens.size() > 2 ? r.number(2) : 0.0f});
    } else if (k == "f") {
      if (r.tokens.size() < 4) r.fail("a face needs at least 3 vertices");
      corners.clear();
      for (size_t i = 1; i < r.tokens.size(); ++i) {
        const std::string_view t = r.tokens[i];
        const size_t s1 = t.find('/'), s2 = s1 == std::string_view::npos ? s1 : t.find('/', s1 + 1);
        Corner c{index(t.substr(0, s1), positions.size(), "vertex"), -1, -1};
        if (s1 != std::string_view::npos) {
          const std::string_view vt = t.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
          if (!vt.empty()) c.t = index(vt, texcoords.size(), "texture");
          if (s2 != std::string_view::npos) c.n = index(t.substr(s2 + 1), normals.size(), "normal");
        }
        corners.push_back(c);
      }
      for (size_t i = 1; i + 1 < corners.size(); ++i) faces.push_back({{corners[0], corners[i], corners[i + 1]}, current});
    } else if (k == "usemtl") {
      const std::string name = r.rest(1);
      current = -1;
      for (size_t i = 0; i < mtls.size(); ++i)
        if (mtls[i].name == name) current = int(i);
      if (current < 0) r.fail(fmt::format("usemtl '{}': no such material in the MTL files read so far", name));
    } else if (k == "mtllib") {
      for (size_t i = 1; i < r.tokens.size(); ++i) {
        const std::string file = (dir / std::string(r.tokens[i])).string();
        try {
          read_mtl(file, mtls);
        } catch (const InputError& e) {
          r.fail(fmt::format("mtllib: {}", e.what()));
        }
      }
    }
    // o, g, s, l, p and the rest: nothing facet renders.
  }
  if (faces.empty()) throw InputError(fmt::format("{}: no geometry (no faces)", path));

  const int material_base = int(scene.materials.size());
  std::map<std::string, int> tex_cache;
  const auto texture = [&](const std::string& name, bool srgb, const ObjMaterial& t, const char* statement) {
    if (name.empty()) return -1;
    const std::string full = (dir / name).string();
    const std::string key = full + (srgb ? "#srgb" : "");
    if (const auto it = tex_cache.find(key); it != tex_cache.end()) return it->second;
    try {
      scene.textures.push_back(read_image(full, srgb));
    } catch (const InputError& e) {
      // The OBJ, the MTL and its material, the statement, and what is wrong with the image file.
      throw InputError(fmt::format("{}: {}:{}: material '{}', {}: {}", path, t.file, t.line, t.name, statement, e.what()));
    }
    return tex_cache[key] = int(scene.textures.size()) - 1;
  };
  for (const ObjMaterial& t : mtls) {
    Material m;
    m.spec.name = t.name;
    DisneyMaterial& d = m.spec.material;
    const auto unit = [](float v) { return std::clamp(v, 0.0f, 1.0f); };
    const Vec3 kd = t.kd.value_or(t.map_kd.empty() ? Vec3{0.8f, 0.8f, 0.8f} : Vec3{1, 1, 1});
    d.base_color = {unit(kd.x), unit(kd.y), unit(kd.z)};
    const bool pbr = t.pr || t.pm || t.ps || t.pc;
    if (pbr) {
      d.roughness = unit(t.pr.value_or(0.5f)), d.metallic = unit(t.pm.value_or(0.0f)), d.sheen = unit(t.ps.value_or(0.0f));
      d.clearcoat = unit(t.pc.value_or(0.0f));
      d.clearcoat_gloss = clearcoat_gloss_from_roughness(unit(t.pcr.value_or(0.0f)));
      d.anisotropic = unit(t.aniso.value_or(0.0f));
    } else {
      // Blinn–Phong exponent → Beckmann/GGX α: α² = 2/(Ns + 2); roughness = √α.
      d.roughness = roughness_from_phong(std::max(0.0f, t.ns.value_or(0.0f)));
      const Vec3 ks = t.ks.value_or(Vec3{0, 0, 0});
      const float k_max = std::max({ks.x, ks.y, ks.z});
      d.specular = k_max > 0 ? specular_from_f0(std::min(1.0f, k_max * 0.04f)) : 0.5f;
    }
    const Vec3 ke = t.ke.value_or(Vec3{0, 0, 0});
    m.emission = Rgb(std::max(0.0f, ke.x), std::max(0.0f, ke.y), std::max(0.0f, ke.z));
    m.base_color_texture.index = texture(t.map_kd, true, t, "map_Kd");
    m.emission_texture.index = texture(t.map_ke, true, t, "map_Ke");
    m.normal_texture.index = texture(t.norm, false, t, "norm");
    scene.materials.push_back(std::move(m));
  }
  int default_material = -1;

  // Triangles grouped by material.
  std::map<int, Mesh> by_material;
  std::map<int, std::map<std::tuple<int64_t, int64_t, int64_t>, uint32_t>> vertex_ids;
  for (const Face& f : faces) {
    Mesh& mesh = by_material[f.material];
    auto& ids = vertex_ids[f.material];
    for (const Corner& c : f.c) {
      const auto key = std::make_tuple(c.v, c.n, c.t);
      auto it = ids.find(key);
      if (it == ids.end()) {
        mesh.positions.push_back(positions[size_t(c.v)]);
        mesh.normals.push_back(c.n >= 0 ? normals[size_t(c.n)] : Vec3{0, 0, 0});  // zero: the geometric normal there
        // OBJ's v runs up the image; facet's (glTF's) down.
        mesh.uvs.push_back(c.t >= 0 ? Vec2{texcoords[size_t(c.t)].x, 1.0f - texcoords[size_t(c.t)].y} : Vec2{0, 0});
        if (mesh.positions.size() > size_t(UINT32_MAX)) throw InputError(fmt::format("{}: more than 2^32 vertices", path));
        it = ids.emplace(key, uint32_t(mesh.positions.size() - 1)).first;
      }
      mesh.indices.push_back(it->second);
    }
  }
  for (auto& [mat, mesh] : by_material) {
    if (mesh.indices.empty()) continue;
    mesh.name = std::filesystem::path(path).filename().string();
    bool any_normal = false;
    for (const Vec3& n : mesh.normals) any_normal = any_normal || length_squared(n) > 0;
    if (!any_normal) mesh.normals.clear();
    if (mat >= 0) {
      mesh.material = material_base + mat;
    } else {
      if (default_material < 0) default_material = scene.add_material("obj default", DisneyMaterial{Rgb(0.8f), 0, 0, 0.5f, 0.5f});
      mesh.material = default_material;
    }
    scene.add_mesh(std::move(mesh), to_world);
  }
}

}  // namespace facet
