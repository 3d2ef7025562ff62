// facet/bsdf/merl.cpp — see merl.h.
#include "facet/bsdf/merl.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <fstream>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/file.h"
#include "facet/math/numeric.h"
#include "facet/sampling/warp.h"

namespace facet {

namespace {

constexpr double kPiD = 3.14159265358979323846;

struct DVec {
  double x, y, z;
};
DVec dnormalize(DVec v) {
  const double l = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  return {v.x / l, v.y / l, v.z / l};
}
DVec rotate(DVec v, DVec axis, double angle) {  // Rodrigues
  const double c = std::cos(angle), s = std::sin(angle);
  const double d = v.x * axis.x + v.y * axis.y + v.z * axis.z;
  const DVec cr{axis.y * v.z - axis.z * v.y, axis.z * v.x - axis.x * v.z, axis.x * v.y - axis.y * v.x};
  return {v.x * c + cr.x * s + axis.x * d * (1 - c), v.y * c + cr.y * s + axis.y * d * (1 - c), v.z * c + cr.z * s + axis.z * d * (1 - c)};
}

// θh, θd, φd (φd in [0, π)) of a pair, in double precision. The pair is put in a fixed order
// first, so that f(wo, wi) and f(wi, wo) read the same bins: reciprocity is exact.
void half_diff(Vec3 a, Vec3 b, double* th, double* td, double* pd) {
  if (std::tie(a.x, a.y, a.z) > std::tie(b.x, b.y, b.z)) std::swap(a, b);
  const DVec in = dnormalize({a.x, a.y, a.z}), out = dnormalize({b.x, b.y, b.z});
  const DVec h = dnormalize({in.x + out.x, in.y + out.y, in.z + out.z});
  *th = std::acos(std::clamp(h.z, -1.0, 1.0));
  const double ph = std::atan2(h.y, h.x);
  DVec d = rotate(in, {0, 0, 1}, -ph);
  d = rotate(d, {0, 1, 0}, -*th);
  *td = std::acos(std::clamp(d.z, -1.0, 1.0));
  double p = std::atan2(d.y, d.x);
  if (p < 0) p += kPiD;
  if (p >= kPiD) p -= kPiD;
  *pd = p;
}

// Continuous bin coordinates: the bin index is their floor (the reference reader's mapping).
double theta_h_coord(double th) { return th <= 0 ? 0.0 : std::sqrt(th / (kPiD / 2)) * MerlBrdf::kThetaH; }
double theta_d_coord(double td) { return td / (kPiD / 2) * MerlBrdf::kThetaD; }
double phi_d_coord(double pd) { return pd / kPiD * MerlBrdf::kPhiD; }

int clamp_index(double x, int n) { return std::clamp(int(std::floor(x)), 0, n - 1); }

}  // namespace

MerlBrdf MerlBrdf::load(const std::string& path) {
  const std::string bytes = read_input_file(path, "MERL file", 2 * kFileBytes);
  const size_t size = bytes.size();
  int32_t dims[3] = {0, 0, 0};
  if (size < sizeof(dims))
    throw InputError(fmt::format("{}: byte 0: truncated header ({} bytes; a MERL file starts with three int32 dimensions)", path, size));
  std::memcpy(dims, bytes.data(), sizeof(dims));
  if (dims[0] != kThetaH || dims[1] != kThetaD || dims[2] != kPhiD)
    throw InputError(fmt::format("{}: byte 0: dimensions {} x {} x {}, expected {} x {} x {}", path, dims[0], dims[1], dims[2], kThetaH, kThetaD, kPhiD));
  if (size != kFileBytes)
    throw InputError(fmt::format("{}: {} bytes, expected exactly {} ({}; 12 header bytes + 3 x {} float64)", path, size, kFileBytes,
                                 size < kFileBytes ? "truncated" : "trailing data", kSamples));
  MerlBrdf m;
  m.values_.resize(3 * kSamples);
  std::memcpy(m.values_.data(), bytes.data() + sizeof(dims), m.values_.size() * sizeof(double));
  for (size_t i = 0; i < m.values_.size(); ++i) {
    // Finite after the channel scale and in float, which is how lookups return it.
    const double scaled = m.values_[i] * kScale[i / kSamples];
    if (!std::isfinite(m.values_[i]) || !(std::abs(scaled) <= double(std::numeric_limits<float>::max())))
      throw InputError(fmt::format("{}: byte {}: sample {} of channel {} is NaN, infinite or too large ({:g})", path, 12 + 8 * i,
                                   i % kSamples, "RGB"[i / kSamples], m.values_[i]));
  }
  for (size_t i = 0; i < kSamples; ++i) m.invalid_ += m.valid(i) ? 0 : 1;
  if (m.invalid_ == kSamples) throw InputError(fmt::format("{}: every sample is negative (not measured)", path));
  m.build_sampler();
  return m;
}

bool MerlBrdf::bin_centre(int ih, int id, int ip, Vec3* wo, Vec3* wi) {
  const double th = std::pow((ih + 0.5) / kThetaH, 2.0) * (kPiD / 2);
  const double td = (id + 0.5) / kThetaD * (kPiD / 2);
  const double pd = (ip + 0.5) / kPhiD * kPiD;
  // d in the half-vector frame, then to the surface frame with φh = 0.
  const DVec d{std::sin(td) * std::cos(pd), std::sin(td) * std::sin(pd), std::cos(td)};
  const DVec in = rotate(d, {0, 1, 0}, th);
  const DVec h{std::sin(th), 0, std::cos(th)};
  const double k = 2 * (in.x * h.x + in.y * h.y + in.z * h.z);
  const DVec out{k * h.x - in.x, k * h.y - in.y, k * h.z - in.z};
  *wi = {float(in.x), float(in.y), float(in.z)};
  *wo = {float(out.x), float(out.y), float(out.z)};
  return in.z > 0 && out.z > 0;
}

MerlBrdf MerlBrdf::tabulate(const std::function<Rgb(Vec3, Vec3)>& f) {
  return tabulate_batch([&f](std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> out) {
    for (size_t k = 0; k < out.size(); ++k) out[k] = f(wo[k], wi[k]);
  });
}

MerlBrdf MerlBrdf::tabulate_batch(const BatchEval& f) {
  MerlBrdf m;
  m.values_.assign(3 * kSamples, -1.0);
  std::vector<Vec3> wos, wis;
  std::vector<size_t> bins;
  wos.reserve(kSamples), wis.reserve(kSamples), bins.reserve(kSamples);
  for (int ih = 0; ih < kThetaH; ++ih)
    for (int id = 0; id < kThetaD; ++id)
      for (int ip = 0; ip < kPhiD; ++ip) {
        Vec3 wo, wi;
        if (!bin_centre(ih, id, ip, &wo, &wi)) {
          ++m.invalid_;
          continue;
        }
        wos.push_back(wo), wis.push_back(wi), bins.push_back(index(ih, id, ip));
      }
  std::vector<Rgb> v(bins.size());
  f(wos, wis, v);
  for (size_t k = 0; k < bins.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      const float x = v[k][c];
      if (!(x >= 0) || !std::isfinite(x)) ++m.clamped_;
      m.values_[size_t(c) * kSamples + bins[k]] = double(std::isfinite(x) ? std::max(0.0f, x) : 0.0f) / kScale[size_t(c)];
    }
  m.build_sampler();
  return m;
}

void MerlBrdf::save(const std::string& path) const {
  std::string bytes(kFileBytes, '\0');
  const int32_t dims[3] = {kThetaH, kThetaD, kPhiD};
  std::memcpy(bytes.data(), dims, sizeof(dims));
  std::memcpy(bytes.data() + sizeof(dims), values_.data(), values_.size() * sizeof(double));
  write_file_atomic(path, bytes);
}

Rgb MerlBrdf::lookup_nearest(double th, double td, double pd) const {
  const size_t i = index(clamp_index(theta_h_coord(th), kThetaH), clamp_index(theta_d_coord(td), kThetaD), clamp_index(phi_d_coord(pd), kPhiD));
  return valid(i) ? at(i) : Rgb();
}

// Trilinear between bin centres in the bins' own coordinates (θh's non-linear one included); φd
// wraps (φd = π is φd = 0 by reciprocity), θh and θd clamp. Unmeasured neighbours are left out
// and the weights renormalised.
Rgb MerlBrdf::lookup_trilinear(double th, double td, double pd) const {
  const double xh = std::clamp(theta_h_coord(th) - 0.5, 0.0, double(kThetaH - 1));
  const double xd = std::clamp(theta_d_coord(td) - 0.5, 0.0, double(kThetaD - 1));
  const double xp = phi_d_coord(pd) - 0.5;
  const int h0 = std::min(int(xh), kThetaH - 2), d0 = std::min(int(xd), kThetaD - 2);
  const int p0 = int(std::floor(xp));
  const double fh = xh - h0, fd = xd - d0, fp = xp - p0;
  Rgb sum;
  double wsum = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        const double w = (a ? fh : 1 - fh) * (b ? fd : 1 - fd) * (c ? fp : 1 - fp);
        const int ip = ((p0 + c) % kPhiD + kPhiD) % kPhiD;
        const size_t i = index(h0 + a, d0 + b, ip);
        if (w <= 0 || !valid(i)) continue;
        sum += at(i) * float(w);
        wsum += w;
      }
  return wsum > 0 ? sum / float(wsum) : Rgb();
}

