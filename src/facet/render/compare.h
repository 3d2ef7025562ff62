// facet/render/compare.h — a picture of a measured BRDF beside its fit: two spheres (measured on
// the left, the fitted Disney material on the right) under the procedural sky and a directional
// key light, path-traced with the same seed.
#pragma once

#include <memory>

#include "facet/bsdf/merl.h"
#include "facet/image/image.h"
#include "facet/scene/material_spec.h"

namespace facet {

Image render_measured_vs_fit(const std::shared_ptr<const MerlBrdf>& measured, const MaterialSpec& fit, int width = 512,
                             int height = 256, int spp = 64);

// The picture written (PNG, SVG or PDF) with its labels: which sphere is the measurement
// (`measured_name`, its file) and which the fit (its model), the light and the sample count.
void write_measured_vs_fit(const std::string& path, const std::shared_ptr<const MerlBrdf>& measured,
                           const std::string& measured_name, const MaterialSpec& fit);

}  // namespace facet
