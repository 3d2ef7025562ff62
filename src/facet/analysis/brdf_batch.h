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
// with 9 significant digits; a failed sample has pdf 0 and w 0 (and wi 0, 0, 0).
//
// Any problem — an unknown, duplicated or missing column, a malformed number, NaN, a value out of
// range, a row with the wrong number of fields — throws InputError with
// "<source>:<line>:<column>: ..." and the column's name. Blank lines are skipped.
#pragma once

#include <iosfwd>
#include <string>

#include "facet/bsdf/disney.h"
#include "facet/bsdf/merl.h"

namespace facet {

enum class BrdfQuery { eval, sample, pdf };

// Processes every row of `in` and writes the results to `out`; returns the number of rows.
// Output is written row by row: callers that must not leave partial output (a file) write to a
// buffer and publish it only on success.
// With `measured`, every row queries that MERL BRDF and material columns are refused.
int64_t run_brdf_batch(BrdfQuery query, const BrdfOptions& options, std::istream& in,
                       const std::string& source_name, std::ostream& out, const MerlBrdf* measured = nullptr);

}  // namespace facet
