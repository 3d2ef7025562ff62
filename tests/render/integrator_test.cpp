// The path tracer against closed forms and against itself: the white furnace, a diffuse plane
// under a uniform sky (ρ·L), punctual lights over a Lambertian plane (I ρ cos / (π d²)), a square
// area light (the differential-area form factor) under all three light strategies, environment
// importance vs uniform sampling, normal maps without light leaks, instancing, cancellation.
// Tolerances are stated per test and derived from the pixels' own spread where noise enters.
#include <cstdio>

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "facet/analysis/checks.h"
#include "facet/bsdf/file_brdf.h"
#include "facet/gl/compute.h"
#include "facet/math/frame.h"
#include "facet/math/numeric.h"
#include "facet/render/accel.h"
#include "facet/render/integrator.h"
#include "facet/render/shading_normal.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace facet {
namespace {

struct Stat {
  double mean = 0, se = 0;
};
// Mean of channel c over a pixel rectangle, and its standard error from the pixels' spread
// (pixels are independent: each has its own random streams).
Stat region(const Image& img, int x0, int y0, int x1, int y1, int c = 1) {
  double s = 0, s2 = 0;
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const double v = img.at(x, y)[c];
      s += v, s2 += v * v, ++n;
    }
  const double m = s / n;
  return {m, std::sqrt(std::max(0.0, s2 / n - m * m) / n)};
}
Stat whole(const Image& img, int c = 1) { return region(img, 0, 0, img.width, img.height, c); }

int lambert(Scene& s, Rgb albedo) {
  DisneyMaterial m;
  m.base_color = albedo;
  const int id = s.add_material("lambert", m);
  s.materials[size_t(id)].lambert = true;
  return id;
}

void add_plane(Scene& s, int material, float half = 100.0f) {
  Mesh m;
  m.positions = {{-half, 0, -half}, {half, 0, -half}, {half, 0, half}, {-half, 0, half}};
  m.indices = {0, 2, 1, 0, 3, 2};
  m.material = material;
  s.add_mesh(std::move(m));
}

// An orthographic camera above the origin looking down at a square of side `size`.
void top_camera(Scene& s, float size) {
  s.camera.kind = Camera::Kind::orthographic;
  s.camera.position = {0, 10, 0};
  s.camera.look_at = {0, 0, 0};
  s.camera.up = {0, 0, -1};
  s.camera.ortho_height = size;
}

TEST(Integrator, WhiteLambertianSphereVanishesInAWhiteFurnace) {
  Scene s;
  s.environment.color = Rgb(1.0f);
  s.spheres.push_back({{0, 0, 0}, 1.0f, lambert(s, Rgb(1.0f))});
  s.camera.position = {0, 0, 4};
  s.camera.fov_deg = 20;  // the sphere fills the view
  s.finalize("test");
  RenderSettings st;
  st.width = st.height = 48, st.spp = 32, st.max_depth = 64;
  const Image img = render(s, st);
  const Stat m = whole(img);
  // The estimator is unbiased with per-pixel noise; 4 standard errors plus float rounding.
  EXPECT_LT(m.se, 0.002);
  EXPECT_NEAR(m.mean, 1.0, 4 * m.se + 1e-4);
}

TEST(Integrator, DiffusePlaneUnderAUniformSkyReadsAlbedoTimesRadiance) {
  for (LightStrategy strategy : {LightStrategy::mis, LightStrategy::light, LightStrategy::brdf}) {
    Scene s;
    s.environment.color = Rgb(2.0f);
    add_plane(s, lambert(s, {0.6f, 0.3f, 0.1f}));
    top_camera(s, 2);
    s.finalize("test");
    RenderSettings st;
    st.width = st.height = 32, st.spp = 16, st.strategy = strategy;
    const Image img = render(s, st);
    const double expected[3] = {1.2, 0.6, 0.2};
    for (int c = 0; c < 3; ++c) {
      const Stat m = whole(img, c);
      EXPECT_NEAR(m.mean, expected[c], 4 * m.se + 1e-5) << "strategy " << int(strategy) << " channel " << c;
    }
  }
}

