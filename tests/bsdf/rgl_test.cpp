// tests/bsdf/rgl_test.cpp — RGL measured BRDFs (bsdf/rgl.h): the piecewise-bilinear warp's
// inverse and Jacobian, the tensor reader on the shared files and on broken ones (each one line
// naming the field), sample/pdf/eval consistency, χ² of the sampler at three views, the albedo
// (reported), and the sampler's variance against cosine sampling. The shared files' tests skip
// where ../shared/data is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <tuple>
#include <algorithm>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "facet/analysis/checks.h"
#include "facet/analysis/chi2.h"
#include "facet/analysis/measured_checks.h"
#include "facet/bsdf/bsdf.h"
#include "facet/bsdf/rgl.h"
#include "facet/error.h"
#include "facet/file.h"
#include "facet/math/spectrum.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace facet {
namespace {

const std::string kRgl = std::string(FACET_SOURCE_DIR) + "/../shared/data/rgl";
#define REQUIRE_RGL() \
  if (!std::filesystem::exists(kRgl)) GTEST_SKIP() << kRgl << " is absent"

// A random grid with two parameters (3 and 2 nodes) for the warp's own tests.
PiecewiseBilinear2D random_warp(Pcg32& rng, int nx, int ny) {
  std::vector<float> data(size_t(3 * 2 * nx * ny));
  for (float& v : data) v = 0.05f + rng.next_float() * rng.next_float() * 4;
  return PiecewiseBilinear2D(data, nx, ny, {{0.0f, 0.4f, 1.0f}, {-1.0f, 2.0f}}, true);
}

TEST(PiecewiseBilinear2D, InvertUndoesSampleAndTheDensityIsNormalised) {
  Pcg32 rng(34, 1);
  const PiecewiseBilinear2D w = random_warp(rng, 9, 7);
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    const float params[2] = {rng.next_float(), 3 * rng.next_float() - 1};
    const Vec2 u{rng.next_float(), rng.next_float()};
    const auto s = w.sample(u, params);
    ASSERT_GT(s.pdf, 0);
    EXPECT_NEAR(s.pdf, w.eval(s.p, params), 1e-5 * s.pdf);
    const auto back = w.invert(s.p, params);
    worst = std::max({worst, double(std::abs(back.p.x - u.x)), double(std::abs(back.p.y - u.y))});
  }
  EXPECT_LT(worst, 2e-4) << "forward then inverse";
  // ∫ density = 1 at a parameter between nodes (midpoint rule, 400²: error ~1e-5).
  const float params[2] = {0.7f, 0.3f};
  double integral = 0;
  constexpr int kN = 400;
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) integral += w.eval({(float(i) + 0.5f) / kN, (float(j) + 0.5f) / kN}, params);
  EXPECT_NEAR(integral / (kN * kN), 1.0, 1e-4);
}

TEST(PiecewiseBilinear2D, ItsJacobianIsTheDensity) {
  // |det ∂invert/∂p| = pdf(p): central differences at random points, away from cell edges.
  Pcg32 rng(34, 2);
  const PiecewiseBilinear2D w = random_warp(rng, 6, 5);
  const float params[2] = {0.25f, 0.5f};
  for (int k = 0; k < 200; ++k) {
    const Vec2 p{0.05f + 0.9f * rng.next_float(), 0.05f + 0.9f * rng.next_float()};
    const float h = 1e-3f;
    const auto at = [&](float dx, float dy) { return w.invert({p.x + dx, p.y + dy}, params).p; };
    const Vec2 px = at(h, 0) - at(-h, 0), py = at(0, h) - at(0, -h);
    const Vec2 ax{px.x / (2 * h), px.y / (2 * h)}, ay{py.x / (2 * h), py.y / (2 * h)};
    const double det = double(ax.x) * ay.y - double(ax.y) * ay.x;
    EXPECT_NEAR(det, w.eval(p, params), 2e-2 * w.eval(p, params)) << p.x << "," << p.y;
  }
}

