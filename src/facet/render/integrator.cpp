// facet/render/integrator.cpp — see integrator.h.
#include "facet/render/integrator.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include <tbb/blocked_range2d.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "facet/bsdf/bsdf.h"
#include "facet/bsdf/conversions.h"
#include "facet/error.h"
#include "facet/math/frame.h"
#include "facet/math/numeric.h"
#include "facet/render/accel.h"
#include "facet/render/lights.h"
#include "facet/render/mnee.h"
#include "facet/render/shading_normal.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/sobol.h"
#include "facet/sampling/warp.h"

namespace facet {

namespace {

float power_heuristic(float a, float b) {
  const float a2 = a * a, b2 = b * b;
  return a2 + b2 > 0 ? a2 / (a2 + b2) : 0.0f;
}

// Ray offsets: proportional to the magnitude of the hit position (float's relative precision).
float ray_epsilon(Vec3 p) { return 1e-4f * (1.0f + std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)})); }

struct Context {
  const Scene& scene;
  const Accel& accel;
  const LightSampler& lights;
  const std::vector<DisneyBrdf>& brdfs;
  const std::vector<std::unique_ptr<TransmissiveBsdf>>& transmissive;  // null for opaque materials
  const RenderSettings& settings;
  const std::vector<CausticSphere>& casters;  // the smooth glass spheres (shadow caustics)
  const std::vector<int>& caster_of_sphere;   // per Scene::spheres entry: its caster, or −1
  bool caustics = false;                      // casters and lights that shadow_caustics joins
  bool delta_lights = false;                  // the scene has point, spot or directional lights
};

// Area lights are joined through the glass at the path's first kAreaCausticDepth vertices only:
// the caustics seen directly and in one bounce (deeper, BSDF sampling alone carries them, blurred
// by the bounces; each receiver's choice is its own, so the estimate stays unbiased).
constexpr int kAreaCausticDepth = 2;
// ... and only from receivers within kAreaCausticReach radii of the caster's centre, where its
// caustic is concentrated; farther, the caustic light is spread (G small) and BSDF sampling alone
// carries it well. Both strategies' weights apply the same rule (caustic_area_reach), so the MIS
// stays a partition of one. Delta lights have no other strategy and are joined from everywhere.
constexpr float kAreaCausticReach = 2.5f;
bool caustic_area_reach(const CausticSphere& s, Vec3 x0) {
  return length_squared(x0 - s.center) < sqr(kAreaCausticReach * s.radius);
}

// The BSDF (shading frame and BRDF) and the geometric normal at a hit seen from direction wo_world.
// A transmissive hit also knows the side it is seen from; a textured one owns its BSDF here.
struct Shading {
  Bsdf bsdf;
  Vec3 ng;  // geometric normal on the side of wo
  bool transmissive = false;
  bool inside = false;  // wo is on the side opposite the geometric normal (inside a closed object)
  // The specular roughness at this hit (textures applied): 0 for Lambert, 1 for measured data.
  float roughness = 1;
  std::optional<TransmissiveBsdf> own;
  Shading() = default;
  Shading(const Shading&) = delete;  // bsdf may point at own
};

// The base colour at a hit: the material's × its texture × COLOR_0.
Rgb base_colour(const Scene& scene, const Material& mat, const Hit& hit) {
  Rgb base = mat.spec.material.base_color * Rgb(hit.color[0], hit.color[1], hit.color[2]);
  if (mat.base_color_texture.valid()) {
    const auto t = lookup(scene, mat.base_color_texture, hit.uv);
    base = base * Rgb(t[0], t[1], t[2]);
  }
  return base;
}

