// facet/bsdf/openpbr.cpp — see openpbr.h; docs/openpbr.md gives each formula's section of the
// OpenPBR Surface specification and the reason for each choice.
#include "facet/bsdf/openpbr.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include <fmt/format.h>

#include "facet/bsdf/energy.h"
#include "facet/bsdf/fresnel.h"
#include "facet/bsdf/gtr.h"
#include "facet/bsdf/smith.h"
#include "facet/bsdf/vndf.h"
#include "facet/math/numeric.h"
#include "facet/math/quadrature.h"
#include "facet/math/spectrum.h"
#include "facet/sampling/warp.h"

namespace facet {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// An entry of the table; its kind is its member's type.
constexpr OpenPbrParam param(std::string_view n, float OpenPbrMaterial::*m, float lo, float hi, bool open, float slo, float shi, bool read) {
  return {n, OpenPbrKind::scalar, lo, hi, open, slo, shi, read, m, nullptr, nullptr};
}
constexpr OpenPbrParam param(std::string_view n, Rgb OpenPbrMaterial::*m, float lo, float hi, bool open, float slo, float shi, bool read) {
  return {n, OpenPbrKind::color, lo, hi, open, slo, shi, read, nullptr, m, nullptr};
}
constexpr OpenPbrParam param(std::string_view n, bool OpenPbrMaterial::*m, float lo, float hi, bool open, float slo, float shi, bool read) {
  return {n, OpenPbrKind::flag, lo, hi, open, slo, shi, read, nullptr, nullptr, m};
}

// The table of the specification's "Parameter reference", in its order.
constexpr OpenPbrParam kParams[] = {
    param("base_weight", &OpenPbrMaterial::base_weight, 0, 1, false, 0, 1, true),
    param("base_color", &OpenPbrMaterial::base_color, 0, 1, false, 0, 1, true),
    param("base_metalness", &OpenPbrMaterial::base_metalness, 0, 1, false, 0, 1, true),
    param("base_diffuse_roughness", &OpenPbrMaterial::base_diffuse_roughness, 0, 1, false, 0, 1, true),
    param("specular_weight", &OpenPbrMaterial::specular_weight, 0, kInf, false, 0, 1, true),
    param("specular_color", &OpenPbrMaterial::specular_color, 0, 1, false, 0, 1, true),
    param("specular_roughness", &OpenPbrMaterial::specular_roughness, 0, 1, false, 0, 1, true),
    param("specular_roughness_anisotropy", &OpenPbrMaterial::specular_roughness_anisotropy, 0, 1, false, 0, 1, true),
    param("specular_ior", &OpenPbrMaterial::specular_ior, 0, kInf, true, 1, 3, true),
    param("transmission_weight", &OpenPbrMaterial::transmission_weight, 0, 1, false, 0, 1, false),
    param("transmission_color", &OpenPbrMaterial::transmission_color, 0, 1, false, 0, 1, false),
    param("transmission_depth", &OpenPbrMaterial::transmission_depth, 0, kInf, false, 0, 1, false),
    param("transmission_scatter", &OpenPbrMaterial::transmission_scatter, 0, 1, false, 0, 1, false),
    param("transmission_scatter_anisotropy", &OpenPbrMaterial::transmission_scatter_anisotropy, -1, 1, false, -1, 1, false),
    param("transmission_dispersion_scale", &OpenPbrMaterial::transmission_dispersion_scale, 0, 1, false, 0, 1, false),
    param("transmission_dispersion_abbe_number", &OpenPbrMaterial::transmission_dispersion_abbe_number, 0, kInf, false, 9, 91, false),
    param("subsurface_weight", &OpenPbrMaterial::subsurface_weight, 0, 1, false, 0, 1, true),
    param("subsurface_color", &OpenPbrMaterial::subsurface_color, 0, 1, false, 0, 1, true),
    param("subsurface_radius", &OpenPbrMaterial::subsurface_radius, 0, kInf, false, 0, 1, false),
    param("subsurface_radius_scale", &OpenPbrMaterial::subsurface_radius_scale, 0, 1, false, 0, 1, false),
    param("subsurface_scatter_anisotropy", &OpenPbrMaterial::subsurface_scatter_anisotropy, -1, 1, false, -1, 1, false),
    param("coat_weight", &OpenPbrMaterial::coat_weight, 0, 1, false, 0, 1, true),
    param("coat_color", &OpenPbrMaterial::coat_color, 0, 1, false, 0, 1, true),
    param("coat_roughness", &OpenPbrMaterial::coat_roughness, 0, 1, false, 0, 1, true),
    param("coat_roughness_anisotropy", &OpenPbrMaterial::coat_roughness_anisotropy, 0, 1, false, 0, 1, true),
    param("coat_ior", &OpenPbrMaterial::coat_ior, 0, kInf, true, 1, 3, true),
    param("coat_darkening", &OpenPbrMaterial::coat_darkening, 0, 1, false, 0, 1, true),
    param("fuzz_weight", &OpenPbrMaterial::fuzz_weight, 0, 1, false, 0, 1, true),
    param("fuzz_color", &OpenPbrMaterial::fuzz_color, 0, 1, false, 0, 1, true),
    param("fuzz_roughness", &OpenPbrMaterial::fuzz_roughness, 0, 1, false, 0, 1, true),
    param("thin_film_weight", &OpenPbrMaterial::thin_film_weight, 0, 1, false, 0, 1, true),
    param("thin_film_thickness", &OpenPbrMaterial::thin_film_thickness, 0, kInf, false, 0, 1, true),
    param("thin_film_ior", &OpenPbrMaterial::thin_film_ior, 0, kInf, true, 1, 3, true),
    param("emission_luminance", &OpenPbrMaterial::emission_luminance, 0, kInf, false, 0, 1000, false),
    param("emission_color", &OpenPbrMaterial::emission_color, 0, 1, false, 0, 1, false),
    param("geometry_opacity", &OpenPbrMaterial::geometry_opacity, 0, 1, false, 0, 1, false),
    param("geometry_thin_walled", &OpenPbrMaterial::geometry_thin_walled, 0, 1, false, 0, 1, false),
};

std::string range_text(const OpenPbrParam& p) {
  const char open = p.lo_open ? '(' : '[';
  if (std::isinf(p.hi)) return fmt::format("{}{}, ∞)", open, p.lo);
  return fmt::format("{}{}, {}]", open, p.lo, p.hi);
}

std::string check_value(const OpenPbrParam& p, float v) {
  if (!std::isfinite(v)) return fmt::format("{} is not a finite number", p.name);
  if (p.kind == OpenPbrKind::flag) {
    if (v != 0 && v != 1) return fmt::format("{} = {} is not 0 or 1 (false or true)", p.name, v);
    return {};
  }
  if (v < p.lo || (p.lo_open && v == p.lo) || v > p.hi)
    return fmt::format("{} = {} is out of range {}", p.name, v, range_text(p));
  return {};
}

inline float lerp(float a, float b, float t) { return a + (b - a) * t; }
inline Rgb lerp(Rgb a, Rgb b, float t) { return a + (b - a) * t; }

}  // namespace

