// glTF 2.0: small files generated here cover each supported feature (accessors and buffers,
// node hierarchies with TRS and matrices, instancing, cameras, KHR_lights_punctual, textures with
// sampler wrap modes, the material mapping with KHR_materials_*), malformed files are refused
// with one-line errors, and the real models in ../shared/data/gltf load and render.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "facet/error.h"
#include "facet/image/image.h"
#include "facet/math/numeric.h"
#include "facet/render/accel.h"
#include "facet/render/integrator.h"
#include "facet/scene/load.h"
#include "support/files.h"

namespace facet {
namespace {

using nlohmann::json;

// A unit quad in the xy plane facing +z: positions, normals, UVs (float) and uint16 indices.
std::string quad_buffer() {
  const float pos[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  const float nrm[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const float uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
  const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
  std::string b(140, '\0');
  std::memcpy(b.data(), pos, 48);
  std::memcpy(b.data() + 48, nrm, 48);
  std::memcpy(b.data() + 96, uv, 32);
  std::memcpy(b.data() + 128, idx, 12);
  return b;
}

json feature_gltf() {
  json g;
  g["asset"] = {{"version", "2.0"}};
  g["extensionsUsed"] = {"KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_materials_clearcoat", "KHR_materials_sheen",
                         "KHR_materials_specular", "KHR_materials_anisotropy", "KHR_materials_ior"};
  g["buffers"] = json::array({{{"byteLength", 140}, {"uri", "data:application/octet-stream;base64," + test::base64(quad_buffer())}}});
  g["bufferViews"] = json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 128}}, {{"buffer", 0}, {"byteOffset", 128}, {"byteLength", 12}}});
  g["accessors"] = json::array({
      {{"bufferView", 0}, {"byteOffset", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}, {"min", {-1, -1, 0}}, {"max", {1, 1, 0}}},
      {{"bufferView", 0}, {"byteOffset", 48}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
      {{"bufferView", 0}, {"byteOffset", 96}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
      {{"bufferView", 1}, {"byteOffset", 0}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}},
  });
  g["meshes"] = json::array({{{"name", "quad"}, {"primitives", json::array({{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}}, {"indices", 3}, {"material", 0}}})}}});
  g["images"] = json::array({{{"uri", "tex.png"}}});
  g["samplers"] = json::array({{{"wrapS", 33071}, {"wrapT", 33648}, {"magFilter", 9728}}});
  g["textures"] = json::array({{{"source", 0}, {"sampler", 0}}, {{"source", 0}}});
  g["materials"] = json::array({{
      {"name", "everything"},
      {"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.6, 0.7, 1.0}}, {"metallicFactor", 0.25}, {"roughnessFactor", 0.6},
                                {"baseColorTexture", {{"index", 0}}}, {"metallicRoughnessTexture", {{"index", 1}}}}},
      {"normalTexture", {{"index", 1}, {"scale", 0.5}}},
      {"emissiveFactor", {1.0, 0.5, 0.25}},
      {"extensions",
       {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4.0}}},
        {"KHR_materials_clearcoat", {{"clearcoatFactor", 0.8}, {"clearcoatRoughnessFactor", 0.2}}},
        {"KHR_materials_sheen", {{"sheenColorFactor", {0.5, 0.25, 0.25}}}},
        {"KHR_materials_specular", {{"specularFactor", 0.5}}},
        {"KHR_materials_anisotropy", {{"anisotropyStrength", 0.7}}},
        {"KHR_materials_ior", {{"ior", 1.5}}}}},
  }});
  g["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.01}}}}});
  g["extensions"] = {{"KHR_lights_punctual", {{"lights", json::array({{{"type", "spot"}, {"color", {1.0, 0.5, 0.25}}, {"intensity", 8.0},
                                                                           {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.4}}}}})}}}};
  const double s = std::sqrt(0.5);
  g["nodes"] = json::array({
      {{"name", "parent"}, {"mesh", 0}, {"translation", {2, 0, 0}}, {"children", {1}}},
      {{"name", "child"}, {"mesh", 0}, {"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 3, 0, 1}}},  // column-major: scale 2, then up 3
      {{"name", "camera"}, {"camera", 0}, {"translation", {0, 0, 10}}},
      {{"name", "light"}, {"translation", {0, 5, 0}}, {"rotation", {-s, 0, 0, s}},  // −90° about x: −z → −y
       {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
  });
  g["scenes"] = json::array({{{"nodes", {0, 2, 3}}}});
  g["scene"] = 0;
  return g;
}

std::string write_gltf(const std::string& dir, const json& g, const std::string& name = "test.gltf") {
  Image tex(2, 2);
  tex.pixels = {Rgb(1.0f), Rgb(0.5f), Rgb(0.25f), Rgb(0.0f)};
  write_png(dir + "tex.png", tex, 0, ToneMap::clamp);
  return test::write_text(dir + name, g.dump(2));
}

TEST(Gltf, EveryFeatureOfTheGeneratedFileLoads) {
  const std::string d = test::temp_dir("gltf");
  const LoadedScene ls = load_scene(write_gltf(d, feature_gltf()));
  const Scene& s = ls.scene;
  // One mesh shared by two nodes (instancing), placed by the hierarchy.
  ASSERT_EQ(s.meshes.size(), 1u);
  ASSERT_EQ(s.instances.size(), 2u);
  EXPECT_EQ(s.instances[0].mesh, s.instances[1].mesh);
  const Vec3 c = s.instances[1].to_world.point({1, 1, 0});  // parent (translate 2) ∘ child (scale 2, up 3)
  EXPECT_NEAR(c.x, 4, 1e-5f);
  EXPECT_NEAR(c.y, 5, 1e-5f);
  const Mesh& m = s.meshes[0];
  EXPECT_EQ(m.triangle_count(), 2u);
  EXPECT_EQ(m.uvs.size(), 4u);
  ASSERT_EQ(m.tangents.size(), 4u);  // computed from the UVs: u runs along +x
  EXPECT_NEAR(m.tangents[0][0], 1, 1e-5f);
  // v runs down the image (glTF), the normal map's +y up: the bitangent n × t · w is +y, w = +1.
  for (const auto& t : m.tangents) EXPECT_EQ(t[3], 1.0f);
  // The camera.
  ASSERT_TRUE(ls.has_camera);
  EXPECT_NEAR(s.camera.position.z, 10, 1e-5f);
  EXPECT_NEAR(s.camera.look_at.z, 9, 1e-5f);
  EXPECT_NEAR(s.camera.fov_deg, 0.5f * 180 / kPi, 1e-4f);
  // The spot light, pointing down.
  ASSERT_EQ(s.lights.size(), 1u);
  const Light& l = s.lights[0];
  EXPECT_EQ(l.kind, Light::Kind::spot);
  EXPECT_NEAR(l.direction.y, -1, 1e-5f);
  EXPECT_NEAR(l.position.y, 5, 1e-5f);
  EXPECT_FLOAT_EQ(l.intensity.g, 4.0f);
  EXPECT_NEAR(l.cos_outer, std::cos(0.4f), 1e-6f);
  // The material mapping (docs/scene-format.md).
  ASSERT_EQ(s.materials.size(), 1u);
  const Material& mat = s.materials[0];
  const DisneyMaterial& dm = mat.spec.material;
  EXPECT_FLOAT_EQ(dm.base_color.g, 0.6f);
  EXPECT_FLOAT_EQ(dm.metallic, 0.25f);
  EXPECT_FLOAT_EQ(dm.roughness, 0.6f);
  EXPECT_NEAR(dm.specular, 0.25f, 1e-6f);  // F0 = 0.04 · 0.5 = 0.08 · specular
  EXPECT_NEAR(dm.clearcoat, 0.8f, 1e-6f);
  EXPECT_NEAR(dm.clearcoat_gloss, (0.1f - 0.04f) / 0.099f, 1e-5f);  // α = 0.2² in both
  // KHR sheen is glTF's own fibre layer (bsdf/sheen.h), not Disney's sheen.
  EXPECT_FLOAT_EQ(dm.khr_sheen_color.r, 0.5f);
  EXPECT_FLOAT_EQ(dm.khr_sheen_color.g, 0.25f);
  EXPECT_FLOAT_EQ(dm.khr_sheen_roughness, 0.0f);  // the spec's default
  EXPECT_EQ(dm.sheen, 0.0f);
  EXPECT_NEAR(dm.anisotropic, 0.7f, 1e-6f);
  EXPECT_FLOAT_EQ(mat.emission.r, 4.0f);
  EXPECT_FLOAT_EQ(mat.emission.b, 1.0f);
  EXPECT_FLOAT_EQ(mat.normal_scale, 0.5f);
  // Textures: the base colour (sRGB, clamp × mirror, nearest) and one linear texture shared by
  // metallic-roughness and the normal map.
  ASSERT_EQ(s.textures.size(), 2u);
  const Texture& base = s.textures[size_t(mat.base_color_texture.index)];
  EXPECT_EQ(base.wrap_s, Wrap::clamp_to_edge);
  EXPECT_EQ(base.wrap_t, Wrap::mirrored_repeat);
  EXPECT_TRUE(base.nearest);
  EXPECT_EQ(mat.metallic_roughness_texture.index, mat.normal_texture.index);
  const Texture& lin = s.textures[size_t(mat.normal_texture.index)];
  EXPECT_EQ(lin.wrap_s, Wrap::repeat);
  EXPECT_NEAR(base.texel(1, 0)[0], 0.5f, 0.01f);          // sRGB 0.5 encoded, decoded back
  EXPECT_NEAR(lin.texel(1, 0)[0], 0.7354f, 0.005f);      // the same byte, not decoded

  RenderSettings st;
  st.width = 24, st.height = 24, st.spp = 2;
  for (const Rgb& p : render(s, st).pixels) ASSERT_TRUE(is_finite(p));
}

TEST(Gltf, OrthographicCameraDefaultMaterialAndNoIndices) {
  const std::string d = test::temp_dir("gltf-ortho");
  json g = feature_gltf();
  g["cameras"] = json::array({{{"type", "orthographic"}, {"orthographic", {{"xmag", 3}, {"ymag", 2}, {"znear", 0.1}, {"zfar", 100}}}}});
  g["meshes"][0]["primitives"][0].erase("material");
  g["meshes"][0]["primitives"][0].erase("indices");
  g["accessors"][0]["count"] = 3;  // three vertices, one triangle, no index buffer
  g["accessors"][1]["count"] = 3;
  g["accessors"][2]["count"] = 3;
  const LoadedScene ls = load_scene(write_gltf(d, g));
  EXPECT_EQ(ls.scene.camera.kind, Camera::Kind::orthographic);
  EXPECT_FLOAT_EQ(ls.scene.camera.ortho_height, 4);
  EXPECT_EQ(ls.scene.meshes[0].triangle_count(), 1u);
  const DisneyMaterial& dm = ls.scene.materials[size_t(ls.scene.meshes[0].material)].spec.material;
  EXPECT_FLOAT_EQ(dm.metallic, 1.0f);  // the spec's default material
  EXPECT_FLOAT_EQ(dm.roughness, 1.0f);
}

// A second buffer: sparse indices (uint16 1, 3), their values (two float3), a morph target's
// position deltas (0, 0, 1) for the quad's four vertices.
json with_sparse_and_morph_buffer(json g) {
  std::string b(76, '\0');
  const uint16_t idx[2] = {1, 3};
  const float values[6] = {2, -1, 0.5f, -1, 2, 0.5f};
  const float delta[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  std::memcpy(b.data(), idx, 4);
  std::memcpy(b.data() + 4, values, 24);
  std::memcpy(b.data() + 28, delta, 48);
  g["buffers"].push_back({{"byteLength", 76}, {"uri", "data:application/octet-stream;base64," + test::base64(b)}});
  g["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 0}, {"byteLength", 4}});   // 2: sparse indices
  g["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 4}, {"byteLength", 24}});  // 3: sparse values
  g["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 28}, {"byteLength", 48}}); // 4: morph deltas
  return g;
}

// Sparse accessors (glTF 2.0 §3.6.2.3): the substitutions over the base view, or over zeros without
// one; bad sparse indices are one-line errors naming the accessor.
TEST(Gltf, SparseAccessorsSubstituteTheirValues) {
  const std::string d = test::temp_dir("gltf-sparse");
  json g = with_sparse_and_morph_buffer(feature_gltf());
  const json sparse = {{"count", 2}, {"indices", {{"bufferView", 2}, {"componentType", 5123}}}, {"values", {{"bufferView", 3}}}};
  g["accessors"][0]["sparse"] = sparse;
  LoadedScene ls = load_scene(write_gltf(d, g));
  const std::vector<Vec3>& p = ls.scene.meshes[0].positions;
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].x, -1.0f);  // the base
  EXPECT_EQ(p[1].x, 2.0f);
  EXPECT_EQ(p[1].y, -1.0f);
  EXPECT_EQ(p[1].z, 0.5f);  // substituted
  EXPECT_EQ(p[2].x, 1.0f);
  EXPECT_EQ(p[2].y, 1.0f);
  EXPECT_EQ(p[3].x, -1.0f);
  EXPECT_EQ(p[3].y, 2.0f);
  EXPECT_EQ(p[3].z, 0.5f);
  // Without a buffer view the base is zeros.
  g["accessors"][0].erase("bufferView");
  ls = load_scene(write_gltf(d, g));
  EXPECT_EQ(ls.scene.meshes[0].positions[0].x, 0.0f);
  EXPECT_EQ(ls.scene.meshes[0].positions[3].y, 2.0f);
  for (const auto& [edit, expect] : std::vector<std::pair<std::function<void(json&)>, std::string>>{
           {[](json& a) { a["sparse"]["count"] = 9; }, "sparse count 9 is not in [1, 4]"},
           {[](json& a) { a["sparse"]["indices"]["componentType"] = 5126; }, "sparse indices must be unsigned"},
           {[](json& a) { a["sparse"]["indices"]["byteOffset"] = 2; }, "sparse indices: reads past the end of its buffer view"},
           {[](json& a) { a["sparse"]["values"]["bufferView"] = 9; }, "buffer view 9 does not exist"},
       }) {
    json bad = with_sparse_and_morph_buffer(feature_gltf());
    bad["accessors"][0]["sparse"] = sparse;
    edit(bad["accessors"][0]);
    const std::string path = write_gltf(d, bad);
    try {
      load_scene(path);
      ADD_FAILURE() << expect;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("accessor 0"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  }
}

// Morph targets at their weights (§3.7.2.2): the mesh's default weights, a node's own weights
// over them; a weight of 0 is the base shape.
TEST(Gltf, MorphTargetsAreAppliedAtTheirDefaultWeights) {
  const std::string d = test::temp_dir("gltf-morph");
  json g = with_sparse_and_morph_buffer(feature_gltf());
  g["accessors"].push_back({{"bufferView", 4}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}});
  const int target = int(g["accessors"].size()) - 1;
  g["meshes"][0]["primitives"][0]["targets"] = json::array({{{"POSITION", target}}});
  g["meshes"][0]["weights"] = {0.25};
  LoadedScene ls = load_scene(write_gltf(d, g));
  for (const Vec3& p : ls.scene.meshes[0].positions) EXPECT_FLOAT_EQ(p.z, 0.25f);
  bool said = false;
  for (const std::string& n : ls.notes) said = said || n.find("morph targets at their weights") != std::string::npos;
  EXPECT_TRUE(said);
  for (auto& n : g["nodes"])
    if (n.contains("mesh")) n["weights"] = {1.0};
  ls = load_scene(write_gltf(d, g));
  for (const Vec3& p : ls.scene.meshes[0].positions) EXPECT_FLOAT_EQ(p.z, 1.0f);
  g["meshes"][0]["weights"] = {0.0};
  for (auto& n : g["nodes"]) n.erase("weights");
  ls = load_scene(write_gltf(d, g));
  for (const Vec3& p : ls.scene.meshes[0].positions) EXPECT_FLOAT_EQ(p.z, 0.0f);
}

// Strips and fans become triangles in the spec's order: a strip's odd triangles swap their first
// two vertices (winding kept), a fan turns about vertex 0; degenerate triangles are dropped.
TEST(Gltf, TriangleStripsAndFansBecomeTriangles) {
  const std::string d = test::temp_dir("gltf-strip");
  for (const int mode : {5, 6}) {
    json g = feature_gltf();
    g["meshes"][0]["primitives"][0].erase("indices");
    g["meshes"][0]["primitives"][0]["mode"] = mode;
    const LoadedScene ls = load_scene(write_gltf(d, g));
    const std::vector<uint32_t> want = mode == 5 ? std::vector<uint32_t>{0, 1, 2, 2, 1, 3} : std::vector<uint32_t>{0, 1, 2, 0, 2, 3};
    EXPECT_EQ(ls.scene.meshes[0].indices, want) << "mode " << mode;
  }
}

// What --info prints: the counts, and every approximation and omission, one line each.
TEST(Gltf, InfoListsWhatWasApproximatedAndIgnored) {
  const std::string d = test::temp_dir("gltf-info");
  json g = feature_gltf();
  g["extensionsUsed"].push_back("KHR_materials_iridescence");
  g["materials"][0]["extensions"]["KHR_materials_iridescence"] = {{"iridescenceFactor", 1.0}};
  g["materials"][0]["occlusionTexture"] = {{"index", 0}};
  g["animations"] = json::array({{{"channels", json::array()}, {"samplers", json::array()}}});
  const LoadedScene ls = load_scene(write_gltf(d, g));
  const std::string info = scene_info("test.gltf", ls);
  for (const char* want : {"geometry: 1 meshes, 2 instances, 4 triangles", "approximated: materials[0] ('everything'): KHR_materials_clearcoat",
                           "approximated: materials[0] ('everything'): KHR_materials_sheen", "approximated: materials[0] ('everything'): KHR_materials_anisotropy",
                           "ignored: materials[0] ('everything'): KHR_materials_iridescence", "ignored: extension KHR_materials_iridescence",
                           "ignored: materials[0] ('everything'): occlusionTexture", "ignored: 1 animations"})
    EXPECT_NE(info.find(want), std::string::npos) << "missing: " << want << "\n" << info;
}

// EXT_mesh_gpu_instancing: a node's mesh once per TRANSLATION/ROTATION/SCALE element, each T·R·S
// and then the node's transform; attributes of different counts are refused.
TEST(Gltf, GpuInstancingPlacesOneInstancePerElement) {
  const std::string d = test::temp_dir("gltf-gpu-instancing");
  json g = feature_gltf();
  const float t[9] = {0, 0, 0, 10, 0, 0, 0, 20, 0};
  const float sc[9] = {1, 1, 1, 2, 2, 2, 1, 1, 3};
  std::string b(reinterpret_cast<const char*>(t), 36);
  b.append(reinterpret_cast<const char*>(sc), 36);
  g["buffers"].push_back({{"byteLength", 72}, {"uri", "data:application/octet-stream;base64," + test::base64(b)}});
  g["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 0}, {"byteLength", 72}});
  g["accessors"].push_back({{"bufferView", 2}, {"byteOffset", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}});
  g["accessors"].push_back({{"bufferView", 2}, {"byteOffset", 36}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}});
  g["extensionsUsed"].push_back("EXT_mesh_gpu_instancing");
  g["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"] = {{"attributes", {{"TRANSLATION", 4}, {"SCALE", 5}}}};
  const LoadedScene ls = load_scene(write_gltf(d, g));
  ASSERT_EQ(ls.scene.instances.size(), 4u);  // three from the instanced parent, one from its child
  // The parent node translates by (2, 0, 0): element 1 puts the quad's corner (1, 1, 0) at 2 + 10 + 2·1.
  const Vec3 p1 = ls.scene.instances[1].to_world.point({1, 1, 0});
  EXPECT_NEAR(p1.x, 14, 1e-5f);
  EXPECT_NEAR(p1.y, 2, 1e-5f);
  const Vec3 p2 = ls.scene.instances[2].to_world.point({1, 1, 1});
  EXPECT_NEAR(p2.y, 21, 1e-5f);
  EXPECT_NEAR(p2.z, 3, 1e-5f);
  g["accessors"][5]["count"] = 2;
  try {
    load_scene(write_gltf(d, g));
    ADD_FAILURE() << "mismatched instancing attributes were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("EXT_mesh_gpu_instancing"), std::string::npos) << e.what();
  }
}

TEST(Gltf, MalformedFilesGiveOneLineErrors) {
  const std::string d = test::temp_dir("gltf-bad");
  struct Case {
    const char* name;
    std::function<void(json&)> edit;
    const char* expect;
  };
  const std::vector<Case> cases = {
      {"accessor past its buffer", [](json& g) { g["accessors"][0]["count"] = 400; }, "accessor 0"},
      {"index past the vertices", [](json& g) { g["accessors"][0]["count"] = 2; g["accessors"][1]["count"] = 2; g["accessors"][2]["count"] = 2; }, "past the 2 vertices"},
      {"missing material", [](json& g) { g["meshes"][0]["primitives"][0]["material"] = 7; }, "material"},
      {"missing node", [](json& g) { g["scenes"][0]["nodes"] = {9}; }, "node"},
      {"missing image file", [](json& g) { g["images"][0]["uri"] = "nope.png"; }, "no such file: "},
      {"bad version", [](json& g) { g["asset"]["version"] = 2; }, ""},
      {"cycle", [](json& g) { g["nodes"][1]["children"] = {0}; }, ""},
      {"no position", [](json& g) { g["meshes"][0]["primitives"][0]["attributes"].erase("POSITION"); }, "POSITION"},
      {"out of range factor", [](json& g) { g["materials"][0]["pbrMetallicRoughness"]["metallicFactor"] = 3; }, "metallicFactor"},
      {"required extension", [](json& g) {
         g["extensionsUsed"] = {"KHR_materials_pbrSpecularGlossiness"};
         g["extensionsRequired"] = {"KHR_materials_pbrSpecularGlossiness"};
       }, "extensionsRequired: KHR_materials_pbrSpecularGlossiness is not implemented"},
  };
  for (const Case& c : cases) {
    json g = feature_gltf();
    c.edit(g);
    const std::string path = write_gltf(d, g);
    try {
      load_scene(path);
      ADD_FAILURE() << c.name << ": no error";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << c.name << ": " << msg;
      EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << c.name << ": " << msg;
    }
  }
  // Truncated and garbage files, text and binary.
  const std::string text = feature_gltf().dump();
  for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"trunc.gltf", text.substr(0, text.size() / 2)}, {"garbage.glb", "glTF\x02\0\0\0garbage"}, {"empty.glb", ""}}) {
    const std::string path = test::write_text(d + name, bytes);
    try {
      load_scene(path);
      ADD_FAILURE() << name << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

// A required extension facet implements is loaded; UnlitTest (which requires KHR_materials_unlit)
// is refused rather than rendered shaded.
TEST(Gltf, RequiredExtensionsAreHonoured) {
  const std::string d = test::temp_dir("gltf-required");
  json g = feature_gltf();
  g["extensionsUsed"] = {"KHR_materials_emissive_strength"};
  g["extensionsRequired"] = {"KHR_materials_emissive_strength"};
  EXPECT_NO_THROW(load_scene(write_gltf(d, g)));
  // An extension facet does not implement, required: refused, naming it.
  g["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  g["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  try {
    load_scene(write_gltf(d, g));
    ADD_FAILURE() << "a required KHR_draco_mesh_compression was not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("KHR_draco_mesh_compression"), std::string::npos) << e.what();
  }
  // UnlitTest requires KHR_materials_unlit, which facet implements.
  const std::string data = test::shared_data();
  if (data.empty()) return;
  const LoadedScene ls = load_scene(data + "/gltf/UnlitTest/UnlitTest.gltf");
  ASSERT_FALSE(ls.scene.materials.empty());
  EXPECT_TRUE(ls.scene.materials[0].unlit);
}

// Two quads side by side whose UVs mirror about their shared edge (as a symmetric model's halves):
// the shared vertices are split, each half keeps its own handedness, and the tangents follow u.
TEST(Gltf, ComputedTangentsSplitAMirroredSeam) {
  Mesh m;
  m.positions = {{-1, -1, 0}, {0, -1, 0}, {0, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {1, 1, 0}};
  m.normals.assign(6, Vec3{0, 0, 1});
  // Left half: u rises to the right; right half: u falls to the right (mirrored). v down the image.
  m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}, {0, 1}, {0, 0}};
  m.indices = {0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2};
  m.compute_tangents();
  ASSERT_EQ(m.positions.size(), 8u);  // vertices 1 and 2 are on the seam: one copy each
  ASSERT_EQ(m.tangents.size(), 8u);
  for (size_t t = 0; t < m.indices.size(); ++t) {
    const auto& tg = m.tangents[m.indices[t]];
    const bool left = t < 6;
    EXPECT_NEAR(tg[0], left ? 1.0f : -1.0f, 1e-5f) << "corner " << t;
    // The bitangent n × t · w must point up (+y) on both halves: w = +1 left, −1 right.
    EXPECT_EQ(tg[3], left ? 1.0f : -1.0f) << "corner " << t;
  }
}

// NormalTangentMirrorTest supplies MikkTSpace tangents: the ones computed without them agree in
// handedness at every corner and in direction to within a few degrees.
TEST(Gltf, ComputedTangentsMatchTheSuppliedMikkTSpaceOnes) {
  const std::string data = test::shared_data();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent";
  const LoadedScene ls = load_scene(data + "/gltf/NormalTangentMirrorTest/NormalTangentMirrorTest.gltf");
  size_t corners = 0, sign_agree = 0, close = 0;
  for (const Mesh& supplied : ls.scene.meshes) {
    if (supplied.tangents.empty() || supplied.uvs.empty()) continue;
    Mesh computed = supplied;
    computed.tangents.clear();
    computed.compute_tangents();
    ASSERT_EQ(computed.indices.size(), supplied.indices.size());
    for (size_t k = 0; k < supplied.indices.size(); ++k) {
      const auto& a = supplied.tangents[supplied.indices[k]];
      const auto& b = computed.tangents[computed.indices[k]];
      ++corners;
      sign_agree += a[3] == b[3];
      close += a[0] * b[0] + a[1] * b[1] + a[2] * b[2] > std::cos(5.0f * kPi / 180);
    }
  }
  ASSERT_GT(corners, 1000u);
  EXPECT_EQ(sign_agree, corners);
  EXPECT_GE(double(close), 0.99 * double(corners));
}

// ---- Generated files, one feature each, rendered noise-free: an unlit quad (KHR_materials_unlit:
// its radiance is its base colour exactly) filling an orthographic view, in front of a uniform
// environment of (0.1, 0.2, 0.3).

// The unit quad of quad_buffer() plus TEXCOORD_1 (constant (0.75, 0.25)) and COLOR_0 (float RGBA).
json quad_file(const json& material, bool uv1, const std::array<float, 4>& colour, bool unlit = true) {
  std::string b = quad_buffer();  // 140 bytes: positions, normals, UV0, indices (+ 4 of padding)
  const float uv1s[8] = {0.75f, 0.25f, 0.75f, 0.25f, 0.75f, 0.25f, 0.75f, 0.25f};
  float col[16];
  for (int v = 0; v < 4; ++v)
    for (int c = 0; c < 4; ++c) col[4 * v + c] = colour[size_t(c)];
  b.append(reinterpret_cast<const char*>(uv1s), 32);
  b.append(reinterpret_cast<const char*>(col), 64);
  json g;
  g["asset"] = {{"version", "2.0"}};
  g["extensionsUsed"] = {"KHR_materials_unlit", "KHR_texture_transform"};
  g["buffers"] = json::array({{{"byteLength", b.size()}, {"uri", "data:application/octet-stream;base64," + test::base64(b)}}});
  g["bufferViews"] = json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 128}},
                                  {{"buffer", 0}, {"byteOffset", 128}, {"byteLength", 12}},
                                  {{"buffer", 0}, {"byteOffset", 140}, {"byteLength", 96}}});
  g["accessors"] = json::array({
      {{"bufferView", 0}, {"byteOffset", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}, {"min", {-1, -1, 0}}, {"max", {1, 1, 0}}},
      {{"bufferView", 0}, {"byteOffset", 48}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
      {{"bufferView", 0}, {"byteOffset", 96}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
      {{"bufferView", 1}, {"byteOffset", 0}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}},
      {{"bufferView", 2}, {"byteOffset", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
      {{"bufferView", 2}, {"byteOffset", 32}, {"componentType", 5126}, {"count", 4}, {"type", "VEC4"}},
  });
  json attributes = {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}, {"COLOR_0", 5}};
  if (uv1) attributes["TEXCOORD_1"] = 4;
  g["meshes"] = json::array({{{"primitives", json::array({{{"attributes", attributes}, {"indices", 3}, {"material", 0}}})}}});
  g["images"] = json::array({{{"uri", "tex.png"}}});
  g["samplers"] = json::array({{{"wrapS", 33071}, {"wrapT", 33071}, {"magFilter", 9728}, {"minFilter", 9728}}});
  g["textures"] = json::array({{{"source", 0}, {"sampler", 0}}});
  json m = material;
  if (unlit) m["extensions"]["KHR_materials_unlit"] = json::object();
  g["materials"] = json::array({m});
  g["nodes"] = json::array({{{"mesh", 0}}});
  g["scenes"] = json::array({{{"nodes", {0}}}});
  return g;
}

// Renders the file 8 × 8 through an orthographic camera that sees the quad's middle 1.6 × 1.6.
Image render_front(const std::string& file, int spp = 1) {
  LoadedScene ls = load_scene(file);
  Scene& s = ls.scene;
  s.environment = Environment{};
  s.environment.color = Rgb(0.1f, 0.2f, 0.3f);
  s.camera.kind = Camera::Kind::orthographic;
  s.camera.position = {0, 0, 5}, s.camera.look_at = {0, 0, 0}, s.camera.up = {0, 1, 0};
  s.camera.ortho_height = 1.6f;
  RenderSettings st;
  st.width = st.height = 8, st.spp = spp;
  return render(s, st);
}

Rgb mean(const Image& img, int y0 = 0, int y1 = -1) {
  if (y1 < 0) y1 = img.height;
  Rgb sum;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < img.width; ++x) sum += img.at(x, y);
  return sum / float((y1 - y0) * img.width);
}

void expect_rgb(Rgb got, Rgb want, float tol, const std::string& what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tol) << what << " channel " << c;
}

TEST(GltfFeatures, UnlitShowsItsBaseColourTimesTheVertexColour) {
  const std::string d = test::temp_dir("gltf-unlit");
  const json m = {{"pbrMetallicRoughness", {{"baseColorFactor", {0.2, 0.4, 0.6, 1.0}}}}};
  expect_rgb(mean(render_front(write_gltf(d, quad_file(m, false, {1, 1, 1, 1})))), Rgb(0.2f, 0.4f, 0.6f), 1e-6f, "unlit");
  // COLOR_0 multiplies the base colour.
  expect_rgb(mean(render_front(write_gltf(d, quad_file(m, false, {0.5f, 1, 0, 1})))), Rgb(0.1f, 0.4f, 0.0f), 1e-6f, "COLOR_0");
  // Lit (a white dielectric): COLOR_0 (1, 0, 0) leaves green and blue only the specular reflection.
  const json white = {{"pbrMetallicRoughness", {{"baseColorFactor", {1.0, 1.0, 1.0, 1.0}}, {"metallicFactor", 0.0}}}};
  const Rgb lit = mean(render_front(write_gltf(d, quad_file(white, false, {1, 0, 0, 1}, false)), 16));
  EXPECT_GT(lit.r, 0.05f);
  // Without COLOR_0, g/r and b/r would be the environment's 2 and 3; with it, ~0.04 (Fresnel).
  EXPECT_LT(lit.g, 0.5f * lit.r);
  EXPECT_LT(lit.b, 0.5f * lit.r);
}

// tex.png is 2 × 2: (1, 0.5 / 0.25, 0) in sRGB-encoded linear values; the quad's UVs cover it.
TEST(GltfFeatures, TextureTransformOffsetAndScaleSelectATexel) {
  const std::string d = test::temp_dir("gltf-transform");
  json m = {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}};
  const Image plain = render_front(write_gltf(d, quad_file(m, false, {1, 1, 1, 1})));
  expect_rgb(plain.at(1, 1), Rgb(1.0f), 2e-3f, "top-left, untransformed");
  expect_rgb(plain.at(6, 6), Rgb(0.0f), 2e-3f, "bottom-right, untransformed");
  // u' = 0.5 u + 0.5: the right column only, 0.5 above and 0 below.
  m["pbrMetallicRoughness"]["baseColorTexture"]["extensions"]["KHR_texture_transform"] = {{"offset", {0.5, 0.0}}, {"scale", {0.5, 1.0}}};
  const Image shifted = render_front(write_gltf(d, quad_file(m, false, {1, 1, 1, 1})));
  expect_rgb(mean(shifted, 0, 4), Rgb(0.5f), 4e-3f, "top half, shifted");
  expect_rgb(mean(shifted, 4, 8), Rgb(0.0f), 2e-3f, "bottom half, shifted");
}

// TEXCOORD_1 is constant (0.75, 0.25): a texture reading it shows the top-right texel everywhere.
TEST(GltfFeatures, TexCoordOneReadsTheSecondUvSet) {
  const std::string d = test::temp_dir("gltf-uv1");
  json m = {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"texCoord", 1}}}}}};
  expect_rgb(mean(render_front(write_gltf(d, quad_file(m, true, {1, 1, 1, 1})))), Rgb(0.5f), 4e-3f, "texCoord 1");
  // KHR_texture_transform's texCoord overrides the textureInfo's.
  m["pbrMetallicRoughness"]["baseColorTexture"]["extensions"]["KHR_texture_transform"] = {{"texCoord", 0}};
  const Image img = render_front(write_gltf(d, quad_file(m, true, {1, 1, 1, 1})));
  expect_rgb(img.at(1, 1), Rgb(1.0f), 2e-3f, "texCoord overridden to 0");
  // A texCoord facet cannot read is refused, naming the material.
  m["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}, {"texCoord", 2}};
  try {
    load_scene(write_gltf(d, quad_file(m, true, {1, 1, 1, 1})));
    ADD_FAILURE() << "texCoord 2 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("materials[0]"), std::string::npos) << e.what();
  }
}

