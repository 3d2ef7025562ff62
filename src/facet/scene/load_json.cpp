// facet/scene/load_json.cpp — facet's JSON scene format (docs/scene-format.md). Every key is
// checked: an unknown key, a wrong type or an out-of-range value is an InputError naming the file
// and the JSON pointer of the value ("scene.json: /shapes/2/radius: ...").
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "facet/bsdf/conversions.h"
#include "facet/error.h"
#include "facet/suggest.h"
#include "facet/file.h"
#include "facet/math/numeric.h"
#include "facet/scene/load.h"

namespace facet {

namespace {

using nlohmann::json;

// A JSON value with its file and pointer, for error messages.
struct Node {
  const json& j;
  std::string file, ptr;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}: {}: {}", file, ptr.empty() ? "/" : ptr, what));
  }
  bool has(const char* key) const { return j.contains(key); }
  Node at(const std::string& key) const { return {j.at(key), file, ptr + "/" + key}; }
  Node at(size_t i) const { return {j.at(i), file, ptr + "/" + std::to_string(i)}; }

  void object(std::initializer_list<const char*> keys) const {
    if (!j.is_object()) fail("expected an object");
    for (const auto& [k, v] : j.items()) {
      bool known = false;
      for (const char* key : keys) known = known || k == key;
      if (!known) {
        const std::vector<std::string> names(keys.begin(), keys.end());
        Node{v, file, ptr + "/" + k}.fail(unknown_word("key", k, names));
      }
    }
  }
  float number(float lo = -std::numeric_limits<float>::max(), float hi = std::numeric_limits<float>::max()) const {
    if (!j.is_number()) fail("expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v) || v < double(lo) || v > double(hi)) fail(fmt::format("{} is out of range [{}, {}]", v, lo, hi));
    return float(v);
  }
  int integer(int lo, int hi) const {
    if (!j.is_number_integer()) fail("expected an integer");
    const auto v = j.get<int64_t>();
    if (v < lo || v > hi) fail(fmt::format("{} is out of range [{}, {}]", v, lo, hi));
    return int(v);
  }
  std::string string() const {
    if (!j.is_string()) fail("expected a string");
    return j.get<std::string>();
  }
  bool boolean() const {
    if (!j.is_boolean()) fail("expected true or false");
    return j.get<bool>();
  }
  Vec3 vec3() const {
    if (!j.is_array() || j.size() != 3) fail("expected an array of 3 numbers");
    return {at(0).number(), at(1).number(), at(2).number()};
  }
  // A colour: [r, g, b] or one number for grey; non-negative.
  Rgb color() const {
    if (j.is_number()) return Rgb(number(0));
    if (!j.is_array() || j.size() != 3) fail("expected a number or an array of 3 numbers (linear RGB)");
    return {at(0).number(0), at(1).number(0), at(2).number(0)};
  }
};

json parse_text(const std::string& text, const std::string& path) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    // "[json.exception.parse_error.101] parse error at line L, column C: ..."; number overflow
    // is an out_of_range exception of the same form.
    std::string msg = e.what();
    const size_t close = msg.find("] ");
    throw InputError(fmt::format("{}: {}", path, close == std::string::npos ? msg : msg.substr(close + 2)));
  }
}

