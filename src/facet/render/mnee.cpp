// facet/render/mnee.cpp — see mnee.h.
#include "facet/render/mnee.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "facet/bsdf/fresnel.h"
#include "facet/math/numeric.h"

namespace facet {

namespace {

// Double precision throughout the solve: Newton's residual reaches 1e-12 and the central
// differences of the geometry term keep eight digits.
struct D3 {
  double x = 0, y = 0, z = 0;
};
D3 d3(Vec3 v) { return {v.x, v.y, v.z}; }
Vec3 f3(D3 v) { return {float(v.x), float(v.y), float(v.z)}; }
D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 operator*(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double norm(D3 a) { return std::sqrt(dot(a, a)); }
D3 unit(D3 a) { return a * (1.0 / norm(a)); }

// The cone around x0 → centre and its gnomonic frame.
struct Cone {
  D3 x0, a, t1, t2;
  bool valid = false;
};

Cone cone_of(const CausticSphere& s, Vec3 x0) {
  Cone c;
  c.x0 = d3(x0);
  const D3 to = d3(s.center) - c.x0;
  const double d = norm(to), r = double(s.radius);
  if (!(d > r * (1 + 1e-9))) return c;  // x0 on or inside the sphere
  c.a = to * (1.0 / d);
  // Any unit vector not along a, then Gram–Schmidt: the frame only has to be fixed for one solve.
  const D3 helper = std::abs(c.a.x) < 0.9 ? D3{1, 0, 0} : D3{0, 1, 0};
  c.t1 = unit(cross(c.a, helper));
  c.t2 = cross(c.a, c.t1);
  c.valid = true;
  return c;
}

D3 direction_of(const Cone& c, double u, double v) { return unit(c.a + c.t1 * u + c.t2 * v); }

// The refracted path in double: entry x1, inside d1, exit x2, leaving d2, and both cosines.
struct Traced {
  D3 x1, d1, x2, d2;
  double cos_entry = 0, cos_exit = 0;  // outside the glass, at x1 and at x2
  bool valid = false;
};

Traced trace(const CausticSphere& s, D3 x0, D3 d0) {
  Traced t;
  const D3 c = d3(s.center);
  const double r = double(s.radius), eta = double(s.eta);
  const D3 oc = x0 - c;
  const double b = dot(oc, d0), cc = dot(oc, oc) - r * r;
  const double disc = b * b - cc;
  if (!(cc > 0) || !(disc > 0)) return t;
  const double t1 = -b - std::sqrt(disc);
  if (!(t1 > 0)) return t;
  t.x1 = x0 + d0 * t1;
  const D3 n1 = (t.x1 - c) * (1.0 / r);
  const double ci = -dot(d0, n1);
  if (!(ci > 0)) return t;
  const double k1 = 1 - (1 - ci * ci) / (eta * eta);  // entering: never total reflection
  t.d1 = unit(d0 * (1 / eta) + n1 * (ci / eta - std::sqrt(std::max(0.0, k1))));
  // Through the sphere: the chord from x1 along d1 ends at x2 = x1 + 2(−n1·d1) r d1.
  const double chord = -2 * r * dot(n1, t.d1);
  if (!(chord > 0)) return t;
  t.x2 = t.x1 + t.d1 * chord;
  const D3 n2 = (t.x2 - c) * (1.0 / r);
  const double cin = dot(t.d1, n2);
  const double k2 = 1 - eta * eta * (1 - cin * cin);
  if (!(cin > 0) || !(k2 > 0)) return t;  // total internal reflection (not on a sphere; kept for safety)
  t.d2 = unit(t.d1 * eta - n2 * (eta * cin - std::sqrt(k2)));
  t.cos_entry = ci, t.cos_exit = dot(t.d2, n2);
  t.valid = true;
  return t;
}

// A traced path's fields: the vertices in float, the Fresnel transmittances, the absorption.
void fill_path(const CausticSphere& s, const Traced& p, Vec3 d0, CausticPath* out) {
  out->d0 = d0;
  out->x1 = f3(p.x1), out->x2 = f3(p.x2), out->d1 = f3(p.d1), out->d2 = f3(p.d2);
  const float f_in = F_dielectric(float(p.cos_entry), s.eta), f_out = F_dielectric(float(p.cos_exit), s.eta);
  const Rgb t_in = s.transmission * (1 - f_in), t_out = s.transmission * (1 - f_out);
  out->refraction_probability = s.glass_weight * (1 - f_in) * s.glass_weight * (1 - f_out);
  const float inside = float(norm(p.x2 - p.x1));
  const Rgb a = s.absorption;
  out->throughput = t_in * t_out * Rgb(std::exp(-a.r * inside), std::exp(-a.g * inside), std::exp(-a.b * inside));
}

// The unit direction from the traced path's exit towards the target.
D3 towards_target(const CausticTarget& t, const Traced& e) {
  return t.directional ? unit(d3(t.towards)) : unit(d3(t.point) - e.x2);
}

// A solver's answer checked by the tracer: the path leaves towards the target, to 1e-6.
bool leaves_towards(const CausticTarget& t, const Traced& e) {
  const D3 want = towards_target(t, e);
  return dot(e.d2, want) > 0 && !(norm(cross(e.d2, want)) > 1e-6);
}

}  // namespace

bool trace_caustic_path(const CausticSphere& s, Vec3 x0, Vec3 d0, CausticPath* out) {
  const Traced p = trace(s, d3(x0), unit(d3(d0)));
  if (!p.valid) return false;
  fill_path(s, p, normalize(d0), out);
  return true;
}

namespace {

// The plane of the path: every refraction at a sphere keeps the ray in the plane of the ray and
// the centre, so x0, the centre and the target fix it, and the unknown is one number, the path's
// signed impact parameter b (its distance from the centre, the same at entry and exit).
struct PathPlane {
  Cone cone;
  D3 w;         // unit, from the centre towards the target (a directional light: its direction)
  D3 in_plane;  // unit, ⊥ the axis, in the plane: d0(b) = cos γ·a + sin γ·in_plane, sin γ = b/|c − x0|
  D3 normal;    // the plane's normal: the residual is the exit direction's turn about it
  double dist = 0;                                           // |c − x0|
  double target_dist = std::numeric_limits<double>::infinity();  // |x3 − c|; infinity for a direction
  double sin_theta = 0;                                      // of the angle Θ from the axis a to w
  bool valid = false;
};

PathPlane plane_of(const CausticSphere& s, Vec3 x0, const CausticTarget& t) {
  PathPlane p;
  p.cone = cone_of(s, x0);
  if (!p.cone.valid) return p;
  if (t.directional) {
    p.w = unit(d3(t.towards));
  } else {
    const D3 q = d3(t.point) - d3(s.center);
    p.target_dist = norm(q);
    if (!(p.target_dist > double(s.radius))) return p;  // a light inside the glass: not this chain
    p.w = q * (1 / p.target_dist);
  }
  const D3 n = cross(p.cone.a, p.w);
  p.sin_theta = norm(n);
  if (!(p.sin_theta > 1e-9)) return p;  // x0, centre and target in a line: a ring of paths (a caustic point)
  p.normal = n * (1 / p.sin_theta);
  p.in_plane = cross(p.normal, p.cone.a);
  p.dist = norm(d3(s.center) - p.cone.x0);
  p.valid = true;
  return p;
}

D3 direction_at(const PathPlane& p, double b) {
  const double sg = b / p.dist, cg = std::sqrt(std::max(0.0, 1 - sg * sg));
  return p.cone.a * cg + p.in_plane * sg;
}

// The residual's sign: how far the exit direction turns past the direction to the target.
bool turn(const CausticSphere& s, const PathPlane& p, const CausticTarget& t, double b, double* f, Traced* out = nullptr) {
  const Traced e = trace(s, p.cone.x0, direction_at(p, b));
  if (!e.valid) return false;
  const D3 want = towards_target(t, e);
  *f = dot(cross(e.d2, want), p.normal);
  if (out) *out = e;
  return dot(e.d2, want) > 0 || out == nullptr;
}

}  // namespace

bool solve_caustic_path(const CausticSphere& s, Vec3 x0, const CausticTarget& t, float seed, CausticPath* out) {
  const PathPlane pl = plane_of(s, x0, t);
  if (!pl.valid) return false;
  const double r = double(s.radius), lim = r * (1 - 1e-9);
  double b = std::clamp(double(seed), -1.0, 1.0) * r, f = 0;
  if (!turn(s, pl, t, b, &f)) return false;
  // Newton's method in b, the derivative by central differences; a step past the sphere's rim is
  // halved, and a residual that does not fall fast enough to converge ends the solve.
  bool converged = std::abs(f) < 1e-11;
  for (int it = 0; it < 24 && !converged; ++it) {
    const double h = 1e-7 * r;
    double fp = 0, fm = 0;
    const double bp = std::min(b + h, lim), bm = std::max(b - h, -lim);
    if (!turn(s, pl, t, bp, &fp) || !turn(s, pl, t, bm, &fm) || !(bp > bm)) return false;
    const double df = (fp - fm) / (bp - bm);
    if (!(std::abs(df) > 1e-300)) return false;
    double step = -f / df;
    bool moved = false;
    for (int k = 0; k < 8; ++k, step *= 0.5) {
      const double nb = std::clamp(b + step, -lim, lim);
      double nf = 0;
      if (turn(s, pl, t, nb, &nf) && std::abs(nf) < std::abs(f)) {
        b = nb, f = nf, moved = true;
        break;
      }
    }
    if (!moved) return false;
    converged = std::abs(f) < 1e-11;
  }
  if (!converged) return false;
  return finish_caustic_path(s, x0, t, f3(direction_at(pl, b)), out);
}

bool finish_caustic_path(const CausticSphere& s, Vec3 x0, const CausticTarget& t, Vec3 d0_in, CausticPath* out) {
  const Cone c = cone_of(s, x0);
  if (!c.valid) return false;
  const D3 d0 = unit(d3(d0_in));
  const Traced e = trace(s, c.x0, d0);
  if (!e.valid) return false;
  if (!leaves_towards(t, e)) return false;
  fill_path(s, e, f3(d0), out);
  // The generalised geometry term over the whole (two-dimensional) neighbourhood of the path:
  // central differences of the traced map in the cone's gnomonic coordinates (u, v).
  const double ca = dot(d0, c.a), u = dot(d0, c.t1) / ca, v = dot(d0, c.t2) / ca;
  const double h = 1e-5 * std::max(1.0, std::hypot(u, v));
  const double gnomonic = std::pow(1 + u * u + v * v, -1.5);  // dω0 / (du dv)
  D3 pu, mu, pv, mv;
  if (t.directional) {
    out->distance = std::numeric_limits<float>::infinity();
    const auto d2_at = [&](double uu, double vv, D3* d) {
      const Traced q = trace(s, c.x0, direction_of(c, uu, vv));
      *d = q.d2;
      return q.valid;
    };
    if (!d2_at(u + h, v, &pu) || !d2_at(u - h, v, &mu) || !d2_at(u, v + h, &pv) || !d2_at(u, v - h, &mv)) return false;
  } else {
    const D3 x3 = d3(t.point);
    out->distance = float(norm(x3 - e.x2));
    const D3 m = e.d2;  // the plane through x3 across the exit ray
    const auto land = [&](double uu, double vv, D3* q) {
      const Traced g = trace(s, c.x0, direction_of(c, uu, vv));
      if (!g.valid) return false;
      const double cosm = dot(g.d2, m);
      if (!(cosm > 0)) return false;
      *q = g.x2 + g.d2 * (dot(x3 - g.x2, m) / cosm);
      return true;
    };
    if (!land(u + h, v, &pu) || !land(u - h, v, &mu) || !land(u, v + h, &pv) || !land(u, v - h, &mv)) return false;
  }
  const double area = norm(cross((pu - mu) * (0.5 / h), (pv - mv) * (0.5 / h)));
  if (!(area > 0)) return false;  // on a caustic: the density of paths is infinite there
  out->geometry = gnomonic / area;
  return std::isfinite(out->geometry);
}

namespace {

// The closed form of a path's turn in its plane. A ray of signed impact parameter L (its angular
// momentum about the plane's normal, the same outside the sphere before and after it) is turned
// towards the centre by δ(|L|) = 2(asin(|L|/R) − asin(|L|/(ηR))) (two refractions of equal
// angles); it leaves x0 at −asin(L/D0) from the axis a and arrives at asin(L/D3) from c → x3. The
// angle Θ ∈ [0, π] from a to w = (x3 − c)/D3 is then g(L) = sgn(L)·δ(|L|) − A(L), A(L) =
// asin(L/D0) + asin(L/D3): every solution is a root of h(L) = Θ (L > 0) or h(L) = −Θ (L < 0) on
// [0, R], h = δ − A. δ and A increase with L and so do their derivatives, which bounds h and h'
// on any interval by the values at its ends: the roots are isolated by bisection of [0, R] where
// the bounds admit one and h is not known to be monotone, then found by safeguarded Newton steps.
struct TurnFunction {
  double R, eta, D0, D3;  // D3 = infinity for a directional light
  double delta(double L) const { return 2 * (std::asin(std::min(1.0, L / R)) - std::asin(L / (eta * R))); }
  double ddelta(double L) const {
    const double a = R * R - L * L;
    return a > 0 ? 2 * (1 / std::sqrt(a) - 1 / std::sqrt(eta * eta * R * R - L * L)) : std::numeric_limits<double>::infinity();
  }
  double A(double L) const { return std::asin(L / D0) + (std::isinf(D3) ? 0.0 : std::asin(L / D3)); }
  double dA(double L) const { return 1 / std::sqrt(D0 * D0 - L * L) + (std::isinf(D3) ? 0.0 : 1 / std::sqrt(D3 * D3 - L * L)); }
  double h(double L) const { return delta(L) - A(L); }
};

// h and its parts at one L: δ, A and their derivatives.
struct TurnAt {
  double L, d, a, dd, da;
  double h() const { return d - a; }
};

struct RootSearch {
  const TurnFunction& f;
  double target;
  double* roots;
  int max_roots, count = 0;