TEST(Integrator, PointLightOverALambertianPlaneFollowsTheInverseSquareLaw) {
  Scene s;
  s.environment.color = Rgb(0.0f);
  const float rho = 0.5f, I = 10.0f, h = 2.0f;
  add_plane(s, lambert(s, Rgb(rho)));
  s.lights.push_back({Light::Kind::point, {0, h, 0}, {0, -1, 0}, Rgb(I)});
  top_camera(s, 4);
  s.finalize("test");
  RenderSettings st;
  st.width = st.height = 64, st.spp = 64;
  const Image img = render(s, st);
  double worst = 0, mean_err = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      // The pixel's footprint on the plane (up = −z, so image rows run towards +z), integrated
      // by an 8 × 8 midpoint rule: the box filter's expectation.
      double expected = 0;
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) {
          const double px = -2 + 4 * (x + (i + 0.5) / 8) / 64, pz = -2 + 4 * (y + (j + 0.5) / 8) / 64;
          const double d2 = px * px + pz * pz + h * h;
          expected += rho / kPi * I * (h / std::sqrt(d2)) / d2 / 64;
        }
      const double err = std::abs(img.at(x, y).g - expected) / expected;
      worst = std::max(worst, err), mean_err += err / (64 * 64);
    }
  // The only randomness is the position within the pixel (the light is sampled exactly): about
  // 0.1 % per pixel at 64 spp, 0.7 % at worst over 4096 pixels. A half-pixel offset of the camera
  // would read 0.7 % on average, a wrong cosine power tens of percent.
  EXPECT_LT(worst, 0.012);
  EXPECT_LT(mean_err, 0.002);
  st.strategy = LightStrategy::brdf;  // BRDF sampling cannot find a delta light
  EXPECT_EQ(whole(render(s, st)).mean, 0.0);
}

TEST(Integrator, SpotAndDirectionalLights) {
  Scene s;
  s.environment.color = Rgb(0.0f);
  const float rho = 0.8f, h = 1.0f;
  add_plane(s, lambert(s, Rgb(rho)));
  Light spot{Light::Kind::spot, {0, h, 0}, {0, -1, 0}, Rgb(4.0f)};
  spot.cos_inner = std::cos(20 * kPi / 180), spot.cos_outer = std::cos(30 * kPi / 180);
  s.lights.push_back(spot);
  top_camera(s, 4);
  s.finalize("test");
  RenderSettings st;
  st.width = st.height = 101, st.spp = 4;
  const Image img = render(s, st);
  const auto value_at = [&](double px) { return img.at(int((px + 2) / 4 * 101), 50).g; };
  const auto full = [&](double px) {
    const double d2 = px * px + h * h;
    return rho / kPi * 4 * (h / std::sqrt(d2)) / d2;
  };
  EXPECT_NEAR(value_at(0.0), full(0.0), 0.01 * full(0.0));
  EXPECT_NEAR(value_at(0.25), full(0.25), 0.02 * full(0.25));  // 14°: inside the inner cone
  EXPECT_EQ(value_at(0.8), 0.0f);                               // 39°: outside the outer cone
  const float mid = value_at(std::tan(25 * kPi / 180));
  EXPECT_GT(mid, 0.05f * full(0.47));
  EXPECT_LT(mid, 0.5f * full(0.47));

  s.lights = {{Light::Kind::directional, {}, normalize(Vec3{0, -1, -1}), Rgb(3.0f)}};
  const Stat d = whole(render(s, st));
  EXPECT_NEAR(d.mean, rho / kPi * 3 * std::cos(kPi / 4), 1e-5);
}

