// facet/bsdf/glsl_brdf.cpp — see glsl_brdf.h.
#include "facet/bsdf/glsl_brdf.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/gl/compute.h"

namespace facet {

namespace {

// facet's wrapper follows the file's text at line wrapper_line(file) and beyond (Mesa ignores a
// #line directive's source-string number in its messages), so a message about it is told apart
// from one about the user's code.
int wrapper_line(const BrdfFile& file) {
  int lines = 0;
  for (char c : file.shader) lines += c == '\n';
  return file.shader_line + lines + 100000;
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

// The first error of a GL info log, as "<file>:<line>: GLSL: <message>" of the .brdf file.
std::string first_error(const std::string& log, const BrdfFile& file) {
  for (size_t start = 0; start < log.size();) {
    size_t end = log.find('\n', start);
    if (end == std::string::npos) end = log.size();
    const std::string line = log.substr(start, end - start);
    start = end + 1;
    long at = 0;
    std::string message;
    if (!parse_log_line(line, &at, &message)) continue;
    if (at < wrapper_line(file)) return fmt::format("{}:{}: GLSL: {}", file.path, at, message);
    return fmt::format("{}:{}: GLSL: {} (in facet's call of BRDF; the shader must define vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y))",
                       file.path, file.shader_line, message);
  }
  const std::string first = log.substr(0, log.find('\n'));
  return fmt::format("{}:{}: GLSL: {}", file.path, file.shader_line, first.empty() ? "the shader does not compile" : first);
}

}  // namespace

std::string GlslBrdf::compute_source(const BrdfFile& file) {
  std::string s = "#version 430 core\n";
  s += fmt::format("layout(local_size_x = {}) in;\n", kGroup);
  s += "layout(std430, binding = 0) readonly buffer FacetIn { float facet_in[]; };\n";
  s += "layout(std430, binding = 1) writeonly buffer FacetOut { float facet_out[]; };\n";
  s += "uniform uint facet_count;\n";
  for (const BrdfParam& p : file.params) {
    const char* type = p.type == BrdfParam::Type::scalar ? "float" : p.type == BrdfParam::Type::boolean ? "bool" : "vec3";
    s += fmt::format("uniform {} {};\n", type, p.name);
  }
  s += fmt::format("#line {} 0\n", file.shader_line);
  s += file.shader;
  s += fmt::format("#line {}\n", wrapper_line(file));
  s += kMain;
  return s;
}

GlslBrdf::GlslBrdf(BrdfFile file) : file_(std::move(file)) {
  if (const std::string why = gl::gl_unavailable(); !why.empty())
    throw InputError(fmt::format("{}: evaluating a .brdf file needs OpenGL 4.3: {}", file_.path, why));
  try {
    program_ = std::make_unique<gl::ComputeProgram>(compute_source(file_));
  } catch (const gl::GlslCompileError& e) {
    throw InputError(first_error(e.what(), file_));
  }
  upload_params();
}

GlslBrdf::~GlslBrdf() = default;

void GlslBrdf::upload_params() {
  for (const BrdfParam& p : file_.params) {
    switch (p.type) {
      case BrdfParam::Type::scalar: program_->set_uniform(p.name, p.value.r); break;
      case BrdfParam::Type::boolean: program_->set_uniform(p.name, p.value.r != 0); break;
      case BrdfParam::Type::color: program_->set_uniform(p.name, p.value); break;
    }
  }
}

void GlslBrdf::set_param(std::string_view name, float value) {
  facet::set_param(file_, name, value);
  upload_params();
}

void GlslBrdf::set_param(std::string_view name, std::string_view value) {
  facet::set_param(file_, name, value);
  upload_params();
}

void GlslBrdf::set_values(std::span<const Rgb> values) {
  if (values.size() != file_.params.size())
    throw std::invalid_argument(fmt::format("GlslBrdf::set_values: {} values for {} parameters", values.size(), file_.params.size()));
  for (size_t i = 0; i < values.size(); ++i) file_.params[i].value = values[i];
  upload_params();
}

void GlslBrdf::eval(std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> f) const {
  const size_t n = std::min({wo.size(), wi.size(), f.size()});
  std::vector<float> in, out;
  for (size_t start = 0; start < n; start += kBatch) {
    const size_t m = std::min(kBatch, n - start);
    in.resize(6 * m), out.resize(3 * m);
    for (size_t i = 0; i < m; ++i) {
      const Vec3 o = wo[start + i], l = wi[start + i];
      float* p = &in[6 * i];
      p[0] = o.x, p[1] = o.y, p[2] = o.z, p[3] = l.x, p[4] = l.y, p[5] = l.z;
    }
    program_->set_uniform("facet_count", unsigned(m));
    program_->run(in, out, unsigned((m + kGroup - 1) / kGroup));
    for (size_t i = 0; i < m; ++i) f[start + i] = Rgb(out[3 * i], out[3 * i + 1], out[3 * i + 2]);
  }
}

Rgb GlslBrdf::eval(Vec3 wo, Vec3 wi) const {
  Rgb f;
  eval(std::span<const Vec3>(&wo, 1), std::span<const Vec3>(&wi, 1), std::span<Rgb>(&f, 1));
  return f;
}

}  // namespace facet
