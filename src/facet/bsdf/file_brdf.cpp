// facet/bsdf/file_brdf.cpp — see file_brdf.h.
#include "facet/bsdf/file_brdf.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace facet {

namespace {

Vec3 rotate_z(Vec3 w, float phi) {
  const float c = std::cos(phi), s = std::sin(phi);
  return {c * w.x - s * w.y, s * w.x + c * w.y, w.z};
}

}  // namespace

FileBrdf::FileBrdf(BrdfFile file, MerlBrdf::BatchEval exact) : file_(std::move(file)), exact_(std::move(exact)) { check_isotropy(); }

const GlslBrdf& FileBrdf::glsl() const {
  if (!glsl_) throw std::logic_error("FileBrdf::glsl: " + file_.path + " is evaluated by another GLSL implementation");
  return *glsl_;
}

const MerlBrdf& FileBrdf::table() const {
  std::call_once(tabulated_, [&] {
    auto m = std::make_unique<MerlBrdf>(MerlBrdf::tabulate_batch(exact_));
    m->set_lookup(MerlLookup::trilinear);
    m->build_sampler();
    table_ = std::move(m);
  });
  return *table_;
}

void FileBrdf::check_isotropy() {
  // Isotropy: 4096 random pairs and the same pairs rotated about the normal by a random angle.
  constexpr int kPairs = 4096;
  Pcg32 rng(0x15071, 0x5eed);
  std::vector<Vec3> wo(2 * kPairs), wi(2 * kPairs);
  for (int i = 0; i < kPairs; ++i) {
    wo[size_t(i)] = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
    wi[size_t(i)] = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
    const float phi = kTwoPi * rng.next_float();
    wo[size_t(kPairs + i)] = rotate_z(wo[size_t(i)], phi), wi[size_t(kPairs + i)] = rotate_z(wi[size_t(i)], phi);
  }
  std::vector<Rgb> f(wo.size());
  exact_(wo, wi, f);
  for (size_t i = 0; i < size_t(kPairs); ++i)
    for (int c = 0; c < 3; ++c) {
      const double a = f[i][c], b = f[kPairs + i][c];
      const double scale = std::max(std::abs(a), std::abs(b));
      if (!(scale > 0) || !std::isfinite(scale)) continue;
      anisotropy_ = std::max(anisotropy_, std::abs(a - b) / scale);
    }
  isotropic_ = anisotropy_ < 1e-3;
}

FileBrdf::Params parse_param_assignments(const std::vector<std::string>& assignments) {
  FileBrdf::Params out;
  for (const std::string& a : assignments) {
    const size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(fmt::format("--param '{}': expected NAME=VALUE", printable(a, 60)));
    out.emplace_back(a.substr(0, eq), a.substr(eq + 1));
  }
  return out;
}

}  // namespace facet