Rgb MerlBrdf::eval(Vec3 wo, Vec3 wi) const {
  if (!(wo.z > 0) || !(wi.z > 0)) return {};
  double th, td, pd;
  half_diff(wo, wi, &th, &td, &pd);
  return lookup_ == MerlLookup::nearest ? lookup_nearest(th, td, pd) : lookup_trilinear(th, td, pd);
}

// Sampling tables, one per θo bin (at its centre): a distribution over the half vector h in wo's
// frame (φo = 0) on a grid of kSampleTheta rings × kSamplePhi sectors. The ring edges follow
// MERL's θh, θh = (π/2) v², so cells are small near the specular peak whatever θo is; within a
// cell h is uniform in solid angle, so the density is finite everywhere (no Jacobian pole at
// θh = 0) and exactly p_cell / Ω_cell. The cell weights are f·cos θi · 4 |wo·h| (dωi/dωh) at the
// cell's centre times its solid angle Ω_cell.
namespace {


Vec3 reflect_about(Vec3 wo, Vec3 h) { return h * (2 * dot(wo, h)) - wo; }

int theta_o_bin(Vec3 wo, int bins) {
  const float theta_o = std::acos(std::clamp(wo.z, -1.0f, 1.0f));
  return std::clamp(int(theta_o / (0.5f * kPi) * float(bins)), 0, bins - 1);
}

double ring_edge(int y, int rings) {  // θh at the ring's lower edge
  const double v = double(y) / rings;
  return (kPiD / 2) * v * v;
}

double ring_cell_solid_angle(int y, int rings, int sectors) {
  return (std::cos(ring_edge(y, rings)) - std::cos(ring_edge(y + 1, rings))) * (2 * kPiD / sectors);
}

}  // namespace