TEST(RglBrdf, ReadsTheSharedFiles) {
  REQUIRE_RGL();
  const RglBrdf paper = RglBrdf::load(kRgl + "/paper_white_rgb.bsdf");
  EXPECT_EQ(paper.description(), "White A4 paper (160 gsm)");
  EXPECT_TRUE(paper.isotropic());
  EXPECT_EQ(paper.theta_nodes().size(), 8u);
  const RglBrdf gold = RglBrdf::load(kRgl + "/vch_golden_yellow_rgb.bsdf");
  EXPECT_NE(gold.description().find("Golden Yellow"), std::string::npos);
  // Paper is near-diffuse (f ≈ 0.28 at normal view), the paint glossy (its mirror peak ≫ its body).
  const Vec3 n{0, 0, 1};
  EXPECT_NEAR(paper.eval(n, n).g, 0.28, 0.02);
  const Vec3 wo{std::sin(1.0f), 0, std::cos(1.0f)}, mirror{-wo.x, 0, wo.z}, off{0, std::sin(1.0f), std::cos(1.0f)};
  EXPECT_GT(gold.eval(wo, mirror).g, 50 * gold.eval(wo, off).g);
  EXPECT_LT(paper.eval(wo, mirror).g, 3 * paper.eval(wo, off).g);
}

// A copy of a shared file with one thing broken: each is one line naming the file and the field.
std::string broken(const std::string& bytes, const std::function<void(std::string&)>& edit) {
  std::string b = bytes;
  edit(b);
  return b;
}

size_t field_entry(const std::string& b, const std::string& name) {  // where a field's name is in the table
  const size_t at = b.find(name);
  EXPECT_NE(at, std::string::npos) << name;
  return at;
}

