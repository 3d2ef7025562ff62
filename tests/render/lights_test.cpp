// Light sampling: the environment's 2D piecewise-constant sampler returns the density that pdf()
// states, that density integrates to one over the sphere, and importance-sampled estimates of
// ∫ L dω match quadrature; triangle lights return their solid-angle density, and the irradiance
// under a square light matches its closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "facet/math/numeric.h"
#include "facet/render/lights.h"
#include "facet/sampling/pcg32.h"

namespace facet {
namespace {

// A 64 × 32 map: a dim gradient and one bright 2 × 2 texel "sun".
Environment test_map(float rotation) {
  auto t = std::make_shared<Texture>();
  t->width = 64, t->height = 32;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const bool sun = (x == 40 || x == 41) && (y == 9 || y == 10);
      const float v = sun ? 500.0f : 0.2f + 0.01f * float(x);
      for (float c : {v, 0.8f * v, 0.6f * v, 1.0f}) t->texels.push_back(c);
    }
  Environment e;
  e.kind = Environment::Kind::map;
  e.map = t;
  e.rotation_deg = rotation;
  return e;
}

// ∫ f(ω) dω over the sphere by the midpoint rule in (θ, φ).
template <class F>
double sphere_quadrature(F f, int n = 800) {
  double s = 0;
  for (int i = 0; i < n; ++i) {
    const double theta = (i + 0.5) * kPi / n;
    for (int j = 0; j < 2 * n; ++j) {
      const double phi = (j + 0.5) * kPi / n;
      const Vec3 d{float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)), float(std::sin(theta) * std::sin(phi))};
      s += f(d) * std::sin(theta) * (kPi / double(n)) * (kPi / double(n));
    }
  }
  return s;
}

TEST(EnvironmentSampler, MapSamplesCarryTheirDensityWhichIntegratesToOne) {
  for (float rotation : {0.0f, 37.0f}) {
    const Environment env = test_map(rotation);
    const EnvironmentSampler es(env, true);
    ASSERT_FALSE(es.uniform());
    Pcg32 rng(11);
    for (int i = 0; i < 2000; ++i) {
      float pdf = 0;
      const Vec3 d = es.sample({rng.next_float(), rng.next_float()}, {0, 0, 1}, &pdf);
      ASSERT_NEAR(length(d), 1.0f, 1e-5f);
      if (pdf > 0) {
        ASSERT_NEAR(es.pdf(d, {0, 0, 1}), pdf, 2e-3f * pdf) << i;
      }
    }
    EXPECT_NEAR(sphere_quadrature([&](Vec3 d) { return es.pdf(d, {0, 0, 1}); }), 1.0, 3e-3) << rotation;
  }
}

TEST(EnvironmentSampler, ImportanceAndUniformEstimatesOfTheIntegralAgreeWithQuadrature) {
  const Environment env = test_map(20);
  const double exact = sphere_quadrature([&](Vec3 d) { return luminance(env.eval(d)); }, 1600);
  double se_of[2] = {0, 0};
  for (bool importance : {true, false}) {
    const EnvironmentSampler es(env, importance);
    Pcg32 rng(5);
    const int n = 400000;
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
      float pdf = 0;
      const Vec3 d = es.sample({rng.next_float(), rng.next_float()}, {0, 0, 1}, &pdf);
      const double v = pdf > 0 ? luminance(env.eval(d)) / pdf : 0.0;
      sum += v, sum2 += v * v;
    }
    const double mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
    EXPECT_NEAR(mean, exact, 4 * se + 2e-3 * exact) << (importance ? "importance" : "uniform");
    se_of[importance] = se;
  }
  EXPECT_LT(se_of[1], 0.2 * se_of[0]);  // the point of importance sampling: much less noise
}

TEST(EnvironmentSampler, SkyIsSampledByItsTabulatedLuminance) {
  Environment sky;
  sky.kind = Environment::Kind::sky;
  const EnvironmentSampler es(sky, true);
  ASSERT_FALSE(es.uniform());
  EXPECT_NEAR(sphere_quadrature([&](Vec3 d) { return es.pdf(d, {0, 0, 1}); }), 1.0, 3e-3);
  EXPECT_GT(es.pdf({0, 1, 0}, {}) + es.pdf({0.1f, 0.995f, 0}, {}), es.pdf({0, -0.9f, 0.43589f}, {}));  // brighter above
}