double MerlBrdf::cell_solid_angle(int y) { return ring_cell_solid_angle(y, kSampleTheta, kSamplePhi); }

Vec3 MerlBrdf::cell_half_vector(int y, int x, double fy, double fx) {
  const double c0 = std::cos(ring_edge(y, kSampleTheta)), c1 = std::cos(ring_edge(y + 1, kSampleTheta));
  const double cos_h = c0 + (c1 - c0) * fy, sin_h = std::sqrt(std::max(0.0, 1 - cos_h * cos_h));
  const double ph = (x + fx) / kSamplePhi * 2 * kPiD;
  return {float(sin_h * std::cos(ph)), float(sin_h * std::sin(ph)), float(cos_h)};
}

bool MerlBrdf::sampling_cell(Vec3 wo, Vec3 wi, int* y, int* x) {
  const double sx = double(wo.x) + wi.x, sy = double(wo.y) + wi.y, sz = double(wo.z) + wi.z;
  const double oh = double(wo.x) * sx + double(wo.y) * sy + double(wo.z) * sz;
  if (!(oh > 0) || !(sz > 0)) return false;
  const double th = std::atan2(std::sqrt(sx * sx + sy * sy), sz);
  double ph = std::atan2(sy, sx) - std::atan2(double(wo.y), double(wo.x));
  ph -= 2 * kPiD * std::floor(ph / (2 * kPiD));
  *y = std::clamp(int(std::sqrt(th / (kPiD / 2)) * kSampleTheta), 0, kSampleTheta - 1);
  *x = std::clamp(int(ph / (2 * kPiD) * kSamplePhi), 0, kSamplePhi - 1);
  return true;
}

double MerlBrdf::tabulated_cell_probability(Vec3 wo, int y, int x) const {
  const Distribution2D& d = (*sampler_)[size_t(theta_o_bin(wo, kSampleThetaO))];
  if (d.empty()) return 0;
  return d.density({(float(x) + 0.5f) / float(kSamplePhi), (float(y) + 0.5f) / float(kSampleTheta)}) / (double(kSamplePhi) * kSampleTheta);
}

double MerlBrdf::cosine_fraction(Vec3 wo) const {
  if (sampling_ == MerlSampling::cosine || (*sampler_)[size_t(theta_o_bin(wo, kSampleThetaO))].empty()) return 1.0;
  return kCosineFraction;
}

