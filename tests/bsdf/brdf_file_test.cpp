// tests/bsdf/brdf_file_test.cpp — the BRDF Explorer `.brdf` format (bsdf/brdf_file.h): every
// shared file parses; malformed files give one line naming the file, the line and what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "facet/bsdf/brdf_file.h"
#include "facet/error.h"

namespace facet {
namespace {

const std::string kShared = std::string(FACET_SOURCE_DIR) + "/../shared/data/brdf-explorer";

const char* kGood = R"(analytic
# a comment
::begin parameters
float alpha 0.01 1 0.25   # trailing comment
bool useF 1
color tint 0.5 0.25 1
::end parameters

::begin shader
vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y) { return tint * alpha; }
::end shader
)";

TEST(BrdfFile, ParsesParametersAndShaderWithItsLine) {
  const BrdfFile f = parse_brdf_file(kGood, "dir/good.brdf");
  EXPECT_EQ(f.name, "good");
  ASSERT_EQ(f.params.size(), 3u);
  EXPECT_EQ(f.params[0].name, "alpha");
  EXPECT_EQ(f.params[0].type, BrdfParam::Type::scalar);
  EXPECT_FLOAT_EQ(f.params[0].min, 0.01f);
  EXPECT_FLOAT_EQ(f.params[0].max, 1.0f);
  EXPECT_FLOAT_EQ(f.params[0].value.r, 0.25f);
  EXPECT_EQ(f.params[0].line, 4);
  EXPECT_EQ(f.params[1].type, BrdfParam::Type::boolean);
  EXPECT_EQ(f.params[1].value.r, 1.0f);
  EXPECT_EQ(f.params[2].type, BrdfParam::Type::color);
  EXPECT_FLOAT_EQ(f.params[2].value.g, 0.25f);
  EXPECT_EQ(f.shader_line, 10);
  EXPECT_EQ(f.shader.substr(0, 9), "vec3 BRDF");
  EXPECT_TRUE(f.is_func.empty());
}

