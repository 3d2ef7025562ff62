// facet/analysis/verify.cpp — see verify.h.
#include "facet/analysis/verify.h"

#include "facet/progress.h"

#include "facet/bsdf/rgl.h"

#include <functional>
#include <memory>
#include <optional>

#include "facet/analysis/measured_checks.h"
#include "facet/error.h"
#include "facet/gl/compute.h"
#include "facet/parallel.h"

#include <algorithm>
#include <stdexcept>
#include <type_traits>
#include <cstring>
#include <cmath>
#include <ostream>

#include <fmt/format.h>
#include <fmt/ostream.h>

namespace facet {

namespace {

// SplitMix64 (Steele et al. 2014): decorrelated seeds for each material and check.
uint64_t mix_seed(uint64_t seed, uint64_t index) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Vec3 direction_deg(float theta_deg, float phi_rad) {
  const float t = theta_deg * kPi / 180.0f;
  return {std::sin(t) * std::cos(phi_rad), std::sin(t) * std::sin(phi_rad), std::cos(t)};
}

std::string format_value(float v) { return fmt::format("{:g}", v); }

// The checks of one BRDF given as functions: `white_fn` is the one whose albedo is checked (the
// material with a white base colour, or a measured BRDF as it is).
using Chi2Runner = std::function<Chi2Result(Vec3 wo, int64_t samples, uint64_t seed, const Chi2Config& cc)>;

Vec3 direction_cos_phi(float c, float phi_deg) {
  const float s = std::sqrt(std::max(0.0f, 1.0f - c * c)), phi = phi_deg * kPi / 180.0f;
  return {s * std::cos(phi), s * std::sin(phi), c};
}

MaterialVerdict verify_functions(const NamedMaterial& nm, const BrdfFunctions& fn, const BrdfFunctions& white_fn,
                                 bool energy_conserving, const VerifyConfig& cfg, uint64_t seed, int chi2_tests,
                                 const Chi2Runner& chi2 = {}, bool check_coloured = true, bool loss_fails = true) {
  MaterialVerdict v;
  v.material = nm;
  v.pairs = check_pairs(fn, cfg.pairs, mix_seed(seed, 1));
  v.albedo_min = 1e30;
  v.albedo_max = -1;
  const double k = cfg.energy_sigmas;
  int index = 0;
  for (float phi : cfg.albedo_phi_deg)
    for (float c : cfg.albedo_cos) {
      const AlbedoEstimate e = directional_albedo(white_fn, direction_cos_phi(c, phi), cfg.samples, mix_seed(seed, 10 + index++), cfg.cancel);
      v.albedo_finite = v.albedo_finite && e.finite;
      for (int ch = 0; ch < 3; ++ch) {
        // The worst is the one furthest outside its bound, in standard errors.
        const double se = e.std_error[ch];
        if (e.mean[ch] - k * se > v.albedo_max - k * v.albedo_max_se) {
          v.albedo_max = e.mean[ch], v.albedo_max_se = se, v.albedo_max_cos = c, v.albedo_max_phi = phi;
        }
        if (e.mean[ch] + k * se < v.albedo_min + k * v.albedo_min_se) {
          v.albedo_min = e.mean[ch], v.albedo_min_se = se, v.albedo_min_cos = c, v.albedo_min_phi = phi;
        }
      }
    }
  v.energy_gain = v.albedo_max > 1.0 + cfg.energy_margin + k * v.albedo_max_se;
  v.energy_loss = v.albedo_min < cfg.energy_floor - k * v.albedo_min_se;
  // A bound crossed by k standard errors among the thousands of estimates of a sweep can be
  // chance (and a heavy-tailed estimate understates its own error): the direction is measured
  // again, independently, with ten times the samples, and that estimate decides.
  const auto confirm = [&](float c, float phi, bool maximum, double* value, double* se) {
    const AlbedoEstimate e = directional_albedo(white_fn, direction_cos_phi(c, phi), 10 * cfg.samples, mix_seed(seed, 90 + maximum), cfg.cancel);
    v.albedo_finite = v.albedo_finite && e.finite;
    *value = maximum ? -1e30 : 1e30;
    for (int ch = 0; ch < 3; ++ch)
      if (maximum ? e.mean[ch] - k * e.std_error[ch] > *value - k * *se : e.mean[ch] + k * e.std_error[ch] < *value + k * *se)
        *value = e.mean[ch], *se = e.std_error[ch];
  };
  if (v.energy_gain) {
    confirm(v.albedo_max_cos, v.albedo_max_phi, true, &v.albedo_max, &v.albedo_max_se);
    v.energy_gain = v.albedo_max > 1.0 + cfg.energy_margin + k * v.albedo_max_se;
  }
  if (v.energy_loss) {
    confirm(v.albedo_min_cos, v.albedo_min_phi, false, &v.albedo_min, &v.albedo_min_se);
    v.energy_loss = v.albedo_min < cfg.energy_floor - k * v.albedo_min_se;
  }
  // The material as it is: no channel may reflect more than it receives either.
  if (check_coloured) {
    v.coloured_max = -1;
    for (float c : cfg.coloured_cos) {
      const AlbedoEstimate e = directional_albedo(fn, direction_cos_phi(c, 45.0f), cfg.samples, mix_seed(seed, 60 + index++), cfg.cancel);
      v.albedo_finite = v.albedo_finite && e.finite;
      for (int ch = 0; ch < 3; ++ch)
        if (e.mean[ch] - k * e.std_error[ch] > v.coloured_max - k * v.coloured_max_se)
          v.coloured_max = e.mean[ch], v.coloured_max_se = e.std_error[ch];
    }
    if (v.coloured_max > 1.0 + cfg.energy_margin + k * v.coloured_max_se) v.energy_gain = true;
  }

  // Sampling: χ² and normalisation at a few view angles.
  Chi2Config cc;
  cc.significance = cfg.significance;
  cc.num_tests = chi2_tests;
  bool chi2_ok = true, norm_ok = true;
  for (size_t i = 0; i < cfg.chi2_theta_deg.size(); ++i) {
    throw_if_cancelled(cfg.cancel);
    const Vec3 wo = direction_deg(cfg.chi2_theta_deg[i], 0.7f);
    Chi2Result r = chi2 ? chi2(wo, cfg.samples, mix_seed(seed, 100 + i), cc) : chi2_brdf(fn, wo, cfg.samples, mix_seed(seed, 100 + i), cc);
    // A failed test of facet's own sampler is run again, independently, with 4x the samples, and
    // that decides: a sampler that disagrees with its pdf fails it by more, while a chance low p
    // — which a shortened run (--samples 10000 over hundreds of tests) meets at the Šidák
    // threshold now and then — does not recur. (The files' runners re-test in their own cells.)
    if (!r.passed && !chi2) {
      const double first = r.p_value;
      r = chi2_brdf(fn, wo, 4 * cfg.samples, mix_seed(seed, 200 + i), cc);
      r.message += fmt::format(" (re-test with 4x the samples; the first gave p = {:.3g})", first);
    }
    if (!r.passed) chi2_ok = false;
    if (r.p_value <= v.chi2_min_p || !r.passed) {
      v.chi2_min_p = r.p_value;
      v.chi2_message = r.message;
    }
    // The pdf's quadrature is good to ~1e-3 even for the sharpest lobes (tests/analysis);
    // the failed fraction is a binomial estimate with its own standard error.
    const double f = r.failed_fraction;
    const double n = double(cfg.samples);
    const double tol = 2e-3 + 4.0 * std::sqrt(std::max(f, 1.0 / n) / n);
    const double err = std::abs(r.pdf_integral + f - 1.0);
    if (err > tol) norm_ok = false;
    if (err / tol >= v.norm_error / std::max(v.norm_tolerance, 1e-300)) {
      v.norm_error = err;
      v.norm_tolerance = tol;
    }
  }

  // A layer that loses by design (KHR sheen's albedo scaling, bsdf/sheen.h) is held to no gain only.
  v.energy_loss = v.energy_loss && loss_fails;
  const bool energy_ok = v.albedo_finite && (!energy_conserving || (!v.energy_gain && !v.energy_loss));
  v.sampling_ok = chi2_ok && norm_ok;
  v.passed = v.pairs.negative == 0 && v.pairs.non_finite == 0 &&
             v.pairs.worst_reciprocity <= cfg.reciprocity_tolerance && energy_ok && chi2_ok && norm_ok;
  return v;
}

// The worse of two verdicts of one material (a transmissive one seen from outside and inside).
MaterialVerdict worse(MaterialVerdict a, const MaterialVerdict& b, double k) {
  if (b.pairs.worst_reciprocity > a.pairs.worst_reciprocity) a.pairs = b.pairs;
  a.pairs.negative = std::max(a.pairs.negative, b.pairs.negative);
  a.pairs.non_finite = std::max(a.pairs.non_finite, b.pairs.non_finite);
  if (b.albedo_max - k * b.albedo_max_se > a.albedo_max - k * a.albedo_max_se)
    a.albedo_max = b.albedo_max, a.albedo_max_se = b.albedo_max_se, a.albedo_max_cos = b.albedo_max_cos, a.albedo_max_phi = b.albedo_max_phi;
  if (b.albedo_min + k * b.albedo_min_se < a.albedo_min + k * a.albedo_min_se)
    a.albedo_min = b.albedo_min, a.albedo_min_se = b.albedo_min_se, a.albedo_min_cos = b.albedo_min_cos, a.albedo_min_phi = b.albedo_min_phi;
  if (b.coloured_max - k * b.coloured_max_se > a.coloured_max - k * a.coloured_max_se)
    a.coloured_max = b.coloured_max, a.coloured_max_se = b.coloured_max_se;
  a.albedo_finite = a.albedo_finite && b.albedo_finite;
  a.energy_gain = a.energy_gain || b.energy_gain;
  a.energy_loss = a.energy_loss || b.energy_loss;
  if (b.chi2_min_p < a.chi2_min_p) a.chi2_min_p = b.chi2_min_p, a.chi2_message = b.chi2_message;
  if (b.norm_error / std::max(b.norm_tolerance, 1e-300) > a.norm_error / std::max(a.norm_tolerance, 1e-300))
    a.norm_error = b.norm_error, a.norm_tolerance = b.norm_tolerance;
  a.passed = a.passed && b.passed;
  return a;
}

// A transmissive material: the generalised reciprocity over the sphere, the flux albedo of both
// views (outside and inside the object, each with +z towards the viewer), χ² over the sphere.
MaterialVerdict verify_transmissive(const NamedMaterial& nm, const VerifyConfig& cfg, uint64_t seed, int chi2_tests) {
  DisneyMaterial white = nm.material;
  white.base_color = Rgb(1.0f);
  const auto bsdf = std::make_shared<const TransmissiveBsdf>(nm.material, cfg.options);
  const auto white_bsdf = std::make_shared<const TransmissiveBsdf>(white, cfg.options);
  const auto fns = cfg.transmissive_functions ? cfg.transmissive_functions : [](const AnyBrdf& b) { return functions_of(b); };
  MaterialVerdict v;
  for (bool inside : {false, true}) {
    const AnyBrdf b(bsdf, inside), w(white_bsdf, inside);
    const MaterialVerdict one = verify_functions(nm, fns(b), fns(w), true, cfg, mix_seed(seed, inside), chi2_tests);
    v = inside ? worse(v, one, cfg.energy_sigmas) : one;
  }
  return v;
}

MaterialVerdict verify_one(const NamedMaterial& nm, const VerifyConfig& cfg, uint64_t seed, int chi2_tests) {
  if (is_transmissive(nm.material)) return verify_transmissive(nm, cfg, seed, chi2_tests);
  const DisneyBrdf brdf(nm.material, cfg.options);
  // Energy: the same material with a white base colour.
  DisneyMaterial white = nm.material;
  white.base_color = Rgb(1.0f);
  const DisneyBrdf white_brdf(white, cfg.options);
  const auto fns = cfg.functions ? cfg.functions : [](const DisneyBrdf& b) { return functions_of(b); };
  return verify_functions(nm, fns(brdf), fns(white_brdf), brdf.energy_conserving(), cfg, seed, chi2_tests, {}, true,
                          !brdf.khr_sheen().active());
}

}  // namespace

VerifyReport run_verify_measured(const MerlBrdf& measured, const std::string& name, const VerifyConfig& cfg) {
  VerifyReport report;
  report.config = cfg;
  report.config.random_materials = 0;
  report.measured = name;
  // Measured reflectance cannot exceed what arrives: an albedo above 1 marks a bad file.
  report.energy_conserving_model = true;
  report.chi2_tests = static_cast<int>(cfg.chi2_theta_deg.size());
  report.chi2_threshold = chi2_sidak_threshold(cfg.significance, report.chi2_tests);
  const AnyBrdf brdf(&measured);
  const BrdfFunctions fn = functions_of(brdf);
  // The tabulated sampler is χ²-tested in its own cells (analysis/measured_checks.h).
  const Chi2Runner chi2 = [&](Vec3 wo, int64_t n, uint64_t s, const Chi2Config& cc) { return chi2_measured(measured, wo, n, s, cc); };
  // A measured material is not white: its albedo is bounded above only.
  VerifyConfig c = cfg;
  c.energy_floor = -1;
  report.config.energy_floor = -1;
  report.rows.push_back(verify_functions({name, DisneyMaterial{}}, fn, fn, true, c, mix_seed(cfg.seed, 1000), report.chi2_tests, chi2, false));
  report.passed = report.rows[0].passed;
  report.gains = report.rows[0].energy_gain ? 1 : 0;
  return report;
}

namespace {

// A report of the files' table: BRDFs that claim nothing (`.brdf` files, RGL measurements), no
// sweep, no furnace, no floor on the albedo, the files' reciprocity tolerance.
VerifyReport files_report(const VerifyConfig& cfg) {
  VerifyReport report;
  report.config = cfg;
  report.config.random_materials = 0;
  report.config.furnace_samples = 0;
  report.config.energy_floor = -1;
  report.config.reciprocity_tolerance = cfg.file_reciprocity_tolerance;
  report.files = true;
  return report;
}

}  // namespace

VerifyReport run_verify_rgl(const RglBrdf& measured, const std::string& name, const VerifyConfig& cfg) {
  VerifyReport report = files_report(cfg);
  report.chi2_tests = static_cast<int>(cfg.chi2_theta_deg.size());
  report.chi2_threshold = chi2_sidak_threshold(cfg.significance, report.chi2_tests);
  const AnyBrdf brdf(&measured);
  const BrdfFunctions fn = functions_of(brdf);
  // χ² in cells uniform in wi's solid angle (chi2_rgl).
  const Chi2Runner chi2 = [&](Vec3 wo, int64_t n, uint64_t seed, const Chi2Config& cc) { return chi2_rgl(measured, wo, n, seed, cc); };
  MaterialVerdict v = verify_functions({name, DisneyMaterial{}}, fn, fn, false, report.config, mix_seed(cfg.seed, 4000), report.chi2_tests, chi2, false);
  v.passed = v.sampling_ok;
  report.passed = v.passed;
  report.gains = v.energy_gain ? 1 : 0;
  report.rows.push_back(std::move(v));
  return report;
}

bool holds_positivity(const MaterialVerdict& r) { return r.pairs.negative == 0 && r.pairs.non_finite == 0; }
bool holds_reciprocity(const MaterialVerdict& r, const VerifyConfig& c) {
  return r.pairs.non_finite == 0 && r.pairs.worst_reciprocity <= c.reciprocity_tolerance;
}
bool holds_energy(const MaterialVerdict& r) { return r.albedo_finite && !r.energy_gain; }

VerifyReport run_verify_files(const std::vector<const FileBrdf*>& files, const VerifyConfig& cfg, const std::vector<std::string>& required) {
  VerifyReport report = files_report(cfg);
  report.required = required;
  for (const std::string& r : required)
    if (r != "positivity" && r != "reciprocity" && r != "energy")
      throw InputError(fmt::format("--require: unknown criterion '{}' (positivity, reciprocity, energy)", printable(r, 40)));
  report.chi2_tests = static_cast<int>(cfg.chi2_theta_deg.size() * std::max<size_t>(files.size(), 1));
  report.chi2_threshold = chi2_sidak_threshold(cfg.significance, report.chi2_tests);
  report.rows.resize(files.size());
  // Files in parallel: their GL batches take turns on the one context (gl/compute.h), their
  // sampling and χ² run side by side. Seeded by index: the table does not depend on threads.
  parallel_indices(files.size(), cfg.threads, [&](size_t i) {
    const FileBrdf& file = *files[i];
    const AnyBrdf brdf(&file);
    const BrdfFunctions fn = functions_of(brdf);  // eval_batch: the GLSL; sample/pdf: the table
    const MerlBrdf& table = file.table();
    // A test that fails is run again, independently, with 4x the samples, and that decides: a
    // sampler that disagrees with its pdf fails it by more, while a chance low p (among the 3 per
    // file of a table of many files, at the Sidak-corrected threshold) does not recur.
    const Chi2Runner chi2 = [&](Vec3 wo, int64_t n, uint64_t seed, const Chi2Config& cc) {
      const Chi2Result first = chi2_measured(table, wo, n, seed, cc);
      if (first.passed) return first;
      Chi2Result again = chi2_measured(table, wo, 4 * n, mix_seed(seed, 77), cc);
      again.message += fmt::format(" (re-test with 4x the samples; the first gave p = {:.3g})", first.p_value);
      return again;
    };
    MaterialVerdict v = verify_functions({file.file().name, DisneyMaterial{}}, fn, fn, false, report.config,
                                         mix_seed(cfg.seed, 2000 + i), report.chi2_tests, chi2, false);
    // The file's own sampler, where it has one (isFunc): it must be unbiased, as facet's must.
    if (file.glsl().has_sampler()) v.own_sampler = check_file_sampler(file, 4 * cfg.samples, mix_seed(cfg.seed, 3000 + i));
    bool ok = v.sampling_ok && (!v.own_sampler || v.own_sampler->passed);
    for (const std::string& r : required)
      ok = ok && (r == "positivity" ? holds_positivity(v) : r == "reciprocity" ? holds_reciprocity(v, report.config) : holds_energy(v));
    v.passed = ok;
    report.rows[i] = std::move(v);
    if (cfg.progress) cfg.progress->fetch_add(1);
    throw_if_cancelled(cfg.cancel);
  });
  report.passed = std::all_of(report.rows.begin(), report.rows.end(), [](const MaterialVerdict& r) { return r.passed; });
  report.gains = static_cast<int>(std::count_if(report.rows.begin(), report.rows.end(), [](const MaterialVerdict& r) { return r.energy_gain; }));
  return report;
}

std::vector<NamedMaterial> verify_materials(int random_count, uint64_t seed, bool transmission) {
  std::vector<NamedMaterial> out;
  const char* names[] = {"baseColor", "metallic", "subsurface", "specular", "roughness",
                         "specularTint", "anisotropic", "sheen", "sheenTint", "clearcoat",
                         "clearcoatGloss"};
  for (int p = 0; p < 11; ++p) {
    for (float value : {0.0f, 0.5f, 1.0f}) {
      DisneyMaterial m;
      if (p == 0) {
        m.base_color = Rgb(value);
      } else {
        set_param(m, static_cast<MaterialParam>(p + 2), value);
      }
      out.push_back({fmt::format("{}={}", names[p], format_value(value)), m});
    }
  }
  // Corner cases: the extremes of anisotropy over the roughness range, and layers over them.
  for (float metallic : {1.0f, 0.0f})
    for (float r : {0.05f, 0.1f, 0.2f, 0.3f, 0.5f, 0.7f, 1.0f}) {
      DisneyMaterial m;
      m.metallic = metallic, m.anisotropic = 1, m.roughness = r;
      out.push_back({fmt::format("aniso=1,r={:g},m={:g}", r, metallic), m});
    }
  {
    DisneyMaterial m;
    for (MaterialParam p : all_params()) set_param(m, p, 1.0f);
    out.push_back({"every parameter=1", m});
    m.metallic = 0;
    out.push_back({"every parameter=1,m=0", m});
    DisneyMaterial coat;
    coat.roughness = 0.6f, coat.clearcoat = 1, coat.sheen = 1;
    out.push_back({"r=0.6,clearcoat=1,sheen=1", coat});
    DisneyMaterial coated_metal;
    coated_metal.metallic = 1, coated_metal.anisotropic = 0.8f, coated_metal.roughness = 0.42f, coated_metal.clearcoat = 1;
    coated_metal.clearcoat_gloss = 0;
    out.push_back({"aniso metal+clearcoat", coated_metal});
    DisneyMaterial smooth;
    smooth.roughness = 0, smooth.anisotropic = 1, smooth.subsurface = 1, smooth.sheen = 1;
    out.push_back({"r=0,aniso=1,ss=1,sheen=1", smooth});
    // KHR_materials_sheen's fibre layer (glTF materials), white, sharp to rough, over a dielectric,
    // an anisotropic metal and a coat: it loses what the fibres scatter twice, and must never gain.
    DisneyMaterial fibre;
    fibre.khr_sheen_color = Rgb(1.0f), fibre.khr_sheen_roughness = 0;
    out.push_back({"khrSheen r=0", fibre});
    fibre.khr_sheen_roughness = 0.4f, fibre.metallic = 1, fibre.anisotropic = 0.8f, fibre.roughness = 0.42f;
    out.push_back({"khrSheen r=.4,aniso metal", fibre});
    fibre = DisneyMaterial{};
    fibre.khr_sheen_color = Rgb(1.0f), fibre.khr_sheen_roughness = 1, fibre.clearcoat = 1, fibre.base_color = {0.8f, 0.3f, 0.2f};
    out.push_back({"khrSheen r=1,coat", fibre});
  }
  if (transmission) {
    for (bool thin : {false, true})
      for (float ior : {1.1f, 1.5f, 2.4f})
        for (float r : {0.4f, 0.7f, 1.0f}) {
          DisneyMaterial m;
          m.spec_trans = 1, m.roughness = r, m.ior = ior, m.thin = thin, m.base_color = Rgb(0.9f, 0.8f, 0.6f);
          out.push_back({fmt::format("{},r={:g},ior={:g}", thin ? "sheet" : "glass", r, ior), m});
        }
    DisneyMaterial half;
    half.spec_trans = 0.5f, half.metallic = 0.3f, half.roughness = 0.5f, half.clearcoat = 1, half.sheen = 1;
    out.push_back({"specTrans=.5,m=.3,coat,sheen", half});
    DisneyMaterial leaf;
    leaf.thin = true, leaf.spec_trans = 0.3f, leaf.diff_trans = 0.7f, leaf.roughness = 0.6f, leaf.base_color = {0.3f, 0.6f, 0.1f};
    out.push_back({"sheet,diffTrans=.7", leaf});
  }
  Pcg32 rng(seed, 0xa54ff53a5f1d36f1ULL);
  for (int i = 0; i < random_count; ++i) {
    DisneyMaterial m;
    for (MaterialParam p : all_params()) set_param(m, p, rng.next_float());
    if (transmission && i % 4 == 3) {
      m.spec_trans = rng.next_float(), m.diff_trans = rng.next_float();
      m.roughness = 0.4f + 0.6f * m.roughness;
      m.ior = 1.05f + 1.95f * rng.next_float();
      m.thin = rng.next_float() < 0.3f;
    }
    out.push_back({fmt::format("random#{}", i), m});
  }
  return out;
}

namespace {

// A material's share of verify_work: one view, or four for a transmissive one.
int64_t work_units(const NamedMaterial& m) { return is_transmissive(m.material) ? 4 : 1; }

}  // namespace

int64_t verify_work(const VerifyConfig& cfg) {
  int64_t work = 0;
  for (const NamedMaterial& m : verify_materials(cfg.random_materials, cfg.seed, cfg.options.model == Model::principled))
    if (!cfg.select || cfg.select(m.name, m.material)) work += work_units(m);
  if (cfg.furnace_samples > 0)
    for (const FurnaceRow& f : furnace_rows(cfg)) work += !cfg.select_furnace || cfg.select_furnace(f.name);
  return work;
}

void filter_rows_by_prefix(VerifyConfig& cfg, const std::vector<std::string>& prefixes) {
  const auto matches = [prefixes](const std::string& name) {
    return std::any_of(prefixes.begin(), prefixes.end(), [&](const std::string& p) { return name.rfind(p, 0) == 0; });
  };
  cfg.select = [matches](const std::string& name, const DisneyMaterial&) { return matches(name); };
  cfg.select_furnace = matches;
}

void select_rows_by_prefix(VerifyConfig& cfg, const std::vector<std::string>& prefixes) {
  filter_rows_by_prefix(cfg, prefixes);
  const auto matches = cfg.select_furnace;
  const auto materials = verify_materials(cfg.random_materials, cfg.seed, cfg.options.model == Model::principled);
  const bool any_row = std::any_of(materials.begin(), materials.end(), [&](const NamedMaterial& m) { return matches(m.name); });
  const auto furnace = cfg.furnace_samples > 0 ? furnace_rows(cfg) : std::vector<FurnaceRow>{};
  const bool any_furnace = std::any_of(furnace.begin(), furnace.end(), [&](const FurnaceRow& f) { return matches(f.name); });
  if (!any_row && !any_furnace)
    throw InputError(fmt::format("facet verify: --only {}: no row of the sweep starts with that (rows are named like "
                                 "'{}', '{}', '{}'; furnace rows like 'metal roughness 0.5', 'glass r 0 ior 1.5 outside')",
                                 fmt::join(prefixes, ","), materials.front().name, materials[14].name,
                                 materials.back().name));
}

namespace {

// A furnace row's albedo at each furnace_cos (seeds first, first + 1, …) and its verdict: every
// channel within [floor, 1 + margin] ± 3 s.e. for a model that conserves energy. The green
// channel is what the table shows (a white material's channels agree but for a film's colours).
void measure_furnace_row(FurnaceRow& row, const BrdfFunctions& fn, uint64_t first, const VerifyConfig& cfg, bool energy_conserving) {
  row.albedo.clear(), row.std_error.clear(), row.passed = true;
  for (size_t k = 0; k < cfg.furnace_cos.size(); ++k) {
    const AlbedoEstimate e = directional_albedo(fn, direction_cos_phi(cfg.furnace_cos[k], row.phi_deg), cfg.furnace_samples,
                                                mix_seed(cfg.seed, first + k));
    row.albedo.push_back(e.mean.g);
    row.std_error.push_back(e.std_error.g);
    for (int ch = 0; ch < 3; ++ch)
      if (energy_conserving && (e.mean[ch] < cfg.energy_floor - 3.0 * e.std_error[ch] ||
                                e.mean[ch] > 1.0 + cfg.energy_margin + 3.0 * e.std_error[ch]))
        row.passed = false;
  }
}

}  // namespace

void estimate_furnace_row(FurnaceRow& row, size_t index, const VerifyConfig& cfg, bool energy_conserving) {
  const DisneyBrdf brdf(row.material, cfg.options);
  std::shared_ptr<const TransmissiveBsdf> t;
  std::optional<AnyBrdf> any;
  BrdfFunctions fn;
  if (is_transmissive(row.material)) {
    t = std::make_shared<const TransmissiveBsdf>(row.material, cfg.options);
    any.emplace(t, row.inside);
    fn = cfg.transmissive_functions ? cfg.transmissive_functions(*any) : functions_of(*any);
  } else {
    fn = cfg.functions ? cfg.functions(brdf) : functions_of(brdf);
  }
  measure_furnace_row(row, fn, 50000 + 100 * index, cfg, energy_conserving);
}

VerifyReport run_verify(const VerifyConfig& cfg) { return run_verify_shard(cfg, 0, 1); }

namespace {

void finish_report(VerifyReport& report) {
  report.passed = std::all_of(report.rows.begin(), report.rows.end(), [](auto& r) { return r.passed; }) &&
                  std::all_of(report.furnace.begin(), report.furnace.end(), [](auto& r) { return r.passed; });
  report.gains = static_cast<int>(std::count_if(report.rows.begin(), report.rows.end(), [](auto& r) { return r.energy_gain; }));
  report.losses = static_cast<int>(std::count_if(report.rows.begin(), report.rows.end(), [](auto& r) { return r.energy_loss; }));
}

// The computed fields of a shard's rows, in a flat byte string (the materials and names are the
// same list on every process and are not sent).
struct Bytes {
  std::string s;
  size_t at = 0;
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    s.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put_text(const std::string& t) {
    put(uint64_t(t.size()));
    s += t;
  }
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (at + sizeof(T) > s.size()) throw std::runtime_error("verify: a shard's report is truncated");
    T v;
    std::memcpy(&v, s.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
  std::string get_text() {
    const uint64_t n = get<uint64_t>();
    if (n > s.size() - at) throw std::runtime_error("verify: a shard's report is truncated");
    std::string t = s.substr(at, size_t(n));
    at += size_t(n);
    return t;
  }
};

void put_verdict(Bytes& b, const MaterialVerdict& v) {
  b.put(v.pairs.pairs), b.put(v.pairs.negative), b.put(v.pairs.non_finite), b.put(v.pairs.worst_reciprocity);
  b.put(v.pairs.worst_wo), b.put(v.pairs.worst_wi), b.put(v.pairs.median_reciprocity);
  b.put(v.albedo_max), b.put(v.albedo_max_se), b.put(v.albedo_max_cos), b.put(v.albedo_max_phi);
  b.put(v.albedo_min), b.put(v.albedo_min_se), b.put(v.albedo_min_cos), b.put(v.albedo_min_phi);
  b.put(v.coloured_max), b.put(v.coloured_max_se), b.put(v.albedo_finite), b.put(v.energy_gain), b.put(v.energy_loss);
  b.put(v.chi2_min_p), b.put_text(v.chi2_message), b.put(v.norm_error), b.put(v.norm_tolerance), b.put(v.sampling_ok), b.put(v.passed);
}

void get_verdict(Bytes& b, MaterialVerdict& v) {
  v.pairs.pairs = b.get<int64_t>(), v.pairs.negative = b.get<int64_t>(), v.pairs.non_finite = b.get<int64_t>();
  v.pairs.worst_reciprocity = b.get<double>(), v.pairs.worst_wo = b.get<Vec3>(), v.pairs.worst_wi = b.get<Vec3>();
  v.pairs.median_reciprocity = b.get<double>();
  v.albedo_max = b.get<double>(), v.albedo_max_se = b.get<double>(), v.albedo_max_cos = b.get<float>(), v.albedo_max_phi = b.get<float>();
  v.albedo_min = b.get<double>(), v.albedo_min_se = b.get<double>(), v.albedo_min_cos = b.get<float>(), v.albedo_min_phi = b.get<float>();
  v.coloured_max = b.get<double>(), v.coloured_max_se = b.get<double>();
  v.albedo_finite = b.get<bool>(), v.energy_gain = b.get<bool>(), v.energy_loss = b.get<bool>();
  v.chi2_min_p = b.get<double>(), v.chi2_message = b.get_text(), v.norm_error = b.get<double>(), v.norm_tolerance = b.get<double>();
  v.sampling_ok = b.get<bool>(), v.passed = b.get<bool>();
}

}  // namespace

std::string verify_shard_bytes(const VerifyReport& report, int shard, int shards) {
  Bytes b;
  for (size_t k = size_t(shard); k < report.rows.size(); k += size_t(shards)) put_verdict(b, report.rows[k]);
  for (size_t k = size_t(shard); k < report.furnace.size(); k += size_t(shards)) {
    const FurnaceRow& f = report.furnace[k];
    b.put(uint64_t(f.albedo.size()));
    for (size_t i = 0; i < f.albedo.size(); ++i) b.put(f.albedo[i]), b.put(f.std_error[i]);
    b.put(f.passed);
  }
  return b.s;
}

void verify_merge_shards(VerifyReport& report, const std::vector<std::string>& shard_bytes, int shards) {
  for (int shard = 0; shard < int(shard_bytes.size()) && shard < shards; ++shard) {
    Bytes b{shard_bytes[size_t(shard)], 0};
    for (size_t k = size_t(shard); k < report.rows.size(); k += size_t(shards)) get_verdict(b, report.rows[k]);
    for (size_t k = size_t(shard); k < report.furnace.size(); k += size_t(shards)) {
      FurnaceRow& f = report.furnace[k];
      const uint64_t n = b.get<uint64_t>();
      if (n > 1024) throw std::runtime_error("verify: a shard's report is corrupt");
      f.albedo.resize(size_t(n)), f.std_error.resize(size_t(n));
      for (size_t i = 0; i < size_t(n); ++i) f.albedo[i] = b.get<double>(), f.std_error[i] = b.get<double>();
      f.passed = b.get<bool>();
    }
  }
  finish_report(report);
}

VerifyReport run_verify_shard(const VerifyConfig& cfg, int shard, int shards) {
  VerifyReport report;
  report.config = cfg;
  report.energy_conserving_model = DisneyBrdf(DisneyMaterial{}, cfg.options).energy_conserving();
  const std::vector<NamedMaterial> materials = verify_materials(cfg.random_materials, cfg.seed, cfg.options.model == Model::principled);
  // A transmissive material is tested from both sides, each with two χ² tests (above, below).
  const size_t views = materials.size() + 3 * size_t(std::count_if(materials.begin(), materials.end(),
                                                                   [](const NamedMaterial& m) { return is_transmissive(m.material); }));
  report.chi2_tests = static_cast<int>(views * cfg.chi2_theta_deg.size());
  report.chi2_threshold = chi2_sidak_threshold(cfg.significance, report.chi2_tests);
  std::vector<size_t> chosen;
  for (size_t i = 0; i < materials.size(); ++i)
    if (!cfg.select || cfg.select(materials[i].name, materials[i].material)) chosen.push_back(i);
  report.rows.resize(chosen.size());

  // Materials are independent and seeded by index, so the result does not depend on threads (or
  // on the shard that computes them).
  for (size_t k = 0; k < chosen.size(); ++k) report.rows[k].material = materials[chosen[k]];
  std::vector<size_t> mine;
  for (size_t k = size_t(shard); k < chosen.size(); k += size_t(std::max(shards, 1))) mine.push_back(k);
  parallel_indices(mine.size(), cfg.threads, [&](size_t m) {
    const size_t k = mine[m], i = chosen[k];
    report.rows[k] = verify_one(materials[i], cfg, mix_seed(cfg.seed, 1000 + i), report.chi2_tests);
    if (cfg.progress) *cfg.progress += work_units(materials[i]);
    throw_if_cancelled(cfg.cancel);
  });

  // The white furnace, one row per case, in parallel too.
  const std::vector<FurnaceRow> all_furnace = furnace_rows(cfg);
  std::vector<size_t> furnace_index;
  for (size_t i = 0; i < all_furnace.size(); ++i)
    if (!cfg.select_furnace || cfg.select_furnace(all_furnace[i].name)) report.furnace.push_back(all_furnace[i]), furnace_index.push_back(i);
  if (cfg.furnace_samples > 0) {
    std::vector<size_t> mine_f;
    for (size_t k = size_t(shard); k < report.furnace.size(); k += size_t(std::max(shards, 1))) mine_f.push_back(k);
    parallel_indices(mine_f.size(), cfg.threads, [&](size_t m) {
      const size_t k = mine_f[m];
      estimate_furnace_row(report.furnace[k], furnace_index[k], cfg, report.energy_conserving_model);
      if (cfg.progress) ++*cfg.progress;
      throw_if_cancelled(cfg.cancel);
    });
  }
  finish_report(report);
  return report;
}

std::vector<OpenPbrNamed> openpbr_verify_materials(int random_count, uint64_t seed) {
  std::vector<OpenPbrNamed> list;
  const OpenPbrMaterial d;
  list.push_back({"default", d});
  auto add = [&](const char* name, auto&& set) {
    OpenPbrMaterial m = d;
    set(m);
    list.push_back({name, m});
  };
  add("gold F82 edge tint", [](OpenPbrMaterial& m) { m.base_metalness = 1, m.base_color = {0.94f, 0.78f, 0.37f}, m.specular_color = {0.99f, 0.92f, 0.7f}; });
  add("brushed metal aniso 0.9", [](OpenPbrMaterial& m) { m.base_metalness = 1, m.specular_roughness = 0.45f, m.specular_roughness_anisotropy = 0.9f; });
  add("mirror metal r 0", [](OpenPbrMaterial& m) { m.base_metalness = 1, m.specular_roughness = 0; });
  add("rough diffuse r 1", [](OpenPbrMaterial& m) { m.base_diffuse_roughness = 1, m.specular_roughness = 1; });
  add("specular_weight 0", [](OpenPbrMaterial& m) { m.specular_weight = 0; });
  add("specular_weight 20", [](OpenPbrMaterial& m) { m.specular_weight = 20; });
  add("ior 1.01 / ior 3", [](OpenPbrMaterial& m) { m.specular_ior = 3, m.coat_weight = 1, m.coat_ior = 1.01f; });
  add("coat ior > base ior", [](OpenPbrMaterial& m) { m.coat_weight = 1, m.coat_ior = 2.5f, m.specular_ior = 1.3f, m.coat_roughness = 0.2f; });
  add("red lacquer coat", [](OpenPbrMaterial& m) { m.coat_weight = 1, m.coat_color = {0.8f, 0.1f, 0.05f}, m.coat_roughness = 0.05f; });
  add("rough coat, no darkening", [](OpenPbrMaterial& m) { m.coat_weight = 0.7f, m.coat_roughness = 0.8f, m.coat_darkening = 0; });
  add("velvet fuzz", [](OpenPbrMaterial& m) { m.fuzz_weight = 1, m.fuzz_color = {0.5f, 0.1f, 0.2f}, m.fuzz_roughness = 0.3f; });
  add("dusty fuzz r 1", [](OpenPbrMaterial& m) { m.fuzz_weight = 1, m.fuzz_roughness = 1; });
  add("subsurface skin", [](OpenPbrMaterial& m) { m.subsurface_weight = 1, m.subsurface_color = {0.85f, 0.55f, 0.45f}; });
  add("soap film 0.4 um", [](OpenPbrMaterial& m) { m.thin_film_weight = 1, m.thin_film_thickness = 0.4f, m.thin_film_ior = 1.33f, m.specular_roughness = 0.1f; });
  add("iridescent metal", [](OpenPbrMaterial& m) { m.base_metalness = 1, m.base_color = {0.9f, 0.9f, 0.9f}, m.thin_film_weight = 0.8f, m.thin_film_thickness = 0.6f; });
  add("all layers", [](OpenPbrMaterial& m) {
    m.base_metalness = 0.5f, m.subsurface_weight = 0.5f, m.coat_weight = 0.5f, m.coat_roughness_anisotropy = 0.6f, m.fuzz_weight = 0.5f;
  });
  Pcg32 rng(seed, 36);
  auto u = [&] { return rng.next_float(); };
  for (int i = 0; i < random_count; ++i) {
    OpenPbrMaterial m;
    m.base_weight = u(), m.base_color = {u(), u(), u()}, m.base_metalness = u(), m.base_diffuse_roughness = u();
    m.specular_weight = 1.5f * u(), m.specular_color = {u(), u(), u()}, m.specular_roughness = u();
    m.specular_roughness_anisotropy = 0.9f * u(), m.specular_ior = 1 + 2 * u();
    m.subsurface_weight = u(), m.subsurface_color = {u(), u(), u()};
    m.coat_weight = u(), m.coat_color = {u(), u(), u()}, m.coat_roughness = u(), m.coat_roughness_anisotropy = 0.9f * u();
    m.coat_ior = 1 + 2 * u(), m.coat_darkening = u();
    m.fuzz_weight = u(), m.fuzz_color = {u(), u(), u()}, m.fuzz_roughness = u();
    if (i % 3 == 0) m.thin_film_weight = u(), m.thin_film_thickness = u(), m.thin_film_ior = 1 + 2 * u();
    list.push_back({fmt::format("random#{}", i), m});
  }
  return list;
}

VerifyReport run_verify_openpbr(const VerifyConfig& cfg) {
  VerifyReport report;
  report.config = cfg;
  report.openpbr = true;
  report.energy_conserving_model = true;
  const std::vector<OpenPbrNamed> materials = openpbr_verify_materials(cfg.random_materials, cfg.seed);
  report.chi2_tests = static_cast<int>(materials.size() * cfg.chi2_theta_deg.size());
  report.chi2_threshold = chi2_sidak_threshold(cfg.significance, report.chi2_tests);
  std::vector<size_t> chosen;
  for (size_t i = 0; i < materials.size(); ++i)
    if (!cfg.select || cfg.select(materials[i].name, DisneyMaterial{})) chosen.push_back(i);
  report.rows.resize(chosen.size());
  parallel_indices(chosen.size(), cfg.threads, [&](size_t k) {
    const size_t i = chosen[k];
    const OpenPbrBrdf brdf(materials[i].material), white(openpbr_white(materials[i].material));
    const AnyBrdf b(&brdf), w(&white);
    const BrdfFunctions fn = functions_of(b);
    // χ² in half-vector cells (dense about the specular peak); where those cells do not resolve
    // the pdf — their quadrature and the sampler's total disagree by more than the normalisation
    // check's tolerance (2e-3 + 4 s.e.): the fuzz lobe of a low
    // fuzz_roughness seen near grazing lies along the horizon, where log-θ cells are coarsest —
    // in cells uniform in cos θi instead, which resolve the horizon. A failure is re-tested
    // independently with 4x the samples, which decides (as for the Disney sweep).
    const Chi2Runner chi2 = [&](Vec3 wo, int64_t n, uint64_t seed, const Chi2Config& cc) {
      auto once = [&](int64_t count, uint64_t s) {
        Chi2Result r = chi2_brdf(fn, wo, count, s, cc);
        const double tol = 2e-3 + 4.0 * std::sqrt(std::max(r.failed_fraction, 1.0 / double(count)) / double(count));
        if (r.passed || std::abs(r.pdf_integral + r.failed_fraction - 1.0) <= tol) return r;
        const double missed = r.pdf_integral;
        r = chi2_brdf_wi(fn, wo, count, s, cc);
        r.message += fmt::format(" (cells uniform in cos theta_i: the half-vector cells integrated the pdf to {:.3f})", missed);
        return r;
      };
      Chi2Result r = once(n, seed);
      if (!r.passed) {
        const double first = r.p_value;
        r = once(4 * n, seed ^ 0x9e3779b97f4a7c15ULL);
        r.message += fmt::format(" (re-test with 4x the samples; the first gave p = {:.3g})", first);
      }
      return r;
    };
    MaterialVerdict v = verify_functions({materials[i].name, DisneyMaterial{}}, fn, functions_of(w), true, cfg,
                                         mix_seed(cfg.seed, 3000 + i), report.chi2_tests, chi2);
    // Reciprocity is reported, not claimed (openpbr.h): the verdict is the other criteria.
    v.passed = holds_positivity(v) && v.albedo_finite && !v.energy_gain && !v.energy_loss && v.sampling_ok;
    report.rows[k] = v;
    if (cfg.progress) ++*cfg.progress;
    throw_if_cancelled(cfg.cancel);
  });
  std::vector<OpenPbrNamed> furnace;
  for (const OpenPbrNamed& f : openpbr_furnace_list())
    if (!cfg.select_furnace || cfg.select_furnace(f.name)) furnace.push_back(f);
  if (cfg.furnace_samples > 0) {
    report.furnace.resize(furnace.size());
    parallel_indices(furnace.size(), cfg.threads, [&](size_t k) {
      const OpenPbrBrdf brdf(furnace[k].material);
      const AnyBrdf b(&brdf);
      const BrdfFunctions fn = functions_of(b);
      FurnaceRow& row = report.furnace[k];
      row.name = furnace[k].name, row.phi_deg = 30.0f;
      measure_furnace_row(row, fn, 70000 + 100 * k, cfg, true);
      if (cfg.progress) ++*cfg.progress;
      throw_if_cancelled(cfg.cancel);
    });
  }
  if (report.rows.empty() && report.furnace.empty())
    throw InputError("facet verify --model openpbr: --only matches no row (rows are named like 'default', 'gold F82 edge tint', "
                     "'random#3'; furnace rows like 'white metal r 0.5')");
  finish_report(report);
  return report;
}

std::vector<FurnaceRow> furnace_rows(const VerifyConfig& cfg) {
  std::vector<FurnaceRow> rows;
  DisneyMaterial white;
  white.base_color = Rgb(1.0f);
  for (bool metal : {true, false})
    for (float r : cfg.furnace_roughness) {
      DisneyMaterial m = white;
      m.metallic = metal ? 1.0f : 0.0f, m.roughness = r;
      rows.push_back({fmt::format("{} roughness {:g}", metal ? "metal" : "dielectric", r), m, 0.0f, false, {}, {}, true});
    }
  for (bool metal : {true, false})
    for (float r : {0.3f, 0.6f, 1.0f})
      for (float phi : {0.0f, 45.0f, 90.0f}) {
        DisneyMaterial m = white;
        m.metallic = metal ? 1.0f : 0.0f, m.roughness = r, m.anisotropic = 1;
        rows.push_back({fmt::format("{} r {:g} aniso 1 phi {:g}", metal ? "metal" : "diel.", r, phi), m, phi, false, {}, {}, true});
      }
  DisneyMaterial coated = white;
  coated.roughness = 0.6f, coated.clearcoat = 1, coated.sheen = 1;
  rows.push_back({"diel. r 0.6 clearcoat+sheen", coated, 0.0f, false, {}, {}, true});
  DisneyMaterial coated_metal = white;
  coated_metal.metallic = 1, coated_metal.roughness = 0.42f, coated_metal.anisotropic = 0.8f, coated_metal.clearcoat = 1;
  rows.push_back({"metal r .42 an .8 clearcoat", coated_metal, 90.0f, false, {}, {}, true});
  // Clear glass (principled only), seen from outside and from inside the object.
  if (cfg.options.model == Model::principled)
    for (bool inside : {false, true})
      for (float ior : {1.1f, 1.5f, 2.4f})
        for (float r : cfg.furnace_roughness) {
          DisneyMaterial m = white;
          m.spec_trans = 1, m.roughness = r, m.ior = ior;
          rows.push_back({fmt::format("glass r {:g} ior {:g} {}", r, ior, inside ? "inside" : "outside"), m, 0.0f, inside, {}, {}, true});
        }
  return rows;
}

namespace {

std::string energy_cell(const MaterialVerdict& r, bool conserving) {
  std::string tag = "";
  if (!r.albedo_finite) tag = " NOT FINITE";
  else if (r.energy_gain) tag = conserving ? " GAIN: FAIL" : " gain*";
  else if (r.energy_loss && conserving) tag = " LOSS: FAIL";
  return fmt::format("{:.4f}±{:.4f} @{:g},{:g}°{}", r.albedo_max, r.albedo_max_se, r.albedo_max_cos, r.albedo_max_phi, tag);
}

void print_row(std::ostream& out, const MaterialVerdict& r, bool conserving) {
  const int64_t bad = r.pairs.negative + r.pairs.non_finite;
  fmt::print(out, "{:<26} {:>5} {:>9.1e} {:<34} {:>6.4f}..{:<6.4f} {:>9.3g} {:>8.1e}/{:<7.1e} {}\n",
             r.material.name, bad, r.pairs.worst_reciprocity, energy_cell(r, conserving),
             r.albedo_min, r.albedo_max, r.chi2_min_p, r.norm_error, r.norm_tolerance,
             r.passed ? "ok" : "FAIL");
}

}  // namespace

namespace {

void print_file_report(const VerifyReport& rep, std::ostream& out) {
  const VerifyConfig& c = rep.config;
  std::string cosines, thetas, phis, required;
  for (float x : c.albedo_cos) cosines += fmt::format("{}{:g}", cosines.empty() ? "" : ", ", x);
  for (float x : c.albedo_phi_deg) phis += fmt::format("{}{:g}", phis.empty() ? "" : ", ", x);
  for (float x : c.chi2_theta_deg) thetas += fmt::format("{}{:g}", thetas.empty() ? "" : ", ", x);
  for (const std::string& r : rep.required) required += fmt::format("{}{}", required.empty() ? "" : ", ", r);
  fmt::print(out,
             "facet verify: {} BRDF Explorer file{} (seed {}), evaluated by their own GLSL ({})\n"
             "checks (per file; a file claims nothing, so each criterion is reported as held or not):\n"
             "  f>=0           f >= 0 and finite over {} direction pairs (10% grazing, 2% normal)\n"
             "  recip          |f(wo,wi) - f(wi,wo)| <= {:g} * max|f|, per channel, same pairs (float GLSL:\n"
             "                 normalize(L + V) of nearly opposite grazing pairs loses digits)\n"
             "  E<=1           directional albedo E of the file as it is, {} samples, at cos(theta_o) in\n"
             "                 {{{}}} x phi_o in {{{}}} deg, per channel: E <= 1 + {:g} + {:g} s.e. (a bound\n"
             "                 crossed is measured again with 10x the samples, which decides)\n"
             "  sampling       facet's sampler for the file (its table, MERL layout, trilinear): chi-square\n"
             "                 in its own cells, {} samples, theta_o in {{{}}} deg, Sidak-corrected alpha {:g}\n"
             "                 over {} tests (each p >= {:.3g}; a failed one is re-run with 4x the samples, which\n"
             "                 decides); |integral of pdf + P(failed) - 1| <= 2e-3 + 4 s.e.\n"
             "verdict: facet's sampling must pass{}\n",
             rep.rows.size(), rep.rows.size() == 1 ? "" : "s", c.seed, gl::ComputeProgram::renderer(), c.pairs,
             c.reciprocity_tolerance, c.samples, cosines, phis, c.energy_margin, c.energy_sigmas, c.samples, thetas,
             c.significance, rep.chi2_tests, rep.chi2_threshold,
             required.empty() ? "; the criteria are reported (--require makes them decide)" : ", and " + required + " must hold");
  fmt::print(out, "\n{:<20} {:>6} {:>9} {:<32} {:>15} {:>9} {:>17} {:<21} {}\n", "file", "f<0", "recip",
             "albedo max (+-se @cos,phi)", "albedo range", "chi2 p", "norm err/tol", "criteria held", "verdict");
  for (const MaterialVerdict& r : rep.rows) {
    const auto mark = [](bool b) { return b ? "yes" : "NO"; };
    const std::string criteria = fmt::format("f>=0 {} recip {} E<=1 {}", mark(holds_positivity(r)), mark(holds_reciprocity(r, c)), mark(holds_energy(r)));
    std::string bad = std::to_string(r.pairs.negative);
    if (r.pairs.non_finite > 0) bad += fmt::format("+{}nan", r.pairs.non_finite);
    fmt::print(out, "{:<20} {:>6} {:>9.1e} {:<32} {:>7.4f}..{:<6.4f} {:>9.3g} {:>8.1e}/{:<7.1e} {:<21} {}\n", r.material.name, bad,
               r.pairs.worst_reciprocity,
               fmt::format("{:.4f}±{:.4f} @{:g},{:g}°{}", r.albedo_max, r.albedo_max_se, r.albedo_max_cos, r.albedo_max_phi,
                           r.albedo_finite ? "" : " NOT FINITE"),
               r.albedo_min, r.albedo_max, r.chi2_min_p, r.norm_error, r.norm_tolerance, criteria,
               r.passed ? "ok" : !r.sampling_ok ? "FAIL (sampling)" : r.own_sampler && !r.own_sampler->passed ? "FAIL (own sampler)" : "FAIL (required)");
  }
  // The files' own samplers (isFunc), where they have one.
  bool own_header = false;
  for (const MaterialVerdict& r : rep.rows) {
    if (!r.own_sampler) continue;
    const FileSamplerCheck& s = *r.own_sampler;
    if (!own_header)
      fmt::print(out, "\nthe files' own samplers (isFunc): f cos/pdf at their samples against facet's estimate, per cell of\n"
                      "8 x 16 equal-solid-angle cells and over the hemisphere, at cos(theta_o) 1, 0.5, 0.2 ({} tests, |z| <= {:.2f}):\n",
                 s.tests, s.threshold);
    own_header = true;
    fmt::print(out, "{:<20} {}: worst |z| {:.2f} at {} (albedo {:.4f} ± {:.4f} by the file's sampler, {:.4f} ± {:.4f} by facet's); "
                    "{:.2g} of its samples invalid\n",
               r.material.name, s.passed ? "unbiased" : "BIASED", s.worst_z, s.worst_where, s.own_albedo, s.own_albedo_se,
               s.facet_albedo, s.facet_albedo_se, s.invalid_fraction);
  }
  const auto count = [&](auto pred) { return std::count_if(rep.rows.begin(), rep.rows.end(), pred); };
  // Where each criterion that does not hold fails, so that a user can look.
  bool any = false;
  for (const MaterialVerdict& r : rep.rows) {
    std::string where;
    if (r.pairs.worst_reciprocity > c.reciprocity_tolerance)
      where += fmt::format("  reciprocity {:.2g} at wo ({:.4f}, {:.4f}, {:.4f}), wi ({:.4f}, {:.4f}, {:.4f})", r.pairs.worst_reciprocity,
                           r.pairs.worst_wo.x, r.pairs.worst_wo.y, r.pairs.worst_wo.z, r.pairs.worst_wi.x, r.pairs.worst_wi.y, r.pairs.worst_wi.z);
    if (r.pairs.non_finite > 0) where += fmt::format("  {} of {} pairs not finite", r.pairs.non_finite, r.pairs.pairs);
    if (r.pairs.negative > 0) where += fmt::format("  {} of {} pairs negative", r.pairs.negative, r.pairs.pairs);
    if (r.energy_gain) where += fmt::format("  gain: albedo {:.4f} ± {:.4f} at cos {:g}, phi {:g} deg", r.albedo_max, r.albedo_max_se, r.albedo_max_cos, r.albedo_max_phi);
    if (where.empty()) continue;
    if (!any) fmt::print(out, "\nwhere the criteria fail:\n");
    any = true;
    fmt::print(out, "{:<20}{}\n", r.material.name, where);
  }
  fmt::print(out, "\ntypical reciprocity error (median over the pairs with both directions above 10 deg elevation):");
  for (const MaterialVerdict& r : rep.rows) fmt::print(out, " {} {:.2g}{}", r.material.name, r.pairs.median_reciprocity, &r == &rep.rows.back() ? "" : ",");
  fmt::print(out, "\n");
  fmt::print(out, "\nheld: f>=0 by {} of {}, reciprocity by {}, E<=1 by {}; facet's sampler passed for {}\n",
             count([](auto& r) { return holds_positivity(r); }), rep.rows.size(), count([&](auto& r) { return holds_reciprocity(r, c); }),
             count([](auto& r) { return holds_energy(r); }), count([](auto& r) { return r.sampling_ok; }));
  fmt::print(out, "result: {} ({} of {} files failed)\n", rep.passed ? "PASS" : "FAIL", count([](auto& r) { return !r.passed; }), rep.rows.size());
}

}  // namespace

void print_verify_report(const VerifyReport& rep, std::ostream& out, bool all_rows) {
  if (rep.files) {
    print_file_report(rep, out);
    return;
  }
  const VerifyConfig& c = rep.config;
  // The random materials' rows (all of them, or those a test selected: VerifyConfig::select).
  const size_t random_rows = size_t(std::count_if(rep.rows.begin(), rep.rows.end(),
                                                  [](const MaterialVerdict& r) { return r.material.name.rfind("random#", 0) == 0; }));
  if (!rep.measured.empty())
    fmt::print(out, "facet verify: measured BRDF {} (seed {}); albedo is of the data as measured\n", rep.measured, c.seed);
  else if (rep.openpbr)
    fmt::print(out, "facet verify: model openpbr (OpenPBR Surface 1.1), {} materials ({} fixed: the default, one layer at a time and corner cases, + {} random, seed {})\n",
               rep.rows.size(), rep.rows.size() - random_rows, random_rows, c.seed);
  else
    fmt::print(out, "facet verify: model {}{}, {} materials ({} fixed: one parameter at a time and corner cases, + {} random, seed {})\n",
               model_name(c.options.model), c.options.g_remap ? " with G remap" : "", rep.rows.size(),
               rep.rows.size() - random_rows, random_rows, c.seed);
  std::string cosines, thetas, phis, coloured;
  for (float x : c.albedo_cos) cosines += fmt::format("{}{:g}", cosines.empty() ? "" : ", ", x);
  for (float x : c.albedo_phi_deg) phis += fmt::format("{}{:g}", phis.empty() ? "" : ", ", x);
  for (float x : c.coloured_cos) coloured += fmt::format("{}{:g}", coloured.empty() ? "" : ", ", x);
  for (float x : c.chi2_theta_deg) thetas += fmt::format("{}{:g}", thetas.empty() ? "" : ", ", x);
  fmt::print(out,
             "checks (per material):\n"
             "  positivity     f >= 0 and finite over {} direction pairs (10% grazing, 2% normal)\n"
             "  reciprocity    |f(wo,wi) - f(wi,wo)| <= {:g} * max|f|, per channel, same pairs{}\n",
             c.pairs, c.reciprocity_tolerance,
             rep.openpbr ? "\n                 (reported, not claimed: the specification's albedo-scaled layering\n"
                           "                 f_top + (1 - E_top(wo)) f_below is not reciprocal; a row fails on the others)"
                         : "");
  if (rep.measured.empty())
    fmt::print(out,
               "  energy         directional albedo E of the material with white {}, {} samples\n"
               "                 at cos(theta_o) in {{{}}} x phi_o in {{{}}} deg, and of the material as it is\n"
               "                 at cos(theta_o) in {{{}}}, phi_o 45 deg, per channel; a gain is E > 1 + {:g}\n"
               "                 + {:g} s.e.; for a model that claims energy conservation ({}) a gain\n"
               "                 fails, and so does a white material's loss, E < {:g} - {:g} s.e. (a bound\n"
               "                 crossed is measured again with 10x the samples, which decides)\n",
               rep.openpbr ? "colours and weights 1" : "baseColor", c.samples, cosines, phis, coloured, c.energy_margin, c.energy_sigmas,
               rep.energy_conserving_model ? "this one does" : "this one does not", c.energy_floor, c.energy_sigmas);
  else
    fmt::print(out,
               "  energy         directional albedo E of the data as measured (no white version: the colour\n"
               "                 is the data), {} samples, at cos(theta_o) in {{{}}} x phi_o in {{{}}} deg, per\n"
               "                 channel; E > 1 + {:g} + {:g} s.e. fails: a surface cannot reflect more than it\n"
               "                 receives (a bound crossed is measured again with 10x the samples, which decides)\n",
               c.samples, cosines, phis, c.energy_margin, c.energy_sigmas);
  fmt::print(out,
             "  sampling       chi-square of sample() against pdf(), {} samples, {},\n"
             "                 theta_o in {{{}}} deg; Sidak-corrected alpha {:g} over {} tests:\n"
             "                 each p >= {:.3g}\n"
             "  normalisation  |integral of pdf + P(failed sample) - 1| <= 2e-3 + 4 binomial s.e.\n",
             c.samples, rep.measured.empty() ? "half-vector cells 32 x 64" : "in the tabulated sampler's own cells",
             thetas, c.significance, rep.chi2_tests, rep.chi2_threshold);
  fmt::print(out, "\n{:<26} {:>5} {:>9} {:<34} {:>14} {:>9} {:>17} {}\n", "material", "f<0", "recip",
             "albedo max (+-se @cos,phi)", "albedo range", "chi2 p", "norm err/tol", "verdict");
  const size_t fixed = rep.rows.size() - random_rows;
  for (size_t i = 0; i < rep.rows.size(); ++i) {
    const MaterialVerdict& r = rep.rows[i];
    if (i < fixed || all_rows || !r.passed) print_row(out, r, rep.energy_conserving_model);
  }

  // Summary over the random materials (and all of them).
  if (random_rows > 0 && !all_rows) {
    const auto begin = rep.rows.begin() + fixed;
    const auto worst_albedo = std::max_element(begin, rep.rows.end(), [](auto& a, auto& b) { return a.albedo_max < b.albedo_max; });
    const auto worst_p = std::min_element(begin, rep.rows.end(), [](auto& a, auto& b) { return a.chi2_min_p < b.chi2_min_p; });
    const auto worst_recip = std::max_element(begin, rep.rows.end(), [](auto& a, auto& b) { return a.pairs.worst_reciprocity < b.pairs.worst_reciprocity; });
    fmt::print(out, "random materials: {} rows not shown (--all shows them); worst of each column:\n", random_rows);
    print_row(out, *worst_recip, rep.energy_conserving_model);
    print_row(out, *worst_albedo, rep.energy_conserving_model);
    print_row(out, *worst_p, rep.energy_conserving_model);
  }

  if (!rep.furnace.empty() && c.furnace_samples > 0) {
    fmt::print(out, "\nwhite furnace{}: albedo of {}, {} samples each{}\n", rep.openpbr ? " (the OpenPBR specification's list)" : "",
               rep.openpbr ? "white materials (green channel shown; all three are checked)" : "baseColor 1", c.furnace_samples,
               rep.energy_conserving_model ? fmt::format("; must lie in [{:g}, {:g}] (+-3 s.e.)", c.energy_floor, 1 + c.energy_margin)
                                           : std::string(" (reported; this model does not conserve energy)"));
    const size_t width = rep.openpbr ? 52 : 32;
    std::string header = fmt::format("{:<{}}", "material            cos(theta_o):", width);
    for (float x : c.furnace_cos) header += fmt::format(" {:>8g}", x);
    fmt::print(out, "{}\n", header);
    for (const FurnaceRow& r : rep.furnace) {
      std::string line = fmt::format("{:<{}}", r.name, width);
      for (double a : r.albedo) line += fmt::format(" {:>8.4f}", a);
      fmt::print(out, "{}{}\n", line, r.passed ? "" : "  FAIL");
    }
  }
  const auto failed_rows = std::count_if(rep.rows.begin(), rep.rows.end(), [](auto& r) { return !r.passed; });
  const auto failed_furnace = std::count_if(rep.furnace.begin(), rep.furnace.end(), [](auto& r) { return !r.passed; });
  const bool furnace_ran = c.furnace_samples > 0 && !rep.furnace.empty();
  fmt::print(out, "\n");
  if (rep.gains > 0 && !rep.energy_conserving_model) {
    fmt::print(out,
               "* energy gain: {} of {} materials reflect more than they receive (max albedo {:.3f}). This is a\n"
               "  known property of the {} model, not a pass: the Burley diffuse's retro-reflection and the\n"
               "  specular lobe are summed without layering. The model does not claim energy conservation.\n",
               rep.gains, rep.rows.size(),
               std::max_element(rep.rows.begin(), rep.rows.end(), [](auto& a, auto& b) { return a.albedo_max < b.albedo_max; })->albedo_max,
               model_name(c.options.model));
  }
  fmt::print(out, "result: {} ({} of {} materials{} failed a check)\n", rep.passed ? "PASS" : "FAIL", failed_rows, rep.rows.size(),
             furnace_ran ? fmt::format(" and {} of {} furnace rows", failed_furnace, rep.furnace.size()) : std::string());
}

}  // namespace facet
