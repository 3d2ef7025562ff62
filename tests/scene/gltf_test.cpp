// glTF 2.0: small files generated here cover each supported feature (accessors and buffers,
// node hierarchies with TRS and matrices, instancing, cameras, KHR_lights_punctual, textures with
// sampler wrap modes, the material mapping with KHR_materials_*), malformed files are refused
// with one-line errors, and the real models in ../shared/data/gltf load and render.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "facet/error.h"
#include "facet/image/image.h"
#include "facet/math/numeric.h"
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
  EXPECT_NEAR(dm.sheen, 0.5f, 1e-6f);
  EXPECT_NEAR(dm.sheen_tint, 0.5f, 1e-6f);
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
  const std::string data = test::shared_data();
  if (data.empty()) return;
  try {
    load_scene(data + "/gltf/UnlitTest/UnlitTest.gltf");
    ADD_FAILURE() << "UnlitTest was not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("KHR_materials_unlit"), std::string::npos) << e.what();
  }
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
