// facet/analysis/verify.h — `facet verify`: the seed's three criteria for a physically correct
// BRDF (f ≥ 0, Helmholtz reciprocity, energy conservation), plus the correctness of sampling,
// checked over a sweep of materials.
//
//   VerifyConfig             model, sample counts, seed, tolerances' inputs
//   verify_materials(n, s)   every parameter at 0, 0.5 and 1 with the others at their defaults,
//                            corner cases (anisotropic 1 from roughness 0.05 to 1, metal and
//                            dielectric; every lobe at once; coats over anisotropic metal),
//                            transmissive ones for principled, then n seeded random materials
//                            (every parameter uniform in [0, 1])
//   run_verify(config)       MaterialVerdict per material, the white furnace table, and the
//                            overall verdict
//   print_verify_report      the table `facet verify` prints, with its tolerances stated
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "facet/analysis/checks.h"
#include "facet/analysis/file_sampler.h"
#include "facet/bsdf/disney.h"
#include "facet/bsdf/file_brdf.h"
#include "facet/bsdf/merl.h"

namespace facet {

class RglBrdf;

struct VerifyConfig {
  BrdfOptions options;
  int64_t samples = 100000;   // per albedo estimate and per χ² test
  int64_t pairs = 10000;      // direction pairs per material for positivity and reciprocity
  uint64_t seed = 1;
  int random_materials = 200;
  int threads = 0;            // 0: all hardware threads
  // Energy: the albedo of the white material at every (cos θo, φo) of these lists, and of the
  // material as it is (coloured) at coloured_cos, φo = 45°.
  std::vector<float> albedo_cos = {1.0f, 0.5f, 0.2f, 0.05f};
  std::vector<float> albedo_phi_deg = {0.0f, 45.0f, 90.0f};
  std::vector<float> coloured_cos = {1.0f, 0.2f, 0.05f};
  std::vector<float> chi2_theta_deg = {10.0f, 50.0f, 80.0f};
  double significance = 0.01;          // χ², before the Šidák correction
  double reciprocity_tolerance = 1e-5; // relative to max|f|
  // The same for a `.brdf` file's float GLSL: H = normalize(L + V) of two nearly opposite grazing
  // directions (|L + V| ~ 1e-3) loses digits that a steep lobe amplifies; every violation of the
  // shared reciprocal files (up to 2.4e-3) is at such a pair, the non-reciprocal ones differ by ~1.
  double file_reciprocity_tolerance = 1e-2;
  double energy_sigmas = 3.0;          // albedo > 1 + margin + k·σ counts as an energy gain
  double energy_margin = 0.001;        // the energy-conserving model's bound: albedo ≤ 1.001
  double energy_floor = 0.99;          // ... and ≥ 0.99 for a white material (− k·σ): a loss fails too
  int64_t furnace_samples = 400000;    // per furnace estimate (0: skip the furnace table)
  std::vector<float> furnace_roughness = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
  std::vector<float> furnace_cos = {1.0f, 0.5f, 0.25f, 0.1f, 0.05f};
  // The functions the checks call for one BRDF. functions_of by default; a test substitutes a
  // deliberately broken BRDF here to see the checks fail.
  std::function<BrdfFunctions(const DisneyBrdf&)> functions;
  // The same for transmissive materials (principled only): functions_of by default.
  std::function<BrdfFunctions(const AnyBrdf&)> transmissive_functions;
  // Only the materials and furnace rows for which these return true (null: all): tests, and
  // `facet verify --only`. Each keeps the seed and the χ² count it has in the whole sweep, so a
  // selected row reads as it would there.
  std::function<bool(const std::string& name, const DisneyMaterial&)> select;
  std::function<bool(const std::string& furnace_row)> select_furnace;
  // Advanced as the work is done, to verify_work(config) in all (a ProgressMeter reads it).
  std::atomic<int64_t>* progress = nullptr;
  // Polled where the progress advances: set, the sweep throws Cancelled (progress.h).
  const std::atomic<bool>* cancel = nullptr;
};

// Selects (VerifyConfig::select, select_furnace) the sweep's rows and furnace rows whose names
// start with one of `prefixes`. Throws InputError naming the prefixes when no row matches.
void select_rows_by_prefix(VerifyConfig& config, const std::vector<std::string>& prefixes);
// The same selection without the check (the openpbr sweep checks its own rows: run_verify_openpbr).
void filter_rows_by_prefix(VerifyConfig& config, const std::vector<std::string>& prefixes);

// The work run_verify does, in the units it advances `progress` by: one per material view (a
// transmissive material has four: two sides, two χ² halves) and one per furnace row.
int64_t verify_work(const VerifyConfig& config);

// The white furnace: white metals and dielectrics, isotropic at each roughness, anisotropic
// (anisotropic 1) seen from φo = 0°, 45° and 90°, and layered (sheen and clearcoat), their albedo
// at each cos θo. An energy-conserving model must keep all in [0.99, 1.001] (+ 3σ).
struct FurnaceRow {
  std::string name;
  DisneyMaterial material;  // base colour 1
  float phi_deg = 0;
  bool inside = false;      // a transmissive material seen from inside the object
  std::vector<double> albedo, std_error;  // per furnace_cos
  bool passed = true;
};
std::vector<FurnaceRow> furnace_rows(const VerifyConfig& config);
// Row `index` of furnace_rows(config), measured as run_verify measures it (the same seeds): its
// albedo per furnace_cos and its verdict.
void estimate_furnace_row(FurnaceRow& row, size_t index, const VerifyConfig& config, bool energy_conserving);

struct NamedMaterial {
  std::string name;
  DisneyMaterial material;
};

// With `transmission` (the principled model), glass and thin sheets join the sweep: fixed ones
// (roughness 0.4, 0.7, 1 × ior 1.1, 1.5, 2.4, solid and thin; roughness from 0.4, where χ² over
// the sphere resolves the lobes), and every fourth random material is transmissive.
std::vector<NamedMaterial> verify_materials(int random_count, uint64_t seed, bool transmission = false);

struct MaterialVerdict {
  NamedMaterial material;
  PairCheck pairs;
  double albedo_max = 0, albedo_max_se = 0;  // worst (largest) albedo, white base colour
  float albedo_max_cos = 1, albedo_max_phi = 0;  // at this cos θo and φo (degrees)
  double albedo_min = 0, albedo_min_se = 0;  // smallest
  float albedo_min_cos = 1, albedo_min_phi = 0;
  double coloured_max = 0, coloured_max_se = 0;  // largest channel albedo of the material as it is
  bool albedo_finite = true;
  bool energy_gain = false;                  // albedo_max (or coloured_max) > 1 + margin + k·σ
  bool energy_loss = false;                  // albedo_min < floor − k·σ (a failure for `principled`)
  double chi2_min_p = 1;
  std::string chi2_message;                  // of the worst test
  double norm_error = 0;                     // worst |∫pdf + P(failed) − 1|
  double norm_tolerance = 0;
  bool sampling_ok = true;                   // χ² and normalisation (facet's sampler)
  std::optional<FileSamplerCheck> own_sampler;  // a .brdf file's isFunc (analysis/file_sampler.h)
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
  int gains = 0;   // materials whose albedo exceeds 1
  int losses = 0;  // white materials whose albedo is below the floor
  std::string measured;  // the file, for a measured BRDF's report
  bool files = false;    // a report of `.brdf` files (run_verify_files)
  bool openpbr = false;  // a report of the OpenPBR sweep (run_verify_openpbr)
  std::vector<std::string> required;  // the criteria that decide a file's verdict (run_verify_files)
};

VerifyReport run_verify(const VerifyConfig& config);

// The sweep over processes (mpirun facet verify): run_verify_shard computes only the rows and
// furnace rows k with k % shards == shard (the others stay as listed, unverified); each process
// sends verify_shard_bytes of its report to one, which verify_merge_shards into its own and
// finishes — the same report as run_verify's for any number of shards (rows are seeded by index).
VerifyReport run_verify_shard(const VerifyConfig& config, int shard, int shards);
std::string verify_shard_bytes(const VerifyReport& report, int shard, int shards);
void verify_merge_shards(VerifyReport& report, const std::vector<std::string>& shard_bytes, int shards);
// The same checks of one measured BRDF (positivity, reciprocity, albedo ≤ 1, χ², normalisation).
VerifyReport run_verify_measured(const MerlBrdf& measured, const std::string& name, const VerifyConfig& config);
// An RGL measured BRDF (bsdf/rgl.h) as one row of the files' table: a measurement claims nothing,
// so positivity, reciprocity (how far from reciprocal) and the albedo (how large) are reported;
// the verdict is the sampler's (χ² and normalisation at the configured views).
VerifyReport run_verify_rgl(const RglBrdf& measured, const std::string& name, const VerifyConfig& config);
// `.brdf` files (bsdf/file_brdf.h), one row each: positivity, reciprocity and albedo of the file's
// GLSL itself (evaluated in batches), χ² and normalisation of facet's tabulated sampler for it.
// A file claims nothing, so each criterion is reported as held or not; the report fails when
// facet's sampler fails, or when a criterion named in `required` ("positivity", "reciprocity",
// "energy") does not hold. Energy: the albedo as the file is (no white version), ≤ 1 + margin +
// k·σ at every (cos θo, φo) of the config.
VerifyReport run_verify_files(const std::vector<const FileBrdf*>& files, const VerifyConfig& config,
                              const std::vector<std::string>& required = {});
// Which of the seed's criteria a file's row meets, as printed ("f>=0 yes, recip yes, E<=1 NO").
bool holds_positivity(const MaterialVerdict& r);
bool holds_reciprocity(const MaterialVerdict& r, const VerifyConfig& config);
bool holds_energy(const MaterialVerdict& r);
// The OpenPBR Surface model (bsdf/openpbr.h): fixed materials (the default, one layer at a time,
// the parameters at their range's ends) and `random_count` random ones, every parameter the BRDF
// reads uniform in its range (specular_weight in [0, 1.5], IORs in [1, 3], anisotropies in
// [0, 0.9]: an aspect αt/αb of at most 10, as Disney's sweep; a thin film on every third; beyond it the lobe is a line that
// the χ² check's 32 × 64 cells do not resolve, though it is evaluated and sampled alike). Each must be
// positive and finite, conserve energy (a gain fails; its white version — openpbr_white — must
// read [0.99, 1.001]) and pass the sampling checks; reciprocity is reported, not required (the
// specification's albedo scaling is not reciprocal). The furnace table is the specification's
// list (openpbr_furnace_list).
std::vector<OpenPbrNamed> openpbr_verify_materials(int random_count, uint64_t seed);
VerifyReport run_verify_openpbr(const VerifyConfig& config);

void print_verify_report(const VerifyReport& report, std::ostream& out, bool all_rows);

}  // namespace facet