std::span<const OpenPbrParam> openpbr_params() { return kParams; }

const OpenPbrParam* find_openpbr_param(std::string_view name) {
  for (const OpenPbrParam& p : kParams)
    if (p.name == name) return &p;
  return nullptr;
}

std::string set_openpbr_param(OpenPbrMaterial& m, std::string_view name, float value, int channel) {
  const OpenPbrParam* p = find_openpbr_param(name);
  if (!p) return fmt::format("'{}' is not an OpenPBR parameter", name);
  if (std::string e = check_value(*p, value); !e.empty()) return e;
  if (p->scalar) m.*(p->scalar) = value;
  if (p->colour) (m.*(p->colour))[std::clamp(channel, 0, 2)] = value;
  if (p->flag) m.*(p->flag) = value != 0;
  return {};
}

namespace {

float value_of(const OpenPbrParam& p, const OpenPbrMaterial& m, int channel) {
  if (p.scalar) return m.*(p.scalar);
  if (p.colour) return (m.*(p.colour))[std::clamp(channel, 0, 2)];
  return m.*(p.flag) ? 1.0f : 0.0f;
}

}  // namespace

float get_openpbr_param(const OpenPbrMaterial& m, std::string_view name, int channel) {
  const OpenPbrParam* p = find_openpbr_param(name);
  return p ? value_of(*p, m, channel) : 0.0f;
}

std::string validate_openpbr(const OpenPbrMaterial& m) {
  for (const OpenPbrParam& p : kParams) {
    const int channels = p.kind == OpenPbrKind::color ? 3 : 1;
    for (int c = 0; c < channels; ++c)
      if (std::string e = check_value(p, value_of(p, m, c)); !e.empty()) return e;
  }
  if (m.transmission_weight > 0)
    return "transmission_weight > 0: OpenPBR's translucent base is not in facet's openpbr BRDF yet (use model principled's specTrans)";
  if (m.geometry_opacity < 1) return "geometry_opacity < 1: facet's renderer has no cut-out surfaces yet";
  if (m.geometry_thin_walled && m.subsurface_weight > 0)
    return "geometry_thin_walled with subsurface_weight > 0 (diffuse transmission) is not in facet's openpbr BRDF yet";
  return {};
}

// ---- the formulas --------------------------------------------------------------------------

AlphaXY openpbr_alphas(float roughness, float anisotropy) {
  const float r2 = roughness * roughness;
  const float inv = 1.0f - anisotropy;
  const float at = r2 * std::sqrt(2.0f / (1.0f + inv * inv));
  return {std::max(kAlphaMin, at), std::max(kAlphaMin, inv * at)};
}

float openpbr_modulated_eta(float eta, float specular_weight) {
  const float fs = sqr((1.0f - eta) / (1.0f + eta));
  if (!(fs > 0)) return eta;
  const float xi = std::clamp(specular_weight, 0.0f, 1.0f / fs);
  const float eps = std::copysign(std::sqrt(xi * fs), eta - 1.0f);
  // ε → 1 (ξ = 1/F_s, a perfect reflector) would make η′ infinite: held just below.
  const float e = std::clamp(eps, -0.9999f, 0.9999f);
  return (1.0f + e) / (1.0f - e);
}

Rgb openpbr_f82(Rgb f0, Rgb tint, float mu) {
  constexpr float kMuBar = 1.0f / 7.0f;
  const float one_minus = 1.0f - kMuBar;
  const float denom = kMuBar * one_minus * one_minus * one_minus * one_minus * one_minus * one_minus;
  const float m = clamp01(mu), om = 1.0f - m;
  const float w = m * om * om * om * om * om * om;
  Rgb out;
  for (int c = 0; c < 3; ++c) {
    const float schlick_bar = f0[c] + (1.0f - f0[c]) * pow5(one_minus);
    const float b = schlick_bar * (1.0f - tint[c]) / denom;
    out[c] = f0[c] + (1.0f - f0[c]) * pow5(om) - b * w;
  }
  return out;
}

EonCoefficients eon_coefficients(float sigma) {
  const float a = 1.0f / (1.0f + (0.5f - 2.0f / (3.0f * kPi)) * sigma);
  return {a, sigma * a};
}

float eon_fon_shape(Vec3 wo, Vec3 wi, float sigma) {
  const EonCoefficients k = eon_coefficients(sigma);
  const float s = dot(wi, wo) - wi.z * wo.z;
  const float st = s > 0 ? s / std::max(wi.z, wo.z) : s;
  return k.a + k.b * st;
}

float eon_albedo(float mu, float sigma) {
  const EonCoefficients k = eon_coefficients(sigma);
  const float c = std::clamp(mu, 1e-6f, 1.0f);
  const float s = std::sqrt(std::max(0.0f, 1.0f - c * c));
  const float theta = std::acos(c);
  // G(θ) = sinθ(θ − sinθ cosθ) + (2/3) tanθ (1 − sin³θ − cosθ), written without tan's 0/0 at θ → 0.
  const float g = s * (theta - s * c) + (2.0f / 3.0f) * (s / c) * (1.0f - s * s * s - c);
  return k.a + k.b * kInvPi * g;
}

float eon_average_albedo(float sigma) {
  const EonCoefficients k = eon_coefficients(sigma);
  return k.a + (2.0f / 3.0f - 28.0f / (15.0f * kPi)) * k.b;
}