void shade(const Context& c, const Hit& hit, Vec3 wo_world, Shading* sh) {
  const Material& mat = c.scene.materials[size_t(hit.material)];
  // Two-sided surfaces: both normals turn to the side the ray comes from.
  const bool flip = dot(hit.ng, wo_world) < 0;
  sh->ng = flip ? -hit.ng : hit.ng;
  Vec3 ns = flip ? -hit.ns : hit.ns;
  Vec3 tangent = hit.tangent;
  float tangent_sign = flip ? -hit.tangent_sign : hit.tangent_sign;
  // A normal map in the mesh's tangent space (glTF: +y up in the image), or ns where it is degenerate.
  const Vec3 ns_mesh = ns;
  auto mapped_normal = [&](const TextureSlot& slot, float scale) {
    const auto t = lookup(c.scene, slot, hit.uv);
    const float x = (2 * t[0] - 1) * scale, y = (2 * t[1] - 1) * scale, z = 2 * t[2] - 1;
    const Vec3 b = cross(ns_mesh, tangent) * tangent_sign;
    const Vec3 n = tangent * x + b * y + ns_mesh * z;
    return length_squared(n) > 1e-12f && is_finite(n) ? normalize(n) : ns_mesh;
  };
  if (mat.normal_texture.valid()) ns = mapped_normal(mat.normal_texture, mat.normal_scale);
  // A shading normal that reflects the viewer into the surface (interpolation, normal maps) is
  // bent towards the geometric one until it does not (shading_normal.h): no black rims.
  ns = bend_shading_normal(ns, sh->ng, wo_world);
  const Frame frame = Frame::from_normal_tangent(ns, tangent);

  if (mat.measured) {
    sh->bsdf = Bsdf(frame, AnyBrdf(mat.measured.get()));
    return;
  }
  if (mat.spec.rgl) {
    sh->bsdf = Bsdf(frame, AnyBrdf(mat.spec.rgl.get()));
    return;
  }
  if (mat.spec.openpbr) {  // untextured (the scene loader refuses textures on it)
    sh->bsdf = Bsdf(frame, AnyBrdf(mat.spec.openpbr.get()));
    sh->roughness = mat.spec.openpbr->material().specular_roughness;
    return;
  }
  if (mat.spec.brdf_file) {  // its table: no GL call per sample (bsdf/file_brdf.h)
    sh->bsdf = Bsdf(frame, AnyBrdf(mat.spec.brdf_file.get()));
    return;
  }
  const Rgb base = base_colour(c.scene, mat, hit);
  const bool vertex_colour = hit.color[0] != 1 || hit.color[1] != 1 || hit.color[2] != 1;
  if (mat.lambert) {
    sh->bsdf = Bsdf(frame, AnyBrdf(LambertBrdf{base}));
    sh->roughness = 0;
    return;
  }
  sh->roughness = mat.spec.material.roughness;
  const TransmissiveBsdf* trans = c.transmissive[size_t(hit.material)].get();
  sh->transmissive = trans != nullptr;
  sh->inside = flip;
  if (!mat.base_color_texture.valid() && !mat.metallic_roughness_texture.valid() && !vertex_colour && !mat.lobe_textured()) {
    sh->bsdf = trans ? Bsdf(frame, AnyBrdf(TransmissiveView{trans, flip})) : Bsdf(frame, AnyBrdf(&c.brdfs[size_t(hit.material)]));
    return;
  }
  DisneyMaterial m = mat.spec.material;
  m.base_color = base;
  if (mat.metallic_roughness_texture.valid()) {
    const auto t = lookup(c.scene, mat.metallic_roughness_texture, hit.uv);
    m.roughness = std::clamp(m.roughness * t[1], 0.0f, 1.0f);
    m.metallic = std::clamp(m.metallic * t[2], 0.0f, 1.0f);
    sh->roughness = m.roughness;
  }
  if (mat.clearcoat_texture.valid()) m.clearcoat = std::clamp(m.clearcoat * lookup(c.scene, mat.clearcoat_texture, hit.uv)[0], 0.0f, 1.0f);
  if (mat.clearcoat_roughness_texture.valid()) {
    const float r = mat.clearcoat_roughness * lookup(c.scene, mat.clearcoat_roughness_texture, hit.uv)[1];
    m.clearcoat_gloss = clearcoat_gloss_from_roughness(std::clamp(r, 0.0f, 1.0f));
  }
  if (mat.sheen_color_texture.valid()) {
    const auto t = lookup(c.scene, mat.sheen_color_texture, hit.uv);
    const Rgb sc = mat.sheen_color * Rgb(t[0], t[1], t[2]);
    m.khr_sheen_color = {clamp01(sc.r), clamp01(sc.g), clamp01(sc.b)};
  }
  if (mat.sheen_roughness_texture.valid())
    m.khr_sheen_roughness = std::clamp(m.khr_sheen_roughness * lookup(c.scene, mat.sheen_roughness_texture, hit.uv)[3], 0.0f, 1.0f);
  if (mat.transmission_texture.valid())
    m.spec_trans = std::clamp(m.spec_trans * lookup(c.scene, mat.transmission_texture, hit.uv)[0], 0.0f, 1.0f);
  if (mat.clearcoat_normal_texture.valid() && m.clearcoat > 0) {
    // The coat's normal in the shading frame, kept at least 3° above the base's horizon.
    Vec3 nc = frame.to_local(mapped_normal(mat.clearcoat_normal_texture, mat.clearcoat_normal_scale));
    if (nc.z < 0.05f) nc = normalize(Vec3{nc.x, nc.y, 0.0f} * (std::sqrt(1.0f - 0.05f * 0.05f) / std::max(1e-6f, std::hypot(nc.x, nc.y))) + Vec3{0, 0, 0.05f});
    m.coat_normal = normalize(nc);
  }
  BrdfOptions o = mat.spec.options;
  if (c.settings.model) o.model = *c.settings.model;
  if (trans) {
    sh->own.emplace(m, o);
    sh->bsdf = Bsdf(frame, AnyBrdf(TransmissiveView{&*sh->own, flip}));
    return;
  }
  sh->bsdf = Bsdf(frame, AnyBrdf(DisneyBrdf(m, o)));
}

