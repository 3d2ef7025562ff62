// facet/bsdf/glsl_brdf.h — a `.brdf` file's GLSL evaluated by a real GLSL implementation
// (gl/compute.h: desktop OpenGL 4.3 compute shaders, Mesa's llvmpipe where there is no GPU), in
// batches of direction pairs. The file's shader text is compiled as it is, in BRDF Explorer's
// dialect (desktop GLSL: implicit int → float conversions work), with its parameters as uniforms
// and a `#line` directive so that the compiler's messages carry the `.brdf` file's own lines.
//
//   GlslBrdf(file)          compiles; InputError "<file>:<line>: GLSL: <the compiler's message>"
//                           for a compile error, or naming what is missing without EGL/Mesa
//   eval(wo, wi, f)         f for every pair, local frame (N = +z, X = +x, Y = +y, as BRDF Explorer
//                           draws), wo = V, wi = L; batches of up to kBatch pairs per dispatch
//   set_param(name, value)  changes a uniform (the file's values are its parameters' at compile)
//   set_values(values)      every parameter's value at once (facet fit's trial points)
//   sample(wo, u, out)      the file's own importance sampler (its isFunc section), where it has
//                           one: BRDF Explorer's vec3 sampleBRDF(float u, float v, vec3 N, vec3 X,
//                           vec3 Y, out vec3 wi, out float pdf), the view in the globals viewVec
//                           and tsViewVec; per sample wi, pdf and the file's BRDF(wi, wo)
#pragma once

#include <memory>
#include <span>
#include <string>

#include "facet/bsdf/brdf_file.h"
#include "facet/math/vec.h"

namespace facet {

namespace gl {
class ComputeProgram;
}

// One sample of a file's own sampler: the direction, the pdf it claims (solid angle) and f there.
struct FileSample {
  Vec3 wi;
  float pdf = 0;
  Rgb f;
};

// The first error of a GL info log (Mesa's "0:12(5): error: …", others' "ERROR: 0:12: …") as
// "<file>:<line>: GLSL: <message>" of the .brdf file; a message about facet's own wrapper says
// which function the file must define.
std::string glsl_error_message(const std::string& log, const BrdfFile& file, bool sampler = false);

class GlslBrdf {
 public:
  static constexpr size_t kBatch = size_t(1) << 20;
  static constexpr unsigned kGroup = 64;

  // es: the file's text translated to GLSL ES and compiled as GLSL ES 3.10 (the check that the
  // translation the explorer's WebGL2 uses changes no value); desktop GLSL otherwise.
  explicit GlslBrdf(BrdfFile file, bool es = false);
  ~GlslBrdf();
  GlslBrdf(const GlslBrdf&) = delete;
  GlslBrdf& operator=(const GlslBrdf&) = delete;

  const BrdfFile& file() const { return file_; }
  void eval(std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> f) const;
  Rgb eval(Vec3 wo, Vec3 wi) const;  // one pair: a dispatch of its own (tests, tools)
  bool has_sampler() const { return bool(sampler_); }
  void sample(std::span<const Vec3> wo, std::span<const Vec2> u, std::span<FileSample> out) const;
  void set_param(std::string_view name, float value);
  void set_param(std::string_view name, std::string_view value);
  // Every parameter's value at once, in the file's order (a fit's trial point): one upload. Values
  // are used as given (the caller keeps them in range); throws if the count differs.
  void set_values(std::span<const Rgb> values);

  // The compute shader facet compiles for `file` (tests, `facet brdf glsl`); with `es`, GLSL ES 3.10
  // with the file's text translated (glsl_es.h): what the native tests compare with the desktop one.
  static std::string compute_source(const BrdfFile& file, bool sampler = false, bool es = false);
  // The WebGL2 fragment shader (GLSL ES 3.00) that evaluates the file for the explorer: V and L
  // from the RGBA32F textures facet_wo and facet_wi at the fragment's texel, f to facet_out.
  static std::string webgl_source(const BrdfFile& file);

 private:
  void upload_params();
  BrdfFile file_;
  std::unique_ptr<gl::ComputeProgram> program_, sampler_;
};

}  // namespace facet
