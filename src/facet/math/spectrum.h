// facet/math/spectrum.h — reflectance spectra to facet's linear Rec. 709 RGB, for the measured data
// that come as spectra (the RGL database's `*_spec.bsdf`).
//
// The convention: a reflectance spectrum ρ(λ) is the colour of the surface lit by CIE standard
// illuminant D65 (Rec. 709's white) and seen by the CIE 1931 2° standard observer,
//   XYZ = Σ ρ(λ) S_D65(λ) (x̄, ȳ, z̄)(λ) / Σ S_D65(λ) ȳ(λ),   RGB = M_709 · XYZ,
// summed over the CIE's 5 nm tables, 380–780 nm (CIE 015:2004, Tables T.1 and T.4). The tables'
// rounding leaves ρ ≡ 1 at (0.9998, 1.0001, 1.0003)-ish rather than white, so each channel is then
// divided by its value for ρ ≡ 1: a constant spectrum is exactly grey, whatever its wavelengths.
// A spectrum given at a few wavelengths is linear between them and constant beyond its ends.
//
//   cie1931_xyz(nm)              the colour-matching functions (x̄, ȳ, z̄), linear between the 5 nm
//                                 rows, 0 outside 380–780 nm
//   cie_d65(nm)                  illuminant D65's relative power (100 at 560 nm), likewise
//   xyz_to_rec709(xyz)           linear Rec. 709 / sRGB primaries, D65 white (IEC 61966-2-1)
//   reflectance_rgb_weights(λs)  per sample wavelength, the RGB weight of its value: the RGB of a
//                                 spectrum given at λs is Σ_k weights[k] · values[k] (linear, so
//                                 tables of spectra convert node by node)
#pragma once

#include <span>
#include <vector>

#include "facet/math/color.h"
#include "facet/math/vec.h"

namespace facet {

Vec3 cie1931_xyz(double nm);
double cie_d65(double nm);
Vec3 xyz_to_rec709(Vec3 xyz);
// Throws std::invalid_argument unless the wavelengths are finite and increasing.
std::vector<Rgb> reflectance_rgb_weights(std::span<const float> wavelengths_nm);

}  // namespace facet