Affine parse_transform(const Node& n) {
  n.object({"translate", "rotate", "scale", "matrix"});
  if (n.has("matrix")) {
    if (n.has("translate") || n.has("rotate") || n.has("scale")) n.fail("\"matrix\" excludes translate, rotate and scale");
    const Node m = n.at("matrix");
    if (!m.j.is_array() || (m.j.size() != 12 && m.j.size() != 16)) m.fail("expected 12 or 16 numbers (row-major)");
    Affine a;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) a.m[size_t(r)][size_t(c)] = m.at(size_t(4 * r + c)).number();
    if (!(std::abs(a.determinant()) > 0)) m.fail("the matrix is singular");
    return a;
  }
  Affine a;
  if (n.has("scale")) {
    const Node s = n.at("scale");
    const Vec3 v = s.j.is_number() ? Vec3{s.number(), s.number(), s.number()} : s.vec3();
    if (!(std::abs(v.x * v.y * v.z) > 0)) s.fail("a scale must not be zero");
    a = Affine::scale(v);
  }
  if (n.has("rotate")) {
    const Node r = n.at("rotate");
    if (!r.j.is_array() || r.j.size() != 4) r.fail("expected [axis x, axis y, axis z, degrees]");
    const Vec3 axis{r.at(0).number(), r.at(1).number(), r.at(2).number()};
    if (!(length_squared(axis) > 0)) r.fail("the rotation axis is zero");
    a = Affine::rotate(axis, r.at(3).number() * kPi / 180.0f) * a;
  }
  if (n.has("translate")) a = Affine::translate(n.at("translate").vec3()) * a;
  return a;
}

// Runs f; an InputError from a file it reads is prefixed with this scene file and the key that
// named that file.
template <class F>
auto nested(const Node& at, F f) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}: {}", at.file, at.ptr, e.what()));
  }
}

struct Loader {
  std::string file;
  std::filesystem::path dir;
  Scene& scene;
  std::vector<std::string>* notes;  // what nested files lost, for --info and the render's warning
  std::map<std::string, int> material_ids;
  std::map<std::pair<std::string, bool>, int> texture_ids;  // (path, sRGB) → index
  std::map<std::string, std::pair<size_t, size_t>> mesh_files;  // OBJ path → meshes [begin, end)

  std::string resolve(const std::string& rel) const {
    const std::filesystem::path p(rel);
    return p.is_absolute() ? rel : (dir / p).string();
  }

  int texture(const Node& n, bool srgb) {
    std::string path;
    Wrap wrap = Wrap::repeat;
    bool nearest = false;
    if (n.j.is_string()) {
      path = n.string();
    } else {
      n.object({"file", "wrap", "filter"});
      if (!n.has("file")) n.fail("a texture needs \"file\"");
      path = n.at("file").string();
      if (n.has("wrap")) {
        const std::string w = n.at("wrap").string();
        if (w == "repeat") wrap = Wrap::repeat;
        else if (w == "clamp") wrap = Wrap::clamp_to_edge;
        else if (w == "mirror") wrap = Wrap::mirrored_repeat;
        else n.at("wrap").fail("expected repeat, clamp or mirror");
      }
      if (n.has("filter")) {
        const std::string f = n.at("filter").string();
        if (f != "bilinear" && f != "nearest") n.at("filter").fail("expected bilinear or nearest");
        nearest = f == "nearest";
      }
    }
    const std::string full = resolve(path);
    const auto key = std::make_pair(full + (nearest ? "#n" : "") + std::to_string(int(wrap)), srgb);
    if (const auto it = texture_ids.find(key); it != texture_ids.end()) return it->second;
    Texture t = nested(n.j.is_string() ? n : n.at("file"), [&] { return read_image(full, srgb); });
    t.wrap_s = t.wrap_t = wrap;
    t.nearest = nearest;
    scene.textures.push_back(std::move(t));
    const int id = int(scene.textures.size()) - 1;
    texture_ids[key] = id;
    return id;
  }