double square_irradiance(double a, double h, double L) {
  const double X = a / h, s = std::sqrt(1 + X * X);
  return kPi * L * 4 * (1 / (2 * kPi)) * 2 * (X / s) * std::atan(X / s);
}

TEST(Integrator, SquareAreaLightMatchesTheFormFactorWithEveryStrategy) {
  Scene s;
  s.environment.color = Rgb(0.0f);
  const float rho = 0.5f;
  add_plane(s, lambert(s, Rgb(rho)));
  Mesh light;
  light.positions = {{-0.5f, 1, -0.5f}, {0.5f, 1, -0.5f}, {0.5f, 1, 0.5f}, {-0.5f, 1, 0.5f}};
  light.indices = {0, 1, 2, 0, 2, 3};
  light.material = s.add_material("light", DisneyMaterial{Rgb(0.0f), 0, 0, 0, 1}, Rgb(3.0f));
  s.add_mesh(std::move(light));
  // A narrow camera between the plane and the light, looking straight down at the origin.
  s.camera.position = {0, 0.5f, 0};
  s.camera.look_at = {0, 0, 0};
  s.camera.up = {0, 0, -1};
  s.camera.fov_deg = 1;
  s.finalize("test");
  const double expected = rho / kPi * square_irradiance(0.5, 1.0, 3.0);
  for (LightStrategy strategy : {LightStrategy::mis, LightStrategy::light, LightStrategy::brdf}) {
    RenderSettings st;
    st.width = st.height = 32, st.spp = strategy == LightStrategy::brdf ? 256 : 64, st.strategy = strategy;
    const Stat m = whole(render(s, st));
    EXPECT_NEAR(m.mean, expected, 4 * m.se + 0.003 * expected) << "strategy " << int(strategy);
    EXPECT_LT(m.se, 0.01 * expected);
  }
}

Environment bright_spot_map() {
  auto t = std::make_shared<Texture>();
  t->width = 64, t->height = 32;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const bool sun = x >= 30 && x <= 33 && y >= 8 && y <= 10;
      const float v = sun ? 60.0f : 0.3f + 0.01f * float(y);
      for (float c : {v, v, 0.9f * v, 1.0f}) t->texels.push_back(c);
    }
  Environment e;
  e.kind = Environment::Kind::map;
  e.map = t;
  e.rotation_deg = 15;
  return e;
}

TEST(Integrator, EnvironmentImportanceAndUniformSamplingAndAllStrategiesAgree) {
  Scene s;
  s.environment = bright_spot_map();
  DisneyMaterial m;
  m.base_color = {0.7f, 0.5f, 0.3f}, m.roughness = 0.4f, m.metallic = 0.3f;
  s.spheres.push_back({{0, 0, 0}, 1, s.add_material("sphere", m)});
  s.camera.position = {0, 0, 3.2f};
  s.camera.fov_deg = 40;
  s.finalize("test");
  RenderSettings st;
  st.width = st.height = 24, st.spp = 256;
  const Image ref = render(s, st);
  const Stat r = whole(ref);
  struct Variant {
    bool importance;
    LightStrategy strategy;
  };
  for (const Variant v : {Variant{false, LightStrategy::mis}, Variant{true, LightStrategy::light}, Variant{true, LightStrategy::brdf}}) {
    st.env_importance = v.importance, st.strategy = v.strategy, st.seed = 9;
    const Image img = render(s, st);
    // The difference image: the same pixels, independent noise; its mean is 0 if both agree.
    Image diff(st.width, st.height);
    for (size_t i = 0; i < img.pixels.size(); ++i) diff.pixels[i] = img.pixels[i] - ref.pixels[i];
    const Stat d = whole(diff);
    EXPECT_NEAR(d.mean, 0.0, 4 * d.se + 1e-3 * r.mean) << "importance " << v.importance << " strategy " << int(v.strategy);
    EXPECT_LT(d.se, 0.02 * r.mean);  // the comparison is tight enough to mean something
  }
}