TEST(GltfFeatures, AlphaMaskCutsOutAndBlendMixesInExpectation) {
  const std::string d = test::temp_dir("gltf-alpha");
  const Rgb env(0.1f, 0.2f, 0.3f), quad(0.9f, 0.8f, 0.7f);
  json m = {{"pbrMetallicRoughness", {{"baseColorFactor", {0.9, 0.8, 0.7, 0.3}}}}, {"alphaMode", "MASK"}};
  expect_rgb(mean(render_front(write_gltf(d, quad_file(m, false, {1, 1, 1, 1})))), env, 1e-6f, "alpha 0.3 under the default cutoff 0.5");
  m["alphaCutoff"] = 0.2;
  expect_rgb(mean(render_front(write_gltf(d, quad_file(m, false, {1, 1, 1, 1})))), quad, 1e-6f, "alpha 0.3 over cutoff 0.2");
  // COLOR_0's alpha multiplies: 0.3 × 0.5 = 0.15 < 0.2.
  expect_rgb(mean(render_front(write_gltf(d, quad_file(m, false, {1, 1, 1, 0.5f})))), env, 1e-6f, "COLOR_0 alpha");
  // OPAQUE ignores alpha.
  m["alphaMode"] = "OPAQUE";
  expect_rgb(mean(render_front(write_gltf(d, quad_file(m, false, {1, 1, 1, 1})))), quad, 1e-6f, "opaque");
  // BLEND: each ray passes with probability 1 − α; 64 pixels × 64 samples, binomial standard
  // error √(α(1 − α)/4096) of the mixing weight.
  m["alphaMode"] = "BLEND";
  const Rgb got = mean(render_front(write_gltf(d, quad_file(m, false, {1, 1, 1, 1})), 64));
  const float se = std::sqrt(0.3f * 0.7f / 4096);
  for (int c = 0; c < 3; ++c) {
    const float w = (got[c] - env[c]) / (quad[c] - env[c]);  // the surface's share
    EXPECT_NEAR(w, 0.3f, 4 * se) << "blend channel " << c;
  }
  m["alphaMode"] = "HALF";
  EXPECT_THROW(load_scene(write_gltf(d, quad_file(m, false, {1, 1, 1, 1}))), InputError);
}