  void material(const std::string& name, const Node& n) {
    if (!n.j.is_object()) n.fail("a material must be an object");
    Material m;
    bool trilinear = false;
    std::shared_ptr<const RglBrdf> rgl;  // a "measured" RGL .bsdf file (set on m.spec below)
    std::optional<Rgb> attenuation_colour;
    std::string brdf_path;
    FileBrdf::Params brdf_params;
    float attenuation_distance = 0;
    json disney = json::object();
    if (n.j.contains("model") && n.j["model"] == "openpbr")
      for (const char* k : {"baseColorTexture", "metallicRoughnessTexture", "normalTexture", "emissionTexture", "measured", "brdf",
                            "attenuationColor", "attenuationDistance"})
        if (n.has(k)) n.at(k).fail("an openpbr material takes constant parameters (no textures, measured data or volume) in this version");
    for (const auto& [k, v] : n.j.items()) {
      const Node c{v, file, n.ptr + "/" + k};
      if (k == "model" && v.is_string() && v.get<std::string>() == "lambert") m.lambert = true;
      else if (k == "emission") m.emission = c.color();
      else if (k == "emissionStrength") m.emission = m.emission * c.number(0);
      else if (k == "baseColorTexture") m.base_color_texture.index = texture(c, true);
      else if (k == "metallicRoughnessTexture") m.metallic_roughness_texture.index = texture(c, false);
      else if (k == "normalTexture") m.normal_texture.index = texture(c, false);
      else if (k == "normalScale") m.normal_scale = c.number(-10, 10);
      else if (k == "emissionTexture") m.emission_texture.index = texture(c, true);
      else if (k == "attenuationColor") attenuation_colour = c.color();
      else if (k == "attenuationDistance") attenuation_distance = c.number(1e-6f, 1e30f);
      else if (k == "castsCaustics") m.casts_caustics = c.boolean();
      else if (k == "receivesCaustics") m.receives_caustics = c.boolean();
      else if (k == "measured") {
        const std::string path = resolve(c.string());
        if (is_rgl_path(path)) rgl = nested(c, [&] { return std::make_shared<const RglBrdf>(RglBrdf::load(path)); });
        else m.measured = nested(c, [&] { return std::make_shared<const MerlBrdf>(MerlBrdf::load(path)); });
      } else if (k == "brdf") {
        brdf_path = resolve(c.string());
      } else if (k == "params") {
        if (!v.is_object()) c.fail("expected an object of the .brdf file's parameters");
        for (const auto& [pk, pv] : v.items()) {
          const Node pn{pv, file, c.ptr + "/" + pk};
          if (pv.is_boolean()) brdf_params.emplace_back(pk, pv.get<bool>() ? "1" : "0");
          else if (pv.is_number()) brdf_params.emplace_back(pk, fmt::format("{}", pn.number()));
          else if (pv.is_array()) {
            const Rgb col = pn.color();
            brdf_params.emplace_back(pk, fmt::format("{},{},{}", col.r, col.g, col.b));
          } else pn.fail("expected a number, a boolean or an [r, g, b] colour");
        }
      } else if (k == "lookup") {
        const std::string l = c.string();
        if (l != "nearest" && l != "trilinear") c.fail("expected nearest or trilinear");
        trilinear = l == "trilinear";
      }
      else disney[k] = v;
    }
    if (n.has("emissionStrength") && !n.has("emission")) n.fail("\"emissionStrength\" needs \"emission\"");
    if (attenuation_colour.has_value() != n.has("attenuationDistance"))
      n.fail("\"attenuationColor\" and \"attenuationDistance\" go together");
    if (attenuation_colour) m.absorption = absorption_from_attenuation(*attenuation_colour, attenuation_distance);
    if (n.has("lookup") && !n.has("measured")) n.fail("\"lookup\" needs \"measured\"");
    if (n.has("params") && !n.has("brdf")) n.fail("\"params\" needs \"brdf\"");
    if (n.has("brdf") && n.has("measured")) n.fail("\"brdf\" and \"measured\" are two BRDFs: give one");
    if (m.measured && trilinear) {
      auto copy = std::make_shared<MerlBrdf>(*m.measured);
      copy->set_lookup(MerlLookup::trilinear);
      copy->build_sampler();
      m.measured = copy;
    }
    if (m.lambert)
      for (const auto& [k, v] : disney.items())
        if (k != "model" && k != "name" && k != "baseColor")
          n.at(k).fail("a lambert material takes baseColor (and the scene's keys: textures, emission), not the Disney model's parameters");
    static const std::vector<std::string> kSceneKeys = {"emission", "emissionStrength", "baseColorTexture", "metallicRoughnessTexture", "normalTexture",
                                                        "normalScale", "emissionTexture", "attenuationColor", "attenuationDistance", "measured",
                                                        "lookup", "brdf", "params", "castsCaustics", "receivesCaustics"};
    m.spec = parse_material_json(disney, fmt::format("{}: {}", file, n.ptr), {}, kSceneKeys);
    if (m.spec.openpbr) {
      if (m.spec.openpbr->material().emission_luminance > 0)
        n.at("emission_luminance").fail("an openpbr material's emission_luminance (cd/m²) has no radiometric scale in facet yet: give the scene's \"emission\" key");
    }
    if (rgl) {
      if (trilinear) n.at("lookup").fail("lookup applies to a MERL .binary table, not an RGL .bsdf file");
      m.spec.rgl = rgl;
    }
    if (!brdf_path.empty()) {
      const Node c = n.at("brdf");
      m.spec.brdf_file = nested(c, [&] { return FileBrdf::load(brdf_path, brdf_params); });
      // The render table is isotropic (MERL's layout): an anisotropic file is refused, not blurred.
      if (!m.spec.brdf_file->isotropic())
        c.fail(fmt::format("{} is anisotropic (f changes by {:.2g} of itself under a rotation about the normal); the renderer's "
                           "table of a .brdf file is isotropic", brdf_path, m.spec.brdf_file->anisotropy()));
      m.spec.brdf_file->table();  // now: the render's threads then only read it
    }
    m.spec.name = name;
    scene.materials.push_back(std::move(m));
    material_ids[name] = int(scene.materials.size()) - 1;
  }

