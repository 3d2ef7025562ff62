// tests/bsdf/glsl_es_test.cpp — desktop GLSL (BRDF Explorer's dialect) translated to GLSL ES
// (bsdf/glsl_es.h), the text the explorer's WebGL2 compiles: each conversion rule on its own
// expression; every .brdf file (the repository's and the shared BRDF Explorer library) compiles as
// GLSL ES 3.10 under Mesa and gives the desktop GLSL's values on random pairs, while the same text
// untranslated does not compile as ES (the check can fail); the WebGL2 fragment shader passes
// glslang's GLSL ES 3.00 validator, an independent compiler (skipped where it is not installed).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "facet/bsdf/brdf_file.h"
#include "facet/bsdf/glsl_brdf.h"
#include "facet/bsdf/glsl_es.h"
#include "facet/error.h"
#include "facet/gl/compute.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace facet {
namespace {

const std::string kShared = std::string(FACET_SOURCE_DIR) + "/../shared/data/brdf-explorer";
const std::string kOwn = std::string(FACET_SOURCE_DIR) + "/tests/data/brdf";

std::string es(const std::string& s, const GlslGlobals& g = {}) {
  const GlslEsTranslation t = glsl_es_from_desktop(s, g);
  EXPECT_TRUE(t.parsed) << s;
  return t.text;
}

TEST(GlslEs, MakesEachImplicitConversionExplicit) {
  EXPECT_EQ(es("float x = 1;"), "float x = 1.0;");
  EXPECT_EQ(es("float f(float a) { return (a-1)/(2*a); }"), "float f(float a) { return (a-1.0)/(2.0*a); }");
  EXPECT_EQ(es("float f(float u) { return pow(1-u, 5); }"), "float f(float u) { return pow(1.0-u, 5.0); }");
  EXPECT_EQ(es("float f(float x) { return x < 0 ? 0 : x; }"), "float f(float x) { return x < 0.0 ? 0.0 : x; }");
  EXPECT_EQ(es("vec3 f(vec3 v) { return v * 2 + -1; }"), "vec3 f(vec3 v) { return v * 2.0 + -1.0; }");
  EXPECT_EQ(es("float f() { return m*2; }", {{"float", "m"}}), "float f() { return m*2.0; }");
  EXPECT_EQ(es("float h(float a) { return a; } float f() { return h(3); }"), "float h(float a) { return a; } float f() { return h(3.0); }");
  EXPECT_EQ(es("float f(float a) { return max(a, 0) + clamp(a, 0, 1); }"), "float f(float a) { return max(a, 0.0) + clamp(a, 0.0, 1.0); }");
  EXPECT_EQ(es("float f(float x) { x += 1; x = 2; return x; }"), "float f(float x) { x += 1.0; x = 2.0; return x; }");
  EXPECT_EQ(es("float f(vec3 v) { return v.x * 3 + v.yz.y; }"), "float f(vec3 v) { return v.x * 3.0 + v.yz.y; }");
  EXPECT_EQ(es("float f() { return 0x10 + 010; }"), "float f() { return 16.0 + 8.0; }");
  EXPECT_EQ(es("float f() { return 1.5lf; }"), "float f() { return 1.5; }");
  EXPECT_EQ(es("bool f(float a, bool b) { return b && a == 0; }"), "bool f(float a, bool b) { return b && a == 0.0; }");
}

TEST(GlslEs, KeepsIntegerArithmeticWhereDesktopGlslKeepsIt) {
  // 1/2 is integer division (0) in desktop GLSL too: wrapped, not rewritten as 1.0/2.0.
  EXPECT_EQ(es("float f() { return 1/2; }"), "float f() { return float(1/2); }");
  EXPECT_EQ(es("float f(float a) { return a * (3 % 2); }"), "float f(float a) { return a * float(3 % 2); }");
  // Int loops, indices, int functions and int declarations are left alone.
  const std::string loop = "float g() { float s = 0.0; for (int i = 0; i < 10; i++) { s += i; } return s; }";
  EXPECT_EQ(es(loop), "float g() { float s = 0.0; for (int i = 0; i < 10; i++) { s += float(i); } return s; }");
  EXPECT_EQ(es("int k(int a) { int b = max(a, 0) * 2; return b; }"), "int k(int a) { int b = max(a, 0) * 2; return b; }");
  EXPECT_EQ(es("float f() { float a[2] = float[2](1, 2); return a[1]; }"), "float f() { float a[2] = float[2](1.0, 2.0); return a[1]; }");
  EXPECT_EQ(es("vec3 f() { return vec3(1, 0, 0); }"), "vec3 f() { return vec3(1, 0, 0); }");  // constructors convert
  EXPECT_EQ(es("uint f() { uint u = 3; return u; }"), "uint f() { uint u = 3u; return u; }");
  // Overloads: the one the arguments meet exactly wins.
  EXPECT_EQ(es("float h(float a) { return a; } int h(int a) { return a; } float f() { return h(2) + h(2.0); }"),
            "float h(float a) { return a; } int h(int a) { return a; } float f() { return float(h(2)) + h(2.0); }");
}

TEST(GlslEs, KeepsCommentsLinesMacrosAndStructs) {
  EXPECT_EQ(es("#define TWO 2\n// 1 + 1\nfloat f(float x) {\n  return x * TWO; /* 3 */\n}\n"),
            "#define TWO 2\n// 1 + 1\nfloat f(float x) {\n  return x * float(TWO); /* 3 */\n}\n");
  EXPECT_EQ(es("struct S { float a; int b; };\nfloat f(S s) { return s.a * s.b; }"),
            "struct S { float a; int b; };\nfloat f(S s) { return s.a * float(s.b); }");
  // ES may not redefine a built-in (desktop GLSL may; the file's function hides it): renamed.
  EXPECT_EQ(es("vec3 reflect(vec3 i, vec3 n) { return i; }\nvec3 f(vec3 a) { return reflect(a, a); }"),
            "vec3 facet_reflect(vec3 i, vec3 n) { return i; }\nvec3 f(vec3 a) { return facet_reflect(a, a); }");
  // Nesting beyond its limit stops it (a bounded stack on hostile input), text kept.
  const std::string deep = "float f() { return " + std::string(100000, '(') + "1" + std::string(100000, ')') + "; }";
  const GlslEsTranslation d = glsl_es_from_desktop(deep);
  EXPECT_FALSE(d.parsed);
  EXPECT_EQ(d.text, deep);
  EXPECT_FALSE(glsl_es_from_desktop("void f() " + std::string(50000, '{') + std::string(50000, '}')).parsed);
  EXPECT_FALSE(glsl_es_from_desktop("float f() { return " + std::string(50000, '-') + "1; }").parsed);
  // What it cannot parse it leaves as it is, and says so.
  const GlslEsTranslation t = glsl_es_from_desktop("float f() { return 1 +; }");
  EXPECT_FALSE(t.parsed);
  EXPECT_NE(t.text.find("1 +;"), std::string::npos);
}

GlslGlobals globals_of(const BrdfFile& file) {
  GlslGlobals g;
  for (const BrdfParam& p : file.params)
    g.emplace_back(p.type == BrdfParam::Type::color ? "vec3" : p.type == BrdfParam::Type::boolean ? "bool" : "float", p.name);
  return g;
}

std::vector<std::string> brdf_files() {
  std::vector<std::string> out;
  for (const std::string& dir : {kOwn, kShared}) {
    if (!std::filesystem::exists(dir)) continue;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".brdf") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(GlslEs, EveryFileGivesTheDesktopValuesAsGlslEs) {
  if (const std::string why = gl::gl_unavailable(); !why.empty()) GTEST_SKIP() << why;
  const std::vector<std::string> files = brdf_files();
  ASSERT_GE(files.size(), 4u);
  constexpr int kPairs = 4096;
  Pcg32 rng(0xe5, 0x300);
  std::vector<Vec3> wo(kPairs), wi(kPairs);
  for (int i = 0; i < kPairs; ++i) {
    wo[size_t(i)] = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
    wi[size_t(i)] = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
  }
  int conversions = 0;
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const BrdfFile file = load_brdf_file(path);
    const GlslEsTranslation t = glsl_es_from_desktop(file.shader, globals_of(file));
    EXPECT_TRUE(t.parsed);
    conversions += t.conversions;
    const GlslBrdf desktop(file), translated(file, /*es=*/true);
    EXPECT_EQ(desktop.has_sampler(), translated.has_sampler());
    std::vector<Rgb> a(kPairs), b(kPairs);
    desktop.eval(wo, wi, a);
    translated.eval(wo, wi, b);
    double worst = 0;
    for (int i = 0; i < kPairs; ++i)
      for (int c = 0; c < 3; ++c) {
        const double x = a[size_t(i)][c], y = b[size_t(i)][c];
        if (std::isnan(x) && std::isnan(y)) continue;
        const double scale = std::max(std::abs(x), std::abs(y));
        if (scale > 0) worst = std::max(worst, std::abs(x - y) / scale);
        if (std::isnan(x) != std::isnan(y)) worst = 1;
      }
    EXPECT_LE(worst, 1e-6);
  }
  EXPECT_GT(conversions, 20);  // the shared files need them: the check below shows they are needed
}

TEST(GlslEs, UntranslatedDesktopTextDoesNotCompileAsEs) {
  if (const std::string why = gl::gl_unavailable(); !why.empty()) GTEST_SKIP() << why;
  // The check above can fail: BRDF Explorer's dialect is refused by an ES compiler as written.
  const std::string shader = "float Fresnel(float f0, float u) { return f0 + (1-f0) * pow(1-u, 5); }\n"
                             "vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y) { return vec3(Fresnel(0.04, dot(L, N))); }\n";
  const std::string raw = "#version 310 es\nprecision highp float;\nlayout(local_size_x = 1) in;\n"
                          "layout(std430, binding = 1) writeonly buffer O { float o[]; };\n" + shader +
                          "void main() { o[0] = BRDF(vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, 1.0), vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0)).x; }\n";
  EXPECT_THROW(gl::ComputeProgram p(raw), gl::GlslCompileError);
  const std::string fixed = "#version 310 es\nprecision highp float;\nlayout(local_size_x = 1) in;\n"
                            "layout(std430, binding = 1) writeonly buffer O { float o[]; };\n" + es(shader) +
                            "void main() { o[0] = BRDF(vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, 1.0), vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0)).x; }\n";
  EXPECT_NO_THROW(gl::ComputeProgram p(fixed));
}

TEST(GlslEs, TheWebGl2ShaderOfEveryFilePassesGlslangsEsValidator) {
  if (std::system("command -v glslangValidator > /dev/null 2>&1") != 0) GTEST_SKIP() << "glslangValidator is not installed (glslang-tools)";
  const std::string dir = testing::TempDir();
  const auto validates = [&](const std::string& source, const std::string& name) {
    const std::string path = dir + "/" + name + ".frag";
    std::ofstream(path) << source;
    return std::system(fmt::format("glslangValidator '{}' > '{}.log' 2>&1", path, path).c_str()) == 0;
  };
  for (const std::string& path : brdf_files()) {
    SCOPED_TRACE(path);
    const BrdfFile file = load_brdf_file(path);
    EXPECT_TRUE(validates(GlslBrdf::webgl_source(file), file.name)) << "see " << dir << "/" << file.name << ".frag.log";
  }
  // And it fails on the untranslated text (the validator is strict about ES's conversions).
  const BrdfFile ward = load_brdf_file(kOwn + "/ward.brdf");
  std::string raw = GlslBrdf::webgl_source(ward);
  const std::string translated = glsl_es_from_desktop(ward.shader, globals_of(ward)).text;
  ASSERT_NE(translated, ward.shader);
  ASSERT_NE(raw.find(translated), std::string::npos);
  raw.replace(raw.find(translated), translated.size(), ward.shader);
  EXPECT_FALSE(validates(raw, "ward-untranslated"));
}

}  // namespace
}  // namespace facet
