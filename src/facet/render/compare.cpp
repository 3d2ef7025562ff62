// facet/render/compare.cpp — see compare.h.
#include "facet/render/compare.h"

#include <fmt/format.h>

#include "facet/plot/picture.h"
#include "facet/render/integrator.h"

namespace facet {

Image render_measured_vs_fit(const std::shared_ptr<const MerlBrdf>& measured, const MaterialSpec& fit, int width, int height,
                             int spp) {
  Scene s;
  s.environment.kind = Environment::Kind::sky;
  s.camera.position = {0, 0.4f, 7};
  s.camera.look_at = {0, 0, 0};
  s.camera.fov_deg = 24;
  const int left = s.add_material("measured", DisneyMaterial{});
  s.materials[size_t(left)].measured = measured;
  const int right = s.add_material(fit.name, fit.material);
  s.materials[size_t(right)].spec.options = fit.options;
  s.spheres.push_back({{-1.1f, 0, 0}, 1.0f, left});
  s.spheres.push_back({{1.1f, 0, 0}, 1.0f, right});
  s.lights.push_back({Light::Kind::directional, {}, normalize(Vec3{-0.5f, -0.7f, -0.6f}), Rgb(2.5f)});
  s.finalize("comparison scene");
  RenderSettings st;
  st.width = width, st.height = height, st.spp = spp;
  return render(s, st);
}

void write_measured_vs_fit(const std::string& path, const std::shared_ptr<const MerlBrdf>& measured,
                           const std::string& measured_name, const MaterialSpec& fit) {
  constexpr int kSpp = 64;
  const Image img = render_measured_vs_fit(measured, fit, 512, 256, kSpp);
  const std::string model = fit.brdf_file ? std::string("its .brdf file") : std::string(model_name(fit.options.model));
  plot::write_labelled_picture(path, img, {"facet fit: the measurement beside the fit", "",
                                           {fmt::format("measured: {}", measured_name), fmt::format("fit: {} ({})", fit.name, model)},
                                           {},
                                           fmt::format("path-traced, {} spp: procedural sky and a directional light", kSpp)});
}

}  // namespace facet
