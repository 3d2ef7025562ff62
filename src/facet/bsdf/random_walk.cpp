// facet/bsdf/random_walk.cpp — see random_walk.h. In double precision: it is a reference.
#include "facet/bsdf/random_walk.h"

#include <algorithm>
#include <cmath>

#include "facet/bsdf/fresnel.h"

namespace facet {

namespace {

struct V {
  double x, y, z;
};
V operator+(V a, V b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V operator*(double s, V a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(V a, V b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V normalized(V a) { return (1 / std::sqrt(dot(a, a))) * a; }

// Smith's Λ of GGX for a direction pointing up (w.z > 0); 0 at the pole.
double lambda_up(V w, double alpha) {
  const double t2 = (w.x * w.x + w.y * w.y) / (w.z * w.z);
  return 0.5 * (std::sqrt(1 + alpha * alpha * t2) - 1);
}

// Uniform heights in [−1, 1]: C1(h) = P(height ≤ h).
double c1(double h) { return std::clamp(0.5 * (h + 1), 0.0, 1.0); }
double inv_c1(double u) { return std::clamp(2 * u - 1, -1.0, 1.0); }

// A GGX normal visible from w (any w, above or below the horizon), density ⟨w·m⟩ D(m) over the
// visible area: in the stretched space the visible normals of the unit hemisphere are w + s,
// s uniform on the part of the unit sphere with (w + s).z > 0 (a spherical cap).
V visible_normal(V w, double alpha, double u1, double u2) {
  const V ws = normalized({alpha * w.x, alpha * w.y, w.z});
  const double phi = 2 * 3.14159265358979323846 * u1;
  const double z = (1 - u2) * (1 + ws.z) - ws.z;
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  const V h = V{s * std::cos(phi), s * std::sin(phi), z} + ws;
  return normalized({alpha * h.x, alpha * h.y, std::max(h.z, 0.0)});
}

}  // namespace

DielectricWalk dielectric_walk(Vec3 wo_f, float alpha_f, float eta_f, Pcg32& rng, int max_order) {
  const double alpha = alpha_f;
  // Local frame of the side the particle is on: z towards that side's medium, heights mirrored
  // with it (side = +1 above the interface, −1 below). d is the travel direction, h the height.
  int side = 1;
  V d = {-double(wo_f.x), -double(wo_f.y), -double(wo_f.z)};
  double h = 1;  // the top of the microsurface: C1 = 1, nothing above can block
  DielectricWalk out;
  for (int order = 0; order <= max_order; ++order) {
    // 1. Where does the ray next meet the microsurface? Going up it may leave: the probability of
    //    no intersection above h is C1(h)^Λ; otherwise P(no hit up to h') = (C1(h)/C1(h'))^Λ, with
    //    Λ = −1 − Λ(−d) < 0 for a ray going down (Heitz 2016, eqs. 34–35).
    const double u = rng.next_double();
    if (d.z > 0) {
      const double lam = lambda_up(d, alpha);
      const double g1 = std::pow(c1(h), lam);
      if (u >= 1 - g1) {
        const V wi = {d.x, d.y, side * d.z};
        const double n = std::sqrt(dot(wi, wi));
        out.wi = {float(wi.x / n), float(wi.y / n), float(wi.z / n)};
        out.order = order;
        out.valid = true;
        return out;
      }
      h = inv_c1(c1(h) / std::pow(1 - u, 1 / lam));
    } else if (d.z < 0) {
      const double lam = -1 - lambda_up({-d.x, -d.y, -d.z}, alpha);
      h = inv_c1(c1(h) / std::pow(1 - u, 1 / lam));
    }
    // 2. A normal visible from where the ray comes, reflection with the Fresnel probability, else
    //    refraction into the other medium (η relative: far side over near side).
    const V w = -1.0 * d;
    const V m = visible_normal(w, alpha, rng.next_double(), rng.next_double());
    const double c = dot(w, m);
    if (!(c > 0)) continue;  // rounding at grazing incidence: draw again at the same height
    const double eta = side > 0 ? double(eta_f) : 1 / double(eta_f);
    const double F = F_dielectric(float(c), float(eta));
    if (rng.next_double() < F) {
      d = normalized((2 * c) * m + d);
    } else {
      const double s2t = (1 - c * c) / (eta * eta);
      const double ct = std::sqrt(std::max(0.0, 1 - s2t));
      const V t = normalized((c / eta - ct) * m + (-1 / eta) * w);
      // Into the other side's frame: z and heights mirror.
      d = {t.x, t.y, -t.z};
      h = -h;
      side = -side;
    }
  }
  return out;
}

}  // namespace facet
