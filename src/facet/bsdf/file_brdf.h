// facet/bsdf/file_brdf.h — a `.brdf` file as a BRDF of every door: the kind behind AnyBrdf.
//
// Two faces of one function. Exact: eval_exact runs the file's GLSL (GlslBrdf) on a batch of
// direction pairs — what `facet verify`'s positivity, reciprocity and albedo, `facet brdf eval`,
// the plots and `facet fit` see. Per sample: eval / sample / pdf read a table built once per
// material from that GLSL (MerlBrdf::tabulate_batch: 1.46 M pairs at the MERL bins' centres,
// trilinear lookup, its tabulated exact-pdf sampler) — what the renderer sees, so that no GL call
// happens per sample. The table is built when first used (a scene builds it at load, so that a
// render's threads only read it); what only evaluates (brdf eval, the plots) never pays for it. The table is isotropic and reciprocal by construction (MERL's
// parametrisation); `isotropic()` says whether the file's function is (checked at load on random
// pairs rotated about the normal), and a render of an anisotropic file is refused with that reason.
//
//   FileBrdf::load(path, params)   parses, sets NAME=VALUE parameters, compiles and tabulates
//   FileBrdf(file, exact)          the same over any evaluator of the file's GLSL (the explorer's
//                                  WebGL2, web/): the table is built when first used
//   load_file_brdfs(paths, params) several, each with the parameters it has
//   eval_exact(wo, wi, f)          the GLSL's values for a batch
//   eval / sample / pdf / eval_pdf the table's (AnyBrdf's interface)
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "facet/bsdf/brdf.h"
#include "facet/bsdf/brdf_file.h"
#include "facet/bsdf/glsl_brdf.h"
#include "facet/bsdf/merl.h"

namespace facet {

class FileBrdf {
 public:
  // The parameters as (name, value text) pairs, applied in order over the file's defaults.
  using Params = std::vector<std::pair<std::string, std::string>>;
  static std::shared_ptr<FileBrdf> load(const std::string& path, const Params& params = {});
  explicit FileBrdf(BrdfFile file);  // GL (file_brdf_gl.cpp): compiled with GlslBrdf
  FileBrdf(BrdfFile file, MerlBrdf::BatchEval exact);

  const BrdfFile& file() const { return file_; }
  bool has_glsl() const { return bool(glsl_); }
  const GlslBrdf& glsl() const;  // the GL evaluator; std::logic_error for one made over another
  const MerlBrdf& table() const;  // built on first use, once (thread-safe)
  bool isotropic() const { return isotropic_; }
  double anisotropy() const { return anisotropy_; }  // largest relative change under rotation

  // Through a function set by the constructor (file_brdf.cpp), so that code which only routes to a
  // FileBrdf (checks.cpp, in the WebAssembly build too) does not link GL.
  void eval_exact(std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> f) const { exact_(wo, wi, f); }
  Rgb eval_exact(Vec3 wo, Vec3 wi) const {
    Rgb f;
    exact_(std::span<const Vec3>(&wo, 1), std::span<const Vec3>(&wi, 1), std::span<Rgb>(&f, 1));
    return f;
  }

  Rgb eval(Vec3 wo, Vec3 wi) const { return table().eval(wo, wi); }
  BrdfSample sample(Vec3 wo, Vec2 u, float u_lobe) const { return table().sample(wo, u, u_lobe); }
  float pdf(Vec3 wo, Vec3 wi) const { return table().pdf(wo, wi); }
  EvalPdf eval_pdf(Vec3 wo, Vec3 wi) const { return table().eval_pdf(wo, wi); }

 private:
  explicit FileBrdf(std::shared_ptr<GlslBrdf> glsl);
  void check_isotropy();
  BrdfFile file_;
  std::shared_ptr<GlslBrdf> glsl_;
  MerlBrdf::BatchEval exact_;
  mutable std::once_flag tabulated_;
  mutable std::unique_ptr<MerlBrdf> table_;
  bool isotropic_ = true;
  double anisotropy_ = 0;
};

// "NAME=VALUE" assignments (the CLI's --param) as Params; InputError for one without '='.
FileBrdf::Params parse_param_assignments(const std::vector<std::string>& assignments);
// Loads every file with the assignments that name one of its parameters; an assignment that names
// a parameter of none of them is an InputError.
std::vector<std::shared_ptr<FileBrdf>> load_file_brdfs(const std::vector<std::string>& paths, const FileBrdf::Params& params);

}  // namespace facet