Rgb eon_brdf(Vec3 wo, Vec3 wi, Rgb rho, float sigma) {
  if (wo.z <= 0 || wi.z <= 0) return {};
  const float single = eon_fon_shape(wo, wi, sigma) * kInvPi;
  if (sigma <= 0) return rho * single;
  const float avg = eon_average_albedo(sigma);
  const float ei = eon_albedo(wi.z, sigma), eo = eon_albedo(wo.z, sigma);
  const float comp = std::max(0.0f, 1.0f - ei) * std::max(0.0f, 1.0f - eo) / (kPi * (1.0f - avg));
  Rgb out;
  for (int c = 0; c < 3; ++c) {
    const float rho_ms = rho[c] * rho[c] * avg / (1.0f - rho[c] * (1.0f - avg));
    out[c] = rho[c] * single + rho_ms * comp;
  }
  return out;
}

namespace {

// Zeltner et al. 2022's fits (the talk's published coefficients): the albedo is a Gaussian in μ
// plus an offset; the LTC's inverse matrix [[a, 0, b], [0, a, 0], [0, 0, 1]] in the frame whose
// x axis is ωo's tangential direction.
float fuzz_fit_roughness(float r) { return std::clamp(r, 0.01f, 1.0f); }

void fuzz_ltc(float mu, float y, float* a_inv, float* b_inv) {
  const float x = clamp01(mu);
  *a_inv = (2.58126f * x + 0.813703f * y) * y / (1.0f + 0.310327f * x * x + 2.60994f * x * y);
  *b_inv = std::sqrt(1.0f - x) * (y - 1.0f) * y * y * y / (0.0000254053f + 1.71228f * x - 1.71506f * x * y + 1.34174f * y * y);
}

// ωo's tangential direction (x) and the bitangent; any frame when ωo is the normal.
void fuzz_frame(Vec3 wo, Vec3* x, Vec3* y) {
  const float len2 = wo.x * wo.x + wo.y * wo.y;
  if (len2 > 1e-14f) {
    const float inv = 1.0f / std::sqrt(len2);
    *x = {wo.x * inv, wo.y * inv, 0.0f};
  } else {
    *x = {1.0f, 0.0f, 0.0f};
  }
  *y = {-x->y, x->x, 0.0f};
}

// D(ωi)/cosθi: the lobe without its cosine (finite at grazing ωi).
float fuzz_lobe_over_cos(Vec3 wo, Vec3 wi, float roughness) {
  if (wo.z <= 0 || wi.z <= 0) return 0.0f;
  float a, b;
  fuzz_ltc(wo.z, fuzz_fit_roughness(roughness), &a, &b);
  Vec3 x, y;
  fuzz_frame(wo, &x, &y);
  const Vec3 w{dot(wi, x), dot(wi, y), wi.z};
  const Vec3 o{a * w.x + b * w.z, a * w.y, w.z};
  const float len2 = dot(o, o);
  return kInvPi * sqr(a / len2);
}

}  // namespace

float fuzz_albedo(float mu, float roughness) {
  const float x = clamp01(mu), y = fuzz_fit_roughness(roughness);
  const float s = y * (0.0206607f + 1.58491f * y) / (0.0379424f + y * (1.32227f + y));
  const float m = y * (-0.193854f + y * (-1.14885f + y * (1.7932f - 0.95943f * y * y))) / (0.046391f + y);
  const float o = y * (0.000654023f + (-0.0207818f + 0.119681f * y) * y) / (1.26264f + y * (-1.92021f + y));
  const float e = std::exp(-0.5f * sqr((x - m) / s)) / (s * std::sqrt(kTwoPi)) + o;
  return clamp01(e);
}

float fuzz_lobe(Vec3 wo, Vec3 wi, float roughness) { return fuzz_lobe_over_cos(wo, wi, roughness) * std::max(0.0f, wi.z); }

std::optional<Vec3> sample_fuzz_lobe(Vec3 wo, float roughness, Vec2 u) {
  if (wo.z <= 0) return std::nullopt;
  float a, b;
  fuzz_ltc(wo.z, fuzz_fit_roughness(roughness), &a, &b);
  const Vec3 c = square_to_cosine_hemisphere(u);
  const Vec3 w = normalize(Vec3{(c.x - c.z * b) / a, c.y / a, c.z});
  Vec3 x, y;
  fuzz_frame(wo, &x, &y);
  const Vec3 wi = x * w.x + y * w.y + Vec3{0, 0, 1} * w.z;
  if (!(wi.z > 0)) return std::nullopt;
  return wi;
}

float fresnel_average(float eta) {
  // 2∫F(μ, η) μ dμ by Gauss–Legendre in μ, split at the critical angle when η < 1.
  const double mu_c = eta < 1 ? std::sqrt(std::max(0.0, 1.0 - double(eta) * eta)) : 0.0;
  const GaussLegendre q(48);
  double sum = mu_c * mu_c;  // total internal reflection below μc: 2∫μ dμ
  for (size_t i = 0; i < q.x.size(); ++i) {
    const double mu = mu_c + (1.0 - mu_c) * q.x[i];
    sum += (1.0 - mu_c) * q.w[i] * 2.0 * mu * F_dielectric(float(mu), eta);
  }
  return float(sum);
}

