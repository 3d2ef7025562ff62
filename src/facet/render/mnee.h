// facet/render/mnee.h — shadow caustics: manifold next-event estimation (Hanika, Droske, Fascione
// 2015, "Manifold Next Event Estimation") through smooth glass spheres, with every solution found
// (the problem Zeltner, Georgiev, Jakob 2020, "Specular Manifold Sampling", solve statistically
// for general shapes; a sphere's symmetry lets it be solved exactly) and multiple importance
// sampling against the BSDF-sampled caustic paths.
//
// Next-event estimation's shadow ray cannot bend: light reaches a diffuse surface through glass
// only along BSDF-sampled paths that happen to hit the light, which for a small light is rarely
// (fireflies) and for a point light never. A caustic path x0 → x1 → x2 → x3 (x0 the shading
// point, x1 and x2 where it enters and leaves a glass sphere, x3 a point on the light) is fixed
// by Snell's law at x1 and x2; which x1, x2 satisfy it for given x0 and x3 is found here.
//
// The unknown. Refraction at a sphere keeps a ray in the plane of the ray and the centre, so the
// whole path lies in the plane of x0, the centre and x3 (or the directional light's direction),
// and one number fixes it: its signed impact parameter b ∈ (−R, R), the distance of the entry
// ray from the centre (the same for the exit ray). The path is traced from x0 through both
// refractions exactly, in double; the constraint is that it leaves towards x3: the turn of the
// exit direction d2 past normalize(x3 − x2) about the plane's normal is zero (Hanika et al.'s
// constraint, which walks the vertices over the surface, reduced by the sphere to one equation).
//
// The measure: a light sampled by area (pdf_A) is connected with the generalised geometry term
// dω0/dA⊥(x3) — the solid angle at x0 per area at x3 across the exit ray, the Jacobian of the map
// from d0 to where the exit ray crosses that plane — times |cos θ3|. A directional light is
// connected by dω0/dω_exit.
//
// Every solution. Several paths can join the same x0 and x3 (inside the caustic's folds: up to
// three). The turn has a closed form in b (mnee.cpp, TurnFunction): g(b) = sgn(b)·δ(|b|) −
// asin(b/D0) − asin(b/D3), δ the deviation of two refractions, and each of its parts increases with
// |b| as do their derivatives, so g and g' are bounded on any interval by their values at its
// ends. caustic_paths bisects [0, R] where the bounds admit a root and g is not known to be
// monotone, and finds each root by safeguarded Newton steps: every solution, deterministically
// (no seeds, no trial counts). The geometry term also follows from the path's symmetry about the
// axis x0 → centre (in closed form); solve_caustic_path, Newton on the traced path from one seed
// with central differences for the geometry, is the independent check of both.
//
// Unbiasedness (integrator.cpp). A delta light is reached by these paths only. An area light's
// caustic paths are also drawn by BSDF sampling from x0 (refracting twice); the two strategies
// are weighted by the power heuristic, MNEE's density in directions at x0 being pdf_A/(G·|cos θ3|)
// and BSDF sampling's its density times refraction_probability. Near a fold G grows without
// bound, so BSDF sampling takes the paths there and the estimate has no heavy tail; a path the
// search missed would keep its BSDF weight 1 (less efficient, not biased). The smooth glass is
// facet's GGX of α 0.001 (bsdf/brdf.h, kAlphaMin), treated here as a mirror-sharp interface.
//
//   CausticSphere              a smooth glass sphere that casts caustics (its index, colours)
//   CausticTarget              the light end: a point, or a direction towards a directional light
//   CausticPath                a solved path: d0, the vertices, the exit direction, throughput
//                              (Fresnel transmittance and tint per interface, Beer–Lambert inside),
//                              the generalised geometry term
//   trace_caustic_path(...)    d0 through the sphere (no solve)
//   caustic_paths(...)         every solution, by the closed form of the turn (the renderer's)
//   solve_caustic_path(...)    Newton from a seed b/R on the traced path (the independent check)
//   finish_caustic_path(...)   a solver's d0 checked by the tracer, geometry by differences
#pragma once

#include "facet/math/color.h"
#include "facet/math/vec.h"

namespace facet {

struct CausticSphere {
  Vec3 center;
  float radius = 1;
  float eta = 1.5f;        // index inside / outside
  Rgb transmission{1.0f};  // per interface: the glass lobe's weight × its tint (its refracted colour)
  Rgb absorption{0.0f};    // Beer–Lambert σ inside, per unit length
  float glass_weight = 1;  // the probability that its BSDF sampler picks the glass lobe
  int sphere = -1;         // index in Scene::spheres
};

struct CausticTarget {
  Vec3 point;              // the light point (area, point, spot light)
  bool directional = false;
  Vec3 towards;            // directional: unit, towards the light
};

struct CausticPath {
  Vec3 d0;                 // unit, x0 → x1
  Vec3 x1, x2;             // entry and exit points
  Vec3 d1, d2;             // unit: inside (x1 → x2), and leaving x2
  float distance = 0;      // |x3 − x2|; infinity for a directional light
  Rgb throughput;          // T(x1)·T(x2)·exp(−σ|x2 − x1|), each T the transmission colour × (1 − F)
  double geometry = 0;     // dω0/dA⊥ at x3 (point target) or dω0/dω_exit (directional)
  // The probability that BSDF sampling refracts at both vertices, Π glass_weight·(1 − F): with
  // its density at x0, the BSDF strategy's density for this path (multiple importance sampling).
  float refraction_probability = 0;
};

// The path from x0 along d0 through the sphere, both refractions exact: false where d0 misses
// the sphere or x0 is not outside it. Fills every field but distance and geometry.
bool trace_caustic_path(const CausticSphere& s, Vec3 x0, Vec3 d0, CausticPath* out);

// Newton's method from the seed b = seed·R, seed ∈ [−1, 1]: true when the turn is below 1e-11
// within 24 steps and the path leaves towards the target; the path, its distance and its geometry
// term filled.
bool solve_caustic_path(const CausticSphere& s, Vec3 x0, const CausticTarget& t, float seed, CausticPath* out);

// The path from x0 leaving along d0 (a solver's answer) checked by the tracer — it must leave
// towards the target to 1e-6 — and completed with its distance and geometry term.
bool finish_caustic_path(const CausticSphere& s, Vec3 x0, const CausticTarget& t, Vec3 d0, CausticPath* out);

// Every refracted path through the sphere from x0 to the target, by the closed form of the
// path's turn (mnee.cpp): at most max_paths of them written to out, their number returned.
int caustic_paths(const CausticSphere& s, Vec3 x0, const CausticTarget& t, CausticPath* out, int max_paths);

}  // namespace facet
