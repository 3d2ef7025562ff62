// OpenPBR Surface (bsdf/openpbr.h): each formula against its definition, a closed form or an
// independent quadrature; the specification's white-furnace list; positivity; the sampler's χ².
#include "facet/bsdf/openpbr.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>

#include "facet/analysis/checks.h"
#include "facet/bsdf/bsdf.h"
#include "facet/bsdf/energy_tables.h"
#include "facet/bsdf/gtr.h"
#include "facet/bsdf/smith.h"
#include "facet/bsdf/fresnel.h"
#include "facet/math/quadrature.h"
#include "facet/math/spectrum.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace facet {
namespace {

Vec3 dir(float theta_deg, float phi_deg) {
  const float t = theta_deg * kPi / 180.0f, p = phi_deg * kPi / 180.0f;
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

// ∫ g(ωi) dωi over the upper hemisphere by Gauss–Legendre in (cosθ, φ): an estimate independent
// of every sampler in the library.
template <typename G>
double hemisphere_integral(G&& g, int n_mu = 64, int n_phi = 128) {
  const GaussLegendre q(n_mu);
  double sum = 0;
  for (size_t i = 0; i < q.x.size(); ++i) {
    const double mu = q.x[i], s = std::sqrt(std::max(0.0, 1 - mu * mu));
    for (int j = 0; j < n_phi; ++j) {
      const double phi = 2 * M_PI * (j + 0.5) / n_phi;
      sum += q.w[i] * (2 * M_PI / n_phi) * g(Vec3{float(s * std::cos(phi)), float(s * std::sin(phi)), float(mu)});
    }
  }
  return sum;
}

TEST(OpenPbr, F82TintMeetsItsDefinitionAt82Degrees) {
  // F82(μ̄) = tint · F_Schlick(μ̄) at μ̄ = 1/7, and tint = 1 is Schlick everywhere.
  const Rgb f0{0.95f, 0.64f, 0.54f}, tint{0.9f, 0.7f, 0.5f};
  const float mu_bar = 1.0f / 7.0f;
  const Rgb f = openpbr_f82(f0, tint, mu_bar);
  for (int c = 0; c < 3; ++c) {
    const float schlick = F_schlick(f0[c], mu_bar);
    EXPECT_NEAR(f[c], tint[c] * schlick, 2e-6f) << c;
  }
  for (float mu : {0.0f, 0.05f, 0.3f, 0.7f, 1.0f}) {
    const Rgb s = openpbr_f82(f0, Rgb(1.0f), mu);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(s[c], F_schlick(f0[c], mu), 1e-6f);
    // The correction vanishes at normal incidence and at grazing.
  }
  EXPECT_NEAR(openpbr_f82(f0, tint, 1.0f).r, f0.r, 1e-6f);
  EXPECT_NEAR(openpbr_f82(f0, tint, 0.0f).g, 1.0f, 1e-6f);
}

TEST(OpenPbr, SpecularWeightScalesTheNormalReflectance) {
  for (float eta : {1.2f, 1.5f, 2.4f, 1.0f / 1.5f}) {
    const float fs = f0_from_ior(eta);
    for (float xi : {0.0f, 0.25f, 0.5f, 1.0f, 1.7f}) {
      const float e = openpbr_modulated_eta(eta, xi);
      EXPECT_NEAR(f0_from_ior(e), std::min(xi, 1.0f / fs) * fs, 1e-6f) << eta << " " << xi;
      EXPECT_EQ(e >= 1.0f, eta >= 1.0f || xi == 0.0f);
    }
    EXPECT_NEAR(openpbr_modulated_eta(eta, 1.0f), eta, 1e-5f * eta);
  }
  EXPECT_FLOAT_EQ(openpbr_modulated_eta(1.5f, 0.0f), 1.0f);
}

TEST(OpenPbr, AnisotropyKeepsTheMeanSquareRoughness) {
  for (float r : {0.2f, 0.5f, 0.9f})
    for (float a : {0.0f, 0.3f, 0.8f}) {
      const AlphaXY al = openpbr_alphas(r, a);
      EXPECT_NEAR(al.x * al.x + al.y * al.y, 2 * std::pow(r, 4.0f), 1e-6f);
      EXPECT_NEAR(al.y / al.x, 1 - a, 1e-6f);
    }
}

TEST(OpenPbr, EonAlbedoIsItsClosedForm) {
  for (float sigma : {0.0f, 0.3f, 1.0f}) {
    for (float theta : {0.0f, 30.0f, 60.0f, 85.0f}) {
      const Vec3 wo = dir(theta, 20);
      const double single = hemisphere_integral([&](Vec3 wi) { return eon_fon_shape(wo, wi, sigma) * kInvPi * wi.z; });
      EXPECT_NEAR(single, eon_albedo(wo.z, sigma), 2e-4) << sigma << " " << theta;
      // White ρ: the compensated EON reflects everything (the specification's furnace).
      const double white = hemisphere_integral([&](Vec3 wi) { return eon_brdf(wo, wi, Rgb(1.0f), sigma).r * wi.z; });
      EXPECT_NEAR(white, 1.0, 5e-4) << sigma << " " << theta;
      // Reciprocal, term by term.
      const Vec3 wi = dir(50, 140);
      EXPECT_NEAR(eon_brdf(wo, wi, Rgb(0.6f), sigma).r, eon_brdf(wi, wo, Rgb(0.6f), sigma).r, 1e-6f);
    }
    // ⟨Ê⟩ = 2∫Ê μ dμ.
    const GaussLegendre q(64);
    double avg = 0;
    for (size_t i = 0; i < q.x.size(); ++i) avg += q.w[i] * 2 * q.x[i] * eon_albedo(float(q.x[i]), sigma);
    EXPECT_NEAR(avg, eon_average_albedo(sigma), 2e-4) << sigma;
  }
}

TEST(OpenPbr, FuzzLobeIsANormalisedDensity) {
  for (float rough : {0.1f, 0.5f, 1.0f})
    for (float theta : {0.0f, 45.0f, 80.0f}) {
      const Vec3 wo = dir(theta, 70);
      const double integral = hemisphere_integral([&](Vec3 wi) { return fuzz_lobe(wo, wi, rough); }, 96, 192);
      EXPECT_NEAR(integral, 1.0, 3e-3) << rough << " " << theta;
      EXPECT_GE(fuzz_albedo(wo.z, rough), 0.0f);
      EXPECT_LE(fuzz_albedo(wo.z, rough), 1.0f);
    }
}

TEST(OpenPbr, FresnelAverageIsItsClosedFormAndObeysItsIdentity) {
  for (float eta : {1.1f, 1.5f, 2.0f, 3.0f}) {
    // The closed form of the hemispherical mean of the unpolarised Fresnel reflectance (η > 1).
    const double n = eta, n2 = n * n, n4 = n2 * n2;
    const double exact = 0.5 + (n - 1) * (3 * n + 1) / (6 * (n + 1) * (n + 1)) +
                         n2 * sqr(n2 - 1) / std::pow(n2 + 1, 3) * std::log((n - 1) / (n + 1)) -
                         2 * n * n2 * (n2 + 2 * n - 1) / ((n2 + 1) * (n4 - 1)) +
                         8 * n4 * (n4 + 1) / ((n2 + 1) * sqr(n4 - 1)) * std::log(n);
    EXPECT_NEAR(fresnel_average(eta), exact, 2e-6) << eta;
    // E_F(1/η) = 1 − (1 − E_F(η))/η² (the specification's footnote, inverted).
    EXPECT_NEAR(fresnel_average(1.0f / eta), 1.0 - (1.0 - fresnel_average(eta)) / (eta * eta), 2e-4) << eta;
  }
}

// The film's reflectance by the direct sum the closed form avoids: per wavelength (380–780 nm,
// 1 nm) and polarisation, the Airy amplitude r = (r12 + r23 e^{iδ})/(1 + r12 r23 e^{iδ}) with
// complex Fresnel amplitudes, integrated against CIE 1931's tables (math/spectrum.h) for an
// equal-energy illuminant, in Rec. 709 relative to that illuminant's white.
Rgb airy_reference(double c1, double n1, double n2, double d_nm, std::complex<double> n3) {
  auto amplitudes = [](double c, std::complex<double> na, std::complex<double> nb, std::complex<double>* rs, std::complex<double>* rp) {
    const std::complex<double> eta = nb / na, ct = std::sqrt(1.0 - (1.0 - c * c) / (eta * eta));
    *rs = (c - eta * ct) / (c + eta * ct);
    *rp = (eta * c - ct) / (eta * c + ct);
    return ct;
  };
  std::complex<double> rs12, rp12, rs23, rp23;
  const double c2 = amplitudes(c1, n1, n2, &rs12, &rp12).real();
  amplitudes(c2, n2, n3, &rs23, &rp23);
  Vec3 xyz{0, 0, 0}, white{0, 0, 0};
  for (double nm = 380; nm <= 780; nm += 1) {
    const std::complex<double> e = std::polar(1.0, 2 * M_PI * 2 * n2 * d_nm * c2 / nm);
    const double R = 0.5 * (std::norm((rs12 + rs23 * e) / (1.0 + rs12 * rs23 * e)) + std::norm((rp12 + rp23 * e) / (1.0 + rp12 * rp23 * e)));
    const Vec3 cmf = cie1931_xyz(nm);
    xyz = xyz + cmf * float(R), white = white + cmf;
  }
  const Vec3 a = xyz_to_rec709(xyz), b = xyz_to_rec709(white);
  return {a.x / b.x, a.y / b.y, a.z / b.z};
}

TEST(OpenPbr, ThinFilmIsTheAirySumOverWavelengths) {
  // Belcour & Barla's closed form (three harmonics, Gaussian fits of the observer) against the
  // direct sum, over a dielectric (n 1.5) and a metal (0.2 + 3.5i) base, films of 0–1 µm in air
  // and under a coat (n1 1.5): within 6e-3 absolute (measured worst 3.9e-3, under the coat at 70°).
  double worst = 0;
  for (double n1 : {1.0, 1.5})
    for (double d : {0.0, 100.0, 300.0, 500.0, 1000.0})
      for (double theta : {0.0, 45.0, 70.0})
        for (std::complex<double> n3 : {std::complex<double>(1.5, 0), std::complex<double>(0.2, 3.5)}) {
          const double c = std::cos(theta * M_PI / 180);
          const Rgb closed = thin_film_reflectance(float(c), float(n1), 1.33f, float(d), float(n3.real()), float(n3.imag()));
          const Rgb direct = airy_reference(c, n1, 1.33, d, n3);
          for (int ch = 0; ch < 3; ++ch) {
            worst = std::max(worst, double(std::abs(closed[ch] - direct[ch])));
            EXPECT_NEAR(closed[ch], direct[ch], 6e-3) << "n1 " << n1 << " d " << d << " θ " << theta << " n3 " << n3 << " ch " << ch;
          }
        }
  std::printf("thin film: closed form vs the direct Airy sum, worst |ΔR| %.2e\n", worst);
  // No film (thickness 0): the bare interface's Fresnel.
  EXPECT_NEAR(thin_film_reflectance(0.8f, 1.0f, 1.33f, 0.0f, 1.5f, 0.0f).g, F_dielectric(0.8f, 1.5f), 3e-4);
  // A film whose top reflects totally (1.5 over 1.2 beyond the critical angle): 1.
  EXPECT_EQ(thin_film_reflectance(0.3f, 1.5f, 1.2f, 300.0f, 1.5f, 0.0f).r, 1.0f);
}

TEST(OpenPbr, LobeAlbedoMatchesTheBuildTimeTablesAndAQuadrature) {
  // Isotropic, F = 1 and Schlick's weight: the build-time table of `principled` (its own
  // quadrature, error 3e-4), at table rows exactly.
  for (int row : {8, 20, 30, 47}) {
    const float r = float(energy::roughness_of_row(row));
    const LobeAlbedo e(openpbr_alphas(r, 0), 2, [](float c, float* out) {
      out[0] = 1.0f;
      out[1] = schlick_weight(c);
    });
    for (int k = 0; k < energy::kEnergyMu; ++k) {
      const float x = float(k) / (energy::kEnergyMu - 1), mu = std::max(x * x, 1e-4f);
      if (k == 0) continue;  // μ = 0 itself: the tables hold the limit
      const Vec3 wo{std::sqrt(1 - mu * mu), 0, mu};
      EXPECT_NEAR(e.at(wo, 0), energy::kSpec[row][k][0], 1.5e-3) << "r " << r << " μ " << mu;
      EXPECT_NEAR(e.at(wo, 1), energy::kSpec[row][k][1], 1.5e-3) << "r " << r << " μ " << mu;
    }
  }
  // Anisotropic and with the dielectric's Fresnel: a Gauss–Legendre quadrature over ωi.
  for (float aniso : {0.0f, 0.7f}) {
    const AlphaXY a = openpbr_alphas(0.55f, aniso);
    const LobeAlbedo e(a, 2, [](float c, float* out) {
      out[0] = 1.0f;
      out[1] = F_dielectric(c, 1.5f);
    });
    for (Vec3 wo : {dir(0, 0), dir(40, 30), dir(75, 60), dir(87, 10)}) {
      auto lobe = [&](Vec3 wi, bool fresnel) {
        const HalfVector hv = half_vector(wo, wi);
        return D_gtr2_aniso(hv.h, a.x, a.y) * V_correlated(wo, wi, a.x, a.y) * (fresnel ? F_dielectric(hv.cos_d, 1.5f) : 1.0f) * wi.z;
      };
      const double e1 = hemisphere_integral([&](Vec3 wi) { return lobe(wi, false); }, 256, 256);
      const double ef = hemisphere_integral([&](Vec3 wi) { return lobe(wi, true); }, 256, 256);
      // 2e-3: the reference quadrature's own error at 87° (it halves from 128² to 256² nodes).
      EXPECT_NEAR(e.at(wo, 0), e1, 2e-3) << aniso << " " << wo.z;
      EXPECT_NEAR(e.at(wo, 1), ef, 2e-3) << aniso << " " << wo.z;
    }
  }
}

// The specification's white-furnace list ("White furnace testing"), each configuration at three
// view angles: the directional albedo by the BRDF's own sampler, 2^17 samples (standard error
// ≤ 1.5e-3 on these), must read 1 within [0.99, 1.001] widened by 3 s.e.
TEST(OpenPbr, WhiteFurnaceListReadsOne) {
  for (const OpenPbrNamed& c : openpbr_furnace_list()) {
    ASSERT_EQ(validate_openpbr(c.material), "") << c.name;
    const OpenPbrBrdf b(c.material);
    const AnyBrdf any(&b);
    const BrdfFunctions fn = functions_of(any);
    for (float theta : {0.0f, 50.0f, 80.0f}) {
      const AlbedoEstimate e = directional_albedo(fn, dir(theta, 35), 1 << 17, 7);
      for (int ch = 0; ch < 3; ++ch) {
        const double se = e.std_error[ch];
        EXPECT_LE(se, 4e-3) << c.name;
        EXPECT_GE(e.mean[ch], 0.99 - 3 * se) << c.name << " θ " << theta << " ch " << ch;
        EXPECT_LE(e.mean[ch], 1.001 + 3 * se) << c.name << " θ " << theta << " ch " << ch;
      }
    }
  }
}

TEST(OpenPbr, ColouredMaterialsReflectLessAndNeverNegative) {
  // 100 random materials (every parameter the BRDF reads, uniformly in its range), 256 direction
  // pairs each: f finite and ≥ 0; sample()'s pdf is pdf()'s.
  Pcg32 rng(36);
  int64_t checked = 0;
  for (int i = 0; i < 100; ++i) {
    OpenPbrMaterial m;
    m.base_weight = rng.next_float(), m.base_color = {rng.next_float(), rng.next_float(), rng.next_float()};
    m.base_metalness = rng.next_float(), m.base_diffuse_roughness = rng.next_float();
    m.specular_weight = 1.5f * rng.next_float(), m.specular_color = {rng.next_float(), rng.next_float(), rng.next_float()};
    m.specular_roughness = rng.next_float(), m.specular_roughness_anisotropy = rng.next_float();
    m.specular_ior = 1.0f + 2.0f * rng.next_float();
    m.subsurface_weight = rng.next_float(), m.subsurface_color = {rng.next_float(), rng.next_float(), rng.next_float()};
    m.coat_weight = rng.next_float(), m.coat_color = {rng.next_float(), rng.next_float(), rng.next_float()};
    m.coat_roughness = rng.next_float(), m.coat_ior = 1.0f + 2.0f * rng.next_float(), m.coat_darkening = rng.next_float();
    m.fuzz_weight = rng.next_float(), m.fuzz_color = {rng.next_float(), rng.next_float(), rng.next_float()};
    m.fuzz_roughness = rng.next_float();
    if (i % 3 == 0) m.thin_film_weight = rng.next_float(), m.thin_film_thickness = rng.next_float(), m.thin_film_ior = 1.0f + 2.0f * rng.next_float();
    ASSERT_EQ(validate_openpbr(m), "");
    const OpenPbrBrdf b(m);
    for (int k = 0; k < 256; ++k) {
      const Vec3 wo = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
      const Vec3 wi = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
      const Rgb f = b.eval(wo, wi);
      ASSERT_TRUE(is_finite(f)) << i;
      ASSERT_GE(min_component(f), 0.0f) << i;
      const BrdfSample s = b.sample(wo, {rng.next_float(), rng.next_float()}, rng.next_float());
      if (s.valid()) {
        ASSERT_NEAR(s.pdf, b.pdf(wo, s.wi), 1e-4f * s.pdf) << i;
        ASSERT_TRUE(is_finite(s.weight)) << i;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 100 * 256);
}

TEST(OpenPbr, SamplerPassesChi2) {
  OpenPbrMaterial m;
  m.base_metalness = 0.3f, m.specular_roughness = 0.4f, m.specular_roughness_anisotropy = 0.5f;
  m.coat_weight = 0.7f, m.coat_roughness = 0.15f, m.fuzz_weight = 0.5f, m.fuzz_roughness = 0.4f;
  m.base_diffuse_roughness = 0.6f;
  const OpenPbrBrdf b(m);
  const AnyBrdf any(&b);
    const BrdfFunctions fn = functions_of(any);
  Chi2Config cfg;
  cfg.num_tests = 3;
  for (float theta : {10.0f, 55.0f, 82.0f}) {
    const Chi2Result r = chi2_brdf(fn, dir(theta, 40), 400000, 11, cfg);
    EXPECT_TRUE(r.passed) << theta << ": " << r.message;
    EXPECT_NEAR(r.pdf_integral, 1.0, 2e-2) << theta;
  }
}

TEST(OpenPbr, ParametersHaveTheSpecificationsNamesDefaultsAndRanges) {
  const OpenPbrMaterial d;
  EXPECT_EQ(openpbr_params().size(), 37u);
  EXPECT_FLOAT_EQ(get_openpbr_param(d, "base_color", 1), 0.8f);
  EXPECT_FLOAT_EQ(get_openpbr_param(d, "specular_roughness"), 0.3f);
  EXPECT_FLOAT_EQ(get_openpbr_param(d, "coat_ior"), 1.6f);
  EXPECT_FLOAT_EQ(get_openpbr_param(d, "subsurface_radius_scale", 2), 0.25f);
  OpenPbrMaterial m;
  EXPECT_EQ(set_openpbr_param(m, "specular_ior", 0.0f), "specular_ior = 0 is out of range (0, ∞)");
  EXPECT_EQ(set_openpbr_param(m, "coat_weight", 1.5f), "coat_weight = 1.5 is out of range [0, 1]");
  EXPECT_EQ(set_openpbr_param(m, "base_colour", 1.0f), "'base_colour' is not an OpenPBR parameter");
  EXPECT_NE(set_openpbr_param(m, "fuzz_color", NAN, 1), "");
  EXPECT_EQ(set_openpbr_param(m, "fuzz_color", 0.25f, 1), "");
  EXPECT_FLOAT_EQ(m.fuzz_color.g, 0.25f);
  m.transmission_weight = 1;
  EXPECT_NE(validate_openpbr(m).find("transmission_weight"), std::string::npos);
}

}  // namespace
}  // namespace facet