std::vector<OpenPbrNamed> openpbr_furnace_list() {
  std::vector<OpenPbrNamed> list;
  auto white = [] {
    OpenPbrMaterial m;
    m.base_color = Rgb(1.0f);
    return m;
  };
  OpenPbrMaterial m = white();
  m.base_metalness = 1, m.specular_roughness = 0.5f;
  list.push_back({"white metal r 0.5", m});
  m.specular_roughness = 1.0f, m.specular_roughness_anisotropy = 0.8f;
  list.push_back({"white metal r 1 anisotropic 0.8", m});
  m = white();
  m.specular_roughness = 0.2f;
  list.push_back({"white diffuse under a dielectric r 0.2", m});
  m.base_diffuse_roughness = 1.0f, m.specular_roughness = 0.7f, m.specular_ior = 2.2f, m.specular_weight = 0.5f;
  list.push_back({"white rough diffuse, ior 2.2, specular_weight 0.5", m});
  m = white();
  m.subsurface_weight = 1, m.subsurface_color = Rgb(1.0f);
  list.push_back({"white subsurface", m});
  m = white();
  m.base_metalness = 0.4f, m.subsurface_weight = 0.3f, m.subsurface_color = Rgb(1.0f), m.specular_roughness = 0.35f;
  list.push_back({"a mix of metal, diffuse and subsurface", m});
  OpenPbrMaterial c = m;
  c.coat_weight = 1, c.coat_roughness = 0.25f;
  list.push_back({"the mix under a white coat r 0.25", c});
  c.coat_weight = 0.6f, c.coat_ior = 1.3f, c.coat_roughness_anisotropy = 0.5f;
  list.push_back({"the mix under 0.6 of a white anisotropic coat, ior 1.3", c});
  OpenPbrMaterial rough = white();
  rough.coat_weight = 1, rough.coat_roughness = 0.9f, rough.coat_ior = 2.5f, rough.base_metalness = 1;
  list.push_back({"white metal under a rough white coat, ior 2.5", rough});
  OpenPbrMaterial f = c;
  f.fuzz_weight = 1, f.fuzz_roughness = 0.3f;
  list.push_back({"all of it under white fuzz r 0.3", f});
  f = white();
  f.fuzz_weight = 0.7f, f.fuzz_roughness = 0.8f, f.specular_roughness = 0.05f;
  list.push_back({"white fuzz 0.7 over a smooth dielectric", f});
  OpenPbrMaterial film = white();
  film.thin_film_weight = 1, film.thin_film_thickness = 0.4f, film.thin_film_ior = 1.33f, film.specular_roughness = 0.3f;
  list.push_back({"white diffuse under a dielectric with a thin film", film});
  film.base_metalness = 1, film.coat_weight = 1, film.coat_roughness = 0.2f;
  list.push_back({"white metal with a thin film under a coat", film});
  return list;
}

OpenPbrMaterial openpbr_white(OpenPbrMaterial m) {
  m.base_color = m.specular_color = m.coat_color = m.fuzz_color = m.subsurface_color = Rgb(1.0f);
  m.base_weight = m.specular_weight = 1.0f;
  return m;
}

// ---- thin film (Belcour & Barla 2017) --------------------------------------------------------

namespace {

// The Fresnel amplitude of natural light's two polarisations, s and p, from a medium of real index
// n1 into one of complex index n2 (κ2 = 0 for a dielectric), at cos θ1 (not beyond the critical
// angle): r = (c1 − η c2)/(c1 + η c2), (η c1 − c2)/(η c1 + c2), η = n2/n1, c2 from Snell's law.
void fresnel_amplitudes(double cos1, double n1, std::complex<double> n2, std::complex<double>* rs, std::complex<double>* rp) {
  const std::complex<double> eta = n2 / n1;
  const std::complex<double> c2 = std::sqrt(1.0 - (1.0 - cos1 * cos1) / (eta * eta));
  *rs = (cos1 - eta * c2) / (cos1 + eta * c2);
  *rp = (eta * cos1 - c2) / (eta * cos1 + c2);
}

// The real part of the Fourier transform of the CIE 1931 colour-matching functions at optical
// path difference opd (nm) and phase `shift`, in XYZ normalised to 1 at opd 0: Belcour & Barla's
// Gaussian fits (val, pos, var per channel; a second lobe for x̄).
Vec3 film_sensitivity(double opd, double shift) {
  const double phase = 2.0 * M_PI * opd * 1e-9;
  const double val[3] = {5.4856e-13, 4.4201e-13, 5.2481e-13}, pos[3] = {1.6810e6, 1.7953e6, 2.2084e6},
               var[3] = {4.3278e9, 9.3046e9, 6.6121e9};
  double xyz[3];
  for (int c = 0; c < 3; ++c) xyz[c] = val[c] * std::sqrt(2.0 * M_PI * var[c]) * std::cos(pos[c] * phase + shift) * std::exp(-var[c] * phase * phase);
  xyz[0] += 9.7470e-14 * std::sqrt(2.0 * M_PI * 4.5282e9) * std::cos(2.2399e6 * phase + shift) * std::exp(-4.5282e9 * phase * phase);
  return {float(xyz[0] / 1.0685e-7), float(xyz[1] / 1.0685e-7), float(xyz[2] / 1.0685e-7)};
}

// XYZ → linear Rec. 709, divided by the equal-energy white's Rec. 709 value: a flat spectrum grey.
Rgb film_rgb(Vec3 xyz) {
  static const Vec3 white = xyz_to_rec709(Vec3{1.0f, 1.0f, 1.0f});
  const Vec3 c = xyz_to_rec709(xyz);
  return {c.x / white.x, c.y / white.y, c.z / white.z};
}

}  // namespace

Rgb thin_film_reflectance(float cos1, float n1, float n2, float thickness_nm, float n3, float k3) {
  const double c1 = std::clamp(double(cos1), 0.0, 1.0);
  const double sin2_2 = sqr(double(n1) / n2) * (1.0 - c1 * c1);
  if (sin2_2 >= 1.0) return Rgb(1.0f);  // total internal reflection at the film's top
  const double c2 = std::sqrt(1.0 - sin2_2);
  std::complex<double> r12[2], r23[2];
  fresnel_amplitudes(c1, n1, n2, &r12[0], &r12[1]);
  fresnel_amplitudes(c2, n2, std::complex<double>(n3, k3), &r23[0], &r23[1]);
  const double opd = 2.0 * n2 * thickness_nm * c2;
  Rgb out;
  for (int pol = 0; pol < 2; ++pol) {
    // Airy: r = r12 + t12 t21 r23 e^{iδ}/(1 − r21 r23 e^{iδ}); as a series in the round trips m,
    // R = C0 + Σ Cm 2 cos(m δ + m φ), with r21 = −r12, T121 = 1 − R12 and the phases of r21, r23.
    const double R12 = std::norm(r12[pol]), R23 = std::norm(r23[pol]);
    const double phi = std::arg(-r12[pol]) + std::arg(r23[pol]);
    const double T121 = 1.0 - R12;
    const double R123 = std::clamp(R12 * R23, 1e-12, 0.9999);
    const double r123 = std::sqrt(R123);
    const double Rs = T121 * T121 * R23 / (1.0 - R123);
    Rgb I(float(R12 + Rs));
    double cm = Rs - T121;
    for (int m = 1; m <= 3; ++m) {
      cm *= r123;
      const Rgb sm = film_rgb(film_sensitivity(m * opd, m * phi));
      I += sm * float(2.0 * cm);
    }
    out += I * 0.5f;
  }
  return {clamp01(out.r), clamp01(out.g), clamp01(out.b)};
}