// clearcoatTexture (R) and sheenColorTexture (RGB) scale their factors per shading point: a
// texture transform picks tex.png's black texel (0) or its white one (1). The black texel renders
// bit-identically to the factor 0 without a texture (the same BRDF, the same random numbers);
// the white one to the factor alone.
TEST(GltfFeatures, ClearcoatAndSheenTexturesScaleTheirFactors) {
  const std::string d = test::temp_dir("gltf-lobe-textures");
  const auto picked = [](double u, double v) {
    return json{{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"offset", {u, v}}, {"scale", {0.0, 0.0}}}}}}};
  };
  const json white_texel = picked(0.25, 0.25), black_texel = picked(0.75, 0.75);
  for (const char* ext : {"KHR_materials_clearcoat", "KHR_materials_sheen"}) {
    const bool coat = std::string(ext) == "KHR_materials_clearcoat";
    const auto material = [&](double factor, const json* texture) {
      json e = coat ? json{{"clearcoatFactor", factor}, {"clearcoatRoughnessFactor", 0.1}} : json{{"sheenColorFactor", {factor, factor, factor}}};
      if (texture) e[coat ? "clearcoatTexture" : "sheenColorTexture"] = *texture;
      return json{{"pbrMetallicRoughness", {{"baseColorFactor", {0.3, 0.3, 0.3, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.5}}},
                  {"extensions", {{ext, e}}}};
    };
    const auto image = [&](const json& m) {
      json g = quad_file(m, false, {1, 1, 1, 1}, false);
      g["extensionsUsed"].push_back(ext);
      return render_front(write_gltf(d, g), 4);
    };
    const Image off = image(material(0.0, nullptr)), on = image(material(1.0, nullptr));
    const Image black = image(material(1.0, &black_texel)), white = image(material(1.0, &white_texel));
    EXPECT_EQ(black.pixels, off.pixels) << ext;
    EXPECT_EQ(white.pixels, on.pixels) << ext;
    EXPECT_NE(on.pixels, off.pixels) << ext << ": the lobe changes the image";
  }
}