// Under MIS a constant environment is sampled as a light only at vertices at least
// kEnvNeeRoughness rough (the smoother ones leave it to BRDF sampling, and the environment's MIS
// weight at the next miss is 1 there): smooth and rough spheres that see each other, in front of a
// white wall, agree with light sampling alone and BRDF sampling alone.
TEST(Integrator, ConstantEnvironmentLeftToBrdfSamplingOnSmoothVerticesStaysUnbiased) {
  Scene s;
  s.environment.kind = Environment::Kind::uniform;
  s.environment.color = {0.9f, 0.8f, 0.7f};
  DisneyMaterial smooth, rough;
  smooth.base_color = {0.8f, 0.6f, 0.4f}, smooth.roughness = 0.2f, smooth.metallic = 0.5f;
  rough.base_color = {0.5f, 0.7f, 0.9f}, rough.roughness = 0.8f;
  s.spheres.push_back({{-0.55f, 0, 0}, 0.5f, s.add_material("smooth", smooth)});
  s.spheres.push_back({{0.55f, 0, 0}, 0.5f, s.add_material("rough", rough)});
  const int wall = lambert(s, Rgb(0.7f));
  Mesh m;
  m.positions = {{-3, -3, -1}, {3, -3, -1}, {3, 3, -1}, {-3, 3, -1}};
  m.indices = {0, 1, 2, 0, 2, 3};
  m.material = wall;
  s.add_mesh(std::move(m));
  s.camera.position = {0, 0, 3.5f};
  s.camera.fov_deg = 40;
  s.finalize("test");
  RenderSettings st;
  st.width = st.height = 24, st.spp = 256, st.max_depth = 8;
  const Image ref = render(s, st);
  const Stat r = whole(ref);
  for (const LightStrategy strategy : {LightStrategy::light, LightStrategy::brdf}) {
    st.strategy = strategy, st.seed = 11;
    const Image img = render(s, st);
    Image diff(st.width, st.height);
    for (size_t i = 0; i < img.pixels.size(); ++i) diff.pixels[i] = img.pixels[i] - ref.pixels[i];
    const Stat d = whole(diff);
    std::printf("strategy %d against MIS: %+.5f ± %.5f (mean %.4f)\n", int(strategy), d.mean, d.se, r.mean);
    EXPECT_NEAR(d.mean, 0.0, 4 * d.se + 1e-3 * r.mean) << "strategy " << int(strategy);
    EXPECT_LT(d.se, 0.01 * r.mean);
  }
}

// A 100 × 100 plane at y = 0 of material `mat` whose normal map tilts the shading normal by
// `tilt_deg` towards +x (u runs along +x: the tangent is +x), seen by top_camera.
void add_normal_mapped_plane(Scene& s, int mat, float tilt_deg) {
  Texture t;
  t.width = t.height = 1;
  const float a = tilt_deg * kPi / 180;
  t.texels = {0.5f + 0.5f * std::sin(a), 0.5f, 0.5f + 0.5f * std::cos(a), 1.0f};
  s.textures.push_back(t);
  s.materials[size_t(mat)].normal_texture.index = int(s.textures.size()) - 1;
  Mesh m;
  m.positions = {{-50, 0, -50}, {50, 0, -50}, {50, 0, 50}, {-50, 0, 50}};
  m.normals.assign(4, Vec3{0, 1, 0});
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 2, 1, 0, 3, 2};
  m.material = mat;
  s.add_mesh(std::move(m));
  top_camera(s, 2);
}

// A white Lambertian plane whose normal map tilts the shading normal by 30° towards +x, lit by a
// directional light.
Scene normal_mapped_plane(Vec3 light_dir) {
  Scene s;
  s.environment.color = Rgb(0.0f);
  add_normal_mapped_plane(s, lambert(s, Rgb(1.0f)), 30);
  s.lights.push_back({Light::Kind::directional, {}, light_dir, Rgb(1.0f)});
  s.finalize("test");
  return s;
}