// Which side of the geometric surface a direction leaves on, as the local frame sees it: a BSDF
// sample or a light direction is used only where the shading and geometric normals agree.
bool same_side(const Shading& sh, Vec3 wi_world, float cos_local) {
  const float g = dot(wi_world, sh.ng);
  if (!sh.transmissive) return g > 0 && cos_local > 0;
  return (g > 0 && cos_local > 0) || (g < 0 && cos_local < 0);
}

Rgb beer_lambert(Rgb sigma, float distance) {
  return {std::exp(-sigma.r * distance), std::exp(-sigma.g * distance), std::exp(-sigma.b * distance)};
}

constexpr float kEnvNeeRoughness = 0.6f;

// The two strategies for a caustic path from x0 to an area light: manifold next-event estimation,
// which draws the light point (density pdf_A) and so d0 with density pdf_A/(G·|cos θ3|), and BSDF
// sampling, which draws d0 with the receiver's density and refracts twice with probability
// refraction_probability. Power heuristic: near a caustic's fold G grows without bound and the
// light point's density in directions vanishes, so the BSDF-sampled paths take over there (the
// estimate has no heavy tail); on a small light MNEE takes over.
// (In double, and as a ratio: a density from G near a rim or a fold overflows a float's square.)
float caustic_mis_weight(double pdf_a, double pdf_b) {
  if (!(pdf_a > 0)) return 0.0f;
  if (!(pdf_b > 0) || std::isinf(pdf_a)) return 1.0f;
  const double r = pdf_b / pdf_a;
  return float(1 / (1 + r * r));
}

// One solved path's contribution: f·|cos θ0|·T·Le·G (MIS-weighted for an area light), zero where
// a segment is blocked.
Rgb caustic_contribution(const Context& c, const Shading& sh, Vec3 wo, Vec3 x0, const CausticSphere& s, const LightPoint& lp,
                         const CausticPath& p, int64_t* rays) {
  const WorldEval e = sh.bsdf.eval_pdf(wo, p.d0);
  if (!same_side(sh, p.d0, e.cos_i) || !(max_component(e.f) > 0)) return {};
  Rgb Le = lp.emission;
  float w = 1;
  if (lp.kind == LightPoint::Kind::triangle) {
    const float cos3 = std::abs(dot(lp.normal, p.d2));
    Le = Le * cos3;  // dA⊥ = |cos θ3| dA
    // With next-event estimation alone (--light-sampling light) BSDF-sampled hits count nothing:
    // MNEE takes every caustic path.
    if (c.settings.strategy != LightStrategy::light)
      w = caustic_mis_weight(double(lp.pdf_area) / (p.geometry * double(cos3)), double(e.pdf) * p.refraction_probability);
  } else {
    Le = Le * lp.falloff(-p.d2);  // a delta light: BSDF sampling cannot reach it
  }
  if (!(max_component(Le) > 0) || !(w > 0)) return {};
  // The three segments: to the sphere, through it (something inside blocks), to the light.
  // Each stops a ray epsilon short of its end, measured from its offset start: the end's own
  // surface must not block it.
  *rays += 3;
  const float e1 = ray_epsilon(p.x1), e2 = ray_epsilon(p.x2);
  if (c.accel.occluded(x0, p.d0, 0.0f, length(p.x1 - x0) - e1)) return {};
  const Vec3 n1 = normalize(p.x1 - s.center), n2 = normalize(p.x2 - s.center);
  const float inside = length(p.x2 - p.x1) - 4 * std::max(e1, e2);
  if (inside > 0 && c.accel.occluded(p.x1 - n1 * e1, p.d1, 0.0f, inside)) return {};
  const Vec3 o2 = p.x2 + n2 * e2;
  const float tmax = std::isinf(p.distance) ? p.distance : length(lp.position - o2) - ray_epsilon(lp.position);
  if (c.accel.occluded(o2, p.d2, 0.0f, tmax)) return {};
  return e.f * p.throughput * Le * (std::abs(e.cos_i) * float(p.geometry) * w);
}

// Shadow caustics at a receiver x0 (mnee.h): one light point, drawn as next-event estimation
// draws it, joined to x0 through each caster sphere by every path that refracts into and out of
// it. The environment is not joined this way (its light through glass stays with BSDF sampling).
Rgb shadow_caustics(const Context& c, const Shading& sh, Vec3 wo, Vec3 x0, bool area_lights, SobolSampler& rng, int64_t* rays) {
  const float u_sel = rng.next_1d();
  const Vec2 u_l = rng.next_2d();
  LightPoint lp;
  if (!c.lights.sample_point(u_sel, u_l, &lp) || lp.kind == LightPoint::Kind::environment) return {};
  if (lp.kind == LightPoint::Kind::triangle && !area_lights) return {};
  CausticTarget t;
  t.directional = lp.kind == LightPoint::Kind::directional;
  t.point = lp.position, t.towards = lp.towards;
  Rgb sum;
  for (const CausticSphere& s : c.casters) {
    if (lp.kind == LightPoint::Kind::triangle && !caustic_area_reach(s, x0)) continue;
    CausticPath paths[4];
    const int n = caustic_paths(s, x0, t, paths, 4);
    for (int k = 0; k < n; ++k) sum += caustic_contribution(c, sh, wo, x0, s, lp, paths[k], rays);
  }
  return sum;
}

