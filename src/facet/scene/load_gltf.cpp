// facet/scene/load_gltf.cpp — glTF 2.0 (.gltf and .glb) through tinygltf. The mapping of glTF
// materials onto the Disney parameters is documented in docs/scene-format.md ("glTF"): what is
// exact, what is approximate, what is ignored.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string_view>

#include <fmt/format.h>
#include <fmt/ranges.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#include <tiny_gltf.h>
#pragma GCC diagnostic pop

#include "facet/bsdf/conversions.h"
#include "facet/error.h"
#include "facet/file.h"
#include "facet/image/decode.h"
#include "facet/math/numeric.h"
#include "facet/scene/load.h"

namespace facet {

namespace {

struct GltfLoader {
  const std::string& path;
  const tinygltf::Model& model;
  Scene& scene;
  int material_base = 0;
  std::map<std::tuple<int, bool>, int> textures;       // (glTF texture, sRGB) → Scene::textures
  std::map<std::tuple<int, int, std::vector<double>>, int> primitive_meshes;  // (mesh, primitive, morph weights) → Scene::meshes
  bool camera_found = false;
  bool take_camera_and_lights = false;
  std::vector<std::string>* notes = nullptr;
  void note(std::string line) const {
    if (notes && std::find(notes->begin(), notes->end(), line) == notes->end()) notes->push_back(std::move(line));
  }
  size_t node_visits = 0;
  // Limits that bound memory before it is allocated: one accessor, and all accessors of a file
  // (256 MiB and 1 GiB as float4; a mesh's vertices take as much again).
  static constexpr size_t kMaxAccessorCount = size_t(1) << 24;
  static constexpr size_t kMaxElementsRead = size_t(1) << 26;
  mutable size_t elements_read = 0;
  static constexpr size_t kMaxNodeVisits = 1000000;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(fmt::format("{}: {}: {}", path, where, what));
  }