// sheenRoughnessTexture's alpha scales sheenRoughnessFactor per shading point (a second texture,
// rough.png: alpha 1 at the texel the transform picks first, 0 at the other); both renders are
// bit-identical to the factor alone and to roughness 0, which differ from each other. A sheen
// factor out of [0, 1] is refused.
TEST(GltfFeatures, SheenRoughnessTextureScalesItsFactorFromAlpha) {
  const std::string d = test::temp_dir("gltf-sheen-roughness");
  write_png16(d + "rough.png", 2, 2, 4, {65535, 65535, 65535, 65535, 0, 0, 0, 0, 0, 0, 0, 0, 65535, 65535, 65535, 0});
  const auto picked = [](double u, double v) {
    return json{{"index", 1}, {"extensions", {{"KHR_texture_transform", {{"offset", {u, v}}, {"scale", {0.0, 0.0}}}}}}};
  };
  const auto material = [&](double roughness, const json* texture) {
    json e = {{"sheenColorFactor", {1.0, 0.8, 0.6}}, {"sheenRoughnessFactor", roughness}};
    if (texture) e["sheenRoughnessTexture"] = *texture;
    return json{{"pbrMetallicRoughness", {{"baseColorFactor", {0.3, 0.3, 0.3, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.5}}},
                {"extensions", {{"KHR_materials_sheen", e}}}};
  };
  const auto file = [&](const json& m) {
    json g = quad_file(m, false, {1, 1, 1, 1}, false);
    g["extensionsUsed"].push_back("KHR_materials_sheen");
    g["images"].push_back({{"uri", "rough.png"}});
    g["textures"].push_back({{"source", 1}, {"sampler", 0}});
    return write_gltf(d, g);
  };
  const json opaque = picked(0.25, 0.25), clear = picked(0.75, 0.75);
  const Image factor = render_front(file(material(0.8, nullptr)), 4), zero = render_front(file(material(0.0, nullptr)), 4);
  EXPECT_EQ(render_front(file(material(0.8, &opaque)), 4).pixels, factor.pixels);
  EXPECT_EQ(render_front(file(material(0.8, &clear)), 4).pixels, zero.pixels);
  EXPECT_NE(factor.pixels, zero.pixels) << "sheen roughness changes the image";
  const LoadedScene ls = load_scene(file(material(0.8, &opaque)));
  EXPECT_TRUE(ls.scene.materials[0].sheen_roughness_texture.valid());
  EXPECT_FLOAT_EQ(ls.scene.materials[0].spec.material.khr_sheen_roughness, 0.8f);
  json bad = material(0.8, nullptr);
  bad["extensions"]["KHR_materials_sheen"]["sheenColorFactor"] = {1.5, 0.0, 0.0};
  try {
    load_scene(file(bad));
    ADD_FAILURE() << "a sheen colour of 1.5 loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sheenColorFactor 1.5 is not in [0, 1]"), std::string::npos) << e.what();
  }
}

