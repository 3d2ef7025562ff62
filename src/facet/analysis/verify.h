// facet/analysis/verify.h — `facet verify`: the seed's three criteria for a physically correct
// BRDF (f ≥ 0, Helmholtz reciprocity, energy conservation), plus the correctness of sampling,
// checked over a sweep of materials.
//
//   VerifyConfig             model, sample counts, seed, tolerances' inputs
//   verify_materials(n, s)   every parameter at 0, 0.5 and 1 with the others at their defaults,
//                            then n seeded random materials (every parameter uniform in [0, 1])
//   run_verify(config)       MaterialVerdict per material, the white furnace table, and the
//                            overall verdict
//   print_verify_report      the table `facet verify` prints, with its tolerances stated
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "facet/analysis/checks.h"
#include "facet/bsdf/disney.h"
#include "facet/bsdf/merl.h"

namespace facet {

struct VerifyConfig {
  BrdfOptions options;
  int64_t samples = 100000;   // per albedo estimate and per χ² test
  int64_t pairs = 10000;      // direction pairs per material for positivity and reciprocity
  uint64_t seed = 1;
  int random_materials = 200;
  int threads = 0;            // 0: all hardware threads
  std::vector<float> albedo_cos = {1.0f, 0.75f, 0.5f, 0.25f, 0.1f, 0.05f};
  std::vector<float> chi2_theta_deg = {10.0f, 50.0f, 80.0f};
  double significance = 0.01;          // χ², before the Šidák correction
  double reciprocity_tolerance = 1e-5; // relative to max|f|
  double energy_sigmas = 3.0;          // albedo > 1 + margin + k·σ counts as an energy gain
  double energy_margin = 0.002;        // the energy tables' stated accuracy (docs/brdf.md)
  int64_t furnace_samples = 1000000;   // per furnace estimate (0: skip the furnace table)
  std::vector<float> furnace_roughness = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
  std::vector<float> furnace_cos = {1.0f, 0.5f, 0.25f, 0.1f, 0.05f};
};

// The white furnace: a white metal and a white dielectric, their albedo at each roughness and
// cos θo. An energy-conserving model must keep both in [0.99, 1.001] (+ 3σ of the estimate).
struct FurnaceRow {
  bool metal = true;
  float roughness = 0;
  std::vector<double> albedo, std_error;  // per furnace_cos
  bool passed = true;
};

struct NamedMaterial {
  std::string name;
  DisneyMaterial material;
};

std::vector<NamedMaterial> verify_materials(int random_count, uint64_t seed);

struct MaterialVerdict {
  NamedMaterial material;
  PairCheck pairs;
  double albedo_max = 0, albedo_max_se = 0;  // worst (largest) albedo, white base colour
  float albedo_max_cos = 1;                  // at this cos θo
  double albedo_min = 0;                     // smallest, for the record (energy loss)
  bool albedo_finite = true;
  bool energy_gain = false;                  // albedo_max > 1 + k·σ
  double chi2_min_p = 1;
  std::string chi2_message;                  // of the worst test
  double norm_error = 0;                     // worst |∫pdf + P(failed) − 1|
  double norm_tolerance = 0;
  bool passed = false;
};

struct VerifyReport {
  VerifyConfig config;
  bool energy_conserving_model = false;
  int chi2_tests = 0;
  double chi2_threshold = 0;
  std::vector<MaterialVerdict> rows;
  std::vector<FurnaceRow> furnace;
  bool passed = false;
  int gains = 0;  // materials whose albedo exceeds 1
  std::string measured;  // the file, for a measured BRDF's report
};

VerifyReport run_verify(const VerifyConfig& config);
// The same checks of one measured BRDF (positivity, reciprocity, albedo ≤ 1, χ², normalisation).
VerifyReport run_verify_measured(const MerlBrdf& measured, const std::string& name, const VerifyConfig& config);
void print_verify_report(const VerifyReport& report, std::ostream& out, bool all_rows);

}  // namespace facet