  // One component of an element as a float, normalised integers converted as glTF says.
  float component(const unsigned char* p, int type, int c, const std::string& at) const {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float v;
        std::memcpy(&v, p + 4 * c, 4);
        return v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return float(p[c]) / 255.0f;
      case TINYGLTF_COMPONENT_TYPE_BYTE: return std::max(float(int8_t(p[c])) / 127.0f, -1.0f);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t s;
        std::memcpy(&s, p + 2 * c, 2);
        return float(s) / 65535.0f;
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t s;
        std::memcpy(&s, p + 2 * c, 2);
        return std::max(float(s) / 32767.0f, -1.0f);
      }
      default: fail(at, fmt::format("component type {} is not a float or normalised integer", type));
    }
  }

  // `count` tightly packed elements of `elem` bytes at `byte_offset` in buffer view `index` (a
  // sparse accessor's indices or values), every byte checked against the view and its buffer.
  const unsigned char* packed(int index, size_t byte_offset, size_t count, size_t elem, const std::string& at) const {
    if (index < 0 || index >= int(model.bufferViews.size())) fail(at, fmt::format("buffer view {} does not exist", index));
    const tinygltf::BufferView& bv = model.bufferViews[size_t(index)];
    if (bv.buffer < 0 || bv.buffer >= int(model.buffers.size())) fail(at, "buffer does not exist");
    const tinygltf::Buffer& buf = model.buffers[size_t(bv.buffer)];
    const size_t bytes = count * elem;
    if (bv.byteOffset + bv.byteLength > buf.data.size() || byte_offset > bv.byteLength || bytes > bv.byteLength - byte_offset)
      fail(at, fmt::format("reads past the end of its buffer view ({} bytes)", bv.byteLength));
    return buf.data.data() + bv.byteOffset + byte_offset;
  }

  // A sparse accessor's substitutions (glTF 2.0 §3.6.2.3): `count` element indices, strictly
  // increasing and below the accessor's count, each with its value at values + k · element size.
  // The byte size of an unsigned-integer component type (byte, short, int), 0 for any other, and
  // one such integer read: indices and sparse indices.
  static size_t unsigned_size(int type) {
    return type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? 1 : type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
         : type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT ? 4 : 0;
  }
  static uint32_t unsigned_at(const unsigned char* p, size_t size) {
    if (size == 1) return p[0];
    if (size == 2) {
      uint16_t s;
      std::memcpy(&s, p, 2);
      return s;
    }
    uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
  }

  struct Sparse {
    std::vector<uint32_t> indices;
    const unsigned char* values = nullptr;
  };
  Sparse sparse(const tinygltf::Accessor& a, size_t elem, const std::string& at) const {
    Sparse sp;
    if (!a.sparse.isSparse) return sp;
    if (a.sparse.count < 1 || size_t(a.sparse.count) > a.count)
      fail(at, fmt::format("sparse count {} is not in [1, {}]", a.sparse.count, a.count));
    const size_t n = size_t(a.sparse.count);
    const size_t isize = unsigned_size(a.sparse.indices.componentType);
    if (isize == 0) fail(at, "sparse indices must be unsigned byte, short or int");
    const unsigned char* ip = packed(a.sparse.indices.bufferView, size_t(a.sparse.indices.byteOffset), n, isize, at + ": sparse indices");
    sp.indices.resize(n);
    for (size_t k = 0; k < n; ++k) {
      const uint32_t v = unsigned_at(ip + isize * k, isize);
      if (v >= a.count) fail(at, fmt::format("sparse index {} is past the {} elements", v, a.count));
      if (k > 0 && v <= sp.indices[k - 1]) fail(at, fmt::format("sparse indices must increase strictly ({} after {})", v, sp.indices[k - 1]));
      sp.indices[k] = v;
    }
    sp.values = packed(a.sparse.values.bufferView, size_t(a.sparse.values.byteOffset), n, elem, at + ": sparse values");
    return sp;
  }

  // An accessor's elements as floats (components 1–4), normalised integers converted as glTF
  // says; a sparse accessor's substitutions applied over its base (zeros without a buffer view).
  std::vector<std::array<float, 4>> read_floats(int index, int components, const std::string& where) const {
    if (index < 0 || index >= int(model.accessors.size())) fail(where, fmt::format("accessor {} does not exist", index));
    const tinygltf::Accessor& a = model.accessors[size_t(index)];
    const std::string at = fmt::format("{} (accessor {})", where, index);
    const int n = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    if (n != components) fail(at, fmt::format("expected {} components, found {}", components, n));
    // Checked before allocating: an accessor without a buffer view holds only its count.
    if (a.count > kMaxAccessorCount) fail(at, fmt::format("{} elements, more than the {} facet reads", a.count, kMaxAccessorCount));
    if ((elements_read += a.count) > kMaxElementsRead)
      fail(at, fmt::format("the file's accessors hold more than {} elements together", kMaxElementsRead));
    const int csize = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    if (csize <= 0) fail(at, fmt::format("component type {} is not a float or normalised integer", a.componentType));
    std::vector<std::array<float, 4>> out(a.count, std::array<float, 4>{0, 0, 0, 0});
    const auto put = [&](size_t i, const unsigned char* p) {
      for (int c = 0; c < n; ++c) {
        const float v = component(p, a.componentType, c, at);
        if (!std::isfinite(v)) fail(at, fmt::format("element {} is NaN or infinite", i));
        out[i][size_t(c)] = v;
      }
    };
    if (a.bufferView >= 0) {  // else all zeros, as the spec says
      const auto [base, stride] = view(a, at);
      for (size_t i = 0; i < a.count; ++i) put(i, base + i * stride);
    }
    const Sparse sp = sparse(a, size_t(csize) * size_t(n), at);
    for (size_t k = 0; k < sp.indices.size(); ++k) put(sp.indices[k], sp.values + k * size_t(csize) * size_t(n));
    return out;
  }

  // Base pointer and stride of an accessor, with every byte it reads checked against its buffer.
  std::pair<const unsigned char*, size_t> view(const tinygltf::Accessor& a, const std::string& at) const {
    if (a.bufferView >= int(model.bufferViews.size())) fail(at, "buffer view does not exist");
    const tinygltf::BufferView& bv = model.bufferViews[size_t(a.bufferView)];
    if (bv.buffer < 0 || bv.buffer >= int(model.buffers.size())) fail(at, "buffer does not exist");
    const tinygltf::Buffer& buf = model.buffers[size_t(bv.buffer)];
    const int stride_i = a.ByteStride(bv);
    if (stride_i <= 0) fail(at, "invalid byte stride");
    const size_t stride = size_t(stride_i);
    const size_t elem = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType))) *
                        size_t(tinygltf::GetNumComponentsInType(uint32_t(a.type)));
    const size_t start = bv.byteOffset + a.byteOffset;
    if (a.count > 0) {
      const size_t last = start + (a.count - 1) * stride + elem;
      if (bv.byteOffset + bv.byteLength > buf.data.size() || last > bv.byteOffset + bv.byteLength || last < start)
        fail(at, fmt::format("reads past the end of its buffer ({} bytes)", buf.data.size()));
    }
    return {buf.data.data() + start, stride};
  }

  std::vector<uint32_t> read_indices(int index, size_t vertex_count, const std::string& where) const {
    const tinygltf::Accessor& a = model.accessors.at(size_t(index));
    const std::string at = fmt::format("{} (accessor {})", where, index);
    if (a.type != TINYGLTF_TYPE_SCALAR) fail(at, "indices must be a scalar accessor");
    if (a.count > kMaxAccessorCount) fail(at, fmt::format("{} elements, more than the {} facet reads", a.count, kMaxAccessorCount));
    const size_t size = unsigned_size(a.componentType);
    if (size == 0) fail(at, "indices must be unsigned byte, short or int");
    std::vector<uint32_t> out(a.count, 0);  // without a buffer view: zeros, then the sparse values
    if (a.bufferView >= 0) {
      const auto [base, stride] = view(a, at);
      for (size_t i = 0; i < a.count; ++i) out[i] = unsigned_at(base + i * stride, size);
    } else if (!a.sparse.isSparse) {
      fail(at, "indices must have a buffer view or sparse values");
    }
    const Sparse sp = sparse(a, size, at);
    for (size_t k = 0; k < sp.indices.size(); ++k) out[sp.indices[k]] = unsigned_at(sp.values + k * size, size);
    for (uint32_t v : out)
      if (v >= vertex_count) fail(at, fmt::format("index {} is past the {} vertices", v, vertex_count));
    return out;
  }

  int texture(int index, bool srgb, const std::string& where) {
    if (index < 0) return -1;
    if (index >= int(model.textures.size())) fail(where, fmt::format("texture {} does not exist", index));
    const auto key = std::make_tuple(index, srgb);
    if (const auto it = textures.find(key); it != textures.end()) return it->second;
    const tinygltf::Texture& t = model.textures[size_t(index)];
    if (t.source < 0 || t.source >= int(model.images.size())) fail(where, fmt::format("texture {} has no image", index));
    const tinygltf::Image& img = model.images[size_t(t.source)];
    const std::string at = fmt::format("images[{}] ('{}')", t.source, img.name.empty() ? img.uri : img.name);
    if (img.width <= 0 || img.height <= 0 || img.image.empty()) {
      // tinygltf only warns when an external image is missing: say which file.
      if (!img.uri.empty() && img.uri.rfind("data:", 0) != 0) {
        std::error_code ec;
        const std::filesystem::path file = std::filesystem::path(path).parent_path() / img.uri;
        if (!std::filesystem::is_regular_file(file, ec)) fail(at, fmt::format("no such file: {}", file.string()));
      }
      fail(at, "the image could not be decoded");
    }
    if (img.bits != 8 && img.bits != 16) fail(at, fmt::format("{} bits per channel is not supported", img.bits));
    if (img.image.size() < size_t(img.width) * size_t(img.height) * size_t(img.component) * size_t(img.bits / 8))
      fail(at, "the decoded image is shorter than its size");
    Texture tex = texture_from_pixels(img.image.data(), img.width, img.height, img.component, img.bits, srgb);
    if (t.sampler >= 0 && t.sampler < int(model.samplers.size())) {
      const tinygltf::Sampler& s = model.samplers[size_t(t.sampler)];
      const auto wrap = [](int w) {
        return w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE ? Wrap::clamp_to_edge
               : w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? Wrap::mirrored_repeat : Wrap::repeat;
      };
      tex.wrap_s = wrap(s.wrapS), tex.wrap_t = wrap(s.wrapT);
      tex.nearest = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
    }
    scene.textures.push_back(std::move(tex));
    const int id = int(scene.textures.size()) - 1;
    textures[key] = id;
    return id;
  }

  // A material's texture reference: the texture, its UV set, and KHR_texture_transform.
  template <typename Info>
  TextureSlot slot(const Info& info, bool srgb, const std::string& where) {
    TextureSlot s;
    s.index = texture(info.index, srgb, where);
    if (s.index < 0) return s;
    int texcoord = info.texCoord;
    if (const auto it = info.extensions.find("KHR_texture_transform"); it != info.extensions.end()) {
      const tinygltf::Value& x = it->second;
      const auto offset = numbers(x, "offset"), scale = numbers(x, "scale");
      const double rotation = number(x, "rotation", 0.0);
      if ((!offset.empty() && offset.size() != 2) || (!scale.empty() && scale.size() != 2))
        fail(where, "KHR_texture_transform: offset and scale have two components");
      const Vec2 o = offset.empty() ? Vec2{0, 0} : Vec2{float(offset[0]), float(offset[1])};
      const Vec2 sc = scale.empty() ? Vec2{1, 1} : Vec2{float(scale[0]), float(scale[1])};
      if (!std::isfinite(o.x) || !std::isfinite(o.y) || !std::isfinite(sc.x) || !std::isfinite(sc.y) || !std::isfinite(rotation))
        fail(where, "KHR_texture_transform: a NaN or infinite value");
      s.set_transform(o, float(rotation), sc);
      if (x.Has("texCoord")) texcoord = int(number(x, "texCoord", 0.0));
    }
    if (texcoord < 0 || texcoord > 1) fail(where, fmt::format("texCoord {}: facet reads TEXCOORD_0 and TEXCOORD_1", texcoord));
    s.texcoord = texcoord;
    return s;
  }

  // A textureInfo inside a material extension (tinygltf leaves those as JSON values).
  TextureSlot extension_slot(const tinygltf::Value& ext, const char* key, const std::string& at) {
    if (!ext.IsObject() || !ext.Has(key)) return {};
    const tinygltf::Value& v = ext.Get(key);
    const std::string where = at + "." + key;
    if (!v.IsObject() || !v.Has("index")) fail(where, "a textureInfo needs an index");
    struct Info {
      int index = -1, texCoord = 0;
      tinygltf::ExtensionMap extensions;
    } info;
    info.index = int(number(v, "index", -1.0));
    info.texCoord = int(number(v, "texCoord", 0.0));
    if (v.Has("extensions") && v.Get("extensions").IsObject() && v.Get("extensions").Has("KHR_texture_transform"))
      info.extensions["KHR_texture_transform"] = v.Get("extensions").Get("KHR_texture_transform");
    return slot(info, key == std::string_view("sheenColorTexture"), where);
  }

  static double number(const tinygltf::Value& obj, const char* key, double fallback) {
    if (!obj.IsObject() || !obj.Has(key)) return fallback;
    const tinygltf::Value& v = obj.Get(key);
    return v.IsNumber() || v.IsInt() ? v.GetNumberAsDouble() : fallback;
  }
  static std::vector<double> numbers(const tinygltf::Value& obj, const char* key) {
    std::vector<double> out;
    if (!obj.IsObject() || !obj.Has(key) || !obj.Get(key).IsArray()) return out;
    const tinygltf::Value& a = obj.Get(key);
    for (size_t i = 0; i < a.ArrayLen(); ++i) out.push_back(a.Get(int(i)).GetNumberAsDouble());
    return out;
  }

  void materials() {
    material_base = int(scene.materials.size());
    for (size_t i = 0; i < model.materials.size(); ++i) {
      const tinygltf::Material& g = model.materials[i];
      const std::string at = fmt::format("materials[{}] ('{}')", i, g.name);
      const auto& pbr = g.pbrMetallicRoughness;
      Material m;
      m.spec.name = g.name.empty() ? fmt::format("gltf material {}", i) : g.name;
      DisneyMaterial& d = m.spec.material;
      const auto unit = [&](double v, const char* what) {
        if (!std::isfinite(v) || v < 0 || v > 1) fail(at, fmt::format("{} {} is not in [0, 1]", what, v));
        return float(v);
      };
      if (pbr.baseColorFactor.size() >= 3)
        d.base_color = {unit(pbr.baseColorFactor[0], "baseColorFactor"), unit(pbr.baseColorFactor[1], "baseColorFactor"),
                        unit(pbr.baseColorFactor[2], "baseColorFactor")};
      d.metallic = unit(pbr.metallicFactor, "metallicFactor");
      d.roughness = unit(pbr.roughnessFactor, "roughnessFactor");  // α = r² in both
      m.base_color_texture = slot(pbr.baseColorTexture, true, at + ".baseColorTexture");
      m.metallic_roughness_texture = slot(pbr.metallicRoughnessTexture, false, at + ".metallicRoughnessTexture");
      m.normal_texture = slot(g.normalTexture, false, at + ".normalTexture");
      m.normal_scale = float(g.normalTexture.scale);
      m.double_sided = g.doubleSided;
      m.emission_texture = slot(g.emissiveTexture, true, at + ".emissiveTexture");
      if (pbr.baseColorFactor.size() == 4) m.alpha = unit(pbr.baseColorFactor[3], "baseColorFactor");
      if (g.alphaMode == "MASK") {
        m.alpha_mode = AlphaMode::mask;
        if (!std::isfinite(g.alphaCutoff) || g.alphaCutoff < 0) fail(at, fmt::format("alphaCutoff {} is not a number ≥ 0", g.alphaCutoff));
        m.alpha_cutoff = float(g.alphaCutoff);
      } else if (g.alphaMode == "BLEND") {
        m.alpha_mode = AlphaMode::blend;
      } else if (!g.alphaMode.empty() && g.alphaMode != "OPAQUE") {
        fail(at, fmt::format("alphaMode '{}' is not OPAQUE, MASK or BLEND", g.alphaMode));
      }
      m.unlit = g.extensions.count("KHR_materials_unlit") > 0;
      if (g.emissiveFactor.size() == 3) m.emission = Rgb(float(g.emissiveFactor[0]), float(g.emissiveFactor[1]), float(g.emissiveFactor[2]));
      const auto ext = [&](const char* name) -> const tinygltf::Value* {
        const auto it = g.extensions.find(name);
        return it == g.extensions.end() ? nullptr : &it->second;
      };
      if (const auto* e = ext("KHR_materials_emissive_strength")) m.emission = m.emission * float(number(*e, "emissiveStrength", 1.0));
      // Dielectric F0 = ((ior − 1)/(ior + 1))² · specularFactor · specularColorFactor; Disney's is
      // 0.08 · specular, tinted by specularTint towards the base colour.
      double f0 = f0_from_ior(1.5f);
      if (const auto* e = ext("KHR_materials_ior")) {
        const double ior = number(*e, "ior", 1.5);
        f0 = ior >= 1 ? f0_from_ior(float(ior)) : f0_from_ior(1.5f);
        if (ior >= 1) d.ior = float(std::min(ior, 3.0));  // the transmissive lobe's index (facet's range ends at 3)
      }
      if (const auto* e = ext("KHR_materials_specular")) {
        const auto c = numbers(*e, "specularColorFactor");
        const double lum = c.size() == 3 ? 0.3 * c[0] + 0.6 * c[1] + 0.1 * c[2] : 1.0;
        f0 *= number(*e, "specularFactor", 1.0) * lum;
      }
      d.specular = specular_from_f0(float(f0));
      if (const auto* e = ext("KHR_materials_clearcoat")) {
        // glTF's coat is a full GGX layer of coverage clearcoatFactor; Disney's is GTR1 scaled
        // by 0.25 with α = mix(0.1, 0.001, gloss). Gloss is set so the two α agree.
        d.clearcoat = std::clamp(float(number(*e, "clearcoatFactor", 0.0)), 0.0f, 1.0f);
        const double r = number(*e, "clearcoatRoughnessFactor", 0.0);
        m.clearcoat_roughness = float(std::clamp(r, 0.0, 1.0));
        d.clearcoat_gloss = clearcoat_gloss_from_roughness(m.clearcoat_roughness);
        m.clearcoat_texture = extension_slot(*e, "clearcoatTexture", at);
        m.clearcoat_roughness_texture = extension_slot(*e, "clearcoatRoughnessTexture", at);
        m.clearcoat_normal_texture = extension_slot(*e, "clearcoatNormalTexture", at);
        if (m.clearcoat_normal_texture.valid()) {
          const tinygltf::Value& t = e->Get("clearcoatNormalTexture");
          m.clearcoat_normal_scale = float(number(t, "scale", 1.0));
          if (!std::isfinite(m.clearcoat_normal_scale)) fail(at + ".clearcoatNormalTexture", "scale is NaN or infinite");
        }
      }
      if (const auto* e = ext("KHR_materials_sheen")) {
        // The fibre layer itself (bsdf/sheen.h), not Disney's sheen: sheenColor and sheenRoughness
        // as the spec defines them, the colour texture's RGB and the roughness texture's A.
        const auto c = numbers(*e, "sheenColorFactor");
        if (c.size() == 3) m.sheen_color = {unit(c[0], "sheenColorFactor"), unit(c[1], "sheenColorFactor"), unit(c[2], "sheenColorFactor")};
        d.khr_sheen_color = m.sheen_color;
        d.khr_sheen_roughness = unit(number(*e, "sheenRoughnessFactor", 0.0), "sheenRoughnessFactor");
        m.sheen_color_texture = extension_slot(*e, "sheenColorTexture", at);
        m.sheen_roughness_texture = extension_slot(*e, "sheenRoughnessTexture", at);
      }
      // KHR_materials_transmission: the weight of the rough dielectric (Disney's specTrans). Without
      // KHR_materials_volume (or with thickness 0) glTF's surface is thin-walled; with it, the mesh
      // itself is the volume and attenuationColor/Distance its Beer–Lambert absorption.
      if (const auto* e = ext("KHR_materials_transmission")) {
        d.spec_trans = unit(number(*e, "transmissionFactor", 0.0), "transmissionFactor");
        m.transmission_texture = extension_slot(*e, "transmissionTexture", at);
        d.thin = true;
        if (const auto* v = ext("KHR_materials_volume")) {
          const double thickness = number(*v, "thicknessFactor", 0.0);
          if (!std::isfinite(thickness) || thickness < 0) fail(at, fmt::format("thicknessFactor {} is not a number ≥ 0", thickness));
          d.thin = thickness == 0;
          const auto c = numbers(*v, "attenuationColor");
          const double dist = number(*v, "attenuationDistance", std::numeric_limits<double>::infinity());
          if (!(dist > 0)) fail(at, fmt::format("attenuationDistance {} is not > 0", dist));
          if (c.size() == 3 && std::isfinite(dist)) {
            const Rgb colour{float(c[0]), float(c[1]), float(c[2])};
            if (!is_finite(colour) || min_component(colour) < 0) fail(at, "attenuationColor is negative or NaN");
            m.absorption = absorption_from_attenuation(colour, float(dist));
          }
        }
      }
      if (const auto* e = ext("KHR_materials_anisotropy"))
        d.anisotropic = std::clamp(float(number(*e, "anisotropyStrength", 0.0)), 0.0f, 1.0f);
      if (!is_finite(m.emission) || min_component(m.emission) < 0) fail(at, "emission is negative or NaN");
      material_notes(g, at);
      scene.materials.push_back(std::move(m));
    }
  }

  // What the mapping onto the Disney parameters approximates or ignores (docs/scene-format.md).
  void material_notes(const tinygltf::Material& g, const std::string& at) const {
    static constexpr std::string_view kRead[] = {"KHR_materials_emissive_strength", "KHR_materials_ior", "KHR_materials_specular",
                                                 "KHR_materials_clearcoat", "KHR_materials_sheen", "KHR_materials_anisotropy",
                                                 "KHR_materials_unlit", "KHR_materials_transmission", "KHR_materials_volume"};
    for (const auto& entry : g.extensions) {
      // Not a structured binding: a lambda cannot capture one before C++20 in Clang 14.
      const std::string& name = entry.first;
      const tinygltf::Value& value = entry.second;
      const auto has = [&](const char* key) { return value.IsObject() && value.Has(key); };
      if (std::find(std::begin(kRead), std::end(kRead), name) == std::end(kRead)) {
        note(fmt::format("ignored: {}: {}", at, name));
      } else if (name == "KHR_materials_clearcoat") {
        note(fmt::format("approximated: {}: KHR_materials_clearcoat as Disney's GTR1 coat (0.25 x clearcoat, alpha = roughness^2){}", at,
                         has("clearcoatNormalTexture") ? "; clearcoatNormalTexture tilts the coat's lobe (its layering then approximate)" : ""));
      } else if (name == "KHR_materials_sheen") {
        // The fibre layer is glTF's own; only its place in the stack differs where there is a coat.
        if (g.extensions.count("KHR_materials_clearcoat"))
          note(fmt::format("approximated: {}: KHR_materials_sheen lies over the clearcoat (glTF puts the coat on top)", at));
        if (g.extensions.count("KHR_materials_transmission"))
          note(fmt::format("approximated: {}: KHR_materials_sheen covers the opaque part only, not the transmission", at));
      } else if (name == "KHR_materials_anisotropy") {
        note(fmt::format("approximated: {}: KHR_materials_anisotropy as Disney's anisotropic{}", at,
                         has("anisotropyRotation") || has("anisotropyTexture") ? " (rotation and texture ignored)" : ""));
      } else if (name == "KHR_materials_volume") {
        if (!g.extensions.count("KHR_materials_transmission")) note(fmt::format("ignored: {}: KHR_materials_volume without KHR_materials_transmission", at));
        else if (has("thicknessTexture")) note(fmt::format("ignored: {}: thicknessTexture (the path tracer refracts through the mesh itself)", at));
      } else if (name == "KHR_materials_transmission") {
        note(fmt::format("approximated: {}: KHR_materials_transmission as the principled rough dielectric (specTrans; coat and sheen over the opaque part only)", at));
      } else if (name == "KHR_materials_specular") {
        const auto c = numbers(value, "specularColorFactor");
        if (c.size() == 3 && (c[0] != c[1] || c[1] != c[2])) note(fmt::format("approximated: {}: specularColorFactor reduced to its luminance", at));
        if (has("specularTexture") || has("specularColorTexture")) note(fmt::format("ignored: {}: KHR_materials_specular textures", at));
      }
    }
    if (g.occlusionTexture.index >= 0) note(fmt::format("ignored: {}: occlusionTexture (a path tracer computes occlusion)", at));
  }

  // `weights`: the morph targets' weights (the node's, else the mesh's defaults; glTF 2.0 §3.7.2.2):
  // the shape drawn is the base plus Σ weight · target for POSITION, NORMAL and TANGENT.
  int primitive_mesh(int mesh_index, int prim_index, const std::vector<double>& weights) {
    const auto key = std::make_tuple(mesh_index, prim_index, weights);
    if (const auto it = primitive_meshes.find(key); it != primitive_meshes.end()) return it->second;
    const tinygltf::Primitive& p = model.meshes[size_t(mesh_index)].primitives[size_t(prim_index)];
    const std::string at = fmt::format("meshes[{}].primitives[{}]", mesh_index, prim_index);
    const bool strip = p.mode == TINYGLTF_MODE_TRIANGLE_STRIP, fan = p.mode == TINYGLTF_MODE_TRIANGLE_FAN;
    if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != -1 && !strip && !fan) {  // points, lines: not surfaces
      note(fmt::format("skipped: {}: mode {} (points or lines)", at, p.mode));
      return primitive_meshes[key] = -1;
    }
    const auto attr = [&](const char* name) {
      const auto it = p.attributes.find(name);
      return it == p.attributes.end() ? -1 : it->second;
    };
    if (attr("POSITION") < 0) fail(at, "has no POSITION");
    Mesh m;
    m.name = model.meshes[size_t(mesh_index)].name;
    for (const auto& v : read_floats(attr("POSITION"), 3, at + ".POSITION")) m.positions.push_back({v[0], v[1], v[2]});
    const auto same_count = [&](size_t n, const char* what) {
      if (n != m.positions.size()) fail(at, fmt::format("{} has {} elements for {} positions", what, n, m.positions.size()));
    };
    if (attr("NORMAL") >= 0) {
      for (const auto& v : read_floats(attr("NORMAL"), 3, at + ".NORMAL")) m.normals.push_back({v[0], v[1], v[2]});
      same_count(m.normals.size(), "NORMAL");
    }
    if (attr("TEXCOORD_0") >= 0) {
      for (const auto& v : read_floats(attr("TEXCOORD_0"), 2, at + ".TEXCOORD_0")) m.uvs.push_back({v[0], v[1]});
      same_count(m.uvs.size(), "TEXCOORD_0");
    }
    if (attr("TEXCOORD_1") >= 0) {
      for (const auto& v : read_floats(attr("TEXCOORD_1"), 2, at + ".TEXCOORD_1")) m.uvs1.push_back({v[0], v[1]});
      same_count(m.uvs1.size(), "TEXCOORD_1");
      if (m.uvs.empty()) fail(at, "has TEXCOORD_1 without TEXCOORD_0");
    }
    if (const int c = attr("COLOR_0"); c >= 0) {
      if (c >= int(model.accessors.size())) fail(at + ".COLOR_0", fmt::format("accessor {} does not exist", c));
      const int n = tinygltf::GetNumComponentsInType(uint32_t(model.accessors[size_t(c)].type));
      if (n != 3 && n != 4) fail(at + ".COLOR_0", fmt::format("a colour has 3 or 4 components, not {}", n));
      m.colors = read_floats(c, n, at + ".COLOR_0");
      if (n == 3)
        for (auto& v : m.colors) v[3] = 1;
      same_count(m.colors.size(), "COLOR_0");
    }
    if (attr("TANGENT") >= 0 && !m.normals.empty()) {
      m.tangents = read_floats(attr("TANGENT"), 4, at + ".TANGENT");
      same_count(m.tangents.size(), "TANGENT");
    }
    if (!p.targets.empty()) {
      if (weights.size() > p.targets.size())
        fail(at, fmt::format("{} morph weights for {} targets", weights.size(), p.targets.size()));
      bool moved = false;
      for (size_t t = 0; t < p.targets.size(); ++t) {
        const float w = t < weights.size() ? float(weights[t]) : 0.0f;  // missing weights are 0
        if (!std::isfinite(w)) fail(at, fmt::format("morph weight {} is not finite", t));
        if (w == 0) continue;
        moved = true;
        const std::string tat = fmt::format("{}.targets[{}]", at, t);
        const auto delta = [&](const char* name, auto apply) {
          const auto it = p.targets[t].find(name);
          if (it == p.targets[t].end()) return;
          const auto d = read_floats(it->second, 3, tat + "." + name);
          same_count(d.size(), (tat + "." + name).c_str());
          for (size_t i = 0; i < d.size(); ++i) apply(i, Vec3{d[i][0], d[i][1], d[i][2]} * w);
        };
        delta("POSITION", [&](size_t i, Vec3 d) { m.positions[i] = m.positions[i] + d; });
        if (!m.normals.empty()) delta("NORMAL", [&](size_t i, Vec3 d) { m.normals[i] = m.normals[i] + d; });
        if (!m.tangents.empty())
          delta("TANGENT", [&](size_t i, Vec3 d) { m.tangents[i][0] += d.x, m.tangents[i][1] += d.y, m.tangents[i][2] += d.z; });
      }
      if (moved) {
        for (Vec3& n : m.normals) n = length_squared(n) > 0 ? normalize(n) : Vec3{0, 0, 1};
        note(fmt::format("approximated: {}: {} morph targets at their weights ({}; no animation)", at, p.targets.size(),
                         weights.empty() ? "all 0" : "the node's or the mesh's defaults"));
      }
    }
    if (p.indices >= 0) {
      m.indices = read_indices(p.indices, m.positions.size(), at + ".indices");
    } else {
      for (uint32_t i = 0; i < m.positions.size(); ++i) m.indices.push_back(i);
    }
    if (strip || fan) {
      // The spec's orders: a strip's odd triangles swap their first two vertices to keep the
      // winding; a fan turns about its first vertex. Degenerate triangles (a repeated index) go.
      std::vector<uint32_t> tri;
      for (size_t i = 0; i + 2 < m.indices.size(); ++i) {
        const uint32_t a = fan ? m.indices[0] : m.indices[i + (i & 1)], b = fan ? m.indices[i + 1] : m.indices[i + 1 - (i & 1)],
                       c = m.indices[i + 2];
        if (a != b && b != c && a != c) tri.insert(tri.end(), {a, b, c});
      }
      m.indices = std::move(tri);
    }
    if (m.indices.size() % 3 != 0) fail(at, fmt::format("{} indices is not a whole number of triangles", m.indices.size()));
    if (p.material >= int(model.materials.size())) fail(at, fmt::format("material {} does not exist", p.material));
    if (p.material >= 0) {
      m.material = material_base + p.material;
    } else {
      m.material = int(scene.materials.size());
      scene.add_material("gltf default", DisneyMaterial{Rgb(1.0f), 1, 0, 0.5f, 1.0f});  // the spec's default: metallic 1, roughness 1
    }
    // glTF's flat shading where normals are missing is what Mesh does without normals.
    scene.meshes.push_back(std::move(m));
    return primitive_meshes[key] = int(scene.meshes.size()) - 1;
  }

  static Affine local_transform(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
      Affine a;  // glTF matrices are column-major
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) a.m[size_t(r)][size_t(c)] = float(n.matrix[size_t(4 * c + r)]);
      return a;
    }
    Affine t;
    if (n.scale.size() == 3) t = Affine::scale({float(n.scale[0]), float(n.scale[1]), float(n.scale[2])});
    if (n.rotation.size() == 4) {
      const double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
      const double len = std::sqrt(x * x + y * y + z * z + w * w);
      if (len > 0) t = Affine::from_quaternion(float(x / len), float(y / len), float(z / len), float(w / len)) * t;
    }
    if (n.translation.size() == 3) t = Affine::translate({float(n.translation[0]), float(n.translation[1]), float(n.translation[2])}) * t;
    return t;
  }

  // EXT_mesh_gpu_instancing: the node's mesh drawn once per element of its TRANSLATION, ROTATION
  // and SCALE accessors (each T·R·S, then the node's own transform); without it, once.
  std::vector<Affine> gpu_instances(const tinygltf::Node& n, int index, const Affine& world) {
    const auto it = n.extensions.find("EXT_mesh_gpu_instancing");
    if (it == n.extensions.end() || !it->second.IsObject() || !it->second.Has("attributes")) return {world};
    const tinygltf::Value& attributes = it->second.Get("attributes");
    const std::string at = fmt::format("nodes[{}].EXT_mesh_gpu_instancing", index);
    const auto read = [&](const char* name, int components) -> std::vector<std::array<float, 4>> {
      if (!attributes.Has(name)) return {};
      return read_floats(attributes.Get(name).GetNumberAsInt(), components, at + "." + name);
    };
    const auto t = read("TRANSLATION", 3), r = read("ROTATION", 4), s = read("SCALE", 3);
    const size_t count = std::max({t.size(), r.size(), s.size()});
    for (const auto* a : {&t, &r, &s})
      if (!a->empty() && a->size() != count) fail(at, fmt::format("its attributes have different counts ({}, {}, {})", t.size(), r.size(), s.size()));
    if ((gpu_instance_count += count) > kMaxNodeVisits) fail(at, fmt::format("more than {} instances in the file", kMaxNodeVisits));
    std::vector<Affine> out;
    out.reserve(count);
    for (size_t i = 0; i < count; ++i) {
      Affine a;
      if (!s.empty()) a = Affine::scale({s[i][0], s[i][1], s[i][2]});
      if (!r.empty()) {
        const float len = std::sqrt(r[i][0] * r[i][0] + r[i][1] * r[i][1] + r[i][2] * r[i][2] + r[i][3] * r[i][3]);
        if (len > 0) a = Affine::from_quaternion(r[i][0] / len, r[i][1] / len, r[i][2] / len, r[i][3] / len) * a;
      }
      if (!t.empty()) a = Affine::translate({t[i][0], t[i][1], t[i][2]}) * a;
      out.push_back(world * a);
    }
    return out;
  }
  size_t gpu_instance_count = 0;

  void node(int index, const Affine& parent, int depth) {
    if (index < 0 || index >= int(model.nodes.size())) fail("nodes", fmt::format("node {} does not exist", index));
    if (depth > 256) fail(fmt::format("nodes[{}]", index), "the node hierarchy is deeper than 256 (a cycle?)");
    // Nodes shared at every level of a graph expand exponentially: the visits are counted.
    if (++node_visits > kMaxNodeVisits)
      fail(fmt::format("nodes[{}]", index), fmt::format("the node graph expands to more than {} node instances", kMaxNodeVisits));
    const tinygltf::Node& n = model.nodes[size_t(index)];
    const Affine world = parent * local_transform(n);
    if (n.mesh >= 0) {
      if (n.mesh >= int(model.meshes.size())) fail(fmt::format("nodes[{}]", index), fmt::format("mesh {} does not exist", n.mesh));
      const std::vector<Affine> placements = gpu_instances(n, index, world);
      const tinygltf::Mesh& mesh = model.meshes[size_t(n.mesh)];
      const std::vector<double>& weights = n.weights.empty() ? mesh.weights : n.weights;
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const int m = primitive_mesh(n.mesh, int(p), weights);
        if (m >= 0)
          for (const Affine& a : placements) scene.instances.push_back({m, a});
      }
    }
    if (take_camera_and_lights && n.camera >= 0 && !camera_found && n.camera < int(model.cameras.size())) {
      const tinygltf::Camera& c = model.cameras[size_t(n.camera)];
      Camera& cam = scene.camera;
      cam.position = world.point({0, 0, 0});
      cam.look_at = cam.position + normalize(world.vector({0, 0, -1}));
      cam.up = normalize(world.vector({0, 1, 0}));
      if (c.type == "orthographic") {
        cam.kind = Camera::Kind::orthographic;
        cam.ortho_height = float(2 * c.orthographic.ymag);
      } else {
        cam.kind = Camera::Kind::perspective;
        cam.fov_deg = float(c.perspective.yfov * 180.0 / kPi);
      }
      camera_found = true;
    }
    if (take_camera_and_lights) {
      const auto it = n.extensions.find("KHR_lights_punctual");
      if (it != n.extensions.end() && it->second.Has("light")) {
        const int li = it->second.Get("light").GetNumberAsInt();
        if (li < 0 || li >= int(model.lights.size())) fail(fmt::format("nodes[{}]", index), fmt::format("light {} does not exist", li));
        const tinygltf::Light& g = model.lights[size_t(li)];
        Light l;
        const Rgb color = g.color.size() == 3 ? Rgb(float(g.color[0]), float(g.color[1]), float(g.color[2])) : Rgb(1.0f);
        l.intensity = color * float(g.intensity);
        l.position = world.point({0, 0, 0});
        l.direction = normalize(world.vector({0, 0, -1}));
        if (g.type == "directional") l.kind = Light::Kind::directional;
        else if (g.type == "spot") {
          l.kind = Light::Kind::spot;
          l.cos_inner = float(std::cos(g.spot.innerConeAngle));
          l.cos_outer = float(std::cos(g.spot.outerConeAngle));
        } else l.kind = Light::Kind::point;
        scene.lights.push_back(l);
      }
    }
    for (int child : n.children) node(child, world, depth + 1);
  }
};

}  // namespace

