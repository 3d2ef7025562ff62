// facet/bsdf/file_brdf_gl.cpp — FileBrdf over GlslBrdf, the GL evaluator (file_brdf.h); the rest
// of file_brdf.cpp is GL-free, so the WebAssembly explorer builds it over its WebGL2 evaluator.
#include <fmt/format.h>

#include "facet/bsdf/file_brdf.h"
#include "facet/error.h"
#include "facet/parallel.h"

namespace facet {

std::shared_ptr<FileBrdf> FileBrdf::load(const std::string& path, const Params& params) {
  BrdfFile file = load_brdf_file(path);
  for (const auto& [name, value] : params) set_param(file, name, value);
  return std::make_shared<FileBrdf>(std::move(file));
}

namespace {

MerlBrdf::BatchEval gl_eval(const std::shared_ptr<GlslBrdf>& g) {
  return [g](std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> f) { g->eval(wo, wi, f); };
}

}  // namespace

FileBrdf::FileBrdf(BrdfFile file) : FileBrdf(std::make_shared<GlslBrdf>(std::move(file))) {}

FileBrdf::FileBrdf(std::shared_ptr<GlslBrdf> glsl) : FileBrdf(glsl->file(), gl_eval(glsl)) { glsl_ = std::move(glsl); }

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
  // In parallel: the GL batches take turns on the one context.
  std::vector<std::shared_ptr<FileBrdf>> out(files.size());
  // An error (a GLSL compile error) is the first file's with one, as in a serial loop.
  parallel_indices(files.size(), 0, [&](size_t i) { out[i] = std::make_shared<FileBrdf>(std::move(files[i])); });
  return out;
}

}  // namespace facet
