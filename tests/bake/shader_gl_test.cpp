// tests/bake/shader_gl_test.cpp — shaders/facet_ibl.glsl (GLSL ES 3.00) run by a real GLSL
// implementation — the process's GL context of gl/compute.h, the one the .brdf files' GLSL runs in
// (desktop GL 4.3 core, which compiles `#version 300 es`; Mesa's llvmpipe through a surfaceless
// EGL context: no display, no GPU needed), reading the files
// `facet bake` wrote (the EXR cube levels and the 16-bit DFG PNG, as a viewer would load them), and
// compared with the CPU's shade_split_sum — the formula `facet bake --check` holds against the path
// tracer. Each sample is one GL point at its own pixel carrying an exact normal and position, so
// the two see the same (n, v). Skips where no EGL display can be opened.
#include <gtest/gtest.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "facet/bake/bake.h"
#include "facet/file.h"
#include "facet/gl/compute.h"
#include "facet/image/decode.h"
#include "facet/image/texture.h"
#include "facet/sampling/pcg32.h"

namespace facet {
namespace {

GLuint compile(GLenum type, const std::string& src, std::string* log) {
  const GLuint s = glCreateShader(type);
  const char* p = src.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char buf[4096];
    glGetShaderInfoLog(s, sizeof buf, nullptr, buf);
    *log += buf;
  }
  return s;
}

// The points: pixel (x, y) of a W-wide target carries the surface point and normal of one sample.
const char* kVertex = R"(#version 300 es
in vec2 a_pixel;
in vec3 a_position;
in vec3 a_normal;
uniform vec2 u_target;
out vec3 v_position;
out vec3 v_normal;
void main() {
  v_position = a_position;
  v_normal = a_normal;
  gl_Position = vec4((a_pixel + 0.5) / u_target * 2.0 - 1.0, 0.0, 1.0);
  gl_PointSize = 1.0;
}
)";

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(ShaderGl, FacetIblGlslMatchesTheCpuShadingFromTheBakedFiles) {
  if (const std::string why = gl::gl_unavailable(); !why.empty()) GTEST_SKIP() << "OpenGL through EGL is not available here: " << why;
  const gl::CurrentContext current;

  // Bake the shared museum map when it is there, else a synthetic sky with a small bright sun.
  const std::string museum = std::string(FACET_SOURCE_DIR) + "/../shared/data/env/museum.exr";
  BakeJob job;
  job.size = 64, job.levels = 6, job.samples = 128, job.lut_size = 64, job.threads = 2;
  Environment env;
  if (std::filesystem::exists(museum)) {
    job.env_path = museum;
    env = load_bake_environment(job);
  } else {
    env.kind = Environment::Kind::sky;
  }
  const std::string dir = (std::filesystem::temp_directory_path() / ("facet-gl-test-" + std::to_string(::getpid()))).string();
  job.out_dir = dir;
  const IblAssets assets = bake_assets(job, env);
  write_bake(job, assets);

  // The files, as a viewer loads them: EXR faces into one mipmapped cube, the PNG table.
  GLuint cube = 0, dfg = 0;
  glGenTextures(1, &cube);
  glBindTexture(GL_TEXTURE_CUBE_MAP, cube);
  const char* faces[6] = {"px", "nx", "py", "ny", "pz", "nz"};
  for (int l = 0; l < job.levels; ++l)
    for (int f = 0; f < 6; ++f) {
      const Texture t = read_image(dir + "/specular_l" + std::to_string(l) + "_" + faces[f] + ".exr", false);
      glTexImage2D(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), l, GL_RGBA32F, t.width, t.height, 0, GL_RGBA, GL_FLOAT, t.texels.data());
    }
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LEVEL, job.levels - 1);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) glTexParameteri(GL_TEXTURE_CUBE_MAP, w, GL_CLAMP_TO_EDGE);
  {
    const std::string bytes = read_input_file(dir + "/dfg.png", "DFG table");
    const DecodedImage png = decode_image(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), "dfg.png");
    ASSERT_EQ(png.bits, 16);
    ASSERT_EQ(png.channels, 3);
    std::vector<float> rgba(size_t(png.width) * png.height * 4, 1.0f);
    const auto* s = reinterpret_cast<const uint16_t*>(png.data.data());
    for (size_t i = 0; i < size_t(png.width) * png.height; ++i)
      for (int c = 0; c < 3; ++c) rgba[i * 4 + c] = float(s[i * 3 + c]) / 65535.0f;
    glGenTextures(1, &dfg);
    glBindTexture(GL_TEXTURE_2D, dfg);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, png.width, png.height, 0, GL_RGBA, GL_FLOAT, rgba.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  std::filesystem::remove_all(dir);
  // Linear filtering of 32-bit float textures and float colour buffers, extensions in ES 3 (a
  // viewer checks OES_texture_float_linear and EXT_color_buffer_float), are core in desktop GL 4.3;
  // seamless cube filtering, always on in ES 3, is a switch there (off, the seams' texels differ:
  // 99th percentile 0.12).
  glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);

  std::string log;
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertex, &log);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, read_text(std::string(FACET_SOURCE_DIR) + "/shaders/facet_ibl.glsl"), &log);
  ASSERT_TRUE(log.empty()) << log;
  const GLuint prog = glCreateProgram();
  glAttachShader(prog, vs);
  glAttachShader(prog, fs);
  glLinkProgram(prog);
  GLint linked = 0;
  glGetProgramiv(prog, GL_LINK_STATUS, &linked);
  ASSERT_TRUE(linked);
  glUseProgram(prog);

  // Samples: normals over the sphere (every face and seam), views on their side of the surface.
  constexpr int kW = 64, kH = 64, kN = kW * kH;
  std::vector<float> pixel, position, normal;
  std::vector<Vec3> ns, vs_cpu;
  const Vec3 camera{0.3f, 0.2f, 4.0f};
  Pcg32 rng(5);
  for (int i = 0; i < kN; ++i) {
    Vec3 n;
    do n = Vec3{2 * rng.next_float() - 1, 2 * rng.next_float() - 1, 2 * rng.next_float() - 1};
    while (length_squared(n) > 1 || length_squared(n) < 1e-4f);
    n = normalize(n);
    // A surface point whose view direction towards the camera makes n·v ≥ 0.05.
    Vec3 v;
    do v = normalize(Vec3{2 * rng.next_float() - 1, 2 * rng.next_float() - 1, 2 * rng.next_float() - 1});
    while (dot(v, n) < 0.05f);
    const Vec3 pos = camera - v * 3.0f;
    pixel.insert(pixel.end(), {float(i % kW), float(i / kW)});
    position.insert(position.end(), {pos.x, pos.y, pos.z});
    normal.insert(normal.end(), {n.x, n.y, n.z});
    ns.push_back(n);
    vs_cpu.push_back(normalize(camera - pos));
  }
  GLuint vao = 0, buf[3] = {};
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(3, buf);
  const std::vector<float>* data[3] = {&pixel, &position, &normal};
  const char* names[3] = {"a_pixel", "a_position", "a_normal"};
  for (int k = 0; k < 3; ++k) {
    glBindBuffer(GL_ARRAY_BUFFER, buf[k]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data[k]->size() * sizeof(float)), data[k]->data(), GL_STATIC_DRAW);
    const GLint loc = glGetAttribLocation(prog, names[k]);
    ASSERT_GE(loc, 0) << names[k];
    glEnableVertexAttribArray(GLuint(loc));
    glVertexAttribPointer(GLuint(loc), k == 0 ? 2 : 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  }
  GLuint fbo = 0, rb = 0;
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, kW, kH);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
  ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));
  glViewport(0, 0, kW, kH);

  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_CUBE_MAP, cube);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, dfg);
  glUniform1i(glGetUniformLocation(prog, "u_specular"), 0);
  glUniform1i(glGetUniformLocation(prog, "u_dfg"), 1);
  glUniform2f(glGetUniformLocation(prog, "u_target"), float(kW), float(kH));
  glUniform3f(glGetUniformLocation(prog, "u_camera"), camera.x, camera.y, camera.z);
  glUniform1f(glGetUniformLocation(prog, "u_levels"), float(job.levels));
  std::vector<float> sh;
  for (const Rgb& c : assets.sh.coeffs) sh.insert(sh.end(), {c.r, c.g, c.b});
  glUniform3fv(glGetUniformLocation(prog, "u_sh"), 9, sh.data());

  struct Case { Rgb c; float metallic, roughness, specular, tint; };
  const Case cases[] = {{Rgb(1.0f), 1, 0.0f, 0.5f, 0}, {Rgb(0.9f, 0.6f, 0.3f), 1, 0.35f, 0.5f, 0}, {Rgb(1.0f), 1, 1.0f, 0.5f, 0},
                        {Rgb(0.5f), 0, 0.1f, 0.5f, 0}, {Rgb(0.2f, 0.5f, 0.8f), 0, 0.6f, 1.0f, 0.7f}, {Rgb(0.8f), 0.5f, 0.8f, 0.3f, 0}};
  std::vector<double> rel;
  for (const Case& cs : cases) {
    glUniform3f(glGetUniformLocation(prog, "baseColor"), cs.c.r, cs.c.g, cs.c.b);
    glUniform1f(glGetUniformLocation(prog, "metallic"), cs.metallic);
    glUniform1f(glGetUniformLocation(prog, "roughness"), cs.roughness);
    glUniform1f(glGetUniformLocation(prog, "specular"), cs.specular);
    glUniform1f(glGetUniformLocation(prog, "specularTint"), cs.tint);
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    glDrawArrays(GL_POINTS, 0, kN);
    std::vector<float> out(size_t(kN) * 4);
    glReadPixels(0, 0, kW, kH, GL_RGBA, GL_FLOAT, out.data());
    ASSERT_EQ(glGetError(), GLenum(GL_NO_ERROR));
    DisneyMaterial m;
    m.base_color = cs.c, m.metallic = cs.metallic, m.roughness = cs.roughness, m.specular = cs.specular, m.specular_tint = cs.tint;
    for (int i = 0; i < kN; ++i) {
      const Rgb cpu = shade_split_sum(assets, m, ns[size_t(i)], vs_cpu[size_t(i)]);
      const float* g = &out[size_t(i) * 4];
      ASSERT_EQ(g[3], 1.0f) << "sample " << i << " was not drawn";
      for (int c = 0; c < 3; ++c) rel.push_back(std::abs(double(g[c]) - cpu[c]) / std::max(1e-3, double(cpu[c])));
    }
  }
  std::sort(rel.begin(), rel.end());
  const double median = rel[rel.size() / 2], p99 = rel[rel.size() * 99 / 100], worst = rel.back();
  std::printf("GLSL vs shade_split_sum over %zu channel values: median %.2g, 99th percentile %.2g, max %.2g\n", rel.size(), median,
              p99, worst);
  // The same formula and the same data: they differ by rounding (llvmpipe filters with 8-bit
  // weights) and at cube corners, where seamless filtering is the implementation's choice.
  // Measured: median 1.7e-4, 99th percentile 1.1e-2 (before the CPU lookup was seamless: 10 %).
  EXPECT_LT(median, 5e-4);
  EXPECT_LT(p99, 2e-2);
}

}  // namespace
}  // namespace facet
