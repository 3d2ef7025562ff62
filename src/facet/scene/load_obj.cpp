// facet/scene/load_obj.cpp — Wavefront OBJ + MTL through tinyobjloader. Faces are triangulated;
// one Mesh per material; vertices are shared where position, normal and UV indices agree.
// MTL → Disney (docs/scene-format.md, "OBJ"): Kd → baseColor; the PBR extension (Pr, Pm, Ps, Pc,
// Pcr, aniso) where present, otherwise roughness from the Phong exponent Ns by the Blinn–Phong ↔
// Beckmann equivalence α² = 2/(Ns + 2); Ke → emission; map_Kd, map_Ke and norm textures.
#include <filesystem>
#include <map>
#include <tuple>

#include <fmt/format.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#include <tiny_obj_loader.h>
#pragma GCC diagnostic pop

#include "facet/bsdf/conversions.h"
#include "facet/error.h"
#include "facet/scene/load.h"

namespace facet {

namespace {

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

void append_obj(const std::string& path, const Affine& to_world, Scene& scene) {
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  config.mtl_search_path = std::filesystem::path(path).parent_path().string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    const std::string e = one_line(reader.Error());
    throw InputError(fmt::format("{}: {}", path, e.empty() ? "cannot be read as OBJ" : e));
  }
  // tinyobjloader reports missing or broken MTL files as warnings; they are errors here.
  if (const std::string w = reader.Warning(); w.find("not found") != std::string::npos || w.find("Failed") != std::string::npos)
    throw InputError(fmt::format("{}: {}", path, one_line(w)));
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  const auto& shapes = reader.GetShapes();
  const auto& mtls = reader.GetMaterials();
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();

  const int material_base = int(scene.materials.size());
  std::map<std::string, int> tex_cache;
  const auto texture = [&](const std::string& name, bool srgb) {
    if (name.empty()) return -1;
    const std::string full = (dir / name).string();
    const std::string key = full + (srgb ? "#srgb" : "");
    if (const auto it = tex_cache.find(key); it != tex_cache.end()) return it->second;
    scene.textures.push_back(read_image(full, srgb));
    return tex_cache[key] = int(scene.textures.size()) - 1;
  };
  for (const tinyobj::material_t& t : mtls) {
    Material m;
    m.spec.name = t.name;
    DisneyMaterial& d = m.spec.material;
    const auto unit = [](double v) { return float(std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 1.0)); };
    d.base_color = {unit(t.diffuse[0]), unit(t.diffuse[1]), unit(t.diffuse[2])};
    const bool pbr = t.roughness > 0 || t.metallic > 0 || t.sheen > 0 || t.clearcoat_thickness > 0 ||
                     t.unknown_parameter.count("Pr") > 0;
    if (pbr) {
      d.roughness = unit(t.roughness), d.metallic = unit(t.metallic), d.sheen = unit(t.sheen);
      d.clearcoat = unit(t.clearcoat_thickness);
      d.clearcoat_gloss = clearcoat_gloss_from_roughness(unit(t.clearcoat_roughness));
      d.anisotropic = unit(t.anisotropy);
    } else {
      // Blinn–Phong exponent → Beckmann/GGX α: α² = 2/(Ns + 2); roughness = √α.
      const double ns = std::max(0.0, double(t.shininess));
      d.roughness = roughness_from_phong(float(ns));
      const double ks = std::max({t.specular[0], t.specular[1], t.specular[2]});
      d.specular = ks > 0 ? specular_from_f0(float(std::min(1.0, ks * 0.04))) : 0.5f;
    }
    m.emission = Rgb(std::max(0.0f, float(t.emission[0])), std::max(0.0f, float(t.emission[1])), std::max(0.0f, float(t.emission[2])));
    m.base_color_texture.index = texture(t.diffuse_texname, true);
    m.emission_texture.index = texture(t.emissive_texname, true);
    m.normal_texture.index = texture(t.normal_texname, false);
    if (!std::isfinite(t.shininess) || !is_finite(m.emission)) throw InputError(fmt::format("{}: material '{}' has NaN values", path, t.name));
    scene.materials.push_back(std::move(m));
  }
  int default_material = -1;

  // Triangles grouped by material across all shapes.
  std::map<int, Mesh> by_material;
  std::map<int, std::map<std::tuple<int, int, int>, uint32_t>> vertex_ids;
  const size_t nv = attrib.vertices.size() / 3, nn = attrib.normals.size() / 3, nt = attrib.texcoords.size() / 2;
  for (const tinyobj::shape_t& sh : shapes) {
    size_t offset = 0;
    for (size_t f = 0; f < sh.mesh.num_face_vertices.size(); ++f) {
      const size_t fv = sh.mesh.num_face_vertices[f];
      if (fv != 3) {
        offset += fv;
        continue;  // degenerate faces the triangulator could not split
      }
      int mat = f < sh.mesh.material_ids.size() ? sh.mesh.material_ids[f] : -1;
      if (mat >= int(mtls.size())) mat = -1;
      Mesh& mesh = by_material[mat];
      auto& ids = vertex_ids[mat];
      for (size_t k = 0; k < 3; ++k) {
        const tinyobj::index_t ix = sh.mesh.indices[offset + k];
        if (ix.vertex_index < 0 || size_t(ix.vertex_index) >= nv)
          throw InputError(fmt::format("{}: shape '{}' face {}: vertex index {} is out of range (1..{})", path, sh.name, f, ix.vertex_index + 1, nv));
        if (ix.normal_index >= 0 && size_t(ix.normal_index) >= nn)
          throw InputError(fmt::format("{}: shape '{}' face {}: normal index {} is out of range", path, sh.name, f, ix.normal_index + 1));
        if (ix.texcoord_index >= 0 && size_t(ix.texcoord_index) >= nt)
          throw InputError(fmt::format("{}: shape '{}' face {}: texture index {} is out of range", path, sh.name, f, ix.texcoord_index + 1));
        const auto key = std::make_tuple(ix.vertex_index, ix.normal_index, ix.texcoord_index);
        auto it = ids.find(key);
        if (it == ids.end()) {
          const size_t v = size_t(ix.vertex_index);
          mesh.positions.push_back({attrib.vertices[3 * v], attrib.vertices[3 * v + 1], attrib.vertices[3 * v + 2]});
          if (ix.normal_index >= 0) {
            const size_t n = size_t(ix.normal_index);
            mesh.normals.push_back({attrib.normals[3 * n], attrib.normals[3 * n + 1], attrib.normals[3 * n + 2]});
          } else {
            mesh.normals.push_back({0, 0, 0});  // zero: the geometric normal there
          }
          if (ix.texcoord_index >= 0) {
            const size_t t = size_t(ix.texcoord_index);
            // OBJ's v runs up the image; facet's (glTF's) down.
            mesh.uvs.push_back({attrib.texcoords[2 * t], 1.0f - attrib.texcoords[2 * t + 1]});
          } else {
            mesh.uvs.push_back({0, 0});
          }
          it = ids.emplace(key, uint32_t(mesh.positions.size() - 1)).first;
        }
        mesh.indices.push_back(it->second);
      }
      offset += fv;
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
