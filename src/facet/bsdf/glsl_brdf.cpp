// facet/bsdf/glsl_brdf.cpp — see glsl_brdf.h.
#include "facet/bsdf/glsl_brdf.h"

#include <algorithm>
#include <cstdlib>
#include <regex>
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

// The first error of a GL info log, as "<line>: <message>" of the .brdf file. Mesa writes
// "0:12(5): error: ..."; others "ERROR: 0:12: ...".
std::string first_error(const std::string& log, const BrdfFile& file) {
  static const std::regex mesa(R"((\d+):(\d+)\((\d+)\): error: (.*))");
  static const std::regex other(R"(ERROR: (\d+):(\d+): (.*))");
  std::string line;
  for (size_t start = 0; start < log.size();) {
    size_t end = log.find('\n', start);
    if (end == std::string::npos) end = log.size();
    line = log.substr(start, end - start);
    start = end + 1;
    std::smatch m;
    std::string string_no, line_no, message;
    if (std::regex_search(line, m, mesa)) string_no = m[1], line_no = m[2], message = m[4];
    else if (std::regex_search(line, m, other)) string_no = m[1], line_no = m[2], message = m[3];
    else continue;
    const long at = std::strtol(line_no.c_str(), nullptr, 10);
    if (at < wrapper_line(file)) return fmt::format("{}:{}: GLSL: {}", file.path, line_no, message);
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