void gulbrandsen_index(float r, float g, float* n, float* k) {
  const float rc = std::clamp(r, 0.0f, 0.9999f), sr = std::sqrt(rc);
  *n = g * (1.0f - rc) / (1.0f + rc) + (1.0f - g) * (1.0f + sr) / (1.0f - sr);
  *k = std::sqrt(std::max(0.0f, (rc * sqr(*n + 1.0f) - sqr(*n - 1.0f)) / (1.0f - rc)));
}

// ---- LobeAlbedo ------------------------------------------------------------------------------

LobeAlbedo::LobeAlbedo(AlphaXY alpha, int channels, const std::function<void(float, float*)>& fresnel)
    : channels_(channels), n_phi_(std::abs(alpha.x - alpha.y) > 1e-6f * std::max(alpha.x, alpha.y) ? kPhiAniso : 1) {
  v_.assign(size_t(n_phi_) * kMu * size_t(channels_), 0.0f);
  std::vector<float> f(static_cast<size_t>(channels_)), acc(static_cast<size_t>(channels_));
  // E(ωo) = E_m~VNDF[F(ωo·m) G2/G1(ωo)] over the visible normals m whose mirror direction is above
  // the horizon. In the VNDF's square (u1 = radius², u2 = angle on its disk) the integrand is
  // bounded and smooth but for that cut, so each line of constant u2 is split where the mirror
  // direction crosses the horizon (sign changes on 12 points, refined by bisection) and each part
  // above it is integrated by Gauss–Legendre in u1, whose nodes crowd towards u1 = 1, the rim of
  // the disk where GGX's heavy tail lies; u2 is the midpoint rule (periodic: it converges
  // geometrically). A plain midpoint grid would cut cells at the horizon and lose the tail.
  static const GaussLegendre q(kGrid);
  constexpr int kScan = 12;
  for (int j = 0; j < n_phi_; ++j) {
    const float phi_o = n_phi_ > 1 ? kPiOver2 * float(j) / float(n_phi_ - 1) : 0.0f;
    for (int k = 0; k < kMu; ++k) {
      const float x = float(k) / float(kMu - 1);
      const float mu = std::max(x * x, 1e-4f);
      const float s = std::sqrt(std::max(0.0f, 1.0f - mu * mu));
      const Vec3 wo{s * std::cos(phi_o), s * std::sin(phi_o), mu};
      const float lambda_o = lambda_ggx(wo, alpha.x, alpha.y);
      std::fill(acc.begin(), acc.end(), 0.0f);
      for (int b = 0; b < kPhiQuad; ++b) {
        const float u2 = (float(b) + 0.5f) / float(kPhiQuad);
        auto height = [&](float u1) { return reflect(wo, sample_vndf_ggx(wo, alpha.x, alpha.y, {u1, u2})).z; };
        auto add = [&](float lo, float hi) {
          for (size_t i = 0; i < q.x.size(); ++i) {
            const float u1 = lo + (hi - lo) * float(q.x[i]);
            const Vec3 m = sample_vndf_ggx(wo, alpha.x, alpha.y, {u1, u2});
            const Vec3 wi = reflect(wo, m);
            if (!(wi.z > 0)) continue;
            const float w = float(q.w[i]) * (hi - lo) * (1.0f + lambda_o) / (1.0f + lambda_o + lambda_ggx(wi, alpha.x, alpha.y));
            fresnel(std::max(0.0f, dot(wo, m)), f.data());
            for (int c = 0; c < channels_; ++c) acc[size_t(c)] += w * f[size_t(c)];
          }
        };
        float start = 0.0f, prev_u = 0.0f;
        bool above = height(0.0f) > 0;
        for (int t = 1; t <= kScan; ++t) {
          const float u = t == kScan ? 1.0f - 1e-7f : float(t) / kScan;
          const bool now = height(u) > 0;
          if (now != above) {
            float lo = prev_u, hi = u;  // the crossing lies in between
            for (int it = 0; it < 24; ++it) {
              const float mid = 0.5f * (lo + hi);
              ((height(mid) > 0) == above ? lo : hi) = mid;
            }
            const float cross = 0.5f * (lo + hi);
            if (above) add(start, cross);
            start = cross;
            above = now;
          }
          prev_u = u;
        }
        if (above) add(start, 1.0f);
      }
      for (int c = 0; c < channels_; ++c)
        v_[(size_t(j) * kMu + size_t(k)) * size_t(channels_) + size_t(c)] = acc[size_t(c)] / float(kPhiQuad);
    }
  }
  // The hemispherical averages of the interpolant: exact over √μ per φ column (exact_average),
  // trapezoidal over φ (exact for the interpolant, linear in φ).
  avg_.assign(size_t(channels_), 0.0f);
  for (int c = 0; c < channels_; ++c) {
    double sum = 0;
    for (int j = 0; j < n_phi_; ++j) {
      float column[kMu];
      for (int k = 0; k < kMu; ++k) column[k] = v_[(size_t(j) * kMu + size_t(k)) * size_t(channels_) + size_t(c)];
      const double w = n_phi_ == 1 ? 1.0 : (j == 0 || j == n_phi_ - 1 ? 0.5 : 1.0) / double(n_phi_ - 1);
      sum += w * exact_average(column, kMu);
    }
    avg_[size_t(c)] = float(sum);
  }
}

float LobeAlbedo::at(Vec3 wo, int channel) const {
  if (v_.empty()) return 0.0f;
  const float x = std::sqrt(clamp01(wo.z)) * float(kMu - 1);
  const int k = std::min(int(x), kMu - 2);
  const float t = x - float(k);
  auto node = [&](int j, int kk) { return v_[(size_t(j) * kMu + size_t(kk)) * size_t(channels_) + size_t(channel)]; };
  auto column = [&](int j) { return node(j, k) + (node(j, k + 1) - node(j, k)) * t; };
  if (n_phi_ == 1) return column(0);
  const float phi = std::atan2(std::abs(wo.y), std::abs(wo.x));  // folded into [0, π/2]
  const float p = phi / kPiOver2 * float(n_phi_ - 1);
  const int j = std::min(int(p), n_phi_ - 2);
  const float s = p - float(j);
  return column(j) + (column(j + 1) - column(j)) * s;
}