// clearcoatNormalTexture tilts the coat's own normal per shading point, in the mesh's tangent
// space: tex.png's white texel is the tangent-space normal (1, 1, 1)/√3. At scale 0 the map is
// flat and the render is bit-identical to the material without it; at scale 1 the coat's
// highlight moves and the image changes; with no coat the coat normal changes nothing.
TEST(GltfFeatures, ClearcoatNormalTextureTiltsTheCoat) {
  const std::string d = test::temp_dir("gltf-coat-normal");
  const auto material = [&](double coat, const json* normal) {
    json e = {{"clearcoatFactor", coat}, {"clearcoatRoughnessFactor", 0.1}};
    if (normal) e["clearcoatNormalTexture"] = *normal;
    return json{{"pbrMetallicRoughness", {{"baseColorFactor", {0.3, 0.3, 0.3, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.5}}},
                {"extensions", {{"KHR_materials_clearcoat", e}}}};
  };
  const auto image = [&](const json& m) {
    json g = quad_file(m, false, {1, 1, 1, 1}, false);
    g["extensionsUsed"].push_back("KHR_materials_clearcoat");
    return render_front(write_gltf(d, g), 4);
  };
  const json white = {{"index", 0}, {"scale", 1.0}, {"extensions", {{"KHR_texture_transform", {{"offset", {0.25, 0.25}}, {"scale", {0.0, 0.0}}}}}}};
  json flat = white;
  flat["scale"] = 0.0;
  const Image none = image(material(1.0, nullptr));
  EXPECT_EQ(image(material(1.0, &flat)).pixels, none.pixels);
  EXPECT_NE(image(material(1.0, &white)).pixels, none.pixels);
  EXPECT_EQ(image(material(0.0, &white)).pixels, image(material(0.0, nullptr)).pixels);
  // --info says what it does.
  json g = quad_file(material(1.0, &white), false, {1, 1, 1, 1}, false);
  g["extensionsUsed"].push_back("KHR_materials_clearcoat");
  const LoadedScene ls = load_scene(write_gltf(d, g));
  bool said = false;
  for (const std::string& n : ls.notes) said = said || n.find("clearcoatNormalTexture tilts the coat") != std::string::npos;
  EXPECT_TRUE(said);
}

// KHR_materials_transmission, _volume and _ior: the factor is specTrans, a surface without a
// volume is thin-walled, one with a thickness is solid glass with Beer–Lambert absorption from
// attenuationColor/Distance; transmissionTexture (R) scales the factor per shading point.
TEST(GltfFeatures, TransmissionVolumeAndIor) {
  const std::string d = test::temp_dir("gltf-transmission");
  const auto material = [](const json& ext) {
    return json{{"pbrMetallicRoughness", {{"baseColorFactor", {0.9, 0.9, 0.9, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.3}}},
                {"extensions", ext}};
  };
  const auto load = [&](const json& m) {
    json g = quad_file(m, false, {1, 1, 1, 1}, false);
    for (const char* e : {"KHR_materials_transmission", "KHR_materials_volume", "KHR_materials_ior"}) g["extensionsUsed"].push_back(e);
    return load_scene(write_gltf(d, g)).scene;
  };
  const Scene thin = load(material({{"KHR_materials_transmission", {{"transmissionFactor", 0.75}}}}));
  const DisneyMaterial& t = thin.materials[0].spec.material;
  EXPECT_FLOAT_EQ(t.spec_trans, 0.75f);
  EXPECT_TRUE(t.thin);
  EXPECT_FLOAT_EQ(t.ior, 1.5f);
  const Scene solid = load(material({{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                                     {"KHR_materials_ior", {{"ior", 1.33}}},
                                     {"KHR_materials_volume", {{"thicknessFactor", 0.1}, {"attenuationColor", {0.5, 0.25, 1.0}}, {"attenuationDistance", 2.0}}}}));
  const Material& sm = solid.materials[0];
  EXPECT_FALSE(sm.spec.material.thin);
  EXPECT_FLOAT_EQ(sm.spec.material.ior, 1.33f);
  EXPECT_NEAR(sm.absorption.r, std::log(2.0f) / 2, 1e-6f);  // exp(−σ·2) = 0.5
  EXPECT_NEAR(sm.absorption.g, std::log(4.0f) / 2, 1e-6f);
  EXPECT_FLOAT_EQ(sm.absorption.b, 0.0f);
  // Malformed volumes are one-line errors naming the material.
  json g = quad_file(material({{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                               {"KHR_materials_volume", {{"thicknessFactor", 1.0}, {"attenuationDistance", -1.0}}}}),
                     false, {1, 1, 1, 1}, false);
  const std::string bad = write_gltf(d, g, "bad.gltf");
  try {
    load_scene(bad);
    ADD_FAILURE() << "a negative attenuationDistance loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("attenuationDistance -1 is not > 0"), std::string::npos) << e.what();
  }
  // Rendered: the transmissive quad shows the background through it, so it differs from the
  // opaque one, and the texture picks between the two.
  const auto picked = [](double u, double v) {
    return json{{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"offset", {u, v}}, {"scale", {0.0, 0.0}}}}}}};
  };
  const auto image = [&](const json& ext) {
    json q = quad_file(material(ext), false, {1, 1, 1, 1}, false);
    for (const char* e : {"KHR_materials_transmission"}) q["extensionsUsed"].push_back(e);
    return render_front(write_gltf(d, q), 4);
  };
  const Image off = image({{"KHR_materials_transmission", {{"transmissionFactor", 0.0}}}});
  const Image on = image({{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}}});
  const Image black = image({{"KHR_materials_transmission", {{"transmissionFactor", 1.0}, {"transmissionTexture", picked(0.75, 0.75)}}}});
  const Image white = image({{"KHR_materials_transmission", {{"transmissionFactor", 1.0}, {"transmissionTexture", picked(0.25, 0.25)}}}});
  EXPECT_NE(on.pixels, off.pixels);
  // The black texel (0) is the opaque material; the white one (1) the factor alone. The BSDF is
  // built per hit for the textured ones, from the same parameters: equal to float precision.
  double d_off = 0, d_on = 0;
  for (size_t i = 0; i < on.pixels.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      d_off = std::max(d_off, double(std::abs(black.pixels[i][c] - off.pixels[i][c])));
      d_on = std::max(d_on, double(std::abs(white.pixels[i][c] - on.pixels[i][c])));
    }
  }
  EXPECT_LT(d_off, 1e-5);
  EXPECT_LT(d_on, 1e-5);
}