TEST(BrdfFile, SetsParametersWithinTheirRanges) {
  BrdfFile f = parse_brdf_file(kGood, "good.brdf");
  set_param(f, "alpha", "0.5");
  EXPECT_FLOAT_EQ(f.find("alpha")->value.r, 0.5f);
  set_param(f, "useF", "false");
  EXPECT_EQ(f.find("useF")->value.r, 0.0f);
  set_param(f, "tint", "0.1,0.2,0.3");
  EXPECT_FLOAT_EQ(f.find("tint")->value.b, 0.3f);
  EXPECT_EQ(describe_params(f), "alpha=0.5, useF=0, tint=0.1,0.2,0.3");
  const auto message = [&](const char* name, const char* value) {
    try {
      set_param(f, name, value);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("alpha", "2"), "good.brdf: parameter 'alpha' = 2 is outside its range [0.01, 1] (line 4)");
  EXPECT_EQ(message("alpha", "nan"), "good.brdf: parameter 'alpha' = nan is not finite");
  EXPECT_EQ(message("alpha", "x"), "good.brdf: parameter 'alpha': 'x' is not a number");
  EXPECT_EQ(message("useF", "2"), "good.brdf: bool parameter 'useF' = 2 is not 0 or 1");
  EXPECT_EQ(message("tint", "0.1,2,0.3"), "good.brdf: color parameter 'tint': component 2 is outside [0, 1]");
  EXPECT_EQ(message("beta", "1"), "good.brdf: no parameter 'beta' (it has: alpha, useF, tint)");
}

// Ten malformed files, each with its one-line error: the file, the line, what is wrong.
TEST(BrdfFile, MalformedFilesGiveOneLineNamingFileAndLine) {
  const std::string shader = "::begin shader\nvec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y) { return vec3(1); }\n::end shader\n";
  const struct {
    std::string text, error;
  } cases[] = {
      {"measured\n" + shader, "bad.brdf:1: the first token is 'measured', not 'analytic' (a BRDF Explorer .brdf file)"},
      {"analytic\n::begin parameters\nint k 0 1 0\n::end parameters\n" + shader, "bad.brdf:3: unknown parameter type 'int' (float, bool or color)"},
      {"analytic\n::begin parameters\nfloat a 1 0 0.5\n::end parameters\n" + shader, "bad.brdf:3: parameter 'a': minimum 1 is above maximum 0"},
      {"analytic\n::begin parameters\nfloat a 0 1 2\n::end parameters\n" + shader, "bad.brdf:3: parameter 'a': default 2 is outside [0, 1]"},
      {"analytic\n::begin parameters\nfloat a 0 1 0.5\n::end parameters\n", "bad.brdf:5: no shader section ('::begin shader' ... '::end shader')"},
      {"analytic\n::begin lighting\n::end lighting\n" + shader, "bad.brdf:2: unknown section 'lighting' (parameters, shader or isFunc)"},
      {"analytic\n::begin parameters\nfloat a 0 1 0.5\nbool a 1\n::end parameters\n" + shader, "bad.brdf:4: parameter 'a' is declared twice (first on line 3)"},
      {"analytic\n::begin parameters\nfloat a 0 1\n::end parameters\n" + shader, "bad.brdf:3: parameter 'a': 2 values where 'float NAME MIN MAX DEFAULT' has 3"},
      {"analytic\n::begin shader\nvec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y) { return vec3(1); }\n", "bad.brdf:2: section 'shader' is not closed ('::end shader')"},
      {"analytic\n::begin shader\nvec3 f(vec3 L) { return L; }\n::end shader\n", "bad.brdf:3: the shader section defines no function BRDF: vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y)"},
      {"analytic\n::begin parameters\nfloat 2x 0 1 0.5\n::end parameters\n" + shader, "bad.brdf:3: parameter name '2x' is not a GLSL identifier"},
      {"analytic\nfloat a 0 1 0.5\n" + shader, "bad.brdf:2: 'float a 0 1 0.5' outside a section (comments begin with '#')"},
      {"analytic\n::begin parameters\nfloat a 0 1 x\n::end parameters\n" + shader, "bad.brdf:3: default 'x' is not a finite number"},
      {"analytic\n" + shader + shader, "bad.brdf:5: a second 'shader' section"},
      {"analytic\n::begin parameters\n::end shader\n" + shader, "bad.brdf:3: '::end shader' closes section 'parameters' (opened on line 2)"},
      {"", "bad.brdf:1: empty file: the first token must be 'analytic'"},
      {"analytic\n::begin parameters\ncolor c 0.5 1.5 0\n::end parameters\n" + shader, "bad.brdf:3: color parameter 'c': component 1.5 is outside [0, 1]"},
  };
  for (const auto& c : cases) {
    try {
      parse_brdf_file(c.text, "bad.brdf");
      ADD_FAILURE() << "accepted:\n" << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), c.error);
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
}

TEST(BrdfFile, MissingFileIsAnInputErrorNamingIt) {
  try {
    load_brdf_file("/nonexistent/x.brdf");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.brdf"), std::string::npos) << e.what();
  }
}

TEST(BrdfFile, EverySharedFileParses) {
  if (!std::filesystem::exists(kShared)) GTEST_SKIP() << kShared << " is absent";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kShared)) {
    if (entry.path().extension() != ".brdf") continue;
    const BrdfFile f = load_brdf_file(entry.path().string());
    EXPECT_FALSE(f.shader.empty()) << entry.path();
    EXPECT_GT(f.shader_line, 1) << entry.path();
    ++n;
  }
  EXPECT_EQ(n, 23);
  const BrdfFile disney = load_brdf_file(kShared + "/disney.brdf");
  ASSERT_EQ(disney.params.size(), 11u);
  EXPECT_EQ(disney.params[0].type, BrdfParam::Type::color);
  EXPECT_FLOAT_EQ(disney.params[0].value.g, 0.67f);
}

}  // namespace
}  // namespace facet