// Where a path is in the chain that shadow_caustics counts: its ray left a receiver that joined
// the lights through the casters (from_receiver), entered a caster by refraction (inside), left it
// by refraction (left). Next-event estimation at the leaving vertex is that path again and counts
// nothing; a light hit after it is weighted against shadow_caustics (caustic_mis_weight), or —
// a delta light — never happens.
enum class Chain { none, from_receiver, inside, left };

// The BSDF strategy's weight for a caustic path that hit area light k at q: the path's exact
// specular twin from x0 to q (the nearest to the sampled d0) gives MNEE's density.
float bsdf_caustic_weight(const Context& c, const CausticSphere& s, Vec3 x0, Vec3 d0, float pdf_receiver, int k, Vec3 q, Vec3 nq) {
  if (!caustic_area_reach(s, x0)) return 1;  // MNEE does not join this receiver to area lights
  CausticTarget t;
  t.point = q;
  CausticPath paths[4];
  const int n = caustic_paths(s, x0, t, paths, 4);
  int best = -1;
  // The sampled glass is a GGX lobe of α 0.001 about the specular path: its single-scattering
  // refractions land within milliradians of their twin; a path through its energy-compensation
  // lobe (diffuse-like) is not MNEE's and almost never lands this close.
  float nearest = 4e-4f;
  for (int i = 0; i < n; ++i) {
    const float d = length_squared(paths[i].d0 - d0);
    if (d < nearest) nearest = d, best = i;
  }
  if (best < 0) return 1;  // no specular twin: MNEE cannot draw this path
  const CausticPath& p = paths[size_t(best)];
  const double cos3 = std::abs(dot(nq, p.d2));
  const double pdf_mnee = double(c.lights.pdf_triangle_area(k)) / (p.geometry * cos3);
  return caustic_mis_weight(double(pdf_receiver) * p.refraction_probability, pdf_mnee);
}

// One camera path: L = Σ β Le w, with β the product of f cos / pdf and w the MIS weight.
// What a denoiser wants of the camera ray's first hit (RenderSettings::aovs).
struct FirstHit {
  Rgb albedo;      // the base colour there (texture × COLOR_0 × material); 0 for a miss
  Vec3 normal;     // the shading normal, facing the camera; 0 for a miss
  float depth = 0; // distance along the ray
  bool hit = false;
};

