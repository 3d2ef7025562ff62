// The noise of a measured material in a render, tabulated vs cosine sampling at equal spp: a sphere
// of tabulated copper (principled, roughness 0.3) under the procedural sky and a directional
// light, 128², RMSE of 64 spp against a 2048-spp tabulated reference, and the time of each.
//   build/release/bench/measured_noise
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string_view>

#include "facet/bsdf/merl.h"
#include "facet/render/integrator.h"

namespace facet {
namespace {

Image render_sphere(const std::shared_ptr<const MerlBrdf>& measured, int spp, uint64_t seed, RenderStats* stats) {
  Scene s;
  s.environment.kind = Environment::Kind::sky;
  s.camera.position = {0, 0.4f, 4};
  s.camera.look_at = {0, 0, 0};
  s.camera.fov_deg = 32;
  const int m = s.add_material("copper", DisneyMaterial{});
  s.materials[size_t(m)].measured = measured;
  s.spheres.push_back({{0, 0, 0}, 1.0f, m});
  s.lights.push_back({Light::Kind::directional, {}, normalize(Vec3{-0.5f, -0.7f, -0.6f}), Rgb(2.5f)});
  s.finalize("measured-noise scene");
  RenderSettings st;
  st.width = st.height = 128, st.spp = spp, st.seed = seed;
  return render(s, st, stats);
}

double rmse(const Image& a, const Image& b) {
  double sum = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) sum += std::pow(double(a.at(x, y)[c]) - double(b.at(x, y)[c]), 2);
  return std::sqrt(sum / (3.0 * a.width * a.height));
}

int run() {
  DisneyMaterial copper;
  copper.base_color = {0.95f, 0.64f, 0.54f}, copper.metallic = 1, copper.roughness = 0.3f;
  const DisneyBrdf brdf(copper);
  auto tabulated = std::make_shared<MerlBrdf>(MerlBrdf::tabulate([&](Vec3 wo, Vec3 wi) { return brdf.eval(wo, wi); }));
  auto cosine = std::make_shared<MerlBrdf>(*tabulated);
  cosine->set_sampling(MerlSampling::cosine);
  RenderStats ref_stats, tab_stats, cos_stats;
  const Image ref = render_sphere(tabulated, 2048, 99, &ref_stats);
  const Image tab = render_sphere(tabulated, 64, 1, &tab_stats);
  const Image cos = render_sphere(cosine, 64, 1, &cos_stats);
  std::printf("reference: 2048 spp, tabulated, %.2f s\n", ref_stats.seconds);
  std::printf("tabulated: 64 spp, RMSE %.4f, %.3f s\n", rmse(tab, ref), tab_stats.seconds);
  std::printf("cosine:    64 spp, RMSE %.4f, %.3f s\n", rmse(cos, ref), cos_stats.seconds);
  return 0;
}

}  // namespace
}  // namespace facet

int main(int argc, char** argv) {
  // It takes no options; --help (or anything else) prints what it measures instead of running
  // for a minute.
  if (argc > 1) {
    std::printf("usage: %s\n\n"
                "The noise of a measured material in a render, tabulated vs cosine sampling at equal spp: a sphere\n"
                "of tabulated copper under the procedural sky and a directional light, 128x128, RMSE of 64 spp\n"
                "against a 2048-spp tabulated reference, and the time of each (about 75 s on 2 cores).\n",
                argv[0]);
    return std::string_view(argv[1]) == "--help" || std::string_view(argv[1]) == "-h" ? 0 : 2;
  }
  return facet::run();
}
