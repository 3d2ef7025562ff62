// facet/bsdf/glsl_source.cpp — the GLSL facet compiles around a `.brdf` file's text (desktop
// compute, GLSL ES 3.10 compute, WebGL2's GLSL ES 3.00 fragment shader) and the compiler's messages
// as the file's lines: no GL here, so the WebAssembly explorer builds the same text (glsl_brdf.h).
#include <algorithm>
#include <string>

#include <fmt/format.h>

#include "facet/bsdf/glsl_brdf.h"
#include "facet/bsdf/glsl_es.h"

namespace facet {

namespace {

// facet's wrapper follows the file's text at line wrapper_line(file) and beyond (Mesa ignores a
// #line directive's source-string number in its messages), so a message about it is told apart
// from one about the user's code.
int wrapper_line(const BrdfFile& file) {
  const auto end = [](const std::string& text, int first) {
    int lines = 0;
    for (char c : text) lines += c == '\n';
    return first + lines;
  };
  return std::max(end(file.shader, file.shader_line), end(file.is_func, file.is_func_line)) + 100000;
}

constexpr const char* kMain = R"(
void main() {
  uint facet_i = gl_GlobalInvocationID.x;
  if (facet_i >= facet_count) return;
  vec3 facet_V = vec3(facet_in[6u * facet_i], facet_in[6u * facet_i + 1u], facet_in[6u * facet_i + 2u]);
  vec3 facet_L = vec3(facet_in[6u * facet_i + 3u], facet_in[6u * facet_i + 4u], facet_in[6u * facet_i + 5u]);
  vec3 facet_f = BRDF(facet_L, facet_V, vec3(0.0, 0.0, 1.0), vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0));
  facet_out[3u * facet_i] = facet_f.x;
  facet_out[3u * facet_i + 1u] = facet_f.y;
  facet_out[3u * facet_i + 2u] = facet_f.z;
}
)";

// The file's own importance sampler (its isFunc section, BRDF Explorer's signature) and its BRDF at
// the sampled direction. The view is BRDF Explorer's IBL shader's globals, viewVec and tsViewVec
// (its sampleBRDF has no view argument), in the local frame.
constexpr const char* kSamplerMain = R"(
void main() {
  uint facet_i = gl_GlobalInvocationID.x;
  if (facet_i >= facet_count) return;
  vec3 facet_V = vec3(facet_in[6u * facet_i], facet_in[6u * facet_i + 1u], facet_in[6u * facet_i + 2u]);
  float facet_u = facet_in[6u * facet_i + 3u], facet_v = facet_in[6u * facet_i + 4u];
  viewVec = facet_V;
  tsViewVec = facet_V;
  vec3 facet_wi = vec3(0.0);
  float facet_pdf = 0.0;
  sampleBRDF(facet_u, facet_v, vec3(0.0, 0.0, 1.0), vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0), facet_wi, facet_pdf);
  vec3 facet_f = BRDF(facet_wi, facet_V, vec3(0.0, 0.0, 1.0), vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0));
  facet_out[7u * facet_i] = facet_wi.x;
  facet_out[7u * facet_i + 1u] = facet_wi.y;
  facet_out[7u * facet_i + 2u] = facet_wi.z;
  facet_out[7u * facet_i + 3u] = facet_pdf;
  facet_out[7u * facet_i + 4u] = facet_f.x;
  facet_out[7u * facet_i + 5u] = facet_f.y;
  facet_out[7u * facet_i + 6u] = facet_f.z;
}
)";

// Digits at s[*i...], advancing *i past them; -1 when there are none.
long digits(const std::string& s, size_t* i) {
  const size_t start = *i;
  long v = 0;
  while (*i < s.size() && s[*i] >= '0' && s[*i] <= '9' && *i - start < 9) v = v * 10 + (s[(*i)++] - '0');
  return *i > start ? v : -1;
}

// The line and the message of one line of a GL info log: Mesa writes "0:12(5): error: ...", other
// drivers "ERROR: 0:12: ...". False for a line that is neither (a warning, a note).
bool parse_log_line(const std::string& line, long* at, std::string* message) {
  size_t i = 0;
  if (line.rfind("ERROR: ", 0) == 0) i = 7;
  if (digits(line, &i) < 0 || i >= line.size() || line[i++] != ':') return false;
  *at = digits(line, &i);
  if (*at < 0) return false;
  if (i < line.size() && line[i] == '(') {  // Mesa's column
    ++i;
    digits(line, &i);
    if (i >= line.size() || line[i++] != ')') return false;
  }
  if (i >= line.size() || line[i++] != ':') return false;
  while (i < line.size() && line[i] == ' ') ++i;
  std::string rest = line.substr(i);
  if (rest.rfind("error: ", 0) == 0) rest = rest.substr(7);
  else if (line.rfind("ERROR: ", 0) != 0) return false;
  *message = rest;
  return true;
}

}  // namespace