Rgb radiance(const Context& c, Ray ray, SobolSampler& rng, int64_t* rays, FirstHit* first = nullptr) {
  const LightStrategy strategy = c.settings.strategy;
  const bool use_lights = strategy != LightStrategy::brdf && !c.lights.empty();
  Rgb L, beta(1.0f);
  float brdf_pdf = 0;  // density of the direction that produced `ray`; 0 for the camera ray
  Vec3 prev_p, prev_n;  // the vertex that produced `ray`, and its shading normal
  Rgb medium;           // absorption σ of the volume `ray` travels in (0: air, clear glass)
  // (η_inside/η_outside)² of the interfaces crossed: radiance inside glass is β/η² of what it
  // carries, so Russian roulette weighs β·eta_scale (the flux), not β (pbrt-v4's etaScale).
  float eta_scale = 1;
  // A constant environment is left to BRDF sampling alone at vertices smoother than
  // kEnvNeeRoughness (MIS only): its term is f·cos·V times a constant, which the BRDF sampler
  // importance-samples nearly exactly there, and a light sample that ignores the BRDF only adds
  // variance (docs/renderer.md, "Where the variance comes from"). env_nee: whether the vertex that
  // produced `ray` sampled the environment as a light (its MIS weight needs the light's pdf).
  const bool constant_env = c.scene.environment.kind == Environment::Kind::uniform && strategy == LightStrategy::mis;
  bool env_nee = true;
  const bool caustics = use_lights && c.caustics;
  const bool caustic_area_lights = caustics && c.settings.shadow_caustics == ShadowCaustics::all;
  Chain chain = Chain::none;
  const CausticSphere* chain_caster = nullptr;  // the sphere the chain is in (inside) or left (left)
  Vec3 receiver_p, receiver_d;  // the receiver of the chain, its sampled direction and density
  float receiver_pdf = 0;
  bool chain_area = false;      // ... and whether it joined the area lights too
  for (int depth = 0; depth <= c.settings.max_depth; ++depth) {
    ++*rays;
    const Hit hit = c.accel.intersect(ray, 0.0f);  // origins are already offset off the surface
    if (hit.valid() && max_component(medium) > 0) beta = beta * beer_lambert(medium, hit.t);
    if (!hit.valid()) {
      float w = 1;
      Rgb Le;
      if (brdf_pdf > 0 && use_lights && env_nee) {
        // The light's pdf and the radiance from one (u, v) of the map.
        const float p_light = c.lights.pdf_environment(ray.dir, prev_n, &Le);
        w = strategy == LightStrategy::light ? 0.0f : power_heuristic(brdf_pdf, p_light);
      } else {
        Le = c.scene.environment.eval(ray.dir);
      }
      if (w > 0) L += beta * Le * w;
      break;
    }
    const Material& mat = c.scene.materials[size_t(hit.material)];
    if (first && depth == 0) {
      first->hit = true, first->depth = hit.t;
      first->albedo = base_colour(c.scene, mat, hit);
      first->normal = dot(hit.ng, ray.dir) > 0 ? -hit.ng : hit.ng;  // replaced by the shading normal below
    }
    if (mat.emissive()) {
      float w = 1;
      const int k = c.lights.triangle_light(hit.instance, hit.prim);
      if (chain == Chain::left && chain_area && k >= 0) {
        // A caustic path: against shadow_caustics, not against next-event estimation at the
        // vertex it left the glass from (which skipped it).
        w = strategy == LightStrategy::light ? 0.0f
                                             : bsdf_caustic_weight(c, *chain_caster, receiver_p, receiver_d, receiver_pdf, k, hit.p, hit.ng);
      } else if (brdf_pdf > 0 && use_lights && k >= 0) {
        w = strategy == LightStrategy::light ? 0.0f : power_heuristic(brdf_pdf, c.lights.pdf_triangle(k, prev_p, hit.p, hit.ng));
      }
      if (w > 0) L += beta * surface_emission(c.scene, mat, hit.uv) * w;
    }
    if (mat.unlit) {  // KHR_materials_unlit: its colour, seen; nothing reflected
      L += beta * base_colour(c.scene, mat, hit);
      break;
    }
    if (depth == c.settings.max_depth) break;

    const Vec3 wo_world = -ray.dir;
    Shading sh;
    shade(c, hit, wo_world, &sh);
    if (first && depth == 0) first->normal = sh.bsdf.normal();
    const float eps = ray_epsilon(hit.p);
    const Vec3 origin = hit.p + sh.ng * eps;
    const Vec3 origin_below = hit.p - sh.ng * eps;  // for directions through a transmissive surface

    // Next-event estimation: one light, one point or direction on it.
    env_nee = !(constant_env && sh.roughness < kEnvNeeRoughness);
    // The vertex where a caustic chain leaves its sphere: its light samples are shadow_caustics'.
    const bool chain_exit = chain == Chain::inside && hit.instance < 0 && hit.prim == chain_caster->sphere;
    if (use_lights) {
      LightSample ls;
      const float u_sel = rng.next_1d();
      const Vec2 u_l = rng.next_2d();
      if (c.lights.sample(origin, sh.bsdf.normal(), u_sel, u_l, &ls) && (env_nee || !ls.environment) &&
          (!chain_exit || ls.environment || (!ls.delta() && !chain_area)) &&
          (sh.transmissive || dot(ls.wi, sh.ng) > 0)) {
        const WorldEval e = sh.bsdf.eval_pdf(wo_world, ls.wi);
        const Rgb f = e.f;
        if (same_side(sh, ls.wi, e.cos_i) && max_component(f) > 0 && max_component(ls.L) > 0) {
          ++*rays;
          const float tmax = std::isinf(ls.distance) ? ls.distance : ls.distance * (1.0f - 1e-4f);
          // Transmissive surfaces block shadow rays: light reaches through them only along sampled
          // paths (refraction moves it; a straight shadow ray would be wrong), docs/renderer.md.
          const float cos_i = std::abs(e.cos_i);
          if (!c.accel.occluded(e.cos_i > 0 ? origin : origin_below, ls.wi, 0.0f, tmax)) {
            if (ls.delta()) {
              L += beta * f * ls.L * cos_i;
            } else {
              const float w = strategy == LightStrategy::light ? 1.0f : power_heuristic(ls.pdf, e.pdf);
              L += beta * f * ls.L * (cos_i * w / ls.pdf);
            }
          }
        }
      }
    }

    // Shadow caustics: at an opaque receiver, the lights joined through the glass spheres.
    const bool area_here = caustic_area_lights && depth < kAreaCausticDepth;
    const bool receiver = caustics && !sh.transmissive && mat.receives_caustics && (c.delta_lights || area_here);
    if (receiver) L += beta * shadow_caustics(c, sh, wo_world, origin, area_here, rng, rays);

    // Continue the path by sampling the BRDF.
    const Vec2 u = rng.next_2d();
    const WorldSample s = sh.bsdf.sample(wo_world, u, rng.next_1d());
    if (!s.valid()) break;
    const Vec3 wi_world = s.wi;
    if (!same_side(sh, wi_world, s.cos_i)) break;  // the shading and geometric normals disagree: no light leaks
    beta = beta * s.weight;
    brdf_pdf = s.pdf;
    const bool through = s.cos_i < 0;
    if (caustics) {
      const int caster = hit.instance < 0 ? c.caster_of_sphere[size_t(hit.prim)] : -1;
      if (receiver) chain = Chain::from_receiver, receiver_p = origin, receiver_d = wi_world, receiver_pdf = s.pdf, chain_area = area_here;
      else if (chain == Chain::from_receiver && caster >= 0 && through && !sh.inside) chain = Chain::inside, chain_caster = &c.casters[size_t(caster)];
      else if (chain_exit && through && sh.inside) chain = Chain::left;
      else chain = Chain::none;
    }
    if (through && !mat.spec.material.thin) {
      medium = sh.inside ? Rgb() : mat.absorption;  // nested media: not tracked
      eta_scale *= sh.bsdf.flux_scale(wo_world, wi_world);
    }
    prev_p = through ? origin_below : origin;
    prev_n = sh.bsdf.normal();
    ray = {prev_p, wi_world};
    if (depth + 1 >= c.settings.rr_depth) {
      const float survive = std::min(0.95f, max_component(beta) * eta_scale);
      if (!(rng.next_1d() < survive)) break;
      beta = beta / survive;
    }
  }
  return L;
}

