// Material specifications: inline lists and JSON, round trips, and every error.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "facet/error.h"
#include "facet/scene/material_spec.h"

namespace facet {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MaterialSpec, Inline) {
  const MaterialSpec s = parse_material_inline("roughness=0.3,metallic=1,baseColor=0.9/0.6/0.2,model=disney2012,name=gold,gRemap=true");
  EXPECT_EQ(s.name, "gold");
  EXPECT_FLOAT_EQ(s.material.roughness, 0.3f);
  EXPECT_FLOAT_EQ(s.material.metallic, 1.0f);
  EXPECT_EQ(s.material.base_color, Rgb(0.9f, 0.6f, 0.2f));
  EXPECT_EQ(s.options.model, Model::disney2012);
  EXPECT_TRUE(s.options.g_remap);
  EXPECT_EQ(parse_material_inline("baseColor=0.5").material.base_color, Rgb(0.5f));
  EXPECT_EQ(parse_material_inline("").material.roughness, DisneyMaterial{}.roughness);
  EXPECT_EQ(parse_material_argument("sheen=1").name, "sheen=1");
}

TEST(MaterialSpec, InlineErrors) {
  EXPECT_NE(error_of([] { parse_material_inline("roughnes=0.3"); }).find("unknown key \"roughnes\" (did you mean \"roughness\"?"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_inline("roughness=1.2"); }).find("roughness = 1.2 is out of range"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_inline("roughness=abc"); }).find("'abc' is not a number"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_inline("roughness=nan"); }).find("not a finite number"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_inline("baseColor=1/2"); }).find("out of range"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_inline("baseColor=0.1/0.2"); }).find("r/g/b"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_inline("roughness"); }).find("not key=value"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_inline("model=phong"); }).find("model 'phong' is unknown"), std::string::npos);
}

TEST(MaterialSpec, JsonRoundTrip) {
  MaterialSpec s;
  s.name = "test";
  s.material.base_color = {0.25f, 0.5f, 0.75f};
  s.material.clearcoat = 0.4f;
  s.options.model = Model::disney2012;
  const MaterialSpec back = parse_material_json(material_to_json(s), "test");
  EXPECT_EQ(back.name, "test");
  EXPECT_EQ(back.material.base_color, s.material.base_color);
  EXPECT_EQ(back.material.clearcoat, 0.4f);
  EXPECT_EQ(back.options.model, Model::disney2012);
  for (MaterialParam p : all_params()) EXPECT_EQ(get_param(back.material, p), get_param(s.material, p));
}

TEST(MaterialSpec, JsonErrors) {
  using nlohmann::json;
  EXPECT_NE(error_of([] { parse_material_json(json::parse(R"({"roughness": "x"})"), "m.json"); }).find("m.json: \"roughness\" must be a number"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_json(json::parse(R"({"baseColor": [1, 2]})"), "m.json"); }).find("array of 3 numbers"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_json(json::parse(R"({"colour": 1})"), "m.json"); }).find("unknown key \"colour\""), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_json(json::parse(R"([1, 2])"), "m.json"); }).find("JSON object"), std::string::npos);
  EXPECT_NE(error_of([] { load_material_file("/nonexistent/m.json"); }).find("/nonexistent/m.json: no such material file"), std::string::npos);
  const std::string path = testing::TempDir() + "broken.json";
  std::ofstream(path) << "{\"roughness\": 0.2,\n";
  const std::string e = error_of([&] { load_material_file(path); });
  EXPECT_NE(e.find(path + ": parse error at line 2"), std::string::npos) << e;
  std::remove(path.c_str());
}

TEST(MaterialSpec, FileNameIsTheDefaultName) {
  const std::string path = testing::TempDir() + "copper.json";
  std::ofstream(path) << R"({"metallic": 1, "baseColor": [0.95, 0.64, 0.54], "roughness": 0.35})";
  const MaterialSpec s = parse_material_argument(path);
  EXPECT_EQ(s.name, "copper");
  EXPECT_FLOAT_EQ(s.material.roughness, 0.35f);
  std::remove(path.c_str());
}

TEST(MaterialSpec, TransmissionKeys) {
  using nlohmann::json;
  const MaterialSpec a = parse_material_inline("specTrans=1,ior=2.4,roughness=0.2,thin=true,diffTrans=0.3");
  EXPECT_FLOAT_EQ(a.material.spec_trans, 1.0f);
  EXPECT_FLOAT_EQ(a.material.ior, 2.4f);
  EXPECT_FLOAT_EQ(a.material.diff_trans, 0.3f);
  EXPECT_TRUE(a.material.thin);
  const MaterialSpec b = parse_material_json(json::parse(R"({"specTrans": 0.5, "ior": 1.33, "thin": false})"), "m.json");
  EXPECT_FLOAT_EQ(b.material.spec_trans, 0.5f);
  EXPECT_FLOAT_EQ(b.material.ior, 1.33f);
  // The brdf of a transmissive spec is the transmissive kind, and it prints back.
  EXPECT_NE(brdf_of(a).transmissive(), nullptr);
  EXPECT_EQ(brdf_of(parse_material_inline("roughness=0.2")).transmissive(), nullptr);
  EXPECT_FLOAT_EQ(material_to_json(b)["ior"].get<float>(), 1.33f);
  // Out of range, and disney2012 (no transmission), are errors naming the key.
  EXPECT_NE(error_of([] { parse_material_inline("ior=3.5"); }).find("ior = 3.5 is out of range [1, 3]"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_inline("specTrans=1.5"); }).find("specTrans = 1.5 is out of range"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_inline("thin=maybe"); }).find("thin = 'maybe' must be true or false"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_inline("specTrans=1,model=disney2012"); }).find("need model principled"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_json(json::parse(R"({"ior": "glass"})"), "m.json"); }).find("\"ior\" must be a number"), std::string::npos);
}

// glTF's sheen layer (bsdf/sheen.h): inline as r/g/b or one grey value, in JSON as an array; it
// prints back, and out-of-range values are errors naming the key.
TEST(MaterialSpec, KhrSheenKeys) {
  using nlohmann::json;
  const MaterialSpec a = parse_material_inline("khrSheenColor=1/0.5/0.25,khrSheenRoughness=0.3");
  EXPECT_FLOAT_EQ(a.material.khr_sheen_color.g, 0.5f);
  EXPECT_FLOAT_EQ(a.material.khr_sheen_roughness, 0.3f);
  EXPECT_FLOAT_EQ(parse_material_inline("khrSheenColor=0.7").material.khr_sheen_color.b, 0.7f);
  const MaterialSpec back = parse_material_json(material_to_json(a), "test");
  EXPECT_FLOAT_EQ(back.material.khr_sheen_color.b, 0.25f);
  EXPECT_FLOAT_EQ(back.material.khr_sheen_roughness, 0.3f);
  EXPECT_FALSE(material_to_json(parse_material_inline("roughness=0.2")).contains("khrSheenColor"));
  EXPECT_TRUE(brdf_of(a).disney()->khr_sheen().active());
  EXPECT_NE(error_of([] { parse_material_inline("khrSheenRoughness=2"); }).find("khrSheenRoughness = 2 is out of range"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_inline("khrSheenColor=1/0.5"); }).find("khrSheenColor = '1/0.5' must be r/g/b"), std::string::npos);
  EXPECT_NE(error_of([] { parse_material_json(json::parse(R"({"khrSheenColor": 1})"), "m.json"); }).find("must be an array of 3 numbers"),
            std::string::npos);
}

}  // namespace
}  // namespace facet