// The spec's own example: offset (0, 1), rotation π/2, scale 0.5 uses the lower-left quadrant of
// the image, rotated clockwise 90°: UV (0, 0) → (0, 1), (1, 0) → (0, 0.5), (0, 1) → (0.5, 1).
TEST(GltfFeatures, TextureTransformFollowsTheSpecsExample) {
  TextureSlot t;
  t.index = 0;
  t.set_transform({0, 1}, kPi / 2, {0.5f, 0.5f});
  auto at = [&](float u, float v) { return t.uv(SurfaceUv{{{u, v}, {u, v}}}); };
  const std::pair<Vec2, Vec2> cases[] = {{{0, 0}, {0, 1}}, {{1, 0}, {0, 0.5f}}, {{0, 1}, {0.5f, 1}}, {{1, 1}, {0.5f, 0.5f}}};
  for (const auto& [in, want] : cases) {
    EXPECT_NEAR(at(in.x, in.y).x, want.x, 1e-6f) << in.x << " " << in.y;
    EXPECT_NEAR(at(in.x, in.y).y, want.y, 1e-6f) << in.x << " " << in.y;
  }
}

// The shared feature-test models, probed where their design says what is right: a ray from the
// front at a point of a tile returns the texel the tile must show.
struct Probe {
  const Scene& scene;
  Accel accel;
  explicit Probe(const Scene& s) : scene(s), accel(s) {}
  std::optional<std::array<float, 4>> base_texel(Vec3 at) const {
    const Hit h = accel.intersect({at + Vec3{0, 0, 5}, {0, 0, -1}}, 0);
    if (!h.valid()) return std::nullopt;
    const Material& m = scene.materials[size_t(h.material)];
    if (!m.base_color_texture.valid()) return std::nullopt;
    return lookup(scene, m.base_color_texture, h.uv);
  }
};