// A point of the truncated Gaussian (σ = 0.5, |x| ≤ 1.5 pixels) per axis, by the Box–Muller
// method with rejection of the tails: the filter is sampled exactly, so each sample has weight 1.
// The first try uses the stratified pair u; the rare retries (0.5 %) a PCG32 stream.
Vec2 gaussian_offset(Vec2 first, Pcg32& rng) {
  for (int attempt = 0; attempt < 64; ++attempt) {
    const Vec2 u = attempt == 0 ? first : Vec2{rng.next_float(), rng.next_float()};
    const float u1 = 1.0f - u.x, u2 = u.y;
    const float r = 0.5f * std::sqrt(-2.0f * std::log(u1));
    const float x = r * std::cos(kTwoPi * u2), y = r * std::sin(kTwoPi * u2);
    if (std::abs(x) <= 1.5f && std::abs(y) <= 1.5f) return {x, y};
  }
  return {0, 0};
}

// The pixel's scrambling key from the seed and the pixel index (SplitMix64 finaliser).
uint32_t pixel_key(uint64_t seed, uint64_t pixel) {
  uint64_t z = seed * 0x9e3779b97f4a7c15ULL + pixel + 0x632be59bd9b4e019ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return uint32_t((z ^ (z >> 31)) >> 32);
}

}  // namespace

const char* shadow_caustics_name(ShadowCaustics s) {
  return s == ShadowCaustics::off ? "off" : s == ShadowCaustics::all ? "all" : "delta";
}

std::optional<ShadowCaustics> shadow_caustics_from_name(const std::string& name) {
  if (name == "off") return ShadowCaustics::off;
  if (name == "delta") return ShadowCaustics::delta;
  if (name == "all") return ShadowCaustics::all;
  return std::nullopt;
}

// ---- units, the film, the pass loop ------------------------------------------------------------

struct Renderer::Impl {
  const Scene& scene;
  RenderSettings st;
  std::vector<DisneyBrdf> brdfs;
  std::vector<std::unique_ptr<TransmissiveBsdf>> transmissive;
  std::optional<tbb::global_control> limit;
  std::optional<Accel> accel;
  std::optional<LightSampler> lights;
  std::optional<Context> ctx;
  std::vector<CausticSphere> casters;
  std::vector<int> caster_of_sphere;
  Camera::Basis camera;
  double setup_seconds = 0;
  int pass_spp = 1;
  Impl(const Scene& s, const RenderSettings& settings) : scene(s), st(settings) {}
};