void MerlBrdf::build_sampler() {
  auto tables = std::make_shared<std::vector<Distribution2D>>();
  tables->reserve(kSampleThetaO);
  for (int b = 0; b < kSampleThetaO; ++b) {
    const double to = (b + 0.5) / kSampleThetaO * (kPiD / 2);
    const Vec3 wo{float(std::sin(to)), 0, float(std::cos(to))};
    std::vector<float> w(size_t(kSampleTheta) * kSamplePhi);
    for (int y = 0; y < kSampleTheta; ++y) {
      const double th = 0.5 * (ring_edge(y, kSampleTheta) + ring_edge(y + 1, kSampleTheta));
      const double omega = ring_cell_solid_angle(y, kSampleTheta, kSamplePhi);
      for (int x = 0; x < kSamplePhi; ++x) {
        const double ph = (x + 0.5) / kSamplePhi * 2 * kPiD;
        const Vec3 h{float(std::sin(th) * std::cos(ph)), float(std::sin(th) * std::sin(ph)), float(std::cos(th))};
        const float oh = dot(wo, h);
        const Vec3 wi = reflect_about(wo, h);
        float target = 0;
        if (oh > 0 && wi.z > 0) {
          const Rgb f = eval(wo, wi);
          const float lum = std::max(0.0f, luminance(f));
          target = float(double(lum) * wi.z * 4 * oh * omega);
        }
        w[size_t(y) * kSamplePhi + size_t(x)] = target;
      }
    }
    tables->emplace_back(w, kSamplePhi, kSampleTheta);
  }
  sampler_ = tables;
}

BrdfSample MerlBrdf::sample(Vec3 wo, Vec2 u, float u_lobe) const {
  if (!(wo.z > 0)) return {};
  const Distribution2D& d = (*sampler_)[size_t(theta_o_bin(wo, kSampleThetaO))];
  Vec3 wi;
  if (sampling_ == MerlSampling::cosine || u_lobe < kCosineFraction || d.empty()) {
    wi = square_to_cosine_hemisphere(u);
  } else {
    const Vec2 uv = d.sample(u, nullptr);
    // The cell, and the position within it (uniform in the cell's (u, v), used as uniform in
    // solid angle: cos θ linear between the ring's edges).
    const float fx = uv.x * kSamplePhi, fy = uv.y * kSampleTheta;
    const int x = std::min(int(fx), kSamplePhi - 1), y = std::min(int(fy), kSampleTheta - 1);
    const Vec3 hl = cell_half_vector(y, x, double(fy - float(y)), double(fx - float(x)));
    const float c = std::cos(std::atan2(wo.y, wo.x)), sn = std::sin(std::atan2(wo.y, wo.x));
    const Vec3 h{c * hl.x - sn * hl.y, sn * hl.x + c * hl.y, hl.z};
    if (!(dot(wo, h) > 0)) return {};  // a cell of the bin's centre that this wo cannot use
    wi = reflect_about(wo, h);
  }
  BrdfSample s;
  if (!(wi.z > 0)) return s;  // reflected below the horizon: a failed sample
  s.wi = normalize(wi);
  s.pdf = pdf(wo, s.wi);
  if (!(s.pdf > 0)) return {};
  s.f = eval(wo, s.wi);
  s.weight = s.f * (s.wi.z / s.pdf);
  s.lobe = Lobe::diffuse;
  return s;
}

float MerlBrdf::pdf(Vec3 wo, Vec3 wi) const {
  if (!(wo.z > 0) || !(wi.z > 0)) return 0;
  const Distribution2D& d = (*sampler_)[size_t(theta_o_bin(wo, kSampleThetaO))];
  const float cosine = wi.z * kInvPi;
  if (d.empty() || sampling_ == MerlSampling::cosine) return cosine;
  // θh from the unnormalised sum wo + wi in double and atan2 of its parts (sampling_cell): acos(h.z)
  // cannot resolve the innermost rings (3.8e-4 rad wide) in float.
  int y = 0, x = 0;
  if (!sampling_cell(wo, wi, &y, &x)) return kCosineFraction * cosine;
  const double sx = double(wo.x) + wi.x, sy = double(wo.y) + wi.y, sz = double(wo.z) + wi.z;
  const double oh = (double(wo.x) * sx + double(wo.y) * sy + double(wo.z) * sz) / std::sqrt(sx * sx + sy * sy + sz * sz);
  const double p_cell = d.density({(float(x) + 0.5f) / float(kSamplePhi), (float(y) + 0.5f) / float(kSampleTheta)}) / (double(kSamplePhi) * kSampleTheta);
  const double pdf_h = p_cell / ring_cell_solid_angle(y, kSampleTheta, kSamplePhi);
  return kCosineFraction * cosine + (1 - kCosineFraction) * float(pdf_h / (4 * oh));
}

}  // namespace facet