TEST(GltfSamples, TextureTransformTestShowsTheCorrectQuadrants) {
  const std::string data = test::shared_data();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent";
  const LoadedScene ls = load_scene(data + "/gltf/TextureTransformTest/TextureTransformTest.gltf");
  const Probe probe(ls.scene);
  // The top row's tiles (centres x = −1.1, 0, 1.1 at y = 0.55) offset UV.png to its green "U",
  // blue "V" and teal "UV" quadrants; the untransformed quadrant is yellow ("not supported").
  struct Tile {
    float x;
    int strongest;  // the channel that dominates the quadrant's colour
    bool red_low;
  };
  for (const Tile& t : {Tile{-1.1f, 1, true}, Tile{0.0f, 2, true}, Tile{1.1f, 2, true}}) {
    const auto texel = probe.base_texel({t.x - 0.4f, 0.55f + 0.4f, 0});  // near the tile's top-left corner
    ASSERT_TRUE(texel) << "tile at x " << t.x;
    const auto& c = *texel;
    EXPECT_GT(c[size_t(t.strongest)], 0.3f) << "tile at x " << t.x;
    EXPECT_LT(c[0], 0.1f) << "tile at x " << t.x << ": the yellow or red of a wrong quadrant";
  }
}

TEST(GltfSamples, FeatureModelsLoadWhatTheyExercise) {
  const std::string data = test::shared_data();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent";
  {  // AlphaBlendModeTest: one BLEND and MASK materials with cutoffs 0.25, 0.5 (default), 0.75.
    const LoadedScene ls = load_scene(data + "/gltf/AlphaBlendModeTest/AlphaBlendModeTest.glb");
    int blend = 0;
    std::vector<float> cutoffs;
    for (const Material& m : ls.scene.materials) {
      blend += m.alpha_mode == AlphaMode::blend;
      if (m.alpha_mode == AlphaMode::mask) cutoffs.push_back(m.alpha_cutoff);
    }
    std::sort(cutoffs.begin(), cutoffs.end());
    EXPECT_GE(blend, 1);
    EXPECT_EQ(cutoffs, (std::vector<float>{0.25f, 0.5f, 0.75f}));
  }
  {  // MultiUVTest: the emissive texture reads TEXCOORD_1.
    const LoadedScene ls = load_scene(data + "/gltf/MultiUVTest/MultiUVTest.gltf");
    ASSERT_FALSE(ls.scene.meshes.empty());
    EXPECT_FALSE(ls.scene.meshes[0].uvs1.empty());
    EXPECT_EQ(ls.scene.materials[0].emission_texture.texcoord, 1);
    EXPECT_EQ(ls.scene.materials[0].base_color_texture.texcoord, 0);
  }
  {  // VertexColorTest: the checks mesh carries red, green and blue vertex colours.
    const LoadedScene ls = load_scene(data + "/gltf/VertexColorTest/VertexColorTest.gltf");
    bool red = false, green = false, blue = false;
    for (const Mesh& m : ls.scene.meshes)
      for (const auto& c : m.colors) {
        red |= c[0] > 0.9f && c[1] < 0.1f && c[2] < 0.1f;
        green |= c[1] > 0.9f && c[0] < 0.1f && c[2] < 0.1f;
        blue |= c[2] > 0.9f && c[0] < 0.1f && c[1] < 0.1f;
      }
    EXPECT_TRUE(red && green && blue);
  }
  {  // TwoSidedPlane: double-sided, so seen from behind it is still there.
    LoadedScene ls = load_scene(data + "/gltf/TwoSidedPlane/TwoSidedPlane.gltf");
    ASSERT_FALSE(ls.scene.materials.empty());
    EXPECT_TRUE(ls.scene.materials[0].double_sided);
  }
}

