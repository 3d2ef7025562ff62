// facet/analysis/chi2.h — Pearson's χ² goodness-of-fit test of a direction sampler against the
// density it claims, as pbrt and Mitsuba test their warps and BSDFs.
//
// The sphere is parametrised by (u, v) ∈ [0, 1]² and cut into a grid of cells. Samples are
// counted per cell; the expected count of a cell is n·∫cell pdf(ω(u, v)) |∂ω/∂(u, v)| du dv by
// composite Simpson quadrature. Cells expecting fewer than 5 samples are pooled, and the
// statistic is compared with the χ² distribution with (cells − 1) degrees of freedom. Several
// tests at significance α are corrected together with Šidák: each must reach 1 − (1 − α)^(1/k).
//
//   Chi2Param          how (u, v) maps to a direction:
//     cos_theta_hemisphere   u = 1 − cosθ (uniform in solid angle), v = φ/2π
//     cos_theta_sphere       u = (1 − cosθ)/2, v = φ/2π
//     log_theta_hemisphere   θ grows exponentially in u: cells shrink towards the pole, so that
//                            the sharp lobes of small α (0.001) still spread over many cells
//     log_theta_sphere       the same to θ = π
//   Chi2Domain         a parametrisation, optionally of the half vector h of wi about a fixed wo
//                      (wi = reflect(wo, h), Jacobian 4 wo·h): every BRDF lobe, however sharp,
//                      is smooth there; for the transmitted half of a BSDF, of the generalised
//                      half vector (wi = refract(wo, h, η)) or of a sheet's mirrored reflection
//   chi2_test(...)     runs the test; Chi2Result has the statistic, dof, p-value, the quadrature
//                      integral of the pdf, the fraction of failed samples and a verdict
//   chi2_sidak_threshold(alpha, tests)
//   gamma_q(a, x)      regularised upper incomplete gamma function, Q(a, x) = Γ(a, x)/Γ(a)
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "facet/math/vec.h"
#include "facet/sampling/pcg32.h"

namespace facet {

enum class Chi2Param { cos_theta_hemisphere, cos_theta_sphere, log_theta_hemisphere, log_theta_sphere };

struct Chi2Domain {
  Chi2Domain() = default;
  Chi2Domain(Chi2Param p, std::optional<Vec3> reflect) : param(p), reflect_wo(reflect) {}
  Chi2Param param = Chi2Param::cos_theta_hemisphere;
  std::optional<Vec3> reflect_wo;  // when set: cells are in h, directions are reflect(wo, h)
  // With reflect_wo, mirror maps h to reflect(wo, h) mirrored through the surface: the lower
  // hemisphere, where a thin sheet's transmission is its reflection's image.
  bool mirror = false;
  // Without reflect_wo: the cells are about this pole (log_theta_sphere: dense near it, over the
  // whole sphere) and only the lower hemisphere (z < 0) is the domain — a BSDF's refracted lobe,
  // about the smooth interface's refraction direction, however narrow an index near 1 makes it.
  std::optional<Vec3> pole;
};

struct Chi2Config {
  int u_cells = 32;
  int v_cells = 64;
  int simpson_steps = 8;      // per cell and axis (even)
  double min_expected = 5.0;  // cells expecting fewer samples are pooled
  double significance = 0.01;
  int num_tests = 1;  // for the Šidák correction
};

struct Chi2Result {
  double statistic = 0;
  int dof = 0;
  double p_value = 0;
  double threshold = 0;       // the corrected significance the p-value is compared with
  double pdf_integral = 0;    // ∫ pdf over the domain, by the same quadrature
  double failed_fraction = 0; // samples the sampler reported as failed
  bool passed = false;
  std::string message;        // why it failed, or a summary
};

// sampler(rng) returns a direction, or nullopt for a failed sample; pdf(ω) its density.
using DirectionSampler = std::function<std::optional<Vec3>(Pcg32&)>;
using DirectionPdf = std::function<double(Vec3)>;

Chi2Result chi2_test(const Chi2Domain& domain, const DirectionSampler& sampler,
                     const DirectionPdf& pdf, int64_t sample_count, uint64_t seed,
                     const Chi2Config& config = {});

double chi2_sidak_threshold(double significance, int num_tests);
double gamma_q(double a, double x);

// The domain's map from (u, v) to a direction and its Jacobian |∂ω/∂(u, v)|; a Jacobian of 0
// marks (u, v) with no direction (a half vector facing away from wo, or wi below the horizon).
Vec3 chi2_domain_to_direction(const Chi2Domain& d, double u, double v, double* jacobian);
// The inverse; nullopt where the direction is outside the domain.
std::optional<Vec2> chi2_direction_to_domain(const Chi2Domain& d, Vec3 w);

}  // namespace facet