TEST(RglBrdf, BrokenFilesAreOneLineNamingTheField) {
  REQUIRE_RGL();
  const std::string path = kRgl + "/paper_white_rgb.bsdf";
  const std::string good = read_input_file(path, "test", size_t(1) << 30);
  const auto error = [&](const std::string& bytes) {
    try {
      RglBrdf::parse(bytes, "x.bsdf");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const auto offset_of = [&](const std::string& b, const std::string& name) {  // the field's data offset bytes
    return field_entry(b, name) + name.size() + 3;
  };
  struct Case {
    const char* what;
    std::function<void(std::string&)> edit;
  };
  const Case cases[] = {
      {"not an RGL tensor file", [](std::string& b) { b[0] = 'T'; }},
      {"version 2.0", [](std::string& b) { b[12] = 2; }},
      {"the file ends inside the field table", [](std::string& b) { b.resize(30); }},
      {"field 'vndf': its", [](std::string& b) { b.resize(300000); }},
      {"field 'ndf' is missing", [&](std::string& b) { b[field_entry(b, "ndf")] = 'm'; }},
      {"field 'theta_i': value 3 is not finite",
       [&](std::string& b) {
         uint64_t off;
         std::memcpy(&off, &b[offset_of(b, "theta_i")], 8);
         const float nan = std::nanf("");
         std::memcpy(&b[size_t(off) + 12], &nan, 4);
       }},
      {"field 'theta_i': nodes not increasing",
       [&](std::string& b) {
         uint64_t off;
         std::memcpy(&off, &b[offset_of(b, "theta_i")], 8);
         const float v = 0.1f;
         std::memcpy(&b[size_t(off) + 8], &v, 4);
       }},
      {"field 'sigma': its", [&](std::string& b) { const uint64_t off = uint64_t(1) << 40; std::memcpy(&b[offset_of(b, "sigma")], &off, 8); }},
      {"field 'jacobian' is 0", [&](std::string& b) {
         uint64_t off;
         std::memcpy(&off, &b[offset_of(b, "jacobian")], 8);
         b[size_t(off)] = 0;
       }},
      {"field 'rgb': dimension 2 is", [&](std::string& b) {
         const size_t at = offset_of(b, "rgb") + 8 + 16;  // its third dimension (3 channels)
         const uint64_t two = 2;
         std::memcpy(&b[at], &two, 8);
       }},
  };
  for (const Case& c : cases) {
    const std::string e = error(broken(good, c.edit));
    EXPECT_NE(e.find(c.what), std::string::npos) << "expected '" << c.what << "', got: " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    EXPECT_EQ(e.rfind("x.bsdf: ", 0), 0u) << e;
  }
  EXPECT_EQ(error(good), "accepted");
}

std::vector<RglBrdf> shared_files() {
  return {RglBrdf::load(kRgl + "/paper_white_rgb.bsdf"), RglBrdf::load(kRgl + "/vch_golden_yellow_rgb.bsdf")};
}

TEST(RglBrdf, SampleAgreesWithEvalAndPdf) {
  REQUIRE_RGL();
  for (const RglBrdf& b : shared_files()) {
    SCOPED_TRACE(b.path());
    Pcg32 rng(34, 3);
    int valid = 0, off = 0;
    for (int k = 0; k < 4000; ++k) {
      const Vec3 wo = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
      const BrdfSample s = b.sample(wo, {rng.next_float(), rng.next_float()}, rng.next_float());
      if (!s.valid()) continue;
      ++valid;
      const float pdf = b.pdf(wo, s.wi);
      const Rgb f = b.eval(wo, s.wi);
      // wi → wm loses wm's azimuth near the pole (θm → 0), where a rounding moves u(wm)'s φ:
      // a few in a thousand differ by up to 1 %; every other agrees to 2e-3.
      bool near = std::abs(pdf - s.pdf) <= 2e-3f * s.pdf;
      for (int c = 0; c < 3; ++c) near = near && std::abs(f[c] - s.f[c]) <= 2e-3f * s.f[c] + 1e-6f;
      off += !near;
      // Away from wm's pole every sample agrees to 1e-2; at it (sin θm < 0.05) u(wm)'s azimuth is
      // rounding, and the tables' values at different azimuths of the pole's cells differ.
      const Vec3 wm = normalize(wo + s.wi);
      if (wm.x * wm.x + wm.y * wm.y > 0.05f * 0.05f) {
        EXPECT_NEAR(pdf, s.pdf, 1e-2f * s.pdf);
      }
      const EvalPdf ep = b.eval_pdf(wo, s.wi);
      EXPECT_EQ(ep.pdf, pdf);
      EXPECT_EQ(ep.f.g, f.g);
    }
    EXPECT_GT(valid, 3800);
    EXPECT_LE(off, valid / 200);
  }
}

TEST(RglBrdf, SamplerPassesChi2AtThreeViews) {
  REQUIRE_RGL();
  // 2 files × 3 views, Šidák-corrected at α = 1 %; cells uniform in wi's solid angle. (In the half
  // vector the density has the parameterisation's kinks at every node of u(wm), which the
  // quadrature of 24 × 48 cells misses by up to 45 % of the integral: cells in wi pass at 4 M
  // samples, p 0.64 and 0.67 for the paper at cos θo 0.6.)
  Chi2Config cfg;
  cfg.num_tests = 6;
  for (const RglBrdf& b : shared_files())
    for (float c : {0.95f, 0.6f, 0.2f}) {
      const Vec3 wo{std::sqrt(1 - c * c), 0, c};
      const Chi2Result r = chi2_rgl(b, wo, 400000, 7, cfg);
      EXPECT_TRUE(r.passed) << b.path() << " cosθo " << c << ": " << r.message;
      // The claimed density integrates to what was not refused (wi below the horizon).
      EXPECT_NEAR(r.pdf_integral + r.failed_fraction, 1.0, 2e-3) << b.path() << " cosθo " << c;
    }
}

TEST(RglBrdf, ImportanceSamplingBeatsCosineSampling) {
  REQUIRE_RGL();
  // The albedo's variance per sample at θo = 45° with the file's sampler and with cosine sampling;
  // the paper's sampler must win by far on the glossy paint and hold its own on the paper.
  const Vec3 wo{std::sqrt(0.5f), 0, std::sqrt(0.5f)};
  const auto files = shared_files();
  double ratio[2] = {0, 0};
  for (size_t k = 0; k < files.size(); ++k) {
    const RglBrdf& b = files[k];
    Pcg32 rng(34, 4);
    double s1 = 0, s2 = 0, c1 = 0, c2 = 0;
    constexpr int kN = 200000;
    for (int i = 0; i < kN; ++i) {
      const BrdfSample s = b.sample(wo, {rng.next_float(), rng.next_float()}, 0);
      const double w = s.valid() ? s.weight.g : 0;
      s1 += w, s2 += w * w;
      const Vec3 wi = square_to_cosine_hemisphere({rng.next_float(), rng.next_float()});
      const double v = wi.z > 0 ? b.eval(wo, wi).g * kPi : 0;
      c1 += v, c2 += v * v;
    }
    const double mean = s1 / kN, var = s2 / kN - mean * mean, cmean = c1 / kN, cvar = c2 / kN - cmean * cmean;
    ratio[k] = cvar / var;
    // Both estimate the same albedo: within 5 standard errors of their difference.
    EXPECT_NEAR(mean, cmean, 5 * std::sqrt(var / kN + cvar / kN)) << b.path();
    std::printf("%s: albedo at 45 deg %.4f (importance) %.4f (cosine); variance ratio cosine/importance %.1f\n",
                b.description().c_str(), mean, cmean, ratio[k]);
  }
  EXPECT_GT(ratio[1], 10.0) << "the golden paint's sampler";
  EXPECT_GT(ratio[0], 0.5) << "the paper's sampler";
}

// ---- a synthetic file: what the paper's acquisition would tabulate for a known BRDF -----------
//
// An anisotropic GGX (αx 0.15, αy 0.45, height-correlated Smith, Schlick F) written as an RGL
// tensor file: D and σ = ∫ D ⟨wo·wm⟩ dωm over u, the VNDF at every view node, and R(s) =
// f · 4 σ cos θi / D = F (1 + Λo) / (1 + Λo + Λi) at the nodes of s, each s mapped to u(wm) by the
// VNDF warp. The file's φi nodes span [0, π] (the model is symmetric under a half turn: reduction
// 2), so views at other azimuths are read by folding. With `spectral`, R is written as spectra (a
// grey R at 20 wavelengths, or R's green times a ramp rising with λ) and `rgb` is left out.

struct AnisoGgx {
  double ax = 0.15, ay = 0.45;
  Rgb f0{0.95f, 0.64f, 0.22f};
  double lambda(Vec3 w) const { return 0.5 * (-1 + std::sqrt(1 + (double(w.x) * w.x * ax * ax + double(w.y) * w.y * ay * ay) / (double(w.z) * w.z))); }
  double D(Vec3 m) const {
    const double t = m.x * m.x / (ax * ax) + m.y * m.y / (ay * ay) + double(m.z) * m.z;
    return 1 / (kPi * ax * ay * t * t);
  }
  double sigma(Vec3 w) const { return 0.5 * (w.z + std::sqrt(double(w.z) * w.z + double(w.x) * w.x * ax * ax + double(w.y) * w.y * ay * ay)); }
  Rgb fresnel(double c) const { return f0 + (Rgb(1.0f) - f0) * float(std::pow(1 - c, 5)); }
  Rgb R(Vec3 wo, Vec3 wi) const {
    if (wi.z <= 0) return {};
    const Vec3 wm = normalize(wo + wi);
    return fresnel(dot(wo, wm)) * float((1 + lambda(wo)) / (1 + lambda(wo) + lambda(wi)));
  }
  Rgb f(Vec3 wo, Vec3 wi) const {
    const Vec3 wm = normalize(wo + wi);
    return fresnel(dot(wo, wm)) * float(D(wm) / ((1 + lambda(wo) + lambda(wi)) * 4 * wo.z * wi.z));
  }
};

enum class Spectra { none, grey, ramp };

std::string tensor_file(const std::vector<std::tuple<std::string, uint8_t, std::vector<uint64_t>, std::string>>& fields) {
  std::string header("tensor_file\0", 12);
  header += char(1), header += char(0);
  const uint32_t count = uint32_t(fields.size());
  header.append(reinterpret_cast<const char*>(&count), 4);
  size_t table = 0;
  for (const auto& [name, dtype, shape, bytes] : fields) table += 2 + name.size() + 11 + 8 * shape.size();
  std::string t, data;
  for (const auto& [name, dtype, shape, bytes] : fields) {
    const uint16_t len = uint16_t(name.size()), ndim = uint16_t(shape.size());
    const uint64_t offset = header.size() + table + data.size();
    t.append(reinterpret_cast<const char*>(&len), 2), t += name;
    t.append(reinterpret_cast<const char*>(&ndim), 2), t += char(dtype), t.append(reinterpret_cast<const char*>(&offset), 8);
    for (uint64_t d : shape) t.append(reinterpret_cast<const char*>(&d), 8);
    data += bytes;
  }
  return header + t + data;
}

std::string f32(const std::vector<float>& v) { return std::string(reinterpret_cast<const char*>(v.data()), v.size() * 4); }

Vec3 from_u(float x, float y) {
  const float theta = x * x * kPi / 2, phi = kTwoPi * y - kPi;
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}
Vec3 direction(float theta, float phi) { return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)}; }