namespace {

// The deepest nesting of arrays and objects in JSON text (strings skipped): tinygltf parses
// `extras` and extensions recursively, so a deep file would overflow the stack.
int json_depth(const char* p, size_t n) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < n; ++i) {
    const char c = p[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

constexpr int kMaxJsonDepth = 64;

// Every file tinygltf opens (buffers, images) goes through read_input_file: regular files only,
// size-capped; paths are used as written (tinygltf's default expands them with wordexp).
bool gltf_file_exists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}
std::string gltf_expand_path(const std::string& path, void*) { return path; }
bool gltf_read_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  try {
    const std::string bytes = read_input_file(path, "glTF resource");
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const InputError& e) {
    if (err) *err += e.what();
    return false;
  }
}
bool gltf_write_file(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "facet does not write glTF files";
  return false;
}

// Images through facet's decoders (image/decode.h), not tinygltf's stb_image.
// tinygltf hands an image stored in a bufferView over as a pointer into the buffer and the view's
// byteLength without checking that the view lies inside the buffer (a GLB whose bufferView ends
// past its buffer's bytes had the PNG decoder read beyond the allocation: found by the gltf fuzz
// campaign). `user` is the model being loaded, its buffers and views already parsed: the view is
// checked here, before a byte of it is read.
bool gltf_decode_image(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
                       const unsigned char* bytes, int size, void* user) {
  try {
    const auto* model = static_cast<const tinygltf::Model*>(user);
    if (model && image->bufferView >= 0) {
      const auto where = fmt::format("images[{}]: bufferView {}", index, image->bufferView);
      if (size_t(image->bufferView) >= model->bufferViews.size()) throw InputError(where + " does not exist");
      const tinygltf::BufferView& view = model->bufferViews[size_t(image->bufferView)];
      if (view.buffer < 0 || size_t(view.buffer) >= model->buffers.size()) throw InputError(where + ": its buffer does not exist");
      const std::vector<unsigned char>& data = model->buffers[size_t(view.buffer)].data;
      if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
        throw InputError(fmt::format("{} (bytes {} + {}) lies outside its buffer of {} bytes", where, view.byteOffset,
                                     view.byteLength, data.size()));
      if (view.byteLength > size_t(std::numeric_limits<int>::max()) || size != int(view.byteLength))
        throw InputError(where + ": image too large");
    }
    DecodedImage d = decode_image(bytes, size_t(std::max(0, size)), fmt::format("images[{}]", index));
    image->width = d.width, image->height = d.height, image->component = d.channels, image->bits = d.bits;
    image->pixel_type = d.bits == 16 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    image->image = std::move(d.data);
    return true;
  } catch (const InputError& e) {
    if (err) *err += e.what();
    return false;
  }
}

}  // namespace