  int material_ref(const Node& n) {
    const std::string name = n.string();
    const auto it = material_ids.find(name);
    if (it == material_ids.end()) n.fail(fmt::format("no material named \"{}\"", name));
    return it->second;
  }

  void shape(const Node& n) {
    if (!n.j.is_object() || !n.has("type")) n.fail("a shape needs a \"type\"");
    const std::string type = n.at("type").string();
    if (type == "sphere") {
      n.object({"type", "center", "radius", "material"});
      Sphere s;
      s.center = n.has("center") ? n.at("center").vec3() : Vec3{};
      s.radius = n.has("radius") ? n.at("radius").number(1e-6f, 1e7f) : 1.0f;
      s.material = n.has("material") ? material_ref(n.at("material")) : default_material();
      scene.spheres.push_back(s);
    } else if (type == "rectangle") {
      // A parallelogram centre ± u ± v, facing u × v.
      n.object({"type", "center", "u", "v", "material", "transform"});
      const Vec3 c = n.has("center") ? n.at("center").vec3() : Vec3{};
      const Vec3 u = n.has("u") ? n.at("u").vec3() : Vec3{1, 0, 0}, v = n.has("v") ? n.at("v").vec3() : Vec3{0, 0, -1};
      if (!(length_squared(cross(u, v)) > 0)) n.fail("\"u\" and \"v\" must span a plane");
      Mesh m;
      m.name = n.ptr;
      m.positions = {c - u - v, c + u - v, c + u + v, c - u + v};
      m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
      const Vec3 nn = normalize(cross(u, v));
      m.normals = {nn, nn, nn, nn};
      m.indices = {0, 1, 2, 0, 2, 3};
      m.material = n.has("material") ? material_ref(n.at("material")) : default_material();
      scene.add_mesh(std::move(m), n.has("transform") ? parse_transform(n.at("transform")) : Affine::identity());
    } else if (type == "mesh") {
      n.object({"type", "positions", "indices", "normals", "uvs", "material", "transform"});
      Mesh m;
      m.name = n.ptr;
      if (!n.has("positions") || !n.has("indices")) n.fail("a mesh needs \"positions\" and \"indices\"");
      const Node p = n.at("positions");
      if (!p.j.is_array()) p.fail("expected an array of [x, y, z]");
      for (size_t i = 0; i < p.j.size(); ++i) m.positions.push_back(p.at(i).vec3());
      const Node ix = n.at("indices");
      if (!ix.j.is_array() || ix.j.size() % 3 != 0) ix.fail("expected an array of vertex indices, three per triangle");
      for (size_t i = 0; i < ix.j.size(); ++i) m.indices.push_back(uint32_t(ix.at(i).integer(0, int(m.positions.size()) - 1)));
      if (n.has("normals")) {
        const Node nn = n.at("normals");
        if (!nn.j.is_array() || nn.j.size() != m.positions.size()) nn.fail("expected one [x, y, z] per position");
        for (size_t i = 0; i < nn.j.size(); ++i) m.normals.push_back(nn.at(i).vec3());
      }
      if (n.has("uvs")) {
        const Node uv = n.at("uvs");
        if (!uv.j.is_array() || uv.j.size() != m.positions.size()) uv.fail("expected one [u, v] per position");
        for (size_t i = 0; i < uv.j.size(); ++i) {
          const Node e = uv.at(i);
          if (!e.j.is_array() || e.j.size() != 2) e.fail("expected [u, v]");
          m.uvs.push_back({e.at(0).number(), e.at(1).number()});
        }
      }
      m.material = n.has("material") ? material_ref(n.at("material")) : default_material();
      scene.add_mesh(std::move(m), n.has("transform") ? parse_transform(n.at("transform")) : Affine::identity());
    } else if (type == "obj" || type == "gltf") {
      n.object({"type", "file", "transform", "material"});
      if (!n.has("file")) n.fail("needs \"file\"");
      const std::string path = resolve(n.at("file").string());
      const Affine t = n.has("transform") ? parse_transform(n.at("transform")) : Affine::identity();
      if (type == "gltf") {
        if (n.has("material")) n.at("material").fail("a glTF file brings its own materials");
        std::vector<std::string> lost;
        nested(n.at("file"), [&] { return append_gltf(path, t, scene, false, &lost); });
        // "approximated: materials[2] ...": the kind first, then the file it is in.
        for (const std::string& l : lost) {
          const size_t colon = l.find(": ");
          notes->push_back(colon == std::string::npos ? fmt::format("{}: {}", printable(path, 200), l)
                                                      : fmt::format("{}: {}: {}", l.substr(0, colon), printable(path, 200), l.substr(colon + 2)));
        }
        return;
      }
      // The same OBJ (with the same material override) twice is one set of meshes with more
      // instances: instancing.
      const int override_id = n.has("material") ? material_ref(n.at("material")) : -1;
      const std::string key = path + "#" + std::to_string(override_id);
      if (const auto it = mesh_files.find(key); it != mesh_files.end()) {
        for (size_t k = it->second.first; k < it->second.second; ++k) scene.instances.push_back({int(k), t});
        return;
      }
      const size_t begin = scene.meshes.size(), inst0 = scene.instances.size();
      nested(n.at("file"), [&] { append_obj(path, Affine::identity(), scene); });
      mesh_files[key] = {begin, scene.meshes.size()};
      for (size_t k = inst0; k < scene.instances.size(); ++k) scene.instances[k].to_world = t;
      if (override_id >= 0)
        for (size_t k = begin; k < scene.meshes.size(); ++k) scene.meshes[k].material = override_id;
    } else {
      n.at("type").fail(fmt::format("unknown shape type \"{}\" (sphere, rectangle, mesh, obj, gltf)", type));
    }
  }