std::string synthetic_file(const AnisoGgx& m, Spectra spectra = Spectra::none, std::vector<float> wavelengths = {}) {
  constexpr int kU = 64, kS = 32, kTheta = 9, kPhi = 9;
  std::vector<float> theta_i(kTheta), phi_i(kPhi);
  for (int k = 0; k < kTheta; ++k) theta_i[size_t(k)] = 1.45f * float(k) / (kTheta - 1);
  for (int k = 0; k < kPhi; ++k) phi_i[size_t(k)] = kPi * float(k) / (kPhi - 1);
  std::vector<float> ndf, sigma, vndf;
  for (int y = 0; y < kU; ++y)
    for (int x = 0; x < kU; ++x) {
      const Vec3 w = from_u(float(x) / (kU - 1), float(y) / (kU - 1));
      ndf.push_back(float(m.D(w))), sigma.push_back(float(m.sigma(w)));
    }
  for (float phi : phi_i)
    for (float theta : theta_i) {
      const Vec3 wo = direction(theta, phi);
      for (int y = 0; y < kU; ++y)
        for (int x = 0; x < kU; ++x) {
          const float ux = float(x) / (kU - 1);
          const Vec3 wm = from_u(ux, float(y) / (kU - 1));
          const float sin_m = std::sin(ux * ux * kPi / 2);
          vndf.push_back(float(m.D(wm) * std::max(0.0f, dot(wo, wm)) * 2 * kPi * kPi * ux * sin_m));
        }
    }
  const PiecewiseBilinear2D warp(vndf, kU, kU, {phi_i, theta_i}, true);
  const size_t nl = wavelengths.size();
  std::vector<float> luminance_grid, rgb, spec;
  for (float phi : phi_i)
    for (float theta : theta_i) {
      const Vec3 wo = direction(theta, phi);
      std::vector<Rgb> r;
      for (int y = 0; y < kS; ++y)
        for (int x = 0; x < kS; ++x) {
          const float params[2] = {phi, theta};
          const Vec2 u = warp.sample({float(x) / (kS - 1), float(y) / (kS - 1)}, params).p;
          const Vec3 wm = from_u(u.x, u.y);
          r.push_back(m.R(wo, wm * (2 * dot(wo, wm)) - wo));
          luminance_grid.push_back(spectra == Spectra::none ? luminance(r.back()) : r.back().g);
        }
      for (int c = 0; c < 3; ++c)
        for (const Rgb& v : r) rgb.push_back(spectra == Spectra::grey ? v.g : v[c]);
      for (size_t k = 0; k < nl; ++k)
        for (const Rgb& v : r) spec.push_back(v.g * (spectra == Spectra::grey ? 1.0f : (wavelengths[k] - wavelengths[0]) / (wavelengths[nl - 1] - wavelengths[0])));
    }
  std::vector<std::tuple<std::string, uint8_t, std::vector<uint64_t>, std::string>> fields = {
      {"description", 1, {9}, "synthetic"},
      {"theta_i", 10, {kTheta}, f32(theta_i)},
      {"phi_i", 10, {kPhi}, f32(phi_i)},
      {"ndf", 10, {kU, kU}, f32(ndf)},
      {"sigma", 10, {kU, kU}, f32(sigma)},
      {"vndf", 10, {kPhi, kTheta, kU, kU}, f32(vndf)},
      {"luminance", 10, {kPhi, kTheta, kS, kS}, f32(luminance_grid)},
      {"jacobian", 1, {1}, std::string(1, '\1')},
  };
  if (spectra == Spectra::none || wavelengths.empty()) {
    fields.push_back({"rgb", 10, {kPhi, kTheta, 3, kS, kS}, f32(rgb)});
  } else {
    fields.push_back({"wavelengths", 10, {nl}, f32(wavelengths)});
    fields.push_back({"spectra", 10, {kPhi, kTheta, nl, kS, kS}, f32(spec)});
  }
  return tensor_file(fields);
}