TEST(Integrator, NormalMapsTiltShadingWithoutLightLeaks) {
  RenderSettings st;
  st.width = st.height = 8, st.spp = 1;
  // Light from 30° towards +x: along the tilted normal, cos = 1.
  const Vec3 towards{std::sin(30 * kPi / 180), std::cos(30 * kPi / 180), 0};
  EXPECT_NEAR(whole(render(normal_mapped_plane(-towards), st)).mean, 1.0 / kPi, 1e-5);
  // From 30° towards −x: 60° from the shading normal, cos = 0.5.
  EXPECT_NEAR(whole(render(normal_mapped_plane({towards.x, -towards.y, 0}), st)).mean, 0.5 / kPi, 1e-5);
  // From below the geometric surface, 10° under the horizon on the +x side, where the shading
  // normal would still see it (cos 50°): nothing, no light leaks.
  const Vec3 below{std::cos(10 * kPi / 180), -std::sin(10 * kPi / 180), 0};
  EXPECT_EQ(whole(render(normal_mapped_plane(-below), st)).mean, 0.0);
}

// bend_shading_normal: the identity while the mirror reflection of wo stays above the geometric
// surface; otherwise a normal whose reflection of wo lies exactly at the threshold above it, with
// the viewer above its horizon. Random normals tilted up to 89° from ng, and views down to 1°.
TEST(ShadingNormal, BendingKeepsTheMirrorReflectionAboveTheSurface) {
  Pcg32 rng(5);
  int bent = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 ng = square_to_uniform_sphere({rng.next_float(), rng.next_float()});
    const Frame f = Frame::from_normal(ng);
    auto around = [&](float max_deg) {
      const float th = max_deg * kPi / 180 * rng.next_float(), ph = kTwoPi * rng.next_float();
      return f.to_world({std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)});
    };
    const Vec3 ns = around(89), wo = around(89);
    const Vec3 n = bend_shading_normal(ns, ng, wo);
    EXPECT_NEAR(length(n), 1.0f, 1e-5f);
    const Vec3 r = n * (2 * dot(n, wo)) - wo;
    const float tau = std::min(0.01f, 0.9f * dot(ng, wo));
    const Vec3 r_ns = ns * (2 * dot(ns, wo)) - wo;
    if (dot(r_ns, ng) >= tau && dot(ns, wo) > 0) {
      EXPECT_EQ(n, ns);  // nothing to fix: untouched
    } else {
      ++bent;
      EXPECT_NEAR(dot(r, ng), tau, 2e-4f);  // lifted exactly to the threshold
      // The reflection keeps its azimuth about ng where it had one.
      const Vec3 a = r - ng * dot(r, ng), b = r_ns - ng * dot(r_ns, ng);
      if (length(b) > 0.1f) {
        EXPECT_GT(dot(normalize(a), normalize(b)), 0.999f);
      }
    }
    EXPECT_GT(dot(n, wo), 0.0f);
    EXPECT_GT(dot(r, ng), 0.0f);
  }
  EXPECT_GT(bent, 1000);  // the sweep reaches the case it is about
}