Renderer::Renderer(const Scene& scene, const RenderSettings& st) : impl_(std::make_unique<Impl>(scene, st)) {
  const auto t0 = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  m.brdfs.reserve(scene.materials.size());
  for (const Material& mat : scene.materials) {
    BrdfOptions o = mat.spec.options;
    if (st.model) o.model = *st.model;
    m.brdfs.emplace_back(mat.spec.material, o);
  }
  m.transmissive.resize(scene.materials.size());
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& mat = scene.materials[i];
    if (mat.measured || mat.spec.rgl || mat.spec.brdf_file || mat.lambert || !is_transmissive(mat.spec.material)) continue;
    BrdfOptions o = mat.spec.options;
    if (st.model) o.model = *st.model;
    if (o.model == Model::disney2012)
      throw InputError(fmt::format("material '{}' is transmissive: --model disney2012 has no transmission (use principled)", mat.spec.name));
    m.transmissive[i] = std::make_unique<TransmissiveBsdf>(mat.spec.material, o);
    if (st.glass_walk && !m.transmissive[i]->set_walk_reference())
      throw InputError(fmt::format("material '{}': the random-walk reference covers clear solid glass only (specTrans 1, "
                                   "metallic 0, not thin)", mat.spec.name));
  }
  if (st.glass_walk && st.strategy != LightStrategy::brdf)
    throw InputError("the random-walk glass reference samples only: it needs BRDF sampling alone (--light-sampling brdf)");
  // The thread limit holds for the setup too (Embree builds its BVHs with TBB).
  if (st.threads > 0) m.limit.emplace(tbb::global_control::max_allowed_parallelism, size_t(st.threads));
  m.accel.emplace(scene);
  m.lights.emplace(scene, *m.accel, st.env_importance);
  // The caster spheres: smooth (roughness 0), solid, untextured glass that casts caustics.
  m.caster_of_sphere.assign(scene.spheres.size(), -1);
  for (size_t i = 0; i < scene.spheres.size(); ++i) {
    const Sphere& sp = scene.spheres[i];
    const Material& mat = scene.materials[size_t(sp.material)];
    const TransmissiveBsdf* t = m.transmissive[size_t(sp.material)].get();
    if (!t || !mat.casts_caustics || t->thin() || mat.textured() || mat.spec.material.roughness > 0 || !(t->glass_weight() > 0)) continue;
    CausticSphere cs;
    cs.center = sp.center, cs.radius = sp.radius, cs.sphere = int(i);
    cs.eta = std::clamp(mat.spec.material.ior, kMinIor, kMaxIor);
    cs.transmission = mat.spec.material.base_color * t->glass_weight();
    cs.absorption = mat.absorption;
    cs.glass_weight = t->glass_weight();
    m.caster_of_sphere[i] = int(m.casters.size());
    m.casters.push_back(cs);
  }
  // Joined lights: point, spot, directional, and with `all` the area lights.
  const bool delta_lights = !scene.lights.empty(), area_lights = m.lights->triangle_count() > 0;
  const bool caustics = !m.casters.empty() && st.shadow_caustics != ShadowCaustics::off &&
                        (delta_lights || (area_lights && st.shadow_caustics == ShadowCaustics::all));
  m.ctx.emplace(Context{scene, *m.accel, *m.lights, m.brdfs, m.transmissive, m.st, m.casters, m.caster_of_sphere, caustics, delta_lights});
  m.camera = scene.camera.basis(float(st.width) / float(st.height));
  // Passes of whole samples per pixel, at least 2^18 camera samples each so that small images
  // are not dominated by scheduling.
  const size_t pixels = size_t(st.width) * size_t(st.height);
  m.pass_spp = std::clamp(int((262144 + pixels - 1) / pixels), 1, std::max(1, st.spp));
  m.setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Renderer::~Renderer() = default;

int Renderer::pass_spp() const { return impl_->pass_spp; }
double Renderer::setup_seconds() const { return impl_->setup_seconds; }
const RenderSettings& Renderer::settings() const { return impl_->st; }

int64_t Renderer::render(const RenderUnit& u, float* beauty, float* aov, const std::atomic<bool>* cancel, bool* aborted) const {
  const Impl& m = *impl_;
  const RenderSettings& st = m.st;
  std::atomic<int64_t> total_rays{0};
  std::atomic<bool> stop{false};
  tbb::parallel_for(tbb::blocked_range2d<int>(u.y0, u.y1, 16, 0, st.width, 16), [&](const tbb::blocked_range2d<int>& r) {
    if (cancel && cancel->load(std::memory_order_relaxed)) {
      stop = true;
      return;
    }
    int64_t rays = 0;
    for (int y = r.rows().begin(); y < r.rows().end(); ++y) {
      for (int x = r.cols().begin(); x < r.cols().end(); ++x) {
        const size_t px = size_t(y) * size_t(st.width) + size_t(x);
        const size_t at = size_t(y - u.y0) * size_t(st.width) + size_t(x);  // within the unit
        const uint32_t key = pixel_key(st.seed, px);
        Rgb sum;
        float a_sum[kAovChannels] = {0, 0, 0, 0, 0, 0, 0, 0};
        for (int i = u.s0; i < u.s1; ++i) {
          SobolSampler rng(key, uint32_t(i));
          Vec2 off = rng.next_2d();
          if (st.filter == PixelFilter::gaussian) {
            Pcg32 retry(key, uint64_t(i));
            const Vec2 g = gaussian_offset(off, retry);
            off = {0.5f + g.x, 0.5f + g.y};
          }
          const float fx = (float(x) + off.x) / float(st.width), fy = (float(y) + off.y) / float(st.height);
          FirstHit fh;
          // A thin lens takes the sample's next two dimensions (a pinhole none: its renders are
          // the same as before lenses existed).
          const Ray ray = m.camera.thin_lens() ? Camera::generate(m.camera, fx, fy, rng.next_2d()) : Camera::generate(m.camera, fx, fy);
          Rgb v = radiance(*m.ctx, ray, rng, &rays, aov ? &fh : nullptr);
          if (!is_finite(v)) v = Rgb();  // never let one bad sample poison a pixel
          sum += v;
          if (aov && fh.hit) {
            const float a[kAovChannels] = {fh.albedo.r, fh.albedo.g, fh.albedo.b, fh.normal.x, fh.normal.y, fh.normal.z, fh.depth, 1.0f};
            for (size_t k = 0; k < kAovChannels; ++k) a_sum[k] += a[k];
          }
        }
        beauty[3 * at] = sum.r, beauty[3 * at + 1] = sum.g, beauty[3 * at + 2] = sum.b;
        if (aov)
          for (size_t k = 0; k < kAovChannels; ++k) aov[kAovChannels * at + k] = a_sum[k];
      }
    }
    total_rays += rays;
    if (st.progress) *st.progress += int64_t(r.rows().size()) * int64_t(r.cols().size()) * (u.s1 - u.s0);
  });
  if (aborted) *aborted = stop;
  return total_rays;
}

