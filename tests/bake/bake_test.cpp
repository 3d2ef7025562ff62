// tests/bake/bake_test.cpp — the IBL assets of facet/bake: the cube's geometry, the filtering's
// energy, spherical harmonics against closed forms, the DFG table against the BRDF's own albedo.
#include <gtest/gtest.h>

#include <cmath>

#include "facet/bake/bake.h"
#include "facet/bake/ibl.h"
#include "facet/bsdf/disney.h"
#include "facet/bsdf/energy.h"
#include "facet/error.h"
#include "facet/image/ktx2.h"
#include "facet/image/texture.h"
#include "support/files.h"
#include "facet/sampling/pcg32.h"

namespace facet {
namespace {

// An equirectangular map environment whose radiance is fn(direction) at each texel centre.
template <typename Fn>
Environment map_env(int w, Fn fn) {
  Environment e;
  e.kind = Environment::Kind::map;
  auto t = std::make_shared<Texture>();
  t->width = w, t->height = w / 2;
  t->texels.resize(size_t(w) * (w / 2) * 4);
  t->wrap_t = Wrap::clamp_to_edge;
  for (int y = 0; y < w / 2; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3 d = e.from_uv({(float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(w / 2)});
      const Rgb c = fn(d);
      float* p = &t->texels[(size_t(y) * w + x) * 4];
      p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = 1;
    }
  e.map = t;
  return e;
}

TEST(Cubemap, FaceOfInvertsDirection) {
  for (int f = 0; f < 6; ++f)
    for (float u : {-0.9f, -0.3f, 0.0f, 0.5f, 0.95f})
      for (float v : {-0.8f, 0.1f, 0.7f}) {
        const Vec3 d = Cubemap::direction_uv(f, u, v);
        float s, t;
        EXPECT_EQ(Cubemap::face_of(d, &s, &t), f);
        EXPECT_NEAR(2 * s - 1, u, 1e-5f);
        EXPECT_NEAR(2 * t - 1, v, 1e-5f);
      }
  // OpenGL's table at the face centres: +X is (1, 0, 0), ..., and +Y's t grows towards +z.
  EXPECT_NEAR(Cubemap::direction_uv(0, 0, 0).x, 1.0f, 1e-6f);
  EXPECT_NEAR(Cubemap::direction_uv(3, 0, 0).y, -1.0f, 1e-6f);
  EXPECT_NEAR(Cubemap::direction_uv(5, 0, 0).z, -1.0f, 1e-6f);
  EXPECT_GT(Cubemap::direction_uv(2, 0, 0.9f).z, 0.5f);
}

TEST(Cubemap, TexelSolidAnglesCoverTheSphere) {
  for (int n : {1, 3, 16}) {
    double sum = 0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) sum += texel_solid_angle(n, x, y);
    EXPECT_NEAR(6 * sum, 4 * M_PI, 1e-9) << n;
  }
}

// Energy is preserved by the filtering: a constant environment bakes to the same constant at every
// level, in the irradiance map (π c) and in the SH (π c).
TEST(Bake, ConstantEnvironmentBakesToConstants) {
  const Rgb c(0.25f, 0.5f, 2.0f);
  const Environment env = map_env(64, [&](Vec3) { return c; });
  BakeJob job;
  job.size = 16, job.levels = 5, job.samples = 64, job.irradiance_size = 4, job.lut_size = 8, job.threads = 2;
  job.irradiance_cube = true;
  const IblAssets a = bake_assets(job, env);
  ASSERT_EQ(a.specular.size(), 5u);
  ASSERT_EQ(a.irradiance.size, 4);  // baked: the loop below checks something
  for (size_t l = 0; l < a.specular.size(); ++l)
    for (int f = 0; f < 6; ++f)
      for (const Rgb& p : a.specular[l].faces[f]) {
        EXPECT_NEAR(p.r, c.r, 1e-5f * 4) << "level " << l;
        EXPECT_NEAR(p.b, c.b, 1e-5f * 4) << "level " << l;
      }
  for (int f = 0; f < 6; ++f)
    for (const Rgb& p : a.irradiance.faces[f]) EXPECT_NEAR(p.g / (kPi * c.g), 1.0f, 2e-3f);
  for (Vec3 n : {Vec3{0, 1, 0}, Vec3{0.6f, 0, 0.8f}, Vec3{0, 0, -1}}) EXPECT_NEAR(a.sh.irradiance(n).b / (kPi * c.b), 1.0f, 1e-3f);
}

// Radiance linear in the direction, L = a + b (d·k), is exactly band-limited to l ≤ 1: its
// irradiance is π a + (2π/3) b (n·k) (the cosine's SH bands), which the SH must reproduce.
TEST(Bake, ShIrradianceOfALinearEnvironmentIsExact) {
  const Vec3 k = normalize(Vec3{0.3f, 0.8f, -0.5f});
  const float a = 1.0f, b = 0.6f;
  const Environment env = map_env(512, [&](Vec3 d) { return Rgb(a + b * dot(d, k)); });
  const ShIrradiance sh = project_sh(env, 512, 256);
  Pcg32 rng(3);
  for (int i = 0; i < 20; ++i) {
    const Vec3 n = normalize(Vec3{rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f});
    const float expected = kPi * a + 2.0f * kPi / 3.0f * b * dot(n, k);
    EXPECT_NEAR(sh.irradiance(n).r / expected, 1.0f, 2e-3f);
  }
}

// A clamped cosine lobe L(d) = max(0, d·k): E(n) = ∫ max(0, d·k) max(0, d·n) dω, by a fine
// independent quadrature (checked at n = k against its closed form 2π/3). The irradiance map is
// the direct convolution (within its downsampling), held to 1 % of E(k); the SH's 9 terms
// approximate it (Ramamoorthi & Hanrahan: a few per cent for such a lobe), held to 6 %.
TEST(Bake, IrradianceOfACosineLobe) {
  const Vec3 k{0, 1, 0};
  const Environment env = map_env(256, [&](Vec3 d) { return Rgb(std::max(0.0f, dot(d, k))); });
  const Cubemap irr = irradiance_cubemap(env, 8, 2);
  const ShIrradiance sh = project_sh(env, 256, 128);
  auto exact = [&](Vec3 n) {
    // 400 × 800 midpoint quadrature over the sphere.
    double e = 0;
    const int nt = 400, np = 800;
    for (int i = 0; i < nt; ++i) {
      const double th = M_PI * (i + 0.5) / nt;
      for (int j = 0; j < np; ++j) {
        const double ph = 2 * M_PI * (j + 0.5) / np;
        const Vec3 d{float(std::sin(th) * std::cos(ph)), float(std::cos(th)), float(std::sin(th) * std::sin(ph))};
        e += std::max(0.0f, dot(d, k)) * std::max(0.0f, dot(d, n)) * std::sin(th) * (M_PI / nt) * (2 * M_PI / np);
      }
    }
    return e;
  };
  EXPECT_NEAR(exact(k), 2 * M_PI / 3, 1e-3);
  for (int face : {0, 2, 3, 4}) {
    const Vec3 n = irr.direction(face, 3, 4);
    const double e = exact(n);
    EXPECT_NEAR(irr.at(face, 3, 4).r, e, 0.01 * 2 * M_PI / 3) << face;
    EXPECT_NEAR(sh.irradiance(n).r, e, 0.06 * 2 * M_PI / 3) << face;
  }
}

// The DFG table reproduces the principled BRDF's directional albedo, estimated by the BRDF's own
// sampler: a metal with F0 = baseColor reflects F0·A + B + F_ms(F0)(1 − E), to 10⁻³ + 3 standard errors.
TEST(Bake, DfgTableReproducesThePrincipledAlbedo) {
  const DfgTable t = DfgTable::compute(64, 2);
  Pcg32 rng(11);
  for (float r : {0.2f, 0.5f, 0.9f})
    for (float mu : {0.15f, 0.5f, 0.95f}) {
      DisneyMaterial m;
      m.metallic = 1, m.roughness = r, m.base_color = Rgb(0.6f);
      const DisneyBrdf brdf(m);
      const Vec3 wo{std::sqrt(1 - mu * mu), 0, mu};
      const int n = 200000;
      double sum = 0, sum2 = 0;
      for (int i = 0; i < n; ++i) {
        const BrdfSample s = brdf.sample(wo, {rng.next_float(), rng.next_float()}, rng.next_float());
        const double w = s.pdf > 0 ? double(s.weight.r) : 0.0;
        sum += w, sum2 += w * w;
      }
      const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
      const auto d = t.lookup(mu, r);
      const float e = d[0] + d[1];
      const float predicted = 0.6f * d[0] + d[1] + kulla_conty_colour(Rgb(0.6f), d[2]).r * (1 - e);
      EXPECT_NEAR(predicted, mean, 1e-3 + 3 * se) << "r " << r << " mu " << mu;
    }
}

// The table's limits: E → 1 for a smooth surface with B → 0 at normal view ((1 − cos θd)⁵ = 0),
// and E_avg at roughness 1 as REFERENCES.md gives it.
TEST(Bake, DfgTableLimits) {
  const DfgTable t = DfgTable::compute(64, 2);
  const auto smooth = t.lookup(0.99f, 0.01f);
  EXPECT_NEAR(smooth[0] + smooth[1], 1.0f, 2e-3f);
  EXPECT_LT(smooth[1], 1e-3f);
  const auto rough = t.lookup(0.5f, 1.0f);
  EXPECT_LT(rough[0] + rough[1], 0.6f);  // single scattering loses ~40 % at roughness 1
  EXPECT_NEAR(rough[2], 0.409f, 0.02f);  // REFERENCES.md: E_avg at roughness 1, height-correlated
}

// The shading formula conserves energy the way the principled model does: a white material under
// a white furnace reflects 1 (the dielectric's diffuse takes what its specular layer passes; the
// metal's multiple scattering restores what single scattering loses); without the MS term a rough
// white metal is dark by what E misses.
TEST(Bake, SplitSumWhiteFurnaceReadsOne) {
  const Environment env = map_env(64, [](Vec3) { return Rgb(1.0f); });
  BakeJob job;
  job.size = 16, job.levels = 5, job.samples = 64, job.irradiance_size = 4, job.lut_size = 32, job.threads = 2;
  const IblAssets a = bake_assets(job, env);
  for (float metallic : {0.0f, 1.0f})
    for (float r : {0.0f, 0.3f, 0.7f, 1.0f})
      for (float mu : {0.2f, 0.6f, 1.0f}) {
        DisneyMaterial m;
        m.base_color = Rgb(1.0f), m.metallic = metallic, m.roughness = r;
        const Vec3 n{0, 0, 1}, v{std::sqrt(1 - mu * mu), 0, mu};
        EXPECT_NEAR(shade_split_sum(a, m, n, v).g, 1.0f, 0.01f) << metallic << " " << r << " " << mu;
        if (metallic == 1 && r == 1.0f) {
          EXPECT_LT(shade_split_sum(a, m, n, v, {false, true}).g, 0.7f);
        }
      }
}

// The KTX2 files hold the assets: every texel of every mip and face of specular.ktx2 is the
// level's (half float: relative 2^-11), dfg.ktx2 the table's four channels; half conversion
// rounds to nearest, and a file cut short or of another format is refused naming it.
TEST(Bake, Ktx2FilesHoldTheLevelsAsMips) {
  const Environment env = map_env(64, [](Vec3 d) { return Rgb(0.5f + 0.5f * d.x, 0.3f + 0.2f * d.y, 2.0f + d.z); });
  BakeJob job;
  job.size = 16, job.levels = 4, job.samples = 32, job.lut_size = 8, job.threads = 2;
  job.out_dir = test::temp_dir("bake-ktx2") + "ibl";
  const IblAssets a = bake_assets(job, env);
  write_bake(job, a);
  const Ktx2Image k = read_ktx2(job.out_dir + "/specular.ktx2");
  ASSERT_EQ(k.faces, 6);
  ASSERT_EQ(k.levels.size(), 4u);
  double worst = 0;
  for (size_t l = 0; l < 4; ++l)
    for (int f = 0; f < 6; ++f) {
      ASSERT_EQ(k.levels[l][size_t(f)].size(), a.specular[l].faces[size_t(f)].size() * 4);
      for (size_t i = 0; i < a.specular[l].faces[size_t(f)].size(); ++i) {
        const Rgb p = a.specular[l].faces[size_t(f)][i];
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(k.levels[l][size_t(f)][4 * i + size_t(c)]) / p[c] - 1));
        EXPECT_EQ(k.levels[l][size_t(f)][4 * i + 3], 1.0f);
      }
    }
  EXPECT_LT(worst, 1.0 / 2048);
  const Ktx2Image d = read_ktx2(job.out_dir + "/dfg.ktx2");
  ASSERT_EQ(d.faces, 1);
  for (size_t i = 0; i < a.dfg.rgba.size(); ++i) EXPECT_NEAR(d.levels[0][0][i], a.dfg.rgba[i], 1e-3 * std::abs(a.dfg.rgba[i]) + 1e-7);
  EXPECT_EQ(float_from_half(half_from_float(1.0f + 1.0f / 4096)), 1.0f);  // a tie rounds to even
  EXPECT_EQ(float_from_half(half_from_float(65504.0f)), 65504.0f);
  const std::string cut = test::write_text(job.out_dir + "/../cut.ktx2", std::string(60, 'x'));
  EXPECT_THROW(read_ktx2(cut), InputError);
}

TEST(Bake, RefusesBadJobs) {
  BakeJob job;
  job.out_dir = "/tmp";
  job.size = 0;
  EXPECT_THROW(check_bake_job(job), InputError);
  job.size = 8, job.levels = 5;  // 8 >> 4 = 0
  EXPECT_THROW(check_bake_job(job), InputError);
  job.levels = 4, job.env_strength = std::nanf("");
  EXPECT_THROW(check_bake_job(job), InputError);
  job.env_strength = 1, job.out_dir = "/nonexistent-facet-dir/sub/out";
  EXPECT_THROW(check_bake_job(job), InputError);
}

}  // namespace
}  // namespace facet
