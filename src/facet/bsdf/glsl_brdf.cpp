// facet/bsdf/glsl_brdf.cpp — see glsl_brdf.h.
#include "facet/bsdf/glsl_brdf.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/gl/compute.h"

namespace facet {

GlslBrdf::GlslBrdf(BrdfFile file, bool es) : file_(std::move(file)) {
  if (const std::string why = gl::gl_unavailable(); !why.empty())
    throw InputError(fmt::format("{}: evaluating a .brdf file needs OpenGL 4.3: {}", file_.path, why));
  try {
    program_ = std::make_unique<gl::ComputeProgram>(compute_source(file_, false, es));
  } catch (const gl::GlslCompileError& e) {
    throw InputError(glsl_error_message(e.what(), file_));
  }
  if (!file_.is_func.empty()) {
    try {
      sampler_ = std::make_unique<gl::ComputeProgram>(compute_source(file_, true, es));
    } catch (const gl::GlslCompileError& e) {
      throw InputError(glsl_error_message(e.what(), file_, true));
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