// A `.brdf` file in the white furnace: an orthographic view straight down at a plane of ward.brdf
// under a white sky reads the file's albedo at normal incidence, which `facet brdf albedo`'s
// estimate (directional_albedo of the GLSL itself) gives. The render reads the file's table, so
// this checks the table and its sampler in the renderer against the GLSL. Skips without GL 4.3.
TEST(Integrator, BrdfFileInAFurnaceReadsItsAlbedo) {
  if (const std::string why = gl::gl_unavailable(); !why.empty()) GTEST_SKIP() << why;
  const auto file = FileBrdf::load(std::string(FACET_SOURCE_DIR) + "/tests/data/brdf/ward.brdf",
                                   {{"rho_d", "0.5"}, {"rho_s", "0.4"}, {"alpha_x", "0.3"}, {"alpha_y", "0.3"}});
  Scene s;
  s.environment.color = Rgb(1.0f);
  const int id = s.add_material("ward", DisneyMaterial{});
  s.materials[size_t(id)].spec.brdf_file = file;
  add_plane(s, id);
  top_camera(s, 2);
  s.finalize("test");
  RenderSettings st;
  st.width = st.height = 32, st.spp = 64;
  const Stat w = whole(render(s, st));
  const AlbedoEstimate e = directional_albedo(functions_of(AnyBrdf(file.get())), {0, 0, 1}, 400000, 5);
  std::printf("render %.5f ± %.5f, albedo of the GLSL %.5f ± %.5f\n", w.mean, w.se, e.mean.g, e.std_error.g);
  EXPECT_LT(w.se, 2e-3);
  // 4 combined standard errors, plus 0.2 % for the table's trilinear reading of the lobe.
  EXPECT_NEAR(w.mean, e.mean.g, 4 * std::hypot(w.se, double(e.std_error.g)) + 0.002);
}

// A white mirror-like metal plane whose normal map tilts the shading normal 60° away, seen from
// straight above in a white furnace: the view reflects 30° below the surface. Dropping those
// paths rendered it black (0); with the bent normal the reflection grazes just above the surface
// and the environment is seen (0.72: the part of the glossy lobe above the horizon survives).
TEST(Integrator, NormalMappedMetalIsNotBlackWhereItsNormalFacesAway) {
  Scene s;
  s.environment.color = Rgb(1.0f);
  DisneyMaterial metal;
  metal.base_color = Rgb(1.0f), metal.metallic = 1, metal.roughness = 0.1f;
  add_normal_mapped_plane(s, s.add_material("metal", metal), 60);
  s.finalize("test");
  RenderSettings st;
  st.width = st.height = 16, st.spp = 16;
  const Stat w = whole(render(s, st));
  std::printf("furnace mean %.4f ± %.4f\n", w.mean, w.se);
  EXPECT_GT(w.mean, 0.6);
  EXPECT_LE(w.mean, 1.0 + 4 * w.se);
}

