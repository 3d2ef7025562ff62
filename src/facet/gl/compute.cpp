// facet/gl/compute.cpp — see compute.h.
#include "facet/gl/compute.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <string>

namespace facet::gl {

namespace {

const char* kPackages = "(Debian: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri libopengl0)";

// `display` initialised, or EGL_NO_DISPLAY.
EGLDisplay initialised(EGLDisplay display) {
  EGLint major = 0, minor = 0;
  return display != EGL_NO_DISPLAY && eglInitialize(display, &major, &minor) ? display : EGL_NO_DISPLAY;
}

// The first EGL device (EGL_EXT_device_enumeration) whose platform display initialises.
EGLDisplay first_device_display(PFNEGLGETPLATFORMDISPLAYEXTPROC get_display) {
  auto query = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (!query) return EGL_NO_DISPLAY;
  EGLDeviceEXT devices[16];
  EGLint count = 0;
  if (!query(16, devices, &count)) return EGL_NO_DISPLAY;
  for (EGLint i = 0; i < count; ++i)
    if (EGLDisplay d = initialised(get_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr)); d != EGL_NO_DISPLAY) return d;
  return EGL_NO_DISPLAY;
}

// The process's one context: created on first use, never destroyed (drivers are unloaded at exit
// in an order facet does not control; the context stays reachable, so it is no leak).
struct Context {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string why;  // non-empty: unavailable
  std::string platform;  // "surfaceless" or "device"
  std::mutex mutex;

  Context() {
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) {
      why = std::string("EGL has no eglGetPlatformDisplayEXT ") + kPackages;
      return;
    }
    // Mesa's surfaceless platform (llvmpipe, or a Mesa GPU driver), else the first EGL device
    // that initialises (EGL_EXT_platform_device: a vendor's GPU driver without Mesa, such as
    // NVIDIA's). FACET_EGL_PLATFORM=device tries the devices first.
    const char* env = std::getenv("FACET_EGL_PLATFORM");
    const bool devices_first = env && std::string(env) == "device";
    for (int attempt = 0; attempt < 2 && display == EGL_NO_DISPLAY; ++attempt) {
      if ((attempt == 0) != devices_first) {
        display = initialised(get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr));
        if (display != EGL_NO_DISPLAY) platform = "surfaceless";
      } else {
        display = first_device_display(get_display);
        if (display != EGL_NO_DISPLAY) platform = "device";
      }
    }
    if (display == EGL_NO_DISPLAY) {
      why = std::string("no surfaceless EGL display (Mesa's EGL_MESA_platform_surfaceless) and no EGL device (EGL_EXT_platform_device) ") + kPackages;
      return;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      why = std::string("EGL cannot bind desktop OpenGL ") + kPackages;
      return;
    }
    const EGLint attrs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 3,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attrs);
    if (context == EGL_NO_CONTEXT) {
      why = std::string("no OpenGL 4.3 core context through EGL (compute shaders) ") + kPackages;
      return;
    }
  }
};

Context& context() {
  static Context* c = new Context();  // see Context
  return *c;
}

std::string info_log(GLuint object, bool program) {
  GLint length = 0;
  if (program) glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  else glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  std::string log(size_t(std::max(length, 1)), '\0');
  if (program) glGetProgramInfoLog(object, length, nullptr, log.data());
  else glGetShaderInfoLog(object, length, nullptr, log.data());
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

}  // namespace

std::string gl_unavailable() { return context().why; }

CurrentContext::CurrentContext() : lock_(context().mutex) {
  const Context& c = context();
  if (!c.why.empty()) throw std::runtime_error("OpenGL is not available: " + c.why);
  if (!eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, c.context)) throw std::runtime_error("OpenGL: eglMakeCurrent failed");
}

CurrentContext::~CurrentContext() { eglMakeCurrent(context().display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

ComputeProgram::ComputeProgram(const std::string& source) {
  CurrentContext current;
  const GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = info_log(shader, false);
    glDeleteShader(shader);
    throw GlslCompileError(log);
  }
  program_ = glCreateProgram();
  glAttachShader(program_, shader);
  glLinkProgram(program_);
  glDeleteShader(shader);
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    const std::string log = info_log(program_, true);
    glDeleteProgram(program_);
    program_ = 0;
    throw GlslCompileError(log);
  }
  glGenBuffers(2, buffers_);
}

ComputeProgram::~ComputeProgram() {
  try {
    CurrentContext current;
    glDeleteBuffers(2, buffers_);
    glDeleteProgram(program_);
  } catch (...) {
  }
}

void ComputeProgram::set_uniform(const std::string& name, float v) {
  CurrentContext current;
  glProgramUniform1f(program_, glGetUniformLocation(program_, name.c_str()), v);
}
void ComputeProgram::set_uniform(const std::string& name, bool v) {
  CurrentContext current;
  glProgramUniform1i(program_, glGetUniformLocation(program_, name.c_str()), v ? 1 : 0);
}
void ComputeProgram::set_uniform(const std::string& name, Rgb v) {
  CurrentContext current;
  glProgramUniform3f(program_, glGetUniformLocation(program_, name.c_str()), v.r, v.g, v.b);
}
void ComputeProgram::set_uniform(const std::string& name, unsigned v) {
  CurrentContext current;
  glProgramUniform1ui(program_, glGetUniformLocation(program_, name.c_str()), v);
}

void ComputeProgram::run(std::span<const float> in, std::span<float> out, unsigned groups) {
  CurrentContext current;
  const size_t in_bytes = std::max<size_t>(in.size_bytes(), 16), out_bytes = std::max<size_t>(out.size_bytes(), 16);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers_[0]);
  if (capacity_[0] < in_bytes) {
    glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(in_bytes), nullptr, GL_STREAM_DRAW);
    capacity_[0] = in_bytes;
  }
  glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(in.size_bytes()), in.data());
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers_[1]);
  if (capacity_[1] < out_bytes) {
    glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(out_bytes), nullptr, GL_STREAM_READ);
    capacity_[1] = out_bytes;
  }
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buffers_[0]);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, buffers_[1]);
  glUseProgram(program_);
  glDispatchCompute(groups, 1, 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers_[1]);
  glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(out.size_bytes()), out.data());
  glUseProgram(0);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw std::runtime_error("OpenGL error " + std::to_string(e) + " running a compute batch");
}

std::string ComputeProgram::renderer() {
  CurrentContext current;
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string(s ? s : "?") + (context().platform == "device" ? ", EGL device platform" : "");
}

std::string egl_platform() { return context().platform; }

}  // namespace facet::gl
