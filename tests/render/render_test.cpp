// The path tracer: the white furnace (issue targets: white metal spheres at every roughness and a
// white dielectric sphere read within 1 % of the background), determinism across thread counts,
// and the image files it writes.
#include <gtest/gtest.h>

#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfFloatAttribute.h>
#include <ImfIntAttribute.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>

#include <cstdio>
#include <fstream>

#include "facet/bsdf/conversions.h"
#include "facet/bsdf/fresnel.h"
#include "facet/error.h"
#include "facet/render/integrator.h"

namespace facet {
namespace {

Scene furnace_scene(Model model) {
  Scene s;
  s.environment.kind = Environment::Kind::uniform;
  s.environment.color = Rgb(1.0f);
  s.camera.position = {0, 0, 12};
  s.camera.look_at = {0, 0, 0};
  s.camera.fov_deg = 6;
  for (int i = 0; i < 6; ++i) {
    DisneyMaterial m;
    m.base_color = Rgb(1.0f);
    m.metallic = i < 5 ? 1.0f : 0.0f;
    m.roughness = i < 5 ? 0.25f * float(i) : 0.5f;
    const int id = s.add_material("white", m);
    s.materials[size_t(id)].spec.options = {model, false};
    s.spheres.push_back({{(float(i) - 2.5f) * 0.42f, 0, 0}, 0.2f, id});
  }
  return s;
}

// Mean radiance (and its standard error, from the spread of independent pixels) of the pixels
// whose centre ray hits sphere k well inside its outline (analytic test, independent of Embree).
struct Mean {
  double mean, se;
};
std::vector<Mean> sphere_means(const Scene& s, const Image& img) {
  std::vector<double> sum(s.spheres.size(), 0), sum2(s.spheres.size(), 0), count(s.spheres.size(), 0);
  const float aspect = float(img.width) / float(img.height);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Ray r = s.camera.generate((float(x) + 0.5f) / float(img.width), (float(y) + 0.5f) / float(img.height), aspect);
      for (size_t k = 0; k < s.spheres.size(); ++k) {
        const Vec3 oc = r.origin - s.spheres[k].center;
        const float b = dot(oc, r.dir), c = dot(oc, oc) - sqr(s.spheres[k].radius * 0.95f);
        if (b * b - c > 0) {
          const double v = img.at(x, y).g;
          sum[k] += v, sum2[k] += v * v, count[k] += 1;
        }
      }
    }
  std::vector<Mean> out;
  for (size_t k = 0; k < sum.size(); ++k) {
    const double n = std::max(1.0, count[k]), m = sum[k] / n;
    out.push_back({m, std::sqrt(std::max(0.0, sum2[k] / n - m * m) / n)});
  }
  return out;
}

TEST(Render, WhiteFurnacePrincipled) {
  const Scene s = furnace_scene(Model::principled);
  RenderSettings st;
  st.width = 210, st.height = 100, st.spp = 128, st.seed = 3;
  const Image img = render(s, st);
  const std::vector<Mean> m = sphere_means(s, img);
  for (size_t k = 0; k < m.size(); ++k) {
    // Within 1 % of the background (the target), a margin of at least 4 standard errors.
    EXPECT_LT(4 * m[k].se, 0.01) << "sphere " << k << ": too noisy for the test to mean anything";
    EXPECT_NEAR(m[k].mean, 1.0, 0.01) << "sphere " << k;
  }
  EXPECT_NEAR(img.at(0, 0).g, 1.0f, 1e-6f);  // the background
}

// Issue 11's render furnace: anisotropic and layered white spheres (the materials the issue found
// at 0.902, 0.515 and 0.983) vanish into a uniform white environment.
TEST(Render, WhiteFurnacePrincipledAnisotropicAndLayered) {
  Scene s = furnace_scene(Model::principled);
  s.spheres.clear();
  const auto add = [&](DisneyMaterial m) {
    m.base_color = Rgb(1.0f);
    const int id = s.add_material("white", m);
    s.materials[size_t(id)].spec.options = {Model::principled, false};
    s.spheres.push_back({{(float(s.spheres.size()) - 2.5f) * 0.42f, 0, 0}, 0.2f, id});
  };
  DisneyMaterial a;
  a.metallic = 1, a.anisotropic = 0.8f, a.roughness = 0.42f;
  add(a);
  a.anisotropic = 1, a.roughness = 0.6f;
  add(a);
  DisneyMaterial coated;
  coated.roughness = 0.6f, coated.clearcoat = 1, coated.sheen = 1;
  add(coated);
  DisneyMaterial diel;
  diel.anisotropic = 1, diel.roughness = 0.3f;
  add(diel);
  DisneyMaterial every;
  for (MaterialParam p : all_params()) set_param(every, p, 1.0f);
  add(every);
  every.metallic = 0, every.roughness = 0.2f;
  add(every);
  RenderSettings st;
  st.width = 210, st.height = 100, st.spp = 128, st.seed = 4;
  const std::vector<Mean> m = sphere_means(s, render(s, st));
  for (size_t k = 0; k < m.size(); ++k) {
    EXPECT_LT(4 * m[k].se, 0.01) << "sphere " << k;
    EXPECT_NEAR(m[k].mean, 1.0, 0.01) << "sphere " << k;
  }
}

// Issue 13's furnace: clear glass spheres, roughness 0 … 1 × ior 1.1, 1.5, 2.4 (rows), and a thin
// sheet, vanish into a uniform white environment: refraction, total internal reflection and the
// η² of radiance crossing an interface all balance.
Scene glass_furnace_scene() {
  Scene s = furnace_scene(Model::principled);
  s.spheres.clear();
  s.camera.fov_deg = 9;
  const float iors[3] = {1.1f, 1.5f, 2.4f};
  for (int row = 0; row < 3; ++row)
    for (int i = 0; i < 5; ++i) {
      DisneyMaterial m;
      m.base_color = Rgb(1.0f);
      m.spec_trans = 1, m.roughness = 0.25f * float(i), m.ior = iors[row];
      const int id = s.add_material("glass", m);
      s.spheres.push_back({{(float(i) - 2) * 0.42f, (1.0f - float(row)) * 0.42f, 0}, 0.2f, id});
    }
  return s;
}

TEST(Render, WhiteFurnaceClearGlass) {
  const Scene s = glass_furnace_scene();
  RenderSettings st;
  st.width = 240, st.height = 160, st.spp = 96, st.seed = 5;
  // Light bounces inside a sphere of ior 2.4 many times: total internal reflection traps it, and
  // roughness 0.25 frees it slowly (depth 64 read 0.983 ± 0.002 there: truncation, not the BSDF).
  st.max_depth = 1024;
  const std::vector<Mean> m = sphere_means(s, render(s, st));
  for (size_t k = 0; k < m.size(); ++k) {
    std::printf("glass sphere %zu (roughness %.2f, ior %.1f): %.4f ± %.4f\n", k, 0.25 * double(k % 5),
                double(s.materials[size_t(s.spheres[k].material)].spec.material.ior), m[k].mean, m[k].se);
    if (k >= 10) {
      // ior 2.4: light trapped by total internal reflection makes long, heavy-tailed paths. Each
      // interaction's flux weight is at most 2 and averages 1 (the BSDF's own furnace reads
      // 1.000), but their products over tens of bounces are not: at roughness 1 the 99th
      // percentile of a path's value is 25× its median and one path in 10⁶ exceeds 10⁴. Up to
      // roughness 0.5 the 1 % bound is held within three standard errors; beyond, the estimate
      // is too heavy-tailed for a test of this size to resolve 1 % (issue 13's open item): the
      // second moment of a weight that stays inside is 1.002 (r 0.75) and 1.094 (r 1) per
      // bounce, so the variance is unbounded (docs/brdf.md, "Why the render furnace …"). At
      // 2048 spp × 4 seeds (bench/glass_furnace.py) they read 1.0035 ± 0.0022 and 1.0014 ± 0.0057.
      if (k <= 12) {
        EXPECT_LT(m[k].se, 0.02) << "sphere " << k;
        EXPECT_NEAR(m[k].mean, 1.0, 0.01 + 3 * m[k].se) << "sphere " << k;
      } else {
        EXPECT_NEAR(m[k].mean, 1.0, 0.07) << "sphere " << k;
      }
      continue;
    }
    // Rough glass is noisier than metal at this sample count (the variance is the open item too):
    // the mean is held to 1 %, the noise to 3 % at four standard errors.
    EXPECT_LT(4 * m[k].se, 0.03) << "sphere " << k;
    EXPECT_NEAR(m[k].mean, 1.0, 0.01) << "sphere " << k;
  }
}

// A smooth glass slab of thickness d, absorbing by Beer–Lambert (transmittance a = e^{−σd} = 0.5
// per crossing), seen head-on in a uniform environment of radiance 1: the radiance is the
// Fresnel series of a slab, R + T²a/(1 − R²a²) + T²R a²/(1 − R²a²) with R = F(0°) = 0.04
// (transmitted, and reflected back off the far face), and 1 without absorption.
Scene slab_scene(float attenuation) {
  Scene s;
  s.environment.kind = Environment::Kind::uniform;
  s.environment.color = Rgb(1.0f);
  s.camera.kind = Camera::Kind::orthographic;
  s.camera.position = {0, 0, 5}, s.camera.look_at = {0, 0, 0}, s.camera.up = {0, 1, 0};
  s.camera.ortho_height = 1;
  DisneyMaterial glass;
  glass.base_color = Rgb(1.0f), glass.spec_trans = 1, glass.roughness = 0, glass.ior = 1.5f;
  const int id = s.add_material("slab", glass);
  if (attenuation < 1) s.materials[size_t(id)].absorption = absorption_from_attenuation(Rgb(attenuation), 1.0f);
  Mesh box;  // x, y in [−5, 5], z in [−0.5, 0.5], wound outwards
  const float w = 5, h = 0.5f;
  box.positions = {{-w, -w, -h}, {w, -w, -h}, {w, w, -h}, {-w, w, -h}, {-w, -w, h}, {w, -w, h}, {w, w, h}, {-w, w, h}};
  box.indices = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
  box.material = id;
  s.add_mesh(std::move(box));
  s.finalize("slab");
  return s;
}

TEST(Render, GlassSlabFollowsFresnelAndBeerLambert) {
  const float R = F_dielectric(1.0f, 1.5f), T = 1 - R;
  EXPECT_NEAR(R, 0.04f, 1e-6f);
  for (float a : {1.0f, 0.5f}) {
    RenderSettings st;
    st.width = st.height = 16, st.spp = 256, st.max_depth = 64, st.seed = 9;
    const Image img = render(slab_scene(a), st);
    double sum = 0;
    for (const Rgb& p : img.pixels) sum += p.g;
    const double mean = sum / double(img.pixels.size());
    const double expected = R + T * T * a / (1 - R * R * a * a) + T * T * R * a * a / (1 - R * R * a * a);
    std::printf("slab, attenuation %.2f: %.4f (series %.4f)\n", a, mean, expected);
    EXPECT_NEAR(mean, expected, 0.004) << "attenuation " << a;
  }
}

// The random-walk glass reference (RenderSettings::glass_walk): the same slab series at roughness
// 0 (the walk at the smallest α is smooth glass: Fresnel, the η² of radiance, Beer–Lambert), and
// the white furnace of rough spheres, each of which the walk carries without loss.
TEST(Render, GlassWalkReferenceFollowsTheSlabAndTheFurnace) {
  const float R = F_dielectric(1.0f, 1.5f), T = 1 - R, a = 0.5f;
  RenderSettings st;
  st.width = st.height = 16, st.spp = 256, st.max_depth = 64, st.seed = 9;
  st.glass_walk = true, st.strategy = LightStrategy::brdf;
  const Image img = render(slab_scene(a), st);
  double sum = 0;
  for (const Rgb& p : img.pixels) sum += p.g;
  const double expected = R + T * T * a / (1 - R * R * a * a) + T * T * R * a * a / (1 - R * R * a * a);
  std::printf("slab by the walk, attenuation %.2f: %.4f (series %.4f)\n", a, sum / double(img.pixels.size()), expected);
  EXPECT_NEAR(sum / double(img.pixels.size()), expected, 0.004);

  // Every walk's weight is 1/η² going in and η² coming out: a white path carries exactly 1, so,
  // unlike the compensated model's (WhiteFurnaceClearGlass), these means have no heavy tail.
  Scene s = glass_furnace_scene();
  st.width = 240, st.height = 160, st.spp = 32, st.seed = 5, st.max_depth = 1024;
  const std::vector<Mean> m = sphere_means(s, render(s, st));
  for (size_t k = 0; k < m.size(); ++k) {
    std::printf("walk, glass sphere %zu: %.4f ± %.4f\n", k, m[k].mean, m[k].se);
    EXPECT_NEAR(m[k].mean, 1.0, 0.01 + 3 * m[k].se) << "sphere " << k;
  }

  // Sample-only: with light sampling it is refused, as is a material that is not all glass.
  st.width = st.height = 8, st.spp = 1;
  st.strategy = LightStrategy::mis;
  EXPECT_THROW(render(s, st), InputError);
  st.strategy = LightStrategy::brdf;
  s.materials[size_t(s.spheres[3].material)].spec.material.spec_trans = 0.5f;
  EXPECT_THROW(render(s, st), InputError);
}

TEST(Render, TransmissiveMaterialWithDisney2012IsAnError) {
  const Scene s = glass_furnace_scene();
  RenderSettings st;
  st.width = 8, st.height = 8, st.spp = 1;
  st.model = Model::disney2012;
  EXPECT_THROW(render(s, st), InputError);
}

// The camera inside clear glass (a sphere of radius 2 around it) in a uniform environment of
// radiance 1 sees η² (the n²-law of radiance: in equilibrium a medium of index n holds n² L),
// whatever the roughness — the first hit is the surface from inside, so this holds the inside
// view (flipped interface, f = η_o² S) and the flux bookkeeping of paths that start in glass.
// Both samplers: the compensated model and the microfacet random walk. (Seen to fail with the
// inside view given the outside interface, TransmissiveBsdf's in_ unflipped: it reads 1/η².)
TEST(Render, CameraInsideGlassSeesEtaSquared) {
  for (float ior : {1.1f, 1.5f})
    for (float r : {0.0f, 0.5f, 1.0f})
      for (bool walk : {false, true}) {
        Scene s;
        s.environment.kind = Environment::Kind::uniform;
        s.environment.color = Rgb(1.0f);
        s.camera.position = {0, 0, 0.3f}, s.camera.look_at = {0, 0, -1}, s.camera.up = {0, 1, 0};
        s.camera.fov_deg = 60;
        DisneyMaterial m;
        m.base_color = Rgb(1.0f), m.spec_trans = 1, m.roughness = r, m.ior = ior;
        s.spheres.push_back({{0, 0, 0}, 2.0f, s.add_material("glass", m)});
        s.finalize("inside");
        RenderSettings st;
        st.width = st.height = 24, st.spp = 64, st.seed = 3, st.max_depth = 256;
        if (walk) st.glass_walk = true, st.strategy = LightStrategy::brdf;
        const Image img = render(s, st);
        double sum = 0, sum2 = 0;
        for (const Rgb& p : img.pixels) sum += p.g, sum2 += double(p.g) * p.g;
        const double n = double(img.pixels.size()), mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
        std::printf("inside glass, ior %.1f, r %.1f, %s: %.4f ± %.4f (η² %.4f)\n", ior, r, walk ? "walk" : "model", mean, se, ior * ior);
        EXPECT_NEAR(mean / (ior * ior), 1.0, 0.01 + 4 * se / (ior * ior)) << "ior " << ior << " r " << r << " walk " << walk;
      }
}

TEST(Render, WhiteFurnaceDisney2012LosesEnergyOnRoughMetal) {
  const Scene s = furnace_scene(Model::disney2012);
  RenderSettings st;
  st.width = 210, st.height = 100, st.spp = 32;
  const std::vector<Mean> m = sphere_means(s, render(s, st));
  EXPECT_NEAR(m[0].mean, 1.0, 0.01);  // a mirror loses nothing
  EXPECT_LT(m[4].mean, 0.7);          // roughness 1: single-scattering GGX
  EXPECT_GT(m[5].mean, 1.02);         // the Burley diffuse's gain
}

TEST(Render, BitIdenticalForAnyThreadCount) {
  const Scene s = default_scene();
  RenderSettings st;
  st.width = 64, st.height = 36, st.spp = 4;
  st.threads = 1;
  const Image a = render(s, st);
  st.threads = 2;
  const Image b = render(s, st);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  for (size_t i = 0; i < a.pixels.size(); ++i) ASSERT_EQ(a.pixels[i], b.pixels[i]) << i;
  st.seed = 2;
  EXPECT_NE(render(s, st).pixels, a.pixels);
}

TEST(Render, DefaultSceneIsFiniteAndLit) {
  RenderSettings st;
  st.width = 48, st.height = 27, st.spp = 2;
  RenderStats stats;
  const Image img = render(default_scene(), st, &stats);
  double sum = 0;
  for (const Rgb& p : img.pixels) {
    ASSERT_TRUE(is_finite(p));
    ASSERT_GE(min_component(p), 0.0f);
    sum += p.g;
  }
  EXPECT_GT(sum / double(img.pixels.size()), 0.1);
  EXPECT_EQ(stats.camera_samples, 48 * 27 * 2);
  EXPECT_GT(stats.rays, stats.camera_samples);
}

TEST(Image, PfmRoundTripAndPngAndExr) {
  Image img(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) img.at(x, y) = {0.1f * float(x), 0.2f * float(y), 3.5f};
  const std::string dir = testing::TempDir();
  write_pfm(dir + "t.pfm", img);
  const Image back = read_pfm(dir + "t.pfm");
  EXPECT_EQ(back.pixels, img.pixels);
  write_png(dir + "t.png", img);
  std::ifstream png(dir + "t.png", std::ios::binary);
  char sig[8];
  png.read(sig, 8);
  EXPECT_EQ(std::string(sig, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  write_exr(dir + "t.exr", img, {{"facet:scene", "x"}, {"facet:spp", "17", MetaEntry::Type::int32}, {"facet:t", "2.5", MetaEntry::Type::float32}});
  Imf::InputFile in((dir + "t.exr").c_str());
  EXPECT_EQ(in.header().dataWindow().max.x, 6);
  EXPECT_EQ(in.header().typedAttribute<Imf::StringAttribute>("facet:scene").value(), "x");
  EXPECT_EQ(in.header().typedAttribute<Imf::IntAttribute>("facet:spp").value(), 17);
  EXPECT_EQ(in.header().typedAttribute<Imf::FloatAttribute>("facet:t").value(), 2.5f);
  ASSERT_TRUE(Imf::hasChromaticities(in.header()));
  EXPECT_EQ(Imf::chromaticities(in.header()).white, Imath::V2f(0.3127f, 0.3290f));  // D65
  EXPECT_THROW(write_png("/nonexistent/dir/x.png", img), InputError);
  EXPECT_THROW(write_exr("/nonexistent/dir/x.exr", img), InputError);
  for (const char* f : {"t.pfm", "t.png", "t.exr"}) std::remove((dir + f).c_str());
}

TEST(Image, NeutralToneMapIsLinearBelowItsShoulderAndBounded) {
  const Rgb low(0.3f, 0.2f, 0.5f);
  const Rgb t = tone_map(low, ToneMap::neutral);
  EXPECT_NEAR(t.b - t.r, low.b - low.r, 1e-6f);  // below 0.76 only a constant offset is applied
  for (float v : {1.0f, 4.0f, 100.0f, 1e6f}) EXPECT_LE(max_component(tone_map(Rgb(v, v * 0.5f, 0.1f), ToneMap::neutral)), 1.0f + 1e-6f);
}

}  // namespace
}  // namespace facet