// ---- OpenPbrBrdf -----------------------------------------------------------------------------

namespace {

// Kulla–Conty's colour of the multiple-scattering lobe for mean Fresnel f_avg: 1 for f_avg = 1.
float kc_colour(float f_avg, float e_avg) { return f_avg * f_avg * e_avg / (1.0f - f_avg * (1.0f - e_avg)); }

// 2∫F(μ) μ dμ of a Fresnel curve (channel by channel), by Gauss–Legendre.
template <typename F>
Rgb fresnel_curve_average(F&& f) {
  static const GaussLegendre q(48);
  Rgb sum;
  for (size_t i = 0; i < q.x.size(); ++i) {
    const float mu = float(q.x[i]);
    sum += f(mu) * float(q.w[i] * 2.0 * q.x[i]);
  }
  return sum;
}

}  // namespace

OpenPbrBrdf::OpenPbrBrdf(const OpenPbrMaterial& material, OpenPbrOptions options) : m_(material), options_(options) {
  const float C = m_.coat_weight;
  // Coat roughening of the base (specification "Coat / Roughening").
  const float rb = m_.specular_roughness, rc = m_.coat_roughness;
  const float r_rough = std::pow(std::min(1.0f, rb * rb * rb * rb + 2.0f * rc * rc * rc * rc), 0.25f);
  const float r_base = lerp(rb, r_rough, C);
  base_alpha_ = openpbr_alphas(r_base, m_.specular_roughness_anisotropy);
  coat_alpha_ = openpbr_alphas(rc, m_.coat_roughness_anisotropy);
  // The base dielectric's IOR ratio: the coat's IOR around it where the coat is (with the
  // total-internal-reflection fix of "Coat / Total internal reflection"), then modulated.
  const float nb = m_.specular_ior, nc = m_.coat_ior;
  const float eta_bc = nc > nb ? nc / nb : nb / nc;
  eta_base_ = openpbr_modulated_eta(lerp(nb, eta_bc, C), m_.specular_weight);
  eta_coat_ = nc;
  sigma_ = m_.base_diffuse_roughness;
  fuzz_rough_ = m_.fuzz_roughness;
  metal_f0_ = m_.base_color * m_.base_weight;
  metal_tint_ = m_.specular_color;

  const float xi = m_.specular_weight;
  if (m_.thin_film_weight > 0) {
    // The film under the coat: the medium above it has the coat's index where the coat is (the
    // same statistical blend as the base's IOR ratio); below it the dielectric (index η′ relative
    // to that medium) or the metal (Gulbrandsen's complex index of its F82 colours).
    const float n1 = lerp(1.0f, m_.coat_ior, C), n2 = m_.thin_film_ior, d = m_.thin_film_thickness * 1000.0f, w = m_.thin_film_weight;
    Rgb metal_n, metal_k;
    for (int c = 0; c < 3; ++c) gulbrandsen_index(metal_f0_[c], metal_tint_[c], &metal_n[c], &metal_k[c]);
    // The film's reflectances alone, on nodes uniform in cos θ2, the cosine inside the film: its
    // optical path 2 n2 d cos θ2 is linear there, so its fringes are evenly resolved, even where
    // cos θ2 → 0 at the film's critical angle (a coat denser than the film), which nodes uniform
    // in cos θ1 alias. Beyond that angle the film reflects totally (film_at).
    film_n1_ = n1, film_n2_ = n2;
    film_t0_ = n1 < n2 ? std::sqrt(1.0f - sqr(n1 / n2)) : 0.0f;
    film_diel_.resize(kFresnelNodes);
    film_metal_.resize(kFresnelNodes);
    for (int i = 0; i < kFresnelNodes; ++i) {
      const float t = film_t0_ + (1.0f - film_t0_) * float(i) / float(kFresnelNodes - 1);
      // cos θ1 of that cos θ2: (n2/n1)² sin²θ2 = sin²θ1.
      const float mu = std::sqrt(std::max(0.0f, 1.0f - sqr(n2 / n1) * (1.0f - t * t)));
      film_diel_[size_t(i)] = thin_film_reflectance(mu, n1, n2, d, eta_base_ * n1, 0.0f);
      Rgb film_m;
      for (int c = 0; c < 3; ++c) film_m[c] = thin_film_reflectance(mu, n1, n2, d, metal_n[c], metal_k[c])[c];
      film_metal_[size_t(i)] = film_m * std::min(1.0f, xi);
    }
    film_weight_ = w;
  }
  base_e_ = LobeAlbedo(base_alpha_, 7, [&](float cos_d, float* out) {
    out[0] = 1.0f;
    const Rgb fd = fresnel_dielectric(cos_d), fm = fresnel_metal(cos_d);
    for (int c = 0; c < 3; ++c) out[1 + c] = fd[c], out[4 + c] = fm[c];
  });
  const float e_avg = base_e_.average(0);
  ms_base_scale_ = 1.0f / (kPi * std::max(1e-6f, 1.0f - e_avg));
  const Rgb diel_avg = fresnel_curve_average([&](float mu) { return fresnel_dielectric(mu); });
  const Rgb metal_avg = fresnel_curve_average([&](float mu) { return fresnel_metal(mu); });
  for (int c = 0; c < 3; ++c) ms_spec_[c] = kc_colour(diel_avg[c], e_avg), ms_metal_[c] = kc_colour(metal_avg[c], e_avg);
  if (C > 0) {
    const float eta_c = eta_coat_;
    coat_e_ = LobeAlbedo(coat_alpha_, 2, [&](float cos_d, float* out) {
      out[0] = 1.0f;
      out[1] = F_dielectric(cos_d, eta_c);
    });
    const float ec_avg = coat_e_.average(0);
    ms_coat_scale_ = 1.0f / (kPi * std::max(1e-6f, 1.0f - ec_avg));
    ms_coat_ = kc_colour(fresnel_average(eta_coat_), ec_avg);
  }
  diffuse_rho_ = m_.base_color;
  sss_rho_ = m_.subsurface_color;
  // Darkening (specification "Coat / Darkening"): K_r for a rough base, the base's roughness
  // estimate r_b, and the base's albedo at normal incidence E_b.
  k_r_ = 1.0f - (1.0f - fresnel_average(eta_coat_)) / (eta_coat_ * eta_coat_);
  const float fs = sqr((1.0f - m_.specular_ior) / (1.0f + m_.specular_ior));
  const float r_d = lerp(1.0f, rb, std::min(1.0f, xi * fs));
  r_b_ = lerp(r_d, rb, m_.base_metalness);
  const Vec3 up{0, 0, 1};
  const Rgb e_spec0 = spec_albedo(up);
  auto eon_albedo_rgb = [&](Rgb rho) {
    if (sigma_ <= 0) return rho;
    const float ehat = eon_albedo(1.0f, sigma_), avg = eon_average_albedo(sigma_);
    Rgb e;
    for (int c = 0; c < 3; ++c) e[c] = rho[c] * ehat + rho[c] * rho[c] * avg / (1.0f - rho[c] * (1.0f - avg)) * (1.0f - ehat);
    return e;
  };
  const Rgb e_t = lerp(eon_albedo_rgb(diffuse_rho_) * m_.base_weight, eon_albedo_rgb(sss_rho_), m_.subsurface_weight);
  const Rgb e_diel = m_.specular_color * e_spec0 + (1.0f - e_spec0) * e_t;
  base_e0_ = lerp(e_diel, metal_albedo(up), m_.base_metalness);
  for (int c = 0; c < 3; ++c) coat_t_log_[c] = 0.5f * std::log(std::max(m_.coat_color[c], 1e-30f));
}

