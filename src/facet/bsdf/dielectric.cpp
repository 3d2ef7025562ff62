// facet/bsdf/dielectric.cpp — see dielectric.h; the energy construction is in docs/brdf.md,
// "Transmission".
#include "facet/bsdf/dielectric.h"

#include <algorithm>
#include <cstring>

#include "facet/bsdf/gtr.h"
#include "facet/bsdf/random_walk.h"
#include "facet/sampling/warp.h"

namespace facet {

namespace {

Vec3 flip_z(Vec3 w) { return {w.x, w.y, -w.z}; }

// 2∫F(μ, η) μ dμ for light arriving from the index-1 side: the hemispherical mean of the exact
// Fresnel reflectance (smooth in μ there: no total internal reflection), 24-point Gauss–Legendre.
float fresnel_average(float eta) {
  static constexpr double kX[12] = {0.0640568928626056, 0.1911188674736163, 0.3150426796961634, 0.4337935076260451,
                                    0.5454214713888396, 0.6480936519369755, 0.7401241915785544, 0.8200019859739029,
                                    0.8864155270044011, 0.9382745520027328, 0.9747285559713095, 0.9951872199970213};
  static constexpr double kW[12] = {0.1279381953467522, 0.1258374563468283, 0.1216704729278034, 0.1155056680537256,
                                    0.1074442701159656, 0.0976186521041139, 0.0861901615319533, 0.0733464814110803,
                                    0.0592985849154368, 0.0442774388174198, 0.0285313886289337, 0.0123412297999872};
  double sum = 0;
  for (int i = 0; i < 12; ++i)
    for (int s = -1; s <= 1; s += 2) {
      const double mu = 0.5 * (1 + s * kX[i]);
      sum += 0.5 * kW[i] * 2 * mu * F_dielectric(float(mu), eta);
    }
  return float(sum);
}

// E(μ) of one side at (roughness, η): bilinear in the roughness row and the η row.
AlbedoCurve dielectric_curve(float rrow, float erow, int side) {
  using namespace energy;
  const int r0 = std::min(int(rrow), kEnergyRows - 2), e0 = std::min(int(erow), kDielEta - 2);
  const float wr = rrow - float(r0), we = erow - float(e0);
  AlbedoCurve c;
  const auto blend = [&](auto at) {
    return (1 - wr) * ((1 - we) * at(r0, e0) + we * at(r0, e0 + 1)) + wr * ((1 - we) * at(r0 + 1, e0) + we * at(r0 + 1, e0 + 1));
  };
  for (int k = 0; k < kEnergyMu; ++k) c.node[k] = std::min(1.0f, blend([&](int r, int e) { return kDielectric[r][e][side][k]; }));
  c.average = std::min(1.0f, blend([&](int r, int e) { return kDielectricAvg[r][e][side]; }));
  return c;
}

constexpr float kNodeStep = 1.0f / float(energy::kEnergyMu - 1);

// ∫ 4x³ (a + b x) dx from x0 to x: the loss density's mass in x on one segment.
float segment_mass(float a, float b, float x0, float x) {
  const float x04 = x0 * x0 * x0 * x0, x4 = x * x * x * x;
  return a * (x4 - x04) + 0.8f * b * (x4 * x - x04 * x0);
}

}  // namespace

void DielectricBsdf::build_cdf(Side& s) {
  float sum = 0;
  s.cdf[0] = 0;
  for (int k = 0; k + 1 < energy::kEnergyMu; ++k) {
    const float x0 = float(k) * kNodeStep;
    const float l0 = 1 - s.e.node[k], l1 = 1 - s.e.node[k + 1];
    const float b = (l1 - l0) / kNodeStep, a = l0 - b * x0;
    sum += std::max(0.0f, segment_mass(a, b, x0, x0 + kNodeStep));
    s.cdf[k + 1] = sum;
  }
  s.loss = sum;
}

// Inverts the cdf: the segment by search, x in it by Newton's method kept inside a bracket.
Vec3 DielectricBsdf::sample_loss(const Side& s, Vec2 u) {
  if (!(s.loss > 1e-7f)) return square_to_cosine_hemisphere(u);
  const float t = u.x * s.loss;
  const int k = std::clamp(int(std::upper_bound(s.cdf, s.cdf + energy::kEnergyMu, t) - s.cdf) - 1, 0, energy::kEnergyMu - 2);
  const float x0 = float(k) * kNodeStep;
  const float l0 = 1 - s.e.node[k], l1 = 1 - s.e.node[k + 1];
  const float b = (l1 - l0) / kNodeStep, a = l0 - b * x0;
  const float target = t - s.cdf[k];
  float lo = x0, hi = x0 + kNodeStep, x = 0.5f * (lo + hi);
  for (int it = 0; it < 12; ++it) {
    const float g = segment_mass(a, b, x0, x) - target;
    if (g > 0) hi = x; else lo = x;
    const float d = 4 * x * x * x * (a + b * x);
    float next = d > 0 ? x - g / d : 0.5f * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5f * (lo + hi);
    x = next;
  }
  const float mu = std::min(1.0f, x * x), sin_t = std::sqrt(std::max(0.0f, 1 - mu * mu));
  const float phi = kTwoPi * u.y;
  return {sin_t * std::cos(phi), sin_t * std::sin(phi), mu};
}

float DielectricBsdf::pdf_loss(const Side& s, float mu) {
  if (!(s.loss > 1e-7f)) return mu * kInvPi;
  return std::max(0.0f, 1 - s.e.at(mu)) * mu * kInvPi / s.loss;
}

DielectricBsdf::DielectricBsdf(float roughness, float ior, bool thin, Rgb tint)
    : alpha_(alpha_from_roughness(roughness)), eta_(std::clamp(ior, kMinIor, kMaxIor)), thin_(thin), tint_(tint) {
  const float rrow = energy::roughness_row(roughness);
  const float fbar = fresnel_average(eta_);
  if (thin_) {
    // Both sides alike: E is the white GGX lobe's (F = 1); the missing energy returns split as a
    // smooth sheet splits it, F̄ reflected and 1 − F̄ transmitted.
    top_.e = AlbedoCurve::from_table(energy::kSpec, energy::kSpecAvg, rrow, 0);
    for (float& v : top_.e.node) v = std::min(v, 1.0f);
    top_.e.average = std::min(top_.e.average, 1.0f);
    top_.k_reflect = fbar;
    build_cdf(top_);
    bottom_ = top_;
    c_transmit_ = (1 - fbar) / std::max(1e-6f, 1 - top_.e.average);
    return;
  }
  const float erow = energy::ior_row(eta_);
  top_.e = dielectric_curve(rrow, erow, 0);
  bottom_.e = dielectric_curve(rrow, erow, 1);
  build_cdf(top_);
  build_cdf(bottom_);
  // The kernel S = c (1 − E_top(μ))(1 − E_bottom(μ'))/π is symmetric; from the top it transmits
  // η² c (1 − Ē_bottom) of the missing energy, from below c (1 − Ē_top). The top's share is set to
  // 1 − F̄ (what a smooth interface transmits on average), unless that asks the bottom for more
  // than all of its missing energy (reciprocity: the two shares are not independent).
  const float lost_top = std::max(1e-6f, 1 - top_.e.average), lost_bottom = std::max(1e-6f, 1 - bottom_.e.average);
  c_transmit_ = std::min((1 - fbar) / (eta_ * eta_ * lost_bottom), 1.0f / lost_top);
  top_.k_reflect = std::max(0.0f, 1 - eta_ * eta_ * c_transmit_ * lost_bottom);
  bottom_.k_reflect = std::max(0.0f, 1 - c_transmit_ * lost_top);
}

DielectricBsdf DielectricBsdf::flipped() const {
  if (thin_) return *this;
  DielectricBsdf d = *this;
  std::swap(d.top_, d.bottom_);
  d.eta_ = 1 / eta_;
  d.c_transmit_ = c_transmit_ * eta_ * eta_;  // f = η_o² S: the viewer's side now has index η
  return d;
}

float DielectricBsdf::flux_scale(Vec3 wo, Vec3 wi) const {
  if (thin_ || wo.z * wi.z > 0) return 1.0f;
  return wo.z > 0 ? eta_ * eta_ : 1 / (eta_ * eta_);
}

float DielectricBsdf::single_albedo(Vec3 wo) const {
  return wo.z > 0 ? top_.e.at(wo.z) : bottom_.e.at(-wo.z);
}

EvalPdf DielectricBsdf::eval_pdf(Vec3 wo, Vec3 wi) const {
  if (wo.z > 0) return eval_canonical(wo, wi, eta_, top_, bottom_, c_transmit_, false);
  if (wo.z < 0) return eval_canonical(flip_z(wo), flip_z(wi), thin_ ? eta_ : 1 / eta_, bottom_, top_, thin_ ? c_transmit_ : c_transmit_ * eta_ * eta_, true);
  return {};
}

BrdfSample DielectricBsdf::sample(Vec3 wo, Vec2 u, float u_lobe) const {
  if (walk_) return sample_walk(wo, u, u_lobe);
  if (wo.z > 0) return sample_canonical(wo, u, u_lobe, eta_, top_, bottom_, c_transmit_, false);
  if (!(wo.z < 0)) return {};
  BrdfSample s = sample_canonical(flip_z(wo), u, u_lobe, thin_ ? eta_ : 1 / eta_, bottom_, top_, thin_ ? c_transmit_ : c_transmit_ * eta_ * eta_, true);
  s.wi = flip_z(s.wi);
  return s;
}

// The walk draws as many numbers as it scatters: they come from a PCG32 stream keyed by the
// sample's three (the Sobol point of this vertex), so the estimator stays deterministic.
BrdfSample DielectricBsdf::sample_walk(Vec3 wo, Vec2 u, float u_lobe) const {
  if (wo.z == 0) return {};
  const auto bits = [](float x) { uint32_t b; std::memcpy(&b, &x, sizeof b); return uint64_t(b); };
  Pcg32 rng(bits(u.x) | bits(u.y) << 32, bits(u_lobe));
  const bool below = wo.z < 0;
  const DielectricWalk w = dielectric_walk(below ? flip_z(wo) : wo, alpha_, below ? 1 / eta_ : eta_, rng);
  if (!w.valid || w.wi.z == 0) return {};
  BrdfSample s;
  s.wi = below ? flip_z(w.wi) : w.wi;
  const bool through = w.wi.z < 0;
  s.weight = (through ? tint_ : Rgb(1.0f)) * (1 / flux_scale(wo, s.wi));
  s.f = s.weight;  // not a density: the walk's f is not evaluated (sample-only)
  s.pdf = std::abs(s.wi.z);
  s.lobe = through ? Lobe::transmission : Lobe::specular;
  return s;
}

// wo.z > 0 on the side `top` (index 1), `bottom` has index η; c the transmission kernel's
// constant in this orientation.
// The single-scattering lobe is sampled with probability max(E(μo), 1/2), the compensation lobes
// with the rest: each part's sample weight is then at most 2 (G2/G1 ≤ 1 over the probability, and
// (1 − E(μo)) over its probability), where E(μo) itself (tiny at grazing angles) gave up to 1/E.
EvalPdf DielectricBsdf::eval_canonical(Vec3 wo, Vec3 wi, float eta, const Side& top, const Side& bottom, float c, bool flipped) const {
  if (wi.z == 0 || !(wo.z > 0)) return {};
  const float a = alpha_;
  const float mo = std::min(wo.z, 1.0f), mi = std::min(std::abs(wi.z), 1.0f);
  const float e_o = top.e.at(mo);
  const float p_ss = std::clamp(e_o, 0.5f, 1.0f);
  const float lo = lambda_ggx(wo, a, a);
  const float g1o = 1 / (1 + lo);
  if (wi.z > 0 || thin_) {
    // Reflection, or a sheet's transmission: the reflection lobe at the mirror image of wi.
    const bool through = wi.z < 0;
    const Vec3 wr = through ? flip_z(wi) : wi;
    const HalfVector hv = half_vector(wo, wr);
    const float F = F_dielectric(hv.cos_d, eta);
    const float w = through ? 1 - F : F;
    const float D = D_gtr2_aniso(hv.h, a, a);
    const float G = 1 / (1 + lo + lambda_ggx(wr, a, a));
    const float spec = w * D * G / (4 * wo.z * wr.z);
    const float pdf_ss = w * g1o * D / (4 * wo.z);
    const Side& s = top;
    const float lost = (1 - e_o) * (1 - s.e.at(mi));
    const float share = through ? 1 - s.k_reflect : s.k_reflect;
    const float ms = through ? c * lost * kInvPi : share * lost * kInvPi / std::max(1e-6f, 1 - s.e.average);
    const float pdf = p_ss * pdf_ss + (1 - p_ss) * share * pdf_loss(s, mi);
    const float f = spec + ms;
    return {through ? tint_ * f : Rgb(f), pdf};
  }
  // Refraction (Walter 2007, eqs. 16–21 and 38). Computed from the pair as this interface holds
  // it — `up` the direction on its +z side (index 1), `down` the other (index η) — whichever is
  // the viewer's, so that f(wo, wi)/η_o² and f(wi, wo)/η_i² are the same floating-point product.
  const float n = eta_;
  const Vec3 up = flipped ? flip_z(wi) : wo, down = flipped ? flip_z(wo) : wi;
  Vec3 h = up + n * down;
  const float len2 = length_squared(h);
  float spec = 0, pdf_ss = 0;
  if (len2 > 0) {
    h = h / std::sqrt(len2);
    if (h.z < 0) h = -h;
    const float cu = dot(up, h), cd = dot(down, h);
    if (cu > 0 && cd < 0) {
      const float F = F_dielectric(cu, n);
      const float den = cu + n * cd;
      if (den != 0 && F < 1) {
        const float D = D_gtr2_aniso(h, a, a);
        const float G = G2_transmission(lambda_ggx(up, a, a), lambda_ggx(down, a, a));
        const float inv_den2 = 1 / (den * den);
        const float S = (-cd) * cu / (up.z * -down.z) * (1 - F) * D * G * inv_den2;  // symmetric
        spec = flipped ? n * n * S : S;  // f = η_o² S
        // D_wo(h) (1 − F) dωh/dωi, dωh/dωi = η_i² |wi·h| / den².
        const float jacobian = flipped ? cu * inv_den2 : n * n * (-cd) * inv_den2;
        pdf_ss = g1o * (flipped ? -cd : cu) * D / wo.z * (1 - F) * jacobian;
      }
    }
  }
  const float lost = (1 - e_o) * (1 - bottom.e.at(mi));
  const float ms = c * lost * kInvPi;
  const float pdf = p_ss * pdf_ss + (1 - p_ss) * (1 - top.k_reflect) * pdf_loss(bottom, mi);
  return {tint_ * (spec + ms), pdf};
}

BrdfSample DielectricBsdf::sample_canonical(Vec3 wo, Vec2 u, float u_lobe, float eta, const Side& top, const Side& bottom,
                                            float c, bool flipped) const {
  const float e_o = top.e.at(std::min(wo.z, 1.0f));
  const float p_ss = std::clamp(e_o, 0.5f, 1.0f);
  Vec3 wi;
  Lobe lobe;
  if (u_lobe < p_ss) {
    const float u2 = u_lobe / p_ss;
    const Vec3 m = sample_vndf_ggx(wo, alpha_, alpha_, u);
    const float F = F_dielectric(dot(wo, m), eta);
    wi = reflect(wo, m);
    lobe = Lobe::specular;
    if (u2 >= F) {
      lobe = Lobe::transmission;
      if (thin_) {
        if (wi.z <= 0) return {};  // the mirror image of a reflection below the horizon
        wi = flip_z(wi);
      } else if (!refract(wo, m, eta, &wi) || wi.z >= 0) {
        return {};  // a refraction that does not cross the surface: lost, as the tables count it
      }
    } else if (wi.z <= 0) {
      return {};
    }
  } else {
    const float u2 = (u_lobe - p_ss) / (1 - p_ss);
    lobe = Lobe::diffuse;
    if (u2 < top.k_reflect) {
      wi = sample_loss(top, u);
    } else {
      wi = flip_z(sample_loss(thin_ ? top : bottom, u));
      lobe = Lobe::transmission;
    }
  }
  if (wi.z == 0) return {};
  const EvalPdf e = eval_canonical(wo, wi, eta, top, bottom, c, flipped);
  if (!(e.pdf > 0)) return {};
  BrdfSample s;
  s.wi = wi;
  s.f = e.f;
  s.pdf = e.pdf;
  s.weight = e.f * (std::abs(wi.z) / e.pdf);
  s.lobe = lobe;
  return s;
}

}  // namespace facet
