// facet/gl/compute.h — one small GL batch evaluator: desktop OpenGL 4.3 compute shaders in a
// surfaceless EGL context (Mesa's llvmpipe on a machine without a display or a GPU; a GPU's driver,
// when there is one, through the same calls). The `.brdf` kind (bsdf/glsl_brdf.h) evaluates a
// user's GLSL with it; nothing per sample of a render ever reaches it.
//
//   gl_unavailable()        empty where a context can be had, else why not (one line, naming the
//                           packages that provide it)
//   ComputeProgram(src)     compiles and links a compute shader in the process's one context;
//                           throws GlslCompileError with the driver's log otherwise
//   set_uniform(name, v)    float, bool, vec3 and uint uniforms (an unknown name is ignored, as
//                           GL does for uniforms the compiler removed)
//   run(in, out, groups)    binds `in` to SSBO 0 and `out` to SSBO 1, dispatches `groups` work
//                           groups and reads `out` back
//   CurrentContext          the context current for a scope, for callers' own GL calls
//
// The display is Mesa's surfaceless platform, else the first EGL device that initialises
// (egl_platform()). The context is made current on the calling thread for each call, under one mutex, so any
// thread may use any program (calls are serialised; a batch is the unit of work).
#pragma once

#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>

#include "facet/math/color.h"

namespace facet::gl {

// Why this process cannot have a GL 4.3 compute context, or "" when it can.
std::string gl_unavailable();
// The EGL platform of the process's context: "surfaceless" (Mesa's, tried first) or "device"
// (EGL_EXT_platform_device: a GPU driver without Mesa; first with FACET_EGL_PLATFORM=device);
// "" when there is none.
std::string egl_platform();

// The process's context made current on this thread, under its mutex, for a scope: for code that
// issues its own GL calls (the bake's shader test draws shaders/facet_ibl.glsl through it). Throws
// std::runtime_error where gl_unavailable() is not empty.
class CurrentContext {
 public:
  CurrentContext();
  ~CurrentContext();
  CurrentContext(const CurrentContext&) = delete;
  CurrentContext& operator=(const CurrentContext&) = delete;

 private:
  std::unique_lock<std::mutex> lock_;
};

class GlslCompileError : public std::runtime_error {
 public:
  explicit GlslCompileError(const std::string& log) : std::runtime_error(log) {}
};

class ComputeProgram {
 public:
  explicit ComputeProgram(const std::string& source);
  ~ComputeProgram();
  ComputeProgram(const ComputeProgram&) = delete;
  ComputeProgram& operator=(const ComputeProgram&) = delete;

  void set_uniform(const std::string& name, float v);
  void set_uniform(const std::string& name, bool v);
  void set_uniform(const std::string& name, Rgb v);
  void set_uniform(const std::string& name, unsigned v);

  void run(std::span<const float> in, std::span<float> out, unsigned groups);

  // The renderer string of the context ("llvmpipe (LLVM 15.0.6, 256 bits)"), for reports.
  static std::string renderer();

 private:
  unsigned program_ = 0;
  unsigned buffers_[2] = {0, 0};
  size_t capacity_[2] = {0, 0};
};

}  // namespace facet::gl