TEST(RglBrdf, AnAnisotropicFileIsTheBrdfItTabulates) {
  // f from the synthetic file against the model, views at every azimuth (folded into the file's
  // [0, π]) and between the nodes: the tables' interpolation error only.
  const AnisoGgx m;
  const RglBrdf b = RglBrdf::parse(synthetic_file(m), "aniso.bsdf");
  EXPECT_FALSE(b.isotropic());
  Pcg32 rng(34, 5);
  std::vector<double> err;
  double worst_fold = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec3 wo = direction(1.2f * std::sqrt(rng.next_float()), kTwoPi * rng.next_float() - kPi);
    const Vec3 wi = square_to_cosine_hemisphere({rng.next_float(), rng.next_float()});
    if (wi.z < 0.15f) continue;
    const float want = m.f(wo, wi).g, got = b.eval(wo, wi).g;
    if (want < 0.05f) continue;  // relative error where f is not ≈ 0
    err.push_back(std::abs(got - want) / want);
    // A half turn of both directions is the same configuration.
    const Vec3 wo2{-wo.x, -wo.y, wo.z}, wi2{-wi.x, -wi.y, wi.z};
    worst_fold = std::max(worst_fold, double(std::abs(b.eval(wo2, wi2).g - got) / got));
  }
  std::sort(err.begin(), err.end());
  const double median = err[err.size() / 2], p90 = err[err.size() * 9 / 10];
  std::printf("anisotropic GGX from its RGL tables: %zu pairs, relative error median %.4f, 90th pct %.4f; half-turn %.2g\n", err.size(), median, p90, worst_fold);
  EXPECT_GT(err.size(), 1000u);
  EXPECT_LT(median, 0.02);
  EXPECT_LT(p90, 0.08);
  EXPECT_LT(worst_fold, 1e-3);
}

