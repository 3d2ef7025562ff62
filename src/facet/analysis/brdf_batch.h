// facet/analysis/brdf_batch.h — the CSV contract of `facet brdf eval | sample | pdf`
// (DESIGN.md, "Contracts other tools rely on").
//
// Input: a header row, then one row per query. Columns, in any order:
//   material   any subset of baseColor_r, baseColor_g, baseColor_b, metallic, subsurface,
//              specular, roughness, specularTint, anisotropic, sheen, sheenTint, clearcoat,
//              clearcoatGloss (linear baseColor; missing ones take the Disney defaults), in [0, 1]
//   directions wo_x, wo_y, wo_z and, for eval and pdf, wi_x, wi_y, wi_z (local frame, unit
//              length to 1e-3; they are renormalised); for sample, u1, u2, u3 in [0, 1)
// Output: a header row, then per input row
//   eval → f_r, f_g, f_b     pdf → pdf     sample → wi_x, wi_y, wi_z, pdf, w_r, w_g, w_b
//   albedo → albedo_r, albedo_g, albedo_b, se_r, se_g, se_b
// with 9 significant digits (a float's exact round trip); a failed sample has pdf 0 and w 0 (and
// wi 0, 0, 0). albedo (wo only) is directional_albedo (analysis/checks.h) with AlbedoBatch's
// sample count, data row r (from 0) seeded albedo_row_seed(seed, r).
//
// The per-row rules (contract_direction, contract_sample, contract_albedo) are functions of their
// own, so that every door — this CSV reader, the Python module — computes the same floats.
//
// Any problem — an unknown, duplicated or missing column, a malformed number, NaN, a value out of
// range, a row with the wrong number of fields — throws InputError with
// "<source>:<line>:<column>: ..." and the column's name. Blank lines are skipped.
#pragma once

#include <atomic>

#include <iosfwd>
#include <string>

#include <optional>

#include "facet/analysis/checks.h"
#include "facet/bsdf/bsdf.h"

namespace facet {

enum class BrdfQuery { eval, sample, pdf, albedo };

struct AlbedoBatch {
  int64_t samples = 100000;  // per row
  uint64_t seed = 1;
  const std::atomic<bool>* cancel = nullptr;  // polled by the estimate (Cancelled, progress.h)
};

// A direction of the contract: accepted when its length is within 1e-3 of 1 (NaN never is), and
// then renormalised. Inline: it runs for every direction of every row.
inline std::optional<Vec3> contract_direction(Vec3 w) {
  // |w| within 1e-3 of 1 is |w|² = 1 + d with |d| ≤ 2.001e-3; then w/|w| = w·(1 + d)^(−1/2), by
  // its Taylor polynomial 1 − d/2 + 3d²/8, whose error (≤ 5|d|³/16 = 2.5e-9) is below a float's
  // rounding: no square root and no division, which matter here because this runs for every
  // direction of every row of a batch (the Python module's included). An exactly unit w
  // (|w|² = 1 in float) is returned unchanged.
  const float d = dot(w, w) - 1.0f;
  if (!(std::abs(d) <= 2.001e-3f)) return std::nullopt;
  return w * (1.0f + d * (-0.5f + 0.375f * d));
}
// sample(wo, (u.x, u.y), u.z), a failed sample as all zeros (wi, pdf, f and weight).
BrdfSample contract_sample(const AnyBrdf& brdf, Vec3 wo, Vec3 u);
uint64_t albedo_row_seed(uint64_t seed, int64_t row);
AlbedoEstimate contract_albedo(const AnyBrdf& brdf, Vec3 wo, const AlbedoBatch& settings, int64_t row);

// Processes every row of `in` and writes the results to `out`; returns the number of rows.
// Output is written row by row: callers that must not leave partial output (a file) write to a
// buffer and publish it only on success.
// With `measured`, every row queries that measured BRDF (a MERL table or an RGL file, as an
// AnyBrdf) and material columns are refused. With `file`
// (a `.brdf` file), the same: eval is its GLSL's value (all rows in one batch), sample and pdf are
// its table's sampler, with the weight f·cos/pdf from the GLSL's f at the sampled direction, and
// albedo estimates the GLSL's albedo with that sampler. With `openpbr` (--model openpbr), the
// material columns are OpenPBR Surface's parameters by their own names (a colour as NAME_r,
// NAME_g, NAME_b; missing ones take the specification's defaults; ranges as openpbr.h).
int64_t run_brdf_batch(BrdfQuery query, const BrdfOptions& options, std::istream& in,
                       const std::string& source_name, std::ostream& out, const AnyBrdf* measured = nullptr,
                       const AlbedoBatch& albedo = {}, const FileBrdf* file = nullptr, bool openpbr = false);

}  // namespace facet
