// tests/math/spectrum_test.cpp — spectra to linear Rec. 709 (math/spectrum.h): the CIE tables
// against the numbers CIE 015 states for them (D65's white point, the spectral locus, the
// equal-energy white), the XYZ → Rec. 709 matrix against the primaries and IEC 61966-2-1's
// rounding, and the weights: a constant spectrum grey on any wavelengths, a spectrum given at a few
// wavelengths equal to the same spectrum summed over the 5 nm table directly.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "facet/math/spectrum.h"

namespace facet {
namespace {

// Σ over the 5 nm rows of f(λ) S(λ) (x̄, ȳ, z̄)(λ) / Σ S ȳ.
template <class F>
Vec3 tristimulus(F rho, bool d65 = true) {
  double x = 0, y = 0, z = 0, n = 0;
  for (double nm = 380; nm <= 780; nm += 5) {
    const double s = d65 ? cie_d65(nm) : 1.0;
    const Vec3 c = cie1931_xyz(nm);
    x += rho(nm) * s * c.x, y += rho(nm) * s * c.y, z += rho(nm) * s * c.z, n += s * c.y;
  }
  return {float(x / n), float(y / n), float(z / n)};
}

TEST(Spectrum, TheTablesGiveTheCiesWhitePointsAndLocus) {
  // CIE 015:2004 Table T.3: D65's white from the 5 nm tables, X = 95.04, Z = 108.88 (Y = 100).
  const Vec3 d65 = tristimulus([](double) { return 1.0; });
  EXPECT_NEAR(d65.x, 0.9504, 1e-4);
  EXPECT_NEAR(d65.z, 1.0888, 1e-4);
  // Illuminant E: the three functions have equal integrals (its white is x = y = 1/3).
  const Vec3 e = tristimulus([](double) { return 1.0; }, false);
  EXPECT_NEAR(e.x, 1.0, 2e-4);
  EXPECT_NEAR(e.z, 1.0, 2e-4);
  // The spectral locus (CIE 015 Table T.4's x, y) at 450, 520 and 600 nm.
  const auto xy = [](double nm) {
    const Vec3 c = cie1931_xyz(nm);
    return std::pair<double, double>(c.x / (c.x + c.y + c.z), c.y / (c.x + c.y + c.z));
  };
  EXPECT_NEAR(xy(450).first, 0.1566, 1e-4);
  EXPECT_NEAR(xy(450).second, 0.0177, 1e-4);
  EXPECT_NEAR(xy(520).first, 0.0743, 1e-4);
  EXPECT_NEAR(xy(520).second, 0.8338, 1e-4);
  EXPECT_NEAR(xy(600).first, 0.6270, 1e-4);
  EXPECT_NEAR(xy(600).second, 0.3725, 1e-4);
  EXPECT_EQ(cie_d65(560), 100.0);
  EXPECT_NEAR(cie_d65(562.5), 0.5 * (100.0 + 98.1671), 1e-9) << "linear between rows";
  EXPECT_EQ(cie1931_xyz(300).y, 0.0f);
  EXPECT_EQ(cie1931_xyz(900).x, 0.0f);
}

TEST(Spectrum, TheMatrixMapsThePrimariesAndWhite) {
  // D65's white (x 0.3127, y 0.3290) is RGB (1, 1, 1); each primary (x, y) with its luminance
  // (the matrix inverse's middle row, 0.2126, 0.7152, 0.0722) is one channel.
  const auto xyz = [](double x, double y, double Y) { return Vec3{float(x / y * Y), float(Y), float((1 - x - y) / y * Y)}; };
  const Vec3 w = xyz_to_rec709(xyz(0.3127, 0.3290, 1.0));
  EXPECT_NEAR(w.x, 1.0, 1e-6);
  EXPECT_NEAR(w.y, 1.0, 1e-6);
  EXPECT_NEAR(w.z, 1.0, 1e-6);
  const Vec3 r = xyz_to_rec709(xyz(0.64, 0.33, 0.212639)), g = xyz_to_rec709(xyz(0.30, 0.60, 0.715169)),
             b = xyz_to_rec709(xyz(0.15, 0.06, 0.072192));
  EXPECT_NEAR(r.x, 1.0, 1e-5); EXPECT_NEAR(r.y, 0.0, 1e-5); EXPECT_NEAR(r.z, 0.0, 1e-5);
  EXPECT_NEAR(g.x, 0.0, 1e-5); EXPECT_NEAR(g.y, 1.0, 1e-5); EXPECT_NEAR(g.z, 0.0, 1e-5);
  EXPECT_NEAR(b.x, 0.0, 1e-5); EXPECT_NEAR(b.y, 0.0, 1e-5); EXPECT_NEAR(b.z, 1.0, 1e-5);
  // IEC 61966-2-1's four-place matrix, first row: 3.2406 −1.5372 −0.4986.
  const Vec3 x1 = xyz_to_rec709({1, 0, 0}), y1 = xyz_to_rec709({0, 1, 0}), z1 = xyz_to_rec709({0, 0, 1});
  EXPECT_NEAR(x1.x, 3.2406, 5e-4); EXPECT_NEAR(y1.x, -1.5372, 5e-4); EXPECT_NEAR(z1.x, -0.4986, 5e-4);
}

Rgb weighted(const std::vector<Rgb>& w, const std::vector<float>& values) {
  Rgb out;
  for (size_t k = 0; k < w.size(); ++k) out += w[k] * values[k];
  return out;
}

TEST(Spectrum, ReflectanceWeights) {
  // A constant spectrum is grey, exactly (the channel normalisation), at any wavelengths.
  std::vector<std::vector<float>> grids = {{550}, {400, 700}, {}, {}};
  for (float nm = 380; nm <= 780; nm += 10) grids[2].push_back(nm);
  for (float nm = 360; nm <= 1000; nm += 4) grids[3].push_back(nm);
  for (const auto& nm : grids) {
    const Rgb c = weighted(reflectance_rgb_weights(nm), std::vector<float>(nm.size(), 0.37f));
    EXPECT_NEAR(c.r, 0.37, 1e-6); EXPECT_NEAR(c.g, 0.37, 1e-6); EXPECT_NEAR(c.b, 0.37, 1e-6);
  }
  // A ramp given at its two ends is the ramp at every row: the weights equal the sums over the
  // table, normalised by the white's RGB.
  const auto ramp = [](double nm) { return (nm - 380) / 400; };
  const Vec3 white = xyz_to_rec709(tristimulus([](double) { return 1.0; }));
  const Vec3 direct = xyz_to_rec709(tristimulus(ramp));
  const Rgb c = weighted(reflectance_rgb_weights(std::vector<float>{380, 780}), {0, 1});
  EXPECT_NEAR(c.r, direct.x / white.x, 1e-5);
  EXPECT_NEAR(c.g, direct.y / white.y, 1e-5);
  EXPECT_NEAR(c.b, direct.z / white.z, 1e-5);
  EXPECT_GT(c.r, c.g);
  EXPECT_GT(c.g, c.b);
  // The normalisation it corrects is the tables' rounding, not a colour cast.
  EXPECT_NEAR(white.x, 1.0, 2e-3); EXPECT_NEAR(white.y, 1.0, 2e-3); EXPECT_NEAR(white.z, 1.0, 2e-3);
  // Reflecting only long waves is red; only short, blue.
  const Rgb red = weighted(reflectance_rgb_weights(std::vector<float>{380, 595, 605, 780}), {0, 0, 1, 1});
  EXPECT_GT(red.r, 5 * red.g);
  const Rgb blue = weighted(reflectance_rgb_weights(std::vector<float>{380, 475, 485, 780}), {1, 1, 0, 0});
  EXPECT_GT(blue.b, 5 * blue.r);
  EXPECT_THROW(reflectance_rgb_weights(std::vector<float>{500, 500}), std::invalid_argument);
  EXPECT_THROW(reflectance_rgb_weights(std::vector<float>{}), std::invalid_argument);
  EXPECT_THROW(reflectance_rgb_weights(std::vector<float>{500, std::nanf("")}), std::invalid_argument);
}

}  // namespace
}  // namespace facet