// The real Khronos sample models (../shared/data/gltf): they load, and render finite, lit images.
TEST(Gltf, SharedSampleModelsLoadAndRender) {
  const std::string data = test::shared_data();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: the real glTF models are not tested";
  struct Expect {
    const char* file;
    size_t min_instances;
    size_t min_textures;
  };
  for (const Expect& e : {Expect{"DamagedHelmet.glb", 1, 4}, Expect{"MetalRoughSpheresNoTextures.glb", 98, 0}, Expect{"TextureSettingsTest.glb", 10, 1}}) {
    const std::string path = data + "/gltf/" + e.file;
    const LoadedScene ls = load_scene(path);
    EXPECT_GE(ls.scene.instances.size(), e.min_instances) << e.file;
    EXPECT_GE(ls.scene.textures.size(), e.min_textures) << e.file;
    RenderSettings st;
    st.width = 32, st.height = 32, st.spp = 2;
    const Image img = render(ls.scene, st);
    double sum = 0;
    for (const Rgb& p : img.pixels) {
      ASSERT_TRUE(is_finite(p)) << e.file;
      sum += p.g;
    }
    EXPECT_GT(sum, 0) << e.file;
  }
}

}  // namespace
}  // namespace facet

namespace facet {
namespace {

TEST(Gltf, ANestedFilesLossesReachTheScenesNotes) {
  // A JSON scene that places the generated glTF as a shape says what the glTF lost, as the glTF
  // given directly does, each line naming the nested file (--info and the render's warning).
  const std::string d = test::temp_dir("gltf-nested");
  const std::string gltf = write_gltf(d, feature_gltf());
  const LoadedScene direct = load_scene(gltf);
  ASSERT_FALSE(direct.notes.empty());
  const std::string scene = test::write_text(d + "wrap.json", R"({"shapes": [{"type": "gltf", "file": "test.gltf"}]})");
  const LoadedScene wrapped = load_scene(scene);
  EXPECT_EQ(wrapped.notes.size(), direct.notes.size());
  for (const std::string& n : wrapped.notes) {
    EXPECT_NE(n.find("test.gltf: "), std::string::npos) << n;
    EXPECT_TRUE(n.rfind("approximated: ", 0) == 0 || n.rfind("ignored: ", 0) == 0 || n.rfind("skipped: ", 0) == 0) << n;
  }
  EXPECT_EQ(scene_info(scene, wrapped).find("nothing approximated"), std::string::npos);
}

}  // namespace
}  // namespace facet