  int default_id = -1;
  int default_material() {
    if (default_id < 0) default_id = scene.add_material("default", DisneyMaterial{});
    return default_id;
  }

  void light(const Node& n) {
    if (!n.j.is_object() || !n.has("type")) n.fail("a light needs a \"type\"");
    const std::string type = n.at("type").string();
    Light l;
    if (type == "point") {
      n.object({"type", "position", "intensity"});
      l.kind = Light::Kind::point;
      l.position = n.has("position") ? n.at("position").vec3() : Vec3{};
      l.intensity = n.has("intensity") ? n.at("intensity").color() : Rgb(1.0f);
    } else if (type == "spot") {
      n.object({"type", "position", "direction", "intensity", "innerAngle", "outerAngle"});
      l.kind = Light::Kind::spot;
      l.position = n.has("position") ? n.at("position").vec3() : Vec3{};
      l.direction = n.has("direction") ? n.at("direction").vec3() : Vec3{0, -1, 0};
      l.intensity = n.has("intensity") ? n.at("intensity").color() : Rgb(1.0f);
      const float outer = n.has("outerAngle") ? n.at("outerAngle").number(0, 90) : 45.0f;
      const float inner = n.has("innerAngle") ? n.at("innerAngle").number(0, outer) : 0.0f;
      l.cos_inner = std::cos(inner * kPi / 180.0f), l.cos_outer = std::cos(outer * kPi / 180.0f);
    } else if (type == "directional") {
      n.object({"type", "direction", "irradiance"});
      l.kind = Light::Kind::directional;
      l.direction = n.has("direction") ? n.at("direction").vec3() : Vec3{0, -1, 0};
      l.intensity = n.has("irradiance") ? n.at("irradiance").color() : Rgb(1.0f);
    } else {
      n.at("type").fail(fmt::format("unknown light type \"{}\" (point, spot, directional)", type));
    }
    if (!(length_squared(l.direction) > 0)) n.fail("the direction is zero");
    l.direction = normalize(l.direction);
    scene.lights.push_back(l);
  }

