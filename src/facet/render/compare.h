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

}  // namespace facet