// The first error of a GL info log, as "<file>:<line>: GLSL: <message>" of the .brdf file.
std::string glsl_error_message(const std::string& log, const BrdfFile& file, bool sampler) {
  for (size_t start = 0; start < log.size();) {
    size_t end = log.find('\n', start);
    if (end == std::string::npos) end = log.size();
    const std::string line = log.substr(start, end - start);
    start = end + 1;
    long at = 0;
    std::string message;
    if (!parse_log_line(line, &at, &message)) continue;
    if (at < wrapper_line(file)) return fmt::format("{}:{}: GLSL: {}", file.path, at, message);
    if (sampler)
      return fmt::format("{}:{}: GLSL: {} (in facet's call of sampleBRDF; the isFunc section must define vec3 sampleBRDF(float u, "
                         "float v, vec3 N, vec3 X, vec3 Y, out vec3 wi, out float pdf))", file.path, file.is_func_line, message);
    return fmt::format("{}:{}: GLSL: {} (in facet's call of BRDF; the shader must define vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y))",
                       file.path, file.shader_line, message);
  }
  const std::string first = log.substr(0, log.find('\n'));
  return fmt::format("{}:{}: GLSL: {}", file.path, file.shader_line, first.empty() ? "the shader does not compile" : first);
}



namespace {

const char* glsl_type(const BrdfParam& p) {
  return p.type == BrdfParam::Type::scalar ? "float" : p.type == BrdfParam::Type::boolean ? "bool" : "vec3";
}

// The file's own text — its shader, and with `sampler` the view's globals and its isFunc section —
// with the #line directives that keep the compiler's line numbers the file's; as GLSL ES when `es`.
std::string user_text(const BrdfFile& file, bool sampler, bool es) {
  std::string s = fmt::format("#line {} 0\n", file.shader_line);
  s += file.shader;
  if (sampler) {
    s += fmt::format("#line {}\n", wrapper_line(file));
    s += "vec3 viewVec;\nvec3 tsViewVec;\n";
    s += fmt::format("#line {} 0\n", file.is_func_line);
    s += file.is_func;
  }
  if (!es) return s;
  GlslGlobals globals;
  for (const BrdfParam& p : file.params) globals.emplace_back(glsl_type(p), p.name);
  return glsl_es_from_desktop(s, globals).text;
}

}  // namespace

std::string GlslBrdf::compute_source(const BrdfFile& file, bool sampler, bool es) {
  std::string s = es ? "#version 310 es\nprecision highp float;\nprecision highp int;\n" : "#version 430 core\n";
  s += fmt::format("layout(local_size_x = {}) in;\n", kGroup);
  s += "layout(std430, binding = 0) readonly buffer FacetIn { float facet_in[]; };\n";
  s += "layout(std430, binding = 1) writeonly buffer FacetOut { float facet_out[]; };\n";
  s += "uniform uint facet_count;\n";
  for (const BrdfParam& p : file.params) s += fmt::format("uniform {} {};\n", glsl_type(p), p.name);
  s += user_text(file, sampler, es);
  s += fmt::format("#line {}\n", wrapper_line(file));
  s += sampler ? kSamplerMain : kMain;
  return s;
}

// WebGL2: one fragment per pair, V and L read from two RGBA32F textures at the fragment's texel,
// f written to an RGBA32F colour attachment (EXT_color_buffer_float), read back with readPixels.
std::string GlslBrdf::webgl_source(const BrdfFile& file) {
  std::string s = "#version 300 es\nprecision highp float;\nprecision highp int;\n";
  s += "uniform highp sampler2D facet_wo;\nuniform highp sampler2D facet_wi;\nout vec4 facet_out;\n";
  for (const BrdfParam& p : file.params) s += fmt::format("uniform {} {};\n", glsl_type(p), p.name);
  s += user_text(file, false, true);
  s += fmt::format("#line {}\n", wrapper_line(file));
  s += R"(
void main() {
  ivec2 facet_p = ivec2(gl_FragCoord.xy);
  vec3 facet_V = texelFetch(facet_wo, facet_p, 0).xyz;
  vec3 facet_L = texelFetch(facet_wi, facet_p, 0).xyz;
  facet_out = vec4(BRDF(facet_L, facet_V, vec3(0.0, 0.0, 1.0), vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0)), 1.0);
}
)";
  return s;
}

}  // namespace facet