TEST(RglBrdf, AnAnisotropicFilesSamplerIsItsPdf) {
  // χ² at two views between φi nodes, one outside the file's range (folded), and the samples'
  // f and pdf against eval and pdf.
  const RglBrdf b = RglBrdf::parse(synthetic_file(AnisoGgx{}), "aniso.bsdf");
  Chi2Config cfg;
  cfg.num_tests = 2;
  for (const Vec3 wo : {direction(0.7f, 2.2f), direction(1.1f, -1.0f)}) {
    const Chi2Result r = chi2_rgl(b, wo, 300000, 8, cfg);
    EXPECT_TRUE(r.passed) << "wo " << wo.x << "," << wo.y << "," << wo.z << ": " << r.message;
    EXPECT_NEAR(r.pdf_integral + r.failed_fraction, 1.0, 3e-3);
    Pcg32 rng(34, 6);
    for (int k = 0; k < 500; ++k) {
      const BrdfSample s = b.sample(wo, {rng.next_float(), rng.next_float()}, 0);
      if (!s.valid()) continue;
      const Vec3 wm = normalize(wo + s.wi);
      if (wm.x * wm.x + wm.y * wm.y < 0.05f * 0.05f) continue;  // wm's pole: see SampleAgreesWithEvalAndPdf
      EXPECT_NEAR(b.pdf(wo, s.wi), s.pdf, 1e-2f * s.pdf);
      EXPECT_NEAR(b.eval(wo, s.wi).g, s.f.g, 1e-2f * s.f.g + 1e-6f);
    }
  }
}