// The square [−1, 1]² at z = 0 facing +z, with normals and UVs (v down): the Accel tests' mesh.
Mesh unit_quad() {
  Mesh m;
  m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

TEST(Accel, InstancesShareAMeshAndReportWorldSpaceAttributes) {
  Scene s;
  Mesh m = unit_quad();
  s.add_mesh(std::move(m), Affine::translate({-3, 0, 0}));
  s.instances.push_back({0, Affine::translate({3, 0, -2}) * Affine::rotate({0, 1, 0}, kPi / 2) * Affine::scale({2, 2, 2})});
  s.finalize("test");
  const Accel accel(s);
  const Hit a = accel.intersect({{-3, 0.5f, 5}, {0, 0, -1}}, 0);
  ASSERT_TRUE(a.valid());
  EXPECT_EQ(a.instance, 0);
  EXPECT_NEAR(a.t, 5, 1e-5f);
  EXPECT_NEAR(a.ns.z, 1, 1e-6f);
  EXPECT_NEAR(a.uv.set[0].x, 0.5f, 1e-5f);
  EXPECT_NEAR(a.uv.set[0].y, 0.25f, 1e-5f);
  // The second instance: rotated a quarter turn about +y (its normal +z becomes +x), scaled 2.
  const Hit b = accel.intersect({{10, 1.0f, -2.5f}, {-1, 0, 0}}, 0);
  ASSERT_TRUE(b.valid());
  EXPECT_EQ(b.instance, 1);
  EXPECT_NEAR(b.t, 7, 1e-4f);
  EXPECT_NEAR(b.ng.x, 1, 1e-5f);
  EXPECT_NEAR(b.ns.x, 1, 1e-5f);
  EXPECT_NEAR(b.p.y, 1.0f, 1e-5f);
  EXPECT_NEAR(b.uv.set[0].y, 0.25f, 1e-5f);  // y = 1 on a mesh of half-size 2 is v = 0.25
  EXPECT_FALSE(accel.intersect({{0, 0, 5}, {0, 0, -1}}, 0).valid());
}

// A single-sided quad placed by a mirroring transform, drawn alone and beside a second instance of
// its mesh: the mirror's negative determinant keeps the object's front the front (glTF's rule;
// the hit filter works in object space), so seen from +z it is hit, from −z it is not, in both
// scenes alike, with the same attributes.
TEST(Accel, AMirroringInstanceKeepsTheObjectsFrontFace) {
  const Affine place = Affine::translate({0.5f, 0, -1}) * Affine::scale({-2, 1, 1});
  const auto build = [&](bool twice) {
    Scene s;
    Mesh m = unit_quad();
    m.material = s.add_material("one-sided", DisneyMaterial{});
    s.materials[0].double_sided = false;
    s.add_mesh(std::move(m), place);
    if (twice) s.instances.push_back({0, Affine::translate({100, 0, 0})});
    s.finalize("test");
    return s;
  };
  const Scene once = build(false), twice = build(true);
  const Accel a(once), b(twice);
  for (float x : {-1.2f, 0.0f, 0.7f, 2.1f}) {
    const Hit front_a = a.intersect({{x, 0.3f, 5}, {0, 0, -1}}, 0), front_b = b.intersect({{x, 0.3f, 5}, {0, 0, -1}}, 0);
    ASSERT_TRUE(front_a.valid()) << x;
    ASSERT_TRUE(front_b.valid()) << x;
    EXPECT_EQ(front_a.instance, 0);
    EXPECT_NEAR(front_a.t, 6, 1e-5f);
    EXPECT_NEAR(front_a.t, front_b.t, 1e-5f);
    EXPECT_NEAR(front_a.ng.z, front_b.ng.z, 1e-6f);
    EXPECT_NEAR(front_a.ng.z, -1, 1e-6f);  // the world winding's normal (Affine::normal, the cofactor): mirrored
    EXPECT_NEAR(front_a.ns.z, front_b.ns.z, 1e-6f);
    EXPECT_NEAR(front_a.uv.set[0].x, front_b.uv.set[0].x, 1e-5f);
    EXPECT_NEAR(front_a.uv.set[0].x, 0.5f - 0.5f * (x - 0.5f) / 2, 1e-5f);  // mirrored: u runs against x
    EXPECT_NEAR(front_a.p.x, x, 1e-5f);
    // From behind, the single-sided quad lets the ray through in both scenes.
    EXPECT_FALSE(a.intersect({{x, 0.3f, -5}, {0, 0, 1}}, 0).valid()) << x;
    EXPECT_FALSE(b.intersect({{x, 0.3f, -5}, {0, 0, 1}}, 0).valid()) << x;
    EXPECT_FALSE(a.occluded({x, 0.3f, -5}, {0, 0, 1}, 0, 10)) << x;
    EXPECT_TRUE(a.occluded({x, 0.3f, 5}, {0, 0, -1}, 0, 10)) << x;
  }
  EXPECT_FALSE(a.intersect({{3.0f, 0.3f, 5}, {0, 0, -1}}, 0).valid());  // beyond the mirrored quad (x in [-1.5, 2.5])
}

TEST(Integrator, GaussianFilterKeepsAUniformImageUniform) {
  Scene s;
  s.environment.color = Rgb(0.7f);
  s.spheres.push_back({{0, 0, -100}, 1, 0});
  s.camera.look_at = {0, 0, 10};  // looking away from the sphere: only the background shows
  s.finalize("test");
  RenderSettings st;
  st.width = st.height = 8, st.spp = 8, st.filter = PixelFilter::gaussian;
  for (const Rgb& p : render(s, st).pixels) EXPECT_FLOAT_EQ(p.g, 0.7f);
}

TEST(Integrator, CancellationStopsAtAPassBoundaryAndReportsTheTrueSpp) {
  const Scene s = default_scene();
  RenderSettings st;
  st.width = 512, st.height = 512, st.spp = 64;  // one sample per pixel per pass
  std::atomic<bool> cancel{false};
  std::atomic<int64_t> progress{0};
  st.cancel = &cancel, st.progress = &progress;
  std::thread watcher([&] {
    while (progress.load() < 2 * 512 * 512) std::this_thread::yield();
    cancel = true;
  });
  RenderStats stats;
  const Image img = render(s, st, &stats);
  watcher.join();
  EXPECT_TRUE(stats.cancelled);
  EXPECT_GE(stats.spp, 2);
  EXPECT_LT(stats.spp, 64);
  EXPECT_EQ(stats.camera_samples, int64_t(stats.spp) * 512 * 512);
  // The partial image is the same as a render asked for exactly that many samples.
  RenderSettings full = st;
  full.spp = stats.spp, full.cancel = nullptr, full.progress = nullptr;
  EXPECT_EQ(render(s, full).pixels, img.pixels);
  // Cancelled before anything: no samples at all.
  cancel = true;
  const Image none = render(s, st, &stats);
  EXPECT_EQ(stats.spp, 0);
}

}  // namespace
}  // namespace facet

