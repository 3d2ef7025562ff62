// Shadow caustics (render/mnee.h): the paths through a glass sphere against the flux that passes
// through it (closed form), every solution found, and the renderer's estimate unbiased — against
// BSDF sampling alone, and in a furnace that must read 1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "facet/bsdf/fresnel.h"
#include "facet/math/numeric.h"
#include "facet/render/integrator.h"
#include "facet/render/mnee.h"

namespace facet {
namespace {

CausticSphere ball(Vec3 centre, float radius) {
  CausticSphere s;
  s.center = centre, s.radius = radius, s.eta = 1.5f;
  return s;
}

// The irradiance the caustic paths bring to x0 from the light, per unit intensity (point) or
// irradiance (directional): Σ over the paths of T·G·cos θ0, cos θ0 against the receiver normal n.
double caustic_irradiance(const CausticSphere& s, Vec3 x0, Vec3 n, const CausticTarget& t, int* paths = nullptr) {
  CausticPath p[8];
  const int k = caustic_paths(s, x0, t, p, 8);
  double e = 0;
  for (int i = 0; i < k; ++i) e += double(p[i].throughput.g) * p[i].geometry * std::max(0.0f, dot(p[i].d0, n));
  if (paths) *paths = k;
  return e;
}

// A point light at distance D from the centre of a glass ball of radius R (η 1.5), and a large
// sphere around the ball that every ray leaving it crosses once: the caustic irradiance integrated
// over that sphere is the flux through the ball along the refracted paths,
//   Φ = I ∫ T(θi)² 2π sin θ dθ over θ < asin(R/D), sin θi = D sin θ / R, T = 1 − F
// (the two interfaces of a ball meet a ray at equal angles), and for a directional light of
// irradiance E, Φ = E ∫ T² 2π b db over the ball's disk. The integral is over the polar angle of
// the large sphere (the caustic is symmetric about the axis), 3000 points, the closed forms by the
// midpoint rule on 2·10⁵. Without the Jacobian of the path (G = 1) the integral is off by orders.
TEST(Mnee, CausticFluxIsTheFluxThroughTheBall) {
  const CausticSphere s = ball({0, 0, 0}, 1);
  for (const bool directional : {false, true}) {
    const double D = 4, big = 20;
    CausticTarget t;
    t.directional = directional, t.point = {0, float(D), 0}, t.towards = {0, 1, 0};
    double closed = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      if (directional) {
        const double b = (i + 0.5) / n, T = 1 - F_dielectric(float(std::sqrt(1 - b * b)), 1.5f);
        closed += T * T * 2 * kPi * b / n;
      } else {
        const double th_max = std::asin(1 / D), th = (i + 0.5) / n * th_max;
        const double si = D * std::sin(th), T = 1 - F_dielectric(float(std::sqrt(std::max(0.0, 1 - si * si))), 1.5f);
        closed += T * T * 2 * kPi * std::sin(th) * th_max / n;
      }
    }
    double integral = 0;
    int most = 0;
    const int m = 3000;
    for (int i = 0; i < m; ++i) {
      const double psi = (i + 0.5) / m * kPi;
      const Vec3 x0{float(big * std::sin(psi)), float(-big * std::cos(psi)), 0};
      int k = 0;
      integral += caustic_irradiance(s, x0, normalize(-x0), t, &k) * 2 * kPi * big * big * std::sin(psi) * kPi / m;
      most = std::max(most, k);
    }
    std::printf("%s light: caustic flux %.6f, closed form %.6f (ratio %.6f), at most %d path(s) per point\n",
                directional ? "directional" : "point", integral, closed, integral / closed, most);
    EXPECT_NEAR(integral / closed, 1.0, 2e-4) << (directional ? "directional" : "point");
    EXPECT_EQ(most, 1);
  }
}

// Under a ball resting just above the floor the caustic folds: up to three paths join one floor
// point to the light. Every path that Newton's method on the traced path finds from 512 seeds
// (carrying more than 1 % through the glass: paths that graze the rim are where Newton stalls,
// and the search finds them too) is among the closed-form search's, with the same geometry term
// (central differences of the traced map there, the path's symmetry here).
TEST(Mnee, EveryPathIsFound) {
  const CausticSphere s = ball({0, 1.1f, 0}, 1);
  CausticTarget t;
  t.point = {0.3f, 5, 0.2f};
  int points = 0, folded = 0, checked = 0, missing = 0, extra = 0;
  double worst = 0;
  for (int i = 0; i < 21; ++i)
    for (int j = 0; j < 21; ++j) {
      const Vec3 x0{-0.5f + float(i) * 0.05f, 0, -0.5f + float(j) * 0.05f};
      std::vector<CausticPath> newton;
      for (int a = 0; a < 512; ++a) {
        CausticPath p;
        if (!solve_caustic_path(s, x0, t, 2 * (float(a) + 0.5f) / 512 - 1, &p)) continue;
        bool seen = false;
        for (const CausticPath& q : newton) seen = seen || length_squared(q.d0 - p.d0) < 1e-8f;
        if (!seen) newton.push_back(p);
      }
      CausticPath found[8];
      const int k = caustic_paths(s, x0, t, found, 8);
      ++points;
      folded += k >= 3;
      extra += k - int(newton.size());
      for (const CausticPath& p : newton) {
        if (p.throughput.g < 0.01f) continue;
        ++checked;
        int match = -1;
        for (int q = 0; q < k; ++q)
          if (length_squared(found[q].d0 - p.d0) < 1e-8f) match = q;
        if (match < 0) {
          ++missing;
          continue;
        }
        worst = std::max(worst, std::abs(found[match].geometry / p.geometry - 1));
      }
    }
  std::printf("%d floor points, %d with three paths; %d of Newton's %d paths missing, %d more found (at the rim); "
              "geometry terms agree to %.1e\n", points, folded, missing, checked, extra, worst);
  EXPECT_GT(folded, 10);
  EXPECT_GT(checked, 400);
  EXPECT_EQ(missing, 0);
  EXPECT_LT(worst, 1e-4);
}

// A clear glass ball (ior 1.5, white) and a grey Lambertian floor at height y of half-width
// `half`, in an unlit scene (black environment): the two caustic scenes below add their light.
Scene ball_over_floor(Vec3 centre, float radius, float y, float half) {
  Scene s;
  s.environment.kind = Environment::Kind::uniform;
  s.environment.color = Rgb(0.0f);
  DisneyMaterial glass;
  glass.base_color = Rgb(1.0f), glass.spec_trans = 1, glass.roughness = 0, glass.ior = 1.5f;
  s.spheres.push_back({centre, radius, s.add_material("glass", glass)});
  DisneyMaterial grey;
  grey.base_color = Rgb(0.8f);
  const int floor = s.add_material("floor", grey);
  s.materials[size_t(floor)].lambert = true;
  Mesh f;
  f.positions = {{-half, y, -half}, {half, y, -half}, {half, y, half}, {-half, y, half}};
  f.indices = {0, 2, 1, 0, 3, 2};
  f.material = floor;
  s.add_mesh(std::move(f));
  return s;
}

// A glass ball on a grey floor under a small square light, no environment. With shadow caustics
// for area lights the caustic comes from manifold next-event estimation and the BSDF-sampled
// caustic paths, weighted against each other (power heuristic); without, from those paths alone.
// The image means agree (4 seeds each: the standard errors from their spread).
Scene caustic_scene() {
  Scene s = ball_over_floor({0, 0.6f, 0}, 0.5f, 0, 5);
  s.camera.position = {0, 3.2f, 4.2f};
  s.camera.look_at = {-0.4f, 0.3f, 0};
  s.camera.fov_deg = 40;
  Mesh q;
  const float h = 0.2f;
  q.positions = {{1.5f - h, 3, -h}, {1.5f + h, 3, -h}, {1.5f + h, 3, h}, {1.5f - h, 3, h}};
  q.indices = {0, 1, 2, 0, 2, 3};
  DisneyMaterial black;
  black.base_color = Rgb(0.0f), black.specular = 0;
  q.material = s.add_material("light", black, Rgb(20.0f / (4 * h * h)));
  s.add_mesh(std::move(q));
  s.finalize("caustic test scene");
  return s;
}

struct SeedMean {
  double mean = 0, se = 0;
};
SeedMean image_mean(const Scene& s, RenderSettings st, int seeds) {
  std::vector<double> m;
  for (int k = 0; k < seeds; ++k) {
    st.seed = uint64_t(11 + k);
    const Image img = render(s, st);
    double sum = 0;
    for (const Rgb& p : img.pixels) sum += p.g;
    m.push_back(sum / double(img.pixels.size()));
  }
  SeedMean r;
  for (double v : m) r.mean += v / seeds;
  for (double v : m) r.se += (v - r.mean) * (v - r.mean) / (seeds - 1) / seeds;
  r.se = std::sqrt(r.se);
  return r;
}

TEST(Mnee, AreaLightCausticsEqualTheBsdfSampledOnes) {
  const Scene s = caustic_scene();
  RenderSettings st;
  st.width = 48, st.height = 36, st.threads = 0;
  st.shadow_caustics = ShadowCaustics::all;
  st.spp = 64;
  const SeedMean on = image_mean(s, st, 4);
  st.shadow_caustics = ShadowCaustics::off;
  st.spp = 256;
  const SeedMean off = image_mean(s, st, 4);
  const double z = (on.mean - off.mean) / std::hypot(on.se, off.se);
  std::printf("image mean, shadow caustics all: %.5f ± %.5f (64 spp); off: %.5f ± %.5f (256 spp); %.2f s.e. apart\n", on.mean, on.se,
              off.mean, off.se, z);
  EXPECT_LT(std::abs(z), 3.5);
  EXPECT_LT(on.se, 0.01 * on.mean);
}

// A point light's caustic exists only by shadow caustics: with them (delta, or all) the
// image gains the light through the ball. A ball of radius 1 with the light 4 above its centre and
// a grey floor 20 below, seen from 10 above the floor looking down (the ball out of view): there
// the rays through the ball have spread without crossing, one path per point, and the caustic
// is smooth. At depth 1 the image's gain is ρ/π · I · Σ T·G·cos θ0 at each pixel's floor point,
// which this test computes on an 8 × 8 grid per pixel; sums over the image are compared.
TEST(Mnee, PointLightCausticIsTheIrradianceOfItsPaths) {
  Scene s = ball_over_floor({0, 0, 0}, 1, -20, 100);
  s.camera.position = {0, -10, 0};
  s.camera.look_at = {0, -20, 0};
  s.camera.up = {0, 0, 1};
  s.camera.fov_deg = 100;
  Light l;
  l.position = {0, 4, 0}, l.intensity = Rgb(400.0f);
  s.lights.push_back(l);
  s.finalize("point light caustic scene");
  RenderSettings st;
  st.width = 64, st.height = 64, st.spp = 16, st.max_depth = 1;
  st.shadow_caustics = ShadowCaustics::delta;
  const Image on = render(s, st);
  st.shadow_caustics = ShadowCaustics::off;
  const Image off = render(s, st);
  const CausticSphere b = ball({0, 0, 0}, 1);
  CausticTarget t;
  t.point = l.position;
  double rendered = 0, expected = 0;
  for (int y = 0; y < st.height; ++y)
    for (int x = 0; x < st.width; ++x) {
      rendered += double(on.at(x, y).g - off.at(x, y).g);
      for (int sy = 0; sy < 8; ++sy)
        for (int sx = 0; sx < 8; ++sx) {
          const Ray r = s.camera.generate((float(x) + (float(sx) + 0.5f) / 8) / float(st.width),
                                          (float(y) + (float(sy) + 0.5f) / 8) / float(st.height), 1.0f);
          const Vec3 p = r.origin + r.dir * ((-20 - r.origin.y) / r.dir.y);
          expected += 0.8 / kPi * 400 * caustic_irradiance(b, p + Vec3{0, 1e-3f, 0}, {0, 1, 0}, t) / 64;
        }
    }
  std::printf("the point light's caustic over the image: rendered %.5f, expected %.5f (ratio %.5f)\n", rendered, expected,
              rendered / expected);
  EXPECT_GT(expected, 1.0);
  EXPECT_NEAR(rendered / expected, 1.0, 0.002);
}

// A closed box whose walls emit 0.5 and reflect half (Lambert), a clear glass ball inside: every
// radiance is 0.5/(1 − 0.5) = 1. With shadow caustics for the walls (area lights) the image still
// reads 1: no path counted twice, none lost.
TEST(Mnee, FurnaceWithGlassAndShadowCausticsReadsOne) {
  Scene s;
  s.environment.kind = Environment::Kind::uniform;
  s.environment.color = Rgb(0.0f);
  s.camera.position = {0, 0, 1.8f};
  s.camera.look_at = {0, 0, 0};
  s.camera.fov_deg = 70;
  DisneyMaterial glass;
  glass.base_color = Rgb(1.0f), glass.spec_trans = 1, glass.roughness = 0, glass.ior = 1.5f;
  s.spheres.push_back({{0, 0, 0}, 0.8f, s.add_material("glass", glass)});
  DisneyMaterial half;
  half.base_color = Rgb(0.5f);
  const int wall = s.add_material("wall", half, Rgb(0.5f));
  s.materials[size_t(wall)].lambert = true;
  Mesh box;
  for (int i = 0; i < 8; ++i) box.positions.push_back({i & 1 ? 2.0f : -2.0f, i & 2 ? 2.0f : -2.0f, i & 4 ? 2.0f : -2.0f});
  box.indices = {0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1, 2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3};
  box.material = wall;
  s.add_mesh(std::move(box));
  s.finalize("glass furnace box");
  RenderSettings st;
  st.width = 40, st.height = 40, st.spp = 32, st.max_depth = 64;
  st.shadow_caustics = ShadowCaustics::all;
  const SeedMean m = image_mean(s, st, 4);
  std::printf("closed emitting box with a glass ball, shadow caustics all: %.5f ± %.5f\n", m.mean, m.se);
  EXPECT_NEAR(m.mean, 1.0, 0.005 + 3 * m.se);
  EXPECT_LT(m.se, 0.005);
}

}  // namespace
}  // namespace facet