bool append_gltf(const std::string& path, const Affine& to_world, Scene& scene, bool take_camera_and_lights,
                 std::vector<std::string>* notes) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({gltf_file_exists, gltf_expand_path, gltf_read_file, gltf_write_file, nullptr});
  loader.SetImageLoader(gltf_decode_image, &model);
  std::string err, warn;
  const std::string bytes = read_input_file(path, "glTF file");
  const bool binary = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
  // The JSON part: all of a .gltf, or a .glb's first chunk (12-byte header, 8-byte chunk header).
  const char* json = bytes.data();
  size_t json_size = bytes.size();
  if (binary) {
    uint32_t chunk = 0;
    if (bytes.size() >= 20) std::memcpy(&chunk, bytes.data() + 12, 4);
    json = bytes.data() + std::min<size_t>(20, bytes.size());
    json_size = std::min<size_t>(chunk, bytes.size() - std::min<size_t>(20, bytes.size()));
  }
  if (const int depth = json_depth(json, json_size); depth > kMaxJsonDepth)
    throw InputError(fmt::format("{}: JSON nested {} deep (at most {})", path, depth, kMaxJsonDepth));
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) throw InputError(fmt::format("{}: larger than 4 GiB", path));
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  bool ok = false;
  try {
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                              unsigned(bytes.size()), base_dir)
                : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base_dir);
  } catch (const std::exception& e) {
    err = e.what();
  }
  if (!ok) {
    std::string msg = err.empty() ? "cannot be read as glTF 2.0" : err;
    for (char& c : msg)
      if (static_cast<unsigned char>(c) < 0x20) c = ' ';
    while (!msg.empty() && msg.back() == ' ') msg.pop_back();
    throw InputError(fmt::format("{}: {}", path, msg));
  }
  // The spec: a loader must refuse an asset that requires an extension it does not implement.
  static constexpr std::string_view kImplemented[] = {
      "KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_materials_ior", "KHR_materials_specular",
      "KHR_materials_clearcoat", "KHR_materials_sheen", "KHR_materials_anisotropy", "KHR_texture_transform",
      "KHR_materials_unlit", "EXT_mesh_gpu_instancing", "KHR_materials_transmission", "KHR_materials_volume"};
  for (const std::string& e : model.extensionsRequired)
    if (std::find(std::begin(kImplemented), std::end(kImplemented), e) == std::end(kImplemented))
      throw InputError(fmt::format("{}: extensionsRequired: {} is not implemented by facet (it implements {})", path, e,
                                   fmt::join(kImplemented, ", ")));
  GltfLoader g{path, model, scene, 0, {}, {}};
  g.take_camera_and_lights = take_camera_and_lights;
  g.notes = notes;
  for (const std::string& e : model.extensionsUsed)
    if (std::find(std::begin(kImplemented), std::end(kImplemented), e) == std::end(kImplemented))
      g.note(fmt::format("ignored: extension {} (used, not required)", e));
  if (!model.animations.empty()) g.note(fmt::format("ignored: {} animations (the rest pose is rendered)", model.animations.size()));
  if (!model.skins.empty()) g.note(fmt::format("ignored: {} skins (the rest pose is rendered)", model.skins.size()));
  g.materials();
  const int scene_index = model.defaultScene >= 0 ? model.defaultScene : 0;
  if (model.scenes.empty()) {
    // No scene: every root node (a node that is nobody's child).
    std::vector<bool> child(model.nodes.size(), false);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && c < int(child.size())) child[size_t(c)] = true;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (!child[i]) g.node(int(i), to_world, 0);
  } else {
    if (scene_index >= int(model.scenes.size())) throw InputError(fmt::format("{}: scene {} does not exist", path, scene_index));
    for (int n : model.scenes[size_t(scene_index)].nodes) g.node(n, to_world, 0);
  }
  return g.camera_found;
}

}  // namespace facet