namespace facet {
namespace {

// The AOVs of a sphere of albedo (0.6, 0.3, 0.1) seen head-on from z = 4: at the centre pixel the
// albedo is the base colour, the normal faces the camera (+z) and the depth is 4 − 1 = 3; the
// background has none. The beauty is the same with and without them, and neither depends on the
// thread count.
TEST(Integrator, AovsHoldTheFirstHitsAlbedoNormalAndDepth) {
  Scene s;
  s.environment.color = Rgb(1.0f);
  s.spheres.push_back({{0, 0, 0}, 1.0f, lambert(s, {0.6f, 0.3f, 0.1f})});
  s.camera.position = {0, 0, 4};
  s.camera.fov_deg = 40;
  s.finalize("test");
  RenderSettings st;
  st.width = st.height = 33, st.spp = 8;
  RenderAovs aovs;
  const Image img = render(s, st, nullptr, &aovs);
  EXPECT_EQ(render(s, st).pixels, img.pixels);
  const size_t centre = 16 * 33 + 16, corner = 0;
  EXPECT_NEAR(aovs.albedo.pixels[centre].r, 0.6f, 1e-6);
  EXPECT_NEAR(aovs.albedo.pixels[centre].b, 0.1f, 1e-6);
  EXPECT_NEAR(aovs.normal.pixels[centre].b, 1.0f, 1e-3);  // z
  EXPECT_NEAR(aovs.depth[centre], 3.0f, 0.01f);
  EXPECT_EQ(aovs.albedo.pixels[corner], Rgb());
  EXPECT_EQ(aovs.normal.pixels[corner], Rgb());
  EXPECT_EQ(aovs.depth[corner], 0.0f);
  // A pixel on the sphere's right edge: its normal points right (+x), depth is larger.
  const size_t right = 16 * 33 + 22;
  EXPECT_GT(aovs.normal.pixels[right].r, 0.3f);
  EXPECT_NEAR(aovs.normal.pixels[right].g, 0.0f, 0.05f);
  EXPECT_GT(aovs.depth[right], 3.0f);
  for (int threads : {1, 2}) {
    RenderSettings t = st;
    t.threads = threads;
    RenderAovs other;
    EXPECT_EQ(render(s, t, nullptr, &other).pixels, img.pixels);
    EXPECT_EQ(other.albedo.pixels, aovs.albedo.pixels);
    EXPECT_EQ(other.normal.pixels, aovs.normal.pixels);
    EXPECT_EQ(other.depth, aovs.depth);
  }
}

}  // namespace
}  // namespace facet