Rgb OpenPbrBrdf::darkening(Vec3 wo) const {
  const float k_s = F_dielectric(wo.z, eta_coat_);
  const float k = lerp(k_s, k_r_, r_b_);
  Rgb d;
  for (int c = 0; c < 3; ++c) d[c] = (1.0f - k) / std::max(1e-6f, 1.0f - base_e0_[c] * k);
  return d;
}

Rgb OpenPbrBrdf::coat_tint(Vec3 wo, Vec3 wi) const {
  auto inv_mu_t = [&](float mu) {
    const float mt2 = 1.0f - (1.0f - mu * mu) / (eta_coat_ * eta_coat_);
    return 1.0f / std::sqrt(std::max(mt2, 1e-6f));
  };
  const float path = inv_mu_t(wo.z) + inv_mu_t(wi.z);
  return {std::exp(coat_t_log_.r * path), std::exp(coat_t_log_.g * path), std::exp(coat_t_log_.b * path)};
}

Rgb OpenPbrBrdf::spec_albedo(Vec3 w) const {
  const float e1 = base_e_.at(w, 0);
  Rgb e;
  for (int c = 0; c < 3; ++c) e[c] = base_e_.at(w, 1 + c) + ms_spec_[c] * (1.0f - e1);
  return e;
}

Rgb OpenPbrBrdf::metal_albedo(Vec3 w) const {
  const float e1 = base_e_.at(w, 0);
  Rgb e;
  for (int c = 0; c < 3; ++c) e[c] = base_e_.at(w, 4 + c) + ms_metal_[c] * (1.0f - e1);
  return e;
}

float OpenPbrBrdf::coat_albedo(Vec3 w) const { return coat_e_.at(w, 1) + ms_coat_ * (1.0f - coat_e_.at(w, 0)); }

Rgb OpenPbrBrdf::coat_scale(Vec3 wo, Vec3 wi) const {
  const float C = m_.coat_weight;
  Rgb scale = lerp(Rgb(1.0f), coat_tint(wo, wi) * std::max(0.0f, 1.0f - coat_albedo(wo)), C);
  if (options_.coat_darkening) scale = scale * lerp(Rgb(1.0f), darkening(wo), C * m_.coat_darkening);
  return scale;
}

Rgb OpenPbrBrdf::film_at(const std::vector<Rgb>& table, float cos_d, Rgb total) const {
  const float sin2_2 = sqr(film_n1_ / film_n2_) * (1.0f - sqr(clamp01(cos_d)));
  if (sin2_2 >= 1.0f) return total;  // total internal reflection at the film's top
  const float t = std::sqrt(1.0f - sin2_2);
  const float x = std::clamp((t - film_t0_) / (1.0f - film_t0_), 0.0f, 1.0f) * float(kFresnelNodes - 1);
  const int i = std::min(int(x), kFresnelNodes - 2);
  return lerp(table[size_t(i)], table[size_t(i) + 1], x - float(i));
}

Rgb OpenPbrBrdf::fresnel_dielectric(float cos_d) const {
  const Rgb plain(F_dielectric(cos_d, eta_base_));
  return film_diel_.empty() ? plain : lerp(plain, film_at(film_diel_, cos_d, Rgb(1.0f)), film_weight_);
}

Rgb OpenPbrBrdf::fresnel_metal(float cos_d) const {
  const Rgb fm = openpbr_f82(metal_f0_, metal_tint_, cos_d);
  const Rgb plain{clamp01(m_.specular_weight * fm.r), clamp01(m_.specular_weight * fm.g), clamp01(m_.specular_weight * fm.b)};
  if (film_metal_.empty()) return plain;
  return lerp(plain, film_at(film_metal_, cos_d, Rgb(std::min(1.0f, m_.specular_weight))), film_weight_);
}

Rgb OpenPbrBrdf::base_eval(Vec3 wo, Vec3 wi, const HalfVector& hv) const {
  const float cos_d = hv.cos_d;
  const float shape = D_gtr2_aniso(hv.h, base_alpha_.x, base_alpha_.y) * V_correlated(wo, wi, base_alpha_.x, base_alpha_.y);
  const float e1o = base_e_.at(wo, 0), e1i = base_e_.at(wi, 0);
  const float comp = std::max(0.0f, 1.0f - e1o) * std::max(0.0f, 1.0f - e1i) * ms_base_scale_;
  const float M = m_.base_metalness;
  Rgb f;
  if (M < 1) {
    const Rgb spec = fresnel_dielectric(cos_d) * shape + ms_spec_ * comp;
    Rgb below = eon_brdf(wo, wi, diffuse_rho_, sigma_) * m_.base_weight;
    if (m_.subsurface_weight > 0) below = lerp(below, eon_brdf(wo, wi, sss_rho_, sigma_), m_.subsurface_weight);
    const Rgb e_spec = spec_albedo(wo);
    const Rgb through{std::max(0.0f, 1.0f - e_spec.r), std::max(0.0f, 1.0f - e_spec.g), std::max(0.0f, 1.0f - e_spec.b)};
    f = (m_.specular_color * spec + through * below) * (1.0f - M);
  }
  if (M > 0) f += (fresnel_metal(cos_d) * shape + ms_metal_ * comp) * M;
  return f;
}