  void environment(const Node& n) {
    if (!n.j.is_object() || !n.has("type")) n.fail("the environment needs a \"type\"");
    Environment& e = scene.environment;
    const std::string type = n.at("type").string();
    if (type == "uniform") {
      n.object({"type", "color", "strength"});
      e.kind = Environment::Kind::uniform;
      e.color = n.has("color") ? n.at("color").color() : Rgb(1.0f);
    } else if (type == "sky") {
      n.object({"type", "zenith", "horizon", "ground", "strength"});
      e.kind = Environment::Kind::sky;
      if (n.has("zenith")) e.zenith = n.at("zenith").color();
      if (n.has("horizon")) e.horizon = n.at("horizon").color();
      if (n.has("ground")) e.ground = n.at("ground").color();
    } else if (type == "map") {
      n.object({"type", "file", "rotation", "strength"});
      if (!n.has("file")) n.fail("a map environment needs \"file\"");
      e.kind = Environment::Kind::map;
      e.map_path = resolve(n.at("file").string());
      std::string note;
      e.map = std::make_shared<Texture>(nested(n.at("file"), [&] { return read_environment_image(e.map_path, &note); }));
      if (!note.empty()) notes->push_back(note);
      if (n.has("rotation")) e.rotation_deg = n.at("rotation").number(-36000, 36000);
    } else if (type == "none") {
      n.object({"type"});
      e.kind = Environment::Kind::uniform;
      e.color = Rgb(0.0f);
    } else {
      n.at("type").fail(fmt::format("unknown environment type \"{}\" (uniform, sky, map, none)", type));
    }
    if (n.has("strength")) e.strength = n.at("strength").number(0, 1e9f);
  }