  TurnAt at(double L) const { return {L, f.delta(L), f.A(L), f.ddelta(L), f.dA(L)}; }

  // The root of the monotone h − target between lo and hi (a sign change): Newton, kept inside
  // the bracket by bisection.
  double refine(double lo, double hi, double flo, double fhi) const {
    double x = lo - flo * (hi - lo) / (fhi - flo);  // the secant through the bracket first
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    for (int it = 0; it < 60; ++it) {
      const double fx = f.h(x) - target;
      if (fx == 0) return x;
      if ((fx < 0) == (flo < 0)) lo = x, flo = fx;
      else hi = x;
      const double d = f.ddelta(x) - f.dA(x);
      double nx = std::isfinite(d) && d != 0 ? x - fx / d : 0.5 * (lo + hi);
      if (!(nx > lo && nx < hi)) nx = 0.5 * (lo + hi);
      if (std::abs(nx - x) < 1e-10 * f.R || hi - lo < 1e-10 * f.R) return nx;
      x = nx;
    }
    return x;
  }

  void search(const TurnAt& lo, const TurnAt& hi, int depth) {
    if (count >= max_roots) return;
    // h on [lo, hi] lies in [δ(lo) − A(hi), δ(hi) − A(lo)]; h' in [δ'(lo) − A'(hi), δ'(hi) − A'(lo)].
    if (target < lo.d - hi.a || target > hi.d - lo.a) return;
    const bool monotone = lo.dd - hi.da > 0 || hi.dd - lo.da < 0;
    if (monotone || depth >= 16) {
      const double flo = lo.h() - target, fhi = hi.h() - target;
      if (flo == 0) roots[count++] = lo.L;
      else if ((flo < 0) != (fhi < 0)) roots[count++] = refine(lo.L, hi.L, flo, fhi);
      return;  // (at the depth limit: a pair of roots closer than R/2^16 is a fold, measure zero)
    }
    const TurnAt mid = at(0.5 * (lo.L + hi.L));
    search(lo, mid, depth + 1);
    search(mid, hi, depth + 1);
  }
};

}  // namespace

int caustic_paths(const CausticSphere& s, Vec3 x0, const CausticTarget& t, CausticPath* out, int max_paths) {
  const PathPlane pl = plane_of(s, x0, t);
  if (!pl.valid || max_paths <= 0) return 0;
  const double theta = std::atan2(pl.sin_theta, dot(pl.cone.a, pl.w));
  const TurnFunction f{double(s.radius), std::max(1.0, double(s.eta)), pl.dist, pl.target_dist};
  // The whole range first, without the search: h ∈ [−A(R), δ(R)] on [0, R].
  const double R = f.R * (1 - 1e-12);
  const TurnAt zero{0, 0, 0, f.ddelta(0), f.dA(0)}, rim{R, f.delta(R), f.A(R), f.ddelta(R), f.dA(R)};
  if (theta > rim.d && theta > rim.a) return 0;  // neither Θ ≤ δ(R) nor −Θ ≥ −A(R)
  double roots[8];
  int count = 0;
  for (const double target : {theta, -theta}) {  // L > 0, then L < 0
    RootSearch rs{f, target, roots + count, 4};
    rs.search(zero, rim, 0);
    for (int k = 0; k < rs.count; ++k) roots[count + k] *= target > 0 ? 1 : -1;
    count += rs.count;
  }
  int found = 0;
  for (int k = 0; k < count && found < max_paths; ++k) {
    // A root L is the path leaving x0 at −asin(L/D0) from the axis: b = −L in the plane's terms.
    const double L = roots[k];
    const D3 d0 = direction_at(pl, -L);
    const Traced e = trace(s, pl.cone.x0, d0);
    if (!e.valid || !leaves_towards(t, e)) continue;  // the tracer confirms the root
    CausticPath& p = out[found];
    fill_path(s, e, f3(d0), &p);
    // The geometry term from the path's symmetry about the axis x0 → c: per (L, φ), φ the turn
    // about that axis, dω0 = |L| dL dφ/(D0 √(D0² − L²)); the exit direction ψ(L) turns by
    // ψ' = δ'(|L|) − 1/√(D0² − L²) in the plane and the target moves by D3 sin Θ dφ across it, so
    // dA⊥ = |D3 cos β ψ' − 1| dL · D3 sin Θ dφ (cos β = √(1 − L²/D3²)); a directional light's
    // dω_exit = |ψ'| dL · sin Θ dφ.
    const double aL = std::abs(L);
    const double psi = f.ddelta(aL) - 1 / std::sqrt(f.D0 * f.D0 - L * L);
    const double domega0 = aL / (f.D0 * std::sqrt(f.D0 * f.D0 - L * L));
    double dtarget;
    if (t.directional) {
      p.distance = std::numeric_limits<float>::infinity();
      dtarget = std::abs(psi) * pl.sin_theta;
    } else {
      p.distance = float(norm(d3(t.point) - e.x2));
      const double cos_b = std::sqrt(std::max(0.0, 1 - (L / f.D3) * (L / f.D3)));
      dtarget = std::abs(f.D3 * cos_b * psi - 1) * f.D3 * pl.sin_theta;
    }
    if (!(dtarget > 0)) continue;  // on the caustic itself
    p.geometry = domega0 / dtarget;
    if (std::isfinite(p.geometry)) ++found;
  }
  return found;
}

}  // namespace facet