Rgb OpenPbrBrdf::eval(Vec3 wo, Vec3 wi) const {
  if (!(wo.z > 0) || !(wi.z > 0)) return {};
  const HalfVector hv = half_vector(wo, wi);
  Rgb f = base_eval(wo, wi, hv);
  const float C = m_.coat_weight;
  if (C > 0) {
    const float comp = std::max(0.0f, 1.0f - coat_e_.at(wo, 0)) * std::max(0.0f, 1.0f - coat_e_.at(wi, 0)) * ms_coat_scale_;
    const float coat = D_gtr2_aniso(hv.h, coat_alpha_.x, coat_alpha_.y) * V_correlated(wo, wi, coat_alpha_.x, coat_alpha_.y) *
                           F_dielectric(hv.cos_d, eta_coat_) +
                       ms_coat_ * comp;
    f = Rgb(C * coat) + coat_scale(wo, wi) * f;
  }
  const float F = m_.fuzz_weight;
  if (F > 0) {
    const float e = fuzz_albedo(wo.z, fuzz_rough_);
    f = m_.fuzz_color * (F * e * fuzz_lobe_over_cos(wo, wi, fuzz_rough_)) + (1.0f - F * e) * f;
  }
  return f;
}

OpenPbrBrdf::Layers OpenPbrBrdf::layers(Vec3 wo) const {
  Layers l;
  l.fuzz_albedo = fuzz_albedo(wo.z, fuzz_rough_);
  l.spec_albedo = spec_albedo(wo);
  l.metal_albedo = metal_albedo(wo);
  if (m_.coat_weight > 0) {
    l.coat_albedo = coat_albedo(wo);
    l.darkening = darkening(wo);
    l.coat_transmit = coat_scale(wo, wo);
  }
  return l;
}

OpenPbrBrdf::Probabilities OpenPbrBrdf::probabilities(Vec3 wo) const {
  Probabilities p;
  const Layers l = layers(wo);
  const float F = m_.fuzz_weight, C = m_.coat_weight, M = m_.base_metalness;
  p.fuzz = F * l.fuzz_albedo * max_component(m_.fuzz_color);
  const float below_fuzz = 1.0f - F * l.fuzz_albedo;
  p.coat = below_fuzz * C * l.coat_albedo;
  const float base = below_fuzz * max_component(l.coat_transmit);
  const float e1 = base_e_.at(wo, 0);
  // The compensation lobes are cosine-like: they are sampled with the diffuse lobe.
  const float spec_ss = max_component(l.spec_albedo - ms_spec_ * (1.0f - e1)) * max_component(m_.specular_color);
  const float metal_ss = max_component(l.metal_albedo - ms_metal_ * (1.0f - e1));
  p.spec = base * ((1.0f - M) * spec_ss + M * std::max(0.0f, metal_ss));
  const Rgb rho = lerp(diffuse_rho_ * m_.base_weight, sss_rho_, m_.subsurface_weight);
  p.diffuse = base * ((1.0f - M) * (max_component((1.0f - l.spec_albedo) * rho) + max_component(ms_spec_) * (1.0f - e1)) +
                      M * max_component(ms_metal_) * (1.0f - e1)) +
              below_fuzz * C * ms_coat_ * (1.0f - coat_e_.at(wo, 0));
  // Every lobe with energy keeps a share, so that its directions stay reachable.
  p.diffuse = std::max(p.diffuse, 0.02f * (p.fuzz + p.coat + p.spec) + 1e-4f);
  const float sum = p.fuzz + p.coat + p.spec + p.diffuse;
  p.fuzz /= sum, p.coat /= sum, p.spec /= sum, p.diffuse /= sum;
  return p;
}

float OpenPbrBrdf::pdf_with(Vec3 wo, Vec3 wi, const Probabilities& p) const {
  if (!(wo.z > 0) || !(wi.z > 0)) return 0.0f;
  const Vec3 h = normalize(wo + wi);
  const float wo_h = dot(wo, h);
  float pdf = p.diffuse * pdf_cosine_hemisphere(wi);
  if (wo_h > 0) {
    if (p.spec > 0) pdf += p.spec * pdf_vndf_ggx(wo, h, base_alpha_.x, base_alpha_.y) / (4.0f * wo_h);
    if (p.coat > 0) pdf += p.coat * pdf_vndf_ggx(wo, h, coat_alpha_.x, coat_alpha_.y) / (4.0f * wo_h);
  }
  if (p.fuzz > 0) pdf += p.fuzz * fuzz_lobe(wo, wi, fuzz_rough_);
  return pdf;
}

float OpenPbrBrdf::pdf(Vec3 wo, Vec3 wi) const {
  if (!(wo.z > 0)) return 0.0f;
  return pdf_with(wo, wi, probabilities(wo));
}

BrdfSample OpenPbrBrdf::sample(Vec3 wo, Vec2 u, float u_lobe) const {
  BrdfSample s;
  if (!(wo.z > 0)) return s;
  const Probabilities p = probabilities(wo);
  std::optional<Vec3> wi;
  Lobe lobe;
  if (u_lobe < p.fuzz) {
    wi = sample_fuzz_lobe(wo, fuzz_rough_, u);
    lobe = Lobe::fuzz;
  } else if (u_lobe < p.fuzz + p.coat) {
    wi = reflect(wo, sample_vndf_ggx(wo, coat_alpha_.x, coat_alpha_.y, u));
    lobe = Lobe::clearcoat;
  } else if (u_lobe < p.fuzz + p.coat + p.spec) {
    wi = reflect(wo, sample_vndf_ggx(wo, base_alpha_.x, base_alpha_.y, u));
    lobe = Lobe::specular;
  } else {
    wi = square_to_cosine_hemisphere(u);
    lobe = Lobe::diffuse;
  }
  if (!wi || !(wi->z > 0)) return s;
  s.wi = *wi;
  s.pdf = pdf_with(wo, s.wi, p);
  if (!(s.pdf > 0)) return {};
  s.f = eval(wo, s.wi);
  s.weight = s.f * (s.wi.z / s.pdf);
  s.lobe = lobe;
  return s;
}

}  // namespace facet
