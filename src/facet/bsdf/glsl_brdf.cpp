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

// The first error of a GL info log, as "<file>:<line>: GLSL: <message>" of the .brdf file.
std::string first_error(const std::string& log, const BrdfFile& file, bool sampler = false) {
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

}  // namespace

std::string GlslBrdf::compute_source(const BrdfFile& file, bool sampler) {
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
  if (sampler) {
    s += fmt::format("#line {}\n", wrapper_line(file));
    s += "vec3 viewVec;\nvec3 tsViewVec;\n";
    s += fmt::format("#line {} 0\n", file.is_func_line);
    s += file.is_func;
  }
  s += fmt::format("#line {}\n", wrapper_line(file));
  s += sampler ? kSamplerMain : kMain;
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
  if (!file_.is_func.empty()) {
    try {
      sampler_ = std::make_unique<gl::ComputeProgram>(compute_source(file_, true));
    } catch (const gl::GlslCompileError& e) {
      throw InputError(first_error(e.what(), file_, true));
    }
  }
  upload_params();
}

GlslBrdf::~GlslBrdf() = default;

void GlslBrdf::upload_params() {
  for (gl::ComputeProgram* program : {program_.get(), sampler_.get()}) {
    if (!program) continue;
    for (const BrdfParam& p : file_.params) {
      switch (p.type) {
        case BrdfParam::Type::scalar: program->set_uniform(p.name, p.value.r); break;
        case BrdfParam::Type::boolean: program->set_uniform(p.name, p.value.r != 0); break;
        case BrdfParam::Type::color: program->set_uniform(p.name, p.value); break;
      }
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

void GlslBrdf::sample(std::span<const Vec3> wo, std::span<const Vec2> u, std::span<FileSample> out) const {
  if (!sampler_) throw std::logic_error("GlslBrdf::sample: " + file_.path + " has no isFunc section");
  const size_t n = std::min({wo.size(), u.size(), out.size()});
  std::vector<float> in, res;
  for (size_t start = 0; start < n; start += kBatch) {
    const size_t m = std::min(kBatch, n - start);
    in.resize(6 * m), res.resize(7 * m);
    for (size_t i = 0; i < m; ++i) {
      float* p = &in[6 * i];
      const Vec3 o = wo[start + i];
      p[0] = o.x, p[1] = o.y, p[2] = o.z, p[3] = u[start + i].x, p[4] = u[start + i].y, p[5] = 0;
    }
    sampler_->set_uniform("facet_count", unsigned(m));
    sampler_->run(in, res, unsigned((m + kGroup - 1) / kGroup));
    for (size_t i = 0; i < m; ++i) {
      const float* r = &res[7 * i];
      out[start + i] = {Vec3{r[0], r[1], r[2]}, r[3], Rgb(r[4], r[5], r[6])};
    }
  }
}

Rgb GlslBrdf::eval(Vec3 wo, Vec3 wi) const {
  Rgb f;
  eval(std::span<const Vec3>(&wo, 1), std::span<const Vec3>(&wi, 1), std::span<Rgb>(&f, 1));
  return f;
}

}  // namespace facet