Scene square_light_scene(float half, float height, float radiance) {
  Scene s;
  s.environment.color = Rgb(0.0f);
  Mesh m;
  m.positions = {{-half, height, -half}, {half, height, -half}, {half, height, half}, {-half, height, half}};
  m.indices = {0, 1, 2, 0, 2, 3};
  m.material = s.add_material("light", DisneyMaterial{}, Rgb(radiance));
  s.add_mesh(std::move(m));
  s.finalize("test");
  return s;
}

// Irradiance at a point under the centre of a square of half-side a at height h with uniform
// radiance L: four corner rectangles, each with the differential-area form factor
// F = (1/2π) [X/√(1+X²) atan(Y/√(1+X²)) + Y/√(1+Y²) atan(X/√(1+Y²))], X = Y = a/h; E = π L ΣF.
double square_irradiance(double a, double h, double L) {
  const double X = a / h, s = std::sqrt(1 + X * X);
  const double F = (1 / (2 * kPi)) * 2 * (X / s) * std::atan(X / s);
  return kPi * L * 4 * F;
}

TEST(LightSampler, TriangleSamplesCarryTheirDensityAndEstimateTheIrradiance) {
  const Scene s = square_light_scene(0.5f, 1.0f, 3.0f);
  const Accel accel(s);
  const LightSampler ls(s, accel, true);
  ASSERT_EQ(ls.triangle_count(), 2u);
  Pcg32 rng(2);
  const Vec3 p{0, 0, 0};
  const int n = 200000;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    LightSample smp;
    ASSERT_TRUE(ls.sample(p, {0, 1, 0}, rng.next_float(), {rng.next_float(), rng.next_float()}, &smp));
    const Vec3 q = p + smp.wi * smp.distance;
    const Hit h = accel.intersect({p, smp.wi}, 0);
    ASSERT_TRUE(h.valid());
    ASSERT_NEAR(h.t, smp.distance, 1e-4f);
    const int k = ls.triangle_light(h.instance, h.prim);
    ASSERT_GE(k, 0);
    ASSERT_NEAR(ls.pdf_triangle(k, p, q, h.ng), smp.pdf, 1e-3f * smp.pdf);
    sum += double(smp.L.g) * smp.wi.y / smp.pdf;
  }
  EXPECT_NEAR(sum / n, square_irradiance(0.5, 1.0, 3.0), 0.005 * square_irradiance(0.5, 1.0, 3.0));
}

TEST(LightSampler, InfiniteAndLocalLightsShareSamplesEquallyAndAUniformSkyIsCosineSampled) {
  Scene s = square_light_scene(0.5f, 1.0f, 3.0f);
  s.environment.color = Rgb(1.0f);
  s.environment.kind = Environment::Kind::uniform;
  const Accel accel(s);
  const LightSampler ls(s, accel, true);
  const Vec3 n = normalize(Vec3{0.3f, 1, 0.2f});
  EXPECT_NEAR(ls.pdf_environment(n, n), 0.5f / kPi, 1e-6f);
  EXPECT_EQ(ls.pdf_environment(-n, n), 0.0f);
  Pcg32 rng(4);
  for (int i = 0; i < 1000; ++i) {
    float pdf = 0;
    const Vec3 d = ls.environment().sample({rng.next_float(), rng.next_float()}, n, &pdf);
    ASSERT_GE(dot(d, n), -1e-6f);
    ASSERT_NEAR(pdf, ls.environment().pdf(d, n), 1e-4f);
  }
  const LightSampler uniform(s, accel, false);  // --env-sampling uniform: the whole sphere
  EXPECT_NEAR(uniform.pdf_environment(-n, n), 0.5f / (4 * kPi), 1e-6f);
}

}  // namespace
}  // namespace facet