  void camera(const Node& n) {
    n.object({"type", "position", "lookAt", "up", "fov", "height", "apertureRadius", "focusDistance"});
    Camera& c = scene.camera;
    const std::string type = n.has("type") ? n.at("type").string() : "perspective";
    if (type == "perspective") c.kind = Camera::Kind::perspective;
    else if (type == "orthographic") c.kind = Camera::Kind::orthographic;
    else n.at("type").fail("expected perspective or orthographic");
    if (n.has("position")) c.position = n.at("position").vec3();
    if (n.has("lookAt")) c.look_at = n.at("lookAt").vec3();
    if (n.has("up")) c.up = n.at("up").vec3();
    if (n.has("fov")) c.fov_deg = n.at("fov").number(1e-3f, 179.0f);
    if (n.has("height")) c.ortho_height = n.at("height").number(1e-6f, 1e9f);
    if (n.has("apertureRadius")) c.aperture_radius = n.at("apertureRadius").number(0, 1e9f);
    if (n.has("focusDistance")) c.focus_distance = n.at("focusDistance").number(1e-6f, 1e9f);
    if (c.kind == Camera::Kind::orthographic && c.aperture_radius > 0) n.at("apertureRadius").fail("a thin lens needs a perspective camera");
    if (!(length_squared(c.look_at - c.position) > 0)) n.fail("position and lookAt coincide");
    if (!(length_squared(cross(c.look_at - c.position, c.up)) > 0)) n.fail("up is along the view direction");
  }

  void render(const Node& n, RenderHints& h) {
    n.object({"width", "height", "spp", "maxDepth", "filter", "shadowCaustics"});
    if (n.has("shadowCaustics")) {
      h.shadow_caustics = n.at("shadowCaustics").string();
      if (h.shadow_caustics != "off" && h.shadow_caustics != "delta" && h.shadow_caustics != "all")
        n.at("shadowCaustics").fail("expected off, delta or all");
    }
    if (n.has("width")) h.width = n.at("width").integer(1, 16384);
    if (n.has("height")) h.height = n.at("height").integer(1, 16384);
    if (n.has("spp")) h.spp = n.at("spp").integer(1, 1 << 20);
    if (n.has("maxDepth")) h.max_depth = n.at("maxDepth").integer(0, 1024);
    if (n.has("filter")) {
      h.filter = n.at("filter").string();
      if (h.filter != "box" && h.filter != "gaussian") n.at("filter").fail("expected box or gaussian");
    }
  }
};

// A parsed facet scene: what load_json_scene and load_json_scene_text share.
LoadedScene load_json_scene_value(const json& j, const std::string& path, const std::string& base_dir) {
  LoadedScene out;
  Loader ld{path, std::filesystem::path(base_dir), out.scene, &out.notes, {}, {}, {}};
  const Node root{j, path, ""};
  root.object({"camera", "render", "environment", "materials", "shapes", "lights", "comment"});
  if (root.has("materials")) {
    const Node m = root.at("materials");
    if (!m.j.is_object()) m.fail("expected an object of named materials");
    for (const auto& [name, v] : m.j.items()) ld.material(name, m.at(name));
  }
  if (root.has("shapes")) {
    const Node s = root.at("shapes");
    if (!s.j.is_array()) s.fail("expected an array of shapes");
    for (size_t i = 0; i < s.j.size(); ++i) ld.shape(s.at(i));
  }
  if (root.has("lights")) {
    const Node l = root.at("lights");
    if (!l.j.is_array()) l.fail("expected an array of lights");
    for (size_t i = 0; i < l.j.size(); ++i) ld.light(l.at(i));
  }
  if (root.has("environment")) ld.environment(root.at("environment"));
  else out.scene.environment.kind = Environment::Kind::sky;
  if (root.has("camera")) {
    ld.camera(root.at("camera"));
    out.has_camera = true;
  }
  if (root.has("render")) ld.render(root.at("render"), out.hints);
  return out;
}

}  // namespace

LoadedScene load_json_scene(const std::string& path) {
  return load_json_scene_value(parse_text(read_input_file(path, "scene file", kMaxTextBytes), path), path, std::filesystem::path(path).parent_path().string());
}

LoadedScene load_json_scene_text(const std::string& text, const std::string& source, const std::string& base_dir) {
  if (text.size() > kMaxTextBytes)
    throw InputError(fmt::format("{}: the scene is {} bytes, over the {} byte limit", source, text.size(), kMaxTextBytes));
  return load_json_scene_value(parse_text(text, source), source, base_dir);
}

}  // namespace facet
