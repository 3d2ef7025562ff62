// The closed BSDF value type (bsdf.h): every kind behind one interface gives exactly what the BRDF
// itself gives, eval_pdf is bit-identical to eval and pdf, and Bsdf's world-space calls are the
// local ones through its frame.
#include <gtest/gtest.h>

#include "facet/analysis/checks.h"
#include "facet/bsdf/bsdf.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace facet {
namespace {

DisneyMaterial layered() {
  DisneyMaterial m;
  m.metallic = 0.3f, m.roughness = 0.4f, m.anisotropic = 0.7f, m.sheen = 0.5f, m.clearcoat = 0.8f, m.subsurface = 0.2f;
  return m;
}

TEST(AnyBrdf, EveryKindAnswersAsTheBrdfItself) {
  const DisneyBrdf principled(layered()), disney(layered(), {Model::disney2012, false});
  const MerlBrdf table = MerlBrdf::tabulate([&](Vec3 wo, Vec3 wi) { return principled.eval(wo, wi); });
  const LambertBrdf lambert{Rgb(0.2f, 0.5f, 0.8f)};
  Pcg32 rng(3);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 wo = square_to_cosine_hemisphere({rng.next_float(), rng.next_float()});
    const Vec3 wi = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
    const Vec2 u{rng.next_float(), rng.next_float()};
    const float ul = rng.next_float();
    const AnyBrdf shared(&principled), owned{DisneyBrdf(layered())}, d(&disney), m(&table), l(lambert);
    EXPECT_EQ(shared.eval(wo, wi), principled.eval(wo, wi));
    EXPECT_EQ(owned.eval(wo, wi), principled.eval(wo, wi));
    EXPECT_EQ(d.pdf(wo, wi), disney.pdf(wo, wi));
    EXPECT_EQ(m.eval(wo, wi), table.eval(wo, wi));
    EXPECT_EQ(m.sample(wo, u, ul).wi.z, table.sample(wo, u, ul).wi.z);
    EXPECT_EQ(l.eval(wo, wi), lambert.eval(wo, wi));
    EXPECT_EQ(shared.sample(wo, u, ul).pdf, principled.sample(wo, u, ul).pdf);
    // eval_pdf: both at once, to the bit.
    for (const AnyBrdf* b : {&shared, &d, &m, &l}) {
      const EvalPdf e = b->eval_pdf(wo, wi);
      EXPECT_EQ(e.f, b->eval(wo, wi));
      EXPECT_EQ(e.pdf, b->pdf(wo, wi));
    }
  }
  EXPECT_TRUE(AnyBrdf(&principled).energy_conserving());
  EXPECT_FALSE(AnyBrdf(&disney).energy_conserving());
  EXPECT_EQ(AnyBrdf(&principled).disney(), &principled);
  EXPECT_EQ(AnyBrdf(&table).disney(), nullptr);
}

TEST(Bsdf, WorldCallsAreTheLocalOnesThroughTheFrame) {
  const DisneyBrdf brdf(layered());
  const Frame frame = Frame::from_normal_tangent(normalize(Vec3{0.3f, -0.5f, 0.8f}), normalize(Vec3{1, 0.2f, 0}));
  const Bsdf bsdf(frame, AnyBrdf(&brdf));
  Pcg32 rng(9);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 wo = square_to_cosine_hemisphere({rng.next_float(), rng.next_float()});
    const Vec3 wi = square_to_cosine_hemisphere({rng.next_float(), rng.next_float()});
    const Vec3 wo_w = frame.to_world(wo), wi_w = frame.to_world(wi);
    const WorldEval e = bsdf.eval_pdf(wo_w, wi_w);
    EXPECT_NEAR(e.cos_i, wi.z, 1e-5f);
    const Rgb f = brdf.eval(frame.to_local(wo_w), frame.to_local(wi_w));
    EXPECT_EQ(e.f, f);
    const WorldSample s = bsdf.sample(wo_w, {rng.next_float(), rng.next_float()}, rng.next_float());
    if (!s.valid()) continue;
    EXPECT_NEAR(length(s.wi), 1.0f, 1e-6f);
    EXPECT_NEAR(dot(s.wi, frame.n), s.cos_i, 1e-5f);
    // The sampled direction, evaluated back through the frame, gives the sample's f and pdf.
    const WorldEval back = bsdf.eval_pdf(wo_w, s.wi);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(back.f[c], s.f[c], 1e-3f * std::max(1.0f, s.f[c]));
    EXPECT_NEAR(back.pdf, s.pdf, 1e-3f * std::max(1.0f, s.pdf));
  }
}

// Verify's checks run on any kind through the same functions: a Lambertian reflector of albedo
// 0.8 reads 0.8 from every direction.
TEST(AnyBrdf, ChecksRunOnEveryKind) {
  const AnyBrdf l(LambertBrdf{Rgb(0.8f)});
  const AlbedoEstimate e = directional_albedo(functions_of(l), normalize(Vec3{0.5f, 0.1f, 0.4f}), 20000, 1);
  EXPECT_NEAR(e.mean.g, 0.8f, 1e-5f);  // cosine sampling of a cosine lobe: zero variance
}

}  // namespace
}  // namespace facet

#include "facet/bsdf/conversions.h"

namespace facet {
namespace {

// bsdf/conversions.h: known values and both directions of every conversion.
TEST(Conversions, KnownValuesAndRoundTrips) {
  EXPECT_NEAR(f0_from_ior(1.5f), 0.04f, 1e-7f);
  EXPECT_NEAR(specular_from_ior(1.5f), 0.5f, 1e-6f);  // Burley: specular 0.5 is F0 = 0.04, ior 1.5
  EXPECT_NEAR(ior_from_specular(0.5f), 1.5f, 1e-5f);
  EXPECT_NEAR(clearcoat_alpha(0.0f), 0.1f, 1e-7f);
  EXPECT_NEAR(clearcoat_alpha(1.0f), 0.001f, 1e-7f);
  EXPECT_NEAR(roughness_from_phong(0.0f), 1.0f, 1e-6f);  // α² = 1
  EXPECT_NEAR(alpha_from_roughness(roughness_from_phong(98.0f)), std::sqrt(2.0f / 100.0f), 1e-6f);
  for (float x = 0.0f; x <= 1.0f; x += 0.05f) {
    EXPECT_NEAR(clearcoat_gloss_from_alpha(clearcoat_alpha(x)), x, 1e-5f);
    EXPECT_NEAR(specular_from_f0(f0_from_specular(x)), x, 1e-6f);
    // specular ∈ [0, 1] spans F0 ∈ [0, 0.08], ior ∈ [1, 1.789]; beyond that specular clamps at 1.
    if (1.0f + x <= 1.78f) {
      EXPECT_NEAR(ior_from_specular(specular_from_ior(1.0f + x)), 1.0f + x, 1e-3f);
    } else {
      EXPECT_EQ(specular_from_ior(1.0f + x), 1.0f);
    }
    if (x >= std::sqrt(kAlphaMin)) {
      EXPECT_NEAR(roughness_from_alpha(alpha_from_roughness(x)), x, 1e-6f);
    }
    // glTF's coat roughness r → the gloss whose GTR1 α is r², inside GTR1's range.
    if (x * x >= 0.001f && x * x <= 0.1f) {
      EXPECT_NEAR(clearcoat_alpha(clearcoat_gloss_from_roughness(x)), x * x, 1e-6f);
    }
  }
}

}  // namespace
}  // namespace facet
