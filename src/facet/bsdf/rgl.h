// facet/bsdf/rgl.h — measured BRDFs of the RGL material database (Dupuy & Jakob 2018, "An
// Adaptive Parameterization for Efficient Material Acquisition and Rendering"): the `.bsdf`
// tensor files pbrt-v4 (MeasuredBxDF) and Mitsuba 3 (`measured`) load, read and evaluated as the
// paper defines them.
//
// The model. With wo the view (the direction the tables are parameterised by) and wi the light,
// wm their half vector and u(θ, φ) = (√(θ / (π/2)), (φ + π) / 2π) the square of directions:
//   f(wo, wi) = R(s) D(u(wm)) / (4 σ(u(wo)) cos θi),  s = V⁻¹(u(wm); wo)
// D is the NDF and σ the projected microfacet area, tabulated over u; V is the warp of the unit
// square onto u(wm) distributed as the visible normals seen from wo (a marginal-conditional warp of
// a piecewise-bilinear density, PiecewiseBilinear2D), and R the RGB reflectance tabulated over V's
// domain s — bilinear in s, linear in the view's (φi, θi) nodes. An isotropic file has one φi node;
// wm's azimuth is then taken relative to wo's. Sampling runs the warps forward: u → s by the
// luminance's own warp L, s → u(wm) by V, wi = reflect(wo, wm), with the exact pdf
//   p(wi) = L(s) V(u(wm)) / (4 (wo·wm) · 2π² u_x sin θm)
// (the densities of the two warps and the Jacobians u → wm → wi).
//
//   RglBrdf::load(path)       reads and checks a file: the magic `tensor_file\0`, version, the
//                             field table; every field the model needs, its dtype, shape and that
//                             the shapes agree, offsets inside the file, finite values, sizes
//                             checked before anything is allocated; InputError "<path>: field
//                             '<name>': <what is wrong>" otherwise. RGB files (`rgb`, the
//                             database's `*_rgb.bsdf`) and spectral ones (`spectra` at
//                             `wavelengths`, `*_spec.bsdf`: converted at load, node by node, to
//                             linear Rec. 709 under D65 through the CIE 1931 observer,
//                             math/spectrum.h). A file whose `jacobian` flag is 0 (its reflectance
//                             not divided by the parameterisation's Jacobian, as the database's
//                             files all are) is refused with that reason.
//   eval / sample / pdf / eval_pdf   AnyBrdf's interface, local frame, wo = view
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "facet/bsdf/brdf.h"
#include "facet/math/color.h"
#include "facet/math/vec.h"

namespace facet {

// A density on [0, 1]² given at an nx × ny node grid (bilinear between nodes), one grid per node
// of up to three parameters (interpolated linearly between their node values). With `normalise`
// each grid is scaled to integrate to 1 and the marginal (in y) and conditional (in x) CDFs are
// built for sample and invert. The layout is the tensor file's: data[p0][p1][p2][y][x].
class PiecewiseBilinear2D {
 public:
  static constexpr int kMaxParams = 3;
  PiecewiseBilinear2D() = default;
  PiecewiseBilinear2D(std::vector<float> data, int nx, int ny, std::vector<std::vector<float>> param_nodes, bool normalise);

  float eval(Vec2 p, std::span<const float> params) const;
  struct Result {
    Vec2 p;
    float pdf = 0;
  };
  // u ∈ [0,1)² → the point and its density (pdf 0 where the density is zero everywhere).
  Result sample(Vec2 u, std::span<const float> params) const;
  // The point → the u that sample maps to it, and the density there.
  Result invert(Vec2 p, std::span<const float> params) const;

  int nx() const { return nx_; }
  int ny() const { return ny_; }

 private:
  struct Slices {
    int count = 0;
    std::array<size_t, 1 << kMaxParams> index{};
    std::array<float, 1 << kMaxParams> weight{};
  };
  Slices slices(std::span<const float> params) const;
  float node(size_t slice, int x, int y) const { return data_[slice * size_t(nx_) * size_t(ny_) + size_t(y) * size_t(nx_) + size_t(x)]; }

  int nx_ = 0, ny_ = 0;
  std::vector<float> data_;
  std::vector<std::vector<float>> params_;
  // With normalise: per slice, the marginal CDF at the y nodes (ny), and per slice and row the
  // joint's partial integrals in x at the x nodes (ny × nx, not normalised: lerped between rows).
  // In double: sample and invert compose through the steep warps of glossy data, where a float
  // CDF's rounding moved the pdf by 0.5 %.
  std::vector<double> marginal_cdf_, conditional_cdf_;
};

// Whether a --measured path names an RGL tensor file (".bsdf", any case) rather than MERL's.
bool is_rgl_path(std::string_view path);

class RglBrdf {
 public:
  static RglBrdf load(const std::string& path);
  static RglBrdf parse(std::string_view bytes, const std::string& path);

  const std::string& path() const { return path_; }
  const std::string& description() const { return description_; }
  bool isotropic() const { return isotropic_; }
  bool spectral() const { return spectral_; }
  const std::vector<float>& theta_nodes() const { return theta_i_; }

  Rgb eval(Vec3 wo, Vec3 wi) const;
  BrdfSample sample(Vec3 wo, Vec2 u, float u_lobe) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  EvalPdf eval_pdf(Vec3 wo, Vec3 wi) const;

  // The warps, for tests: u(wm) → s and back at the view (φo, θo).
  const PiecewiseBilinear2D& vndf() const { return vndf_; }
  const PiecewiseBilinear2D& luminance() const { return luminance_; }

 private:
  struct View {
    float phi = 0, theta = 0;  // of wo, φ folded into the file's φi range
    float rotation = 0;        // subtracted from every azimuth to fold wo there
    Vec2 u{};                  // u(wo)
  };
  // What eval and pdf share for one pair: the view, u(wm), the VNDF warp's inverse there.
  struct Lookup {
    View v;
    Vec2 u_wm{};
    PiecewiseBilinear2D::Result inv;
    float sin_m = 0, wo_dot_wm = 0;
  };
  View view(Vec3 wo) const;
  Lookup lookup(Vec3 wo, Vec3 wi) const;
  Rgb f_at(Vec2 s, Vec2 u_wm, const View& v, float cos_i) const;  // R(s) D / (4 σ cos θi)
  float pdf_at(const Lookup& l) const;
  Vec2 u_of_half(Vec3 wm, const View& v) const;
  Rgb reflectance(Vec2 s, const View& v) const;
  float jacobian(Vec2 u_wm, float sin_theta_m, float wo_dot_wm) const;

  std::string path_, description_;
  bool isotropic_ = true, spectral_ = false;
  float phi_period_ = 0;  // 2π / the file's φi symmetry (anisotropic files)
  std::vector<float> theta_i_, phi_i_;
  PiecewiseBilinear2D ndf_, sigma_, vndf_, luminance_, rgb_;
};

}  // namespace facet
