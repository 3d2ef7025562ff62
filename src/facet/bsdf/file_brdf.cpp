// facet/bsdf/file_brdf.cpp — see file_brdf.h.
#include "facet/bsdf/file_brdf.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/parallel.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace facet {

namespace {

Vec3 rotate_z(Vec3 w, float phi) {
  const float c = std::cos(phi), s = std::sin(phi);
  return {c * w.x - s * w.y, s * w.x + c * w.y, w.z};
}

}  // namespace

std::shared_ptr<FileBrdf> FileBrdf::load(const std::string& path, const Params& params) {
  BrdfFile file = load_brdf_file(path);
  for (const auto& [name, value] : params) set_param(file, name, value);
  return std::make_shared<FileBrdf>(std::move(file));
}

MerlBrdf FileBrdf::build_table(const GlslBrdf& glsl) {
  MerlBrdf m = MerlBrdf::tabulate_batch([&](std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> out) { glsl.eval(wo, wi, out); });
  m.set_lookup(MerlLookup::trilinear);
  m.build_sampler();
  return m;
}

FileBrdf::FileBrdf(BrdfFile file)
    : glsl_(std::make_shared<GlslBrdf>(std::move(file))),
      exact_([g = glsl_](std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> f) { g->eval(wo, wi, f); }),
      table_(build_table(*glsl_)) {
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
  glsl_->eval(wo, wi, f);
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

std::vector<std::shared_ptr<FileBrdf>> load_file_brdfs(const std::vector<std::string>& paths, const FileBrdf::Params& params) {
  std::vector<BrdfFile> files;
  for (const std::string& p : paths) files.push_back(load_brdf_file(p));
  for (const auto& [name, value] : params) {
    bool used = false;
    for (BrdfFile& f : files)
      if (f.find(name)) set_param(f, name, value), used = true;
    if (!used) throw InputError(fmt::format("--param {}={}: no parameter '{}' in {}", printable(name, 40), printable(value, 40), printable(name, 40),
                                            paths.size() == 1 ? paths[0] : "any of the files"));
  }
  // In parallel: the GL batches take turns on the one context, the samplers' tables build side by side.
  std::vector<std::shared_ptr<FileBrdf>> out(files.size());
  // An error (a GLSL compile error) is the first file's with one, as in a serial loop.
  parallel_indices(files.size(), 0, [&](size_t i) { out[i] = std::make_shared<FileBrdf>(std::move(files[i])); });
  return out;
}

}  // namespace facet