Film::Film(int w, int h, bool with_aovs)
    : width(w), height(h), beauty(size_t(w) * size_t(h) * 3, 0.0), aov(with_aovs ? size_t(w) * size_t(h) * kAovChannels : 0, 0.0) {}

void Film::add(const RenderUnit& u, const float* b, const float* a) {
  const size_t first = size_t(u.y0) * size_t(width), count = size_t(u.y1 - u.y0) * size_t(width);
  for (size_t k = 0; k < 3 * count; ++k) beauty[3 * first + k] += double(b[k]);
  if (!aov.empty() && a)
    for (size_t k = 0; k < kAovChannels * count; ++k) aov[kAovChannels * first + k] += double(a[k]);
}

Image Film::image() const {
  Image img(width, height);
  const size_t pixels = size_t(width) * size_t(height);
  if (spp > 0)
    for (size_t px = 0; px < pixels; ++px)
      img.pixels[px] = Rgb(float(beauty[3 * px] / spp), float(beauty[3 * px + 1] / spp), float(beauty[3 * px + 2] / spp));
  return img;
}

void Film::fill_aovs(RenderAovs* aovs) const {
  // Albedo and depth are means over all samples (a miss counts 0 albedo); depth is the mean
  // distance of the samples that hit (0 where none did); the normal is the mean, renormalised.
  const size_t pixels = size_t(width) * size_t(height);
  aovs->albedo = Image(width, height), aovs->normal = Image(width, height);
  aovs->depth.assign(pixels, 0.0f);
  if (spp > 0 && !aov.empty())
    for (size_t px = 0; px < pixels; ++px) {
      const double* a = &aov[kAovChannels * px];
      aovs->albedo.pixels[px] = Rgb(float(a[0] / spp), float(a[1] / spp), float(a[2] / spp));
      const Vec3 n{float(a[3]), float(a[4]), float(a[5])};
      const float len = length(n);
      aovs->normal.pixels[px] = len > 0 ? Rgb(n.x / len, n.y / len, n.z / len) : Rgb();
      aovs->depth[px] = a[7] > 0 ? float(a[6] / a[7]) : 0.0f;
    }
}

void render_passes(const Renderer& renderer, Film& film, RenderStats* stats, const std::function<void(const Film&)>& after_pass) {
  const auto t0 = std::chrono::steady_clock::now();
  const RenderSettings& st = renderer.settings();
  const auto cancelled = [&] { return st.cancel && st.cancel->load(std::memory_order_relaxed); };
  const size_t pixels = size_t(st.width) * size_t(st.height);
  std::vector<float> pass(pixels * 3, 0.0f), aov_pass(film.aov.empty() ? 0 : pixels * kAovChannels, 0.0f);
  int64_t rays = 0;
  int passes = 0;
  const int start = film.spp;
  bool time_limited = false;
  const RenderUnit all{0, st.height, 0, 0};
  while (film.spp < st.spp) {
    RenderUnit u = all;
    u.s0 = film.spp, u.s1 = std::min(st.spp, film.spp + renderer.pass_spp());
    bool aborted = false;
    rays += renderer.render(u, pass.data(), film.aov.empty() ? nullptr : aov_pass.data(), st.cancel, &aborted);
    if (aborted) break;
    film.add(u, pass.data(), aov_pass.data());
    film.spp = u.s1, ++film.passes, ++passes;
    if (after_pass) after_pass(film);
    if (cancelled()) break;
    if (st.time_limit_s > 0 && film.spp < st.spp && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= st.time_limit_s) {
      time_limited = true;
      break;
    }
  }
  if (stats) {
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats->spp = film.spp;
    stats->camera_samples = int64_t(pixels) * (film.spp - start);
    stats->rays = rays;
    stats->cancelled = film.spp < st.spp && !time_limited;
    stats->time_limited = time_limited;
    stats->passes = passes;
  }
}

Image render(const Scene& scene, const RenderSettings& st, RenderStats* stats, RenderAovs* aovs) {
  const auto t0 = std::chrono::steady_clock::now();
  const Renderer renderer(scene, st);
  Film film(st.width, st.height, aovs != nullptr);
  render_passes(renderer, film, stats, nullptr);
  if (stats) {
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats->setup_seconds = renderer.setup_seconds();
  }
  if (aovs) film.fill_aovs(aovs);
  return film.image();
}

}  // namespace facet
