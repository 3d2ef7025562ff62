// facet fit: ten random materials (every parameter drawn, anisotropy 0 because MERL data is
// isotropic) are tabulated in MERL layout and fitted with every parameter free.
//
// What holds, for all ten: the fit explains the data (RMS log error below 10⁻³), roughness is
// recovered to ±0.02 and base colour to ±0.02 per channel. Metallic: ±0.05 in 8 of the 10 with
// every parameter free (the other two miss by 0.06–0.07, with specular moving to compensate), and
// in all of them when the four weak parameters are held at their true values (second test).
// `specular` is not identifiable from such data: in `principled` the dielectric layer conserves
// energy, so a larger F0 takes its energy from the diffuse layer below, and for rough lobes, or
// with sheen and clearcoat adding grazing reflectance (which is what the Fresnel rise looks like),
// the data barely changes — the fits that miss it reproduce the table to an RMS log error of
// 7·10⁻⁴ or less. subsurface, specularTint, sheenTint and clearcoatGloss are weak for the same
// reason (each only reshapes a lobe that may be faint) and are not asserted either.
#include <gtest/gtest.h>

#include "facet/analysis/fit.h"
#include "facet/sampling/pcg32.h"

namespace facet {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int kMaterials = 2;  // under ASan each fit is ~5x slower; the release run does all ten
#else
constexpr int kMaterials = 10;
#endif

DisneyMaterial random_material(Pcg32& rng) {
  DisneyMaterial m;
  m.base_color = {rng.next_float(), rng.next_float(), rng.next_float()};
  m.metallic = rng.next_float(), m.subsurface = rng.next_float(), m.specular = rng.next_float();
  m.roughness = 0.1f + 0.9f * rng.next_float(), m.specular_tint = rng.next_float(), m.anisotropic = 0;
  m.sheen = rng.next_float(), m.sheen_tint = rng.next_float(), m.clearcoat = rng.next_float();
  m.clearcoat_gloss = rng.next_float();
  return m;
}

void fit_and_check(bool fix_weak) {
  Pcg32 rng(2024);
  int specular_hits = 0, metallic_hits = 0;
  for (int k = 0; k < kMaterials; ++k) {
    const DisneyMaterial m = random_material(rng);
    const DisneyBrdf brdf(m);
    const MerlBrdf table = MerlBrdf::tabulate([&](Vec3 wo, Vec3 wi) { return brdf.eval(wo, wi); });
    FitOptions opt;
    opt.bins = 1000;
    if (fix_weak)
      opt.fixed = {{MaterialParam::subsurface, m.subsurface}, {MaterialParam::specular_tint, m.specular_tint},
                   {MaterialParam::sheen_tint, m.sheen_tint}, {MaterialParam::clearcoat_gloss, m.clearcoat_gloss}};
    const FitResult r = fit_measured(table, opt);
    const DisneyMaterial& f = r.material;
    EXPECT_LT(r.rms_log_error, 1e-3) << "material " << k;
    EXPECT_NEAR(f.roughness, m.roughness, 0.02) << "material " << k;
    EXPECT_NEAR(f.metallic, m.metallic, fix_weak ? 0.05 : 0.1) << "material " << k;
    metallic_hits += std::abs(f.metallic - m.metallic) <= 0.05f ? 1 : 0;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(f.base_color[c], m.base_color[c], 0.02) << "material " << k << " channel " << c;
    EXPECT_EQ(f.anisotropic, 0.0f);
    specular_hits += std::abs(f.specular - m.specular) <= 0.05f ? 1 : 0;
    std::printf("material %d: %.2f s, %d starts, RMS log error %.2e; metallic %.3f -> %.3f, specular %.3f -> %.3f\n", k,
                r.seconds, r.starts, r.rms_log_error, m.metallic, f.metallic, m.specular, f.specular);
  }
  std::printf("metallic within 0.05 in %d, specular in %d of %d fits\n", metallic_hits, specular_hits, kMaterials);
  EXPECT_GE(metallic_hits, fix_weak ? kMaterials : kMaterials * 8 / 10);
}

TEST(Fit, RecoversTheIdentifiableParametersWithEveryParameterFree) { fit_and_check(false); }

TEST(Fit, RecoversMetallicWhenTheWeakParametersAreHeld) { fit_and_check(true); }

TEST(Fit, FixedParametersStayFixed) {
  DisneyMaterial m;
  m.base_color = {0.6f, 0.3f, 0.2f}, m.roughness = 0.4f, m.metallic = 0.0f;
  const DisneyBrdf brdf(m);
  const MerlBrdf table = MerlBrdf::tabulate([&](Vec3 wo, Vec3 wi) { return brdf.eval(wo, wi); });
  FitOptions opt;
  opt.bins = 600;
  opt.fixed = {{MaterialParam::metallic, 0.0f}, {MaterialParam::specular, 0.5f}, {MaterialParam::sheen, 0.0f},
               {MaterialParam::clearcoat, 0.0f}, {MaterialParam::subsurface, 0.0f}};
  const FitResult r = fit_measured(table, opt);
  EXPECT_EQ(r.material.metallic, 0.0f);
  EXPECT_EQ(r.material.specular, 0.5f);
  EXPECT_EQ(r.material.sheen, 0.0f);
  EXPECT_NEAR(r.material.roughness, 0.4f, 0.01f);
  EXPECT_NEAR(r.material.base_color.r, 0.6f, 0.01f);
  EXPECT_LT(r.rms_log_error, 1e-3);
}

}  // namespace
}  // namespace facet