TEST(RglBrdf, ASpectralFileIsItsSpectraSeenUnderD65) {
  // A grey spectrum at 20 wavelengths reads as the RGB file holding that grey; a spectrum rising
  // with λ as red > green > blue (its wavelengths in order); broken wavelengths one line each.
  const AnisoGgx m;
  std::vector<float> nm;
  for (int k = 0; k < 20; ++k) nm.push_back(400 + 15.0f * float(k));
  const RglBrdf grey = RglBrdf::parse(synthetic_file(m, Spectra::grey, nm), "spec.bsdf");
  const RglBrdf rgb = RglBrdf::parse(synthetic_file(m, Spectra::grey), "rgb.bsdf");
  const RglBrdf ramp = RglBrdf::parse(synthetic_file(m, Spectra::ramp, nm), "ramp.bsdf");
  EXPECT_TRUE(grey.spectral());
  EXPECT_FALSE(rgb.spectral());
  Rgb ramp_colour;
  const std::vector<Rgb> weights = reflectance_rgb_weights(nm);
  for (size_t k = 0; k < nm.size(); ++k) ramp_colour += weights[k] * (float(k) / float(nm.size() - 1));
  Pcg32 rng(34, 7);
  for (int k = 0; k < 300; ++k) {
    const Vec3 wo = direction(1.2f * rng.next_float(), kTwoPi * rng.next_float() - kPi);
    const Vec3 wi = square_to_cosine_hemisphere({rng.next_float(), rng.next_float()});
    const Rgb a = grey.eval(wo, wi), e = rgb.eval(wo, wi);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], e[c], 1e-5f * e[c] + 1e-7f);
    // The ramp's colour is its spectrum's (math/spectrum.h, checked there): red > green > blue.
    const Rgb r = ramp.eval(wo, wi);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r[c], e.g * ramp_colour[c], 1e-5f * e.g + 1e-7f);
  }
  EXPECT_GT(ramp_colour.r, ramp_colour.g);
  EXPECT_GT(ramp_colour.g, ramp_colour.b);
  const auto error = [&](std::string bytes) {
    try {
      RglBrdf::parse(bytes, "x.bsdf");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::vector<float> reversed(nm.rbegin(), nm.rend()), metres(nm.size());
  for (size_t k = 0; k < nm.size(); ++k) metres[k] = float(double(nm[k]) * 1e-9);
  EXPECT_EQ(error(synthetic_file(m, Spectra::grey, reversed)), "x.bsdf: field 'wavelengths': wavelengths not increasing");
  const std::string in_metres = error(synthetic_file(m, Spectra::grey, metres));
  EXPECT_EQ(in_metres.rfind("x.bsdf: field 'wavelengths': value 0 is 4e-07 ", 0), 0u) << in_metres;
  EXPECT_NE(in_metres.find("e-07 (nanometres, 100 to 5000 expected)"), std::string::npos) << in_metres;
  std::string bytes = synthetic_file(m, Spectra::grey, nm);
  const size_t at = bytes.find("wavelengths") + 11 + 11;  // its one dimension
  const uint64_t nineteen = 19;
  std::memcpy(&bytes[at], &nineteen, 8);
  EXPECT_EQ(error(bytes), "x.bsdf: field 'spectra': dimension 2 is 20 (19 expected from its channels)");
}

TEST(RglBrdf, IsAKindOfAnyBrdf) {
  REQUIRE_RGL();
  const RglBrdf b = RglBrdf::load(kRgl + "/paper_white_rgb.bsdf");
  const AnyBrdf any(&b);
  EXPECT_EQ(any.rgl(), &b);
  const Vec3 wo{0.6f, 0, 0.8f}, wi{-0.3f, 0.1f, 0.948683f};
  EXPECT_EQ(any.eval(wo, wi).g, b.eval(wo, wi).g);
  EXPECT_EQ(any.pdf(wo, wi), b.pdf(wo, wi));
  EXPECT_TRUE(is_rgl_path("a/B.BSDF"));
  EXPECT_FALSE(is_rgl_path("a/b.binary"));
}

}  // namespace
}  // namespace facet
