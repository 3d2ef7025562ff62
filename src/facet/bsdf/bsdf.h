// facet/bsdf/bsdf.h — the one closed BSDF value type every door of facet uses: the renderer, the
// CSV batch interface, verify, fit and the plots.
//
//   LambertBrdf        ρ/π, cosine-sampled (analytic tests, scenes' "lambert" materials)
//   EvalPdf            f and the density of the sampling routine at one direction pair, at once
//   AnyBrdf            a Disney BRDF (either model; owned, or shared with the material that keeps
//                      it), a Lambertian one, a measured table, or a user's `.brdf` file (its
//                      table per sample; file_brdf.h), or an OpenPBR Surface (openpbr.h), behind eval / sample / pdf /
//                      eval_pdf in the local frame (brdf.h); the kinds are chosen in this file only,
//                      by std::visit
//   Bsdf               an AnyBrdf at a shading point: it owns the shading frame and is the only
//                      place that converts between world and local directions
#pragma once

#include <memory>
#include <span>
#include <variant>

#include "facet/bsdf/brdf.h"
#include "facet/bsdf/disney.h"
#include "facet/bsdf/file_brdf.h"
#include "facet/bsdf/merl.h"
#include "facet/bsdf/openpbr.h"
#include "facet/bsdf/rgl.h"
#include "facet/bsdf/transmissive.h"
#include "facet/math/frame.h"

namespace facet {

struct LambertBrdf {
  Rgb albedo{1.0f};

  Rgb eval(Vec3 wo, Vec3 wi) const;
  BrdfSample sample(Vec3 wo, Vec2 u, float u_lobe) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  EvalPdf eval_pdf(Vec3 wo, Vec3 wi) const { return {eval(wo, wi), pdf(wo, wi)}; }
};

class AnyBrdf {
 public:
  // Every call goes through here: the one place that knows the kinds. f(b) is called with the
  // concrete BRDF (each kind has eval / sample / pdf / eval_pdf); a batch over many rows of one
  // BRDF visits once and loops inside, so that the kind is chosen once, not per row.
  template <typename F>
  decltype(auto) visit(F&& f) const {
    return std::visit(
        [&](const auto& k) -> decltype(auto) {
          using K = std::decay_t<decltype(k)>;
          if constexpr (std::is_pointer_v<K>) {
            return f(*k);
          } else {
            return f(k);
          }
        },
        kind_);
  }

  AnyBrdf() : kind_(LambertBrdf{}) {}
  // By pointer: refers to a BRDF kept alive by its owner (a scene material, a loaded file).
  explicit AnyBrdf(const DisneyBrdf* shared) : kind_(shared) {}
  explicit AnyBrdf(const MerlBrdf* shared) : kind_(shared) {}
  explicit AnyBrdf(const FileBrdf* shared) : kind_(shared) {}
  explicit AnyBrdf(const RglBrdf* shared) : kind_(shared) {}
  explicit AnyBrdf(const OpenPbrBrdf* shared) : kind_(shared) {}
  explicit AnyBrdf(std::shared_ptr<const OpenPbrBrdf> own) : kind_(OwnedOpenPbr{std::move(own)}) {}
  // By value: owns a BRDF built for one shading point (a textured hit) or one query.
  explicit AnyBrdf(DisneyBrdf own) : kind_(std::move(own)) {}
  explicit AnyBrdf(LambertBrdf own) : kind_(own) {}
  // A transmissive material at one hit (the renderer keeps the TransmissiveBsdf), or owned.
  explicit AnyBrdf(TransmissiveView view) : kind_(view) {}
  explicit AnyBrdf(std::shared_ptr<const TransmissiveBsdf> own, bool inside = false)
      : kind_(OwnedTransmissive{std::move(own), inside}) {}

  Rgb eval(Vec3 wo, Vec3 wi) const {
    return visit([&](const auto& b) { return b.eval(wo, wi); });
  }
  BrdfSample sample(Vec3 wo, Vec2 u, float u_lobe) const {
    return visit([&](const auto& b) { return b.sample(wo, u, u_lobe); });
  }
  float pdf(Vec3 wo, Vec3 wi) const {
    return visit([&](const auto& b) { return b.pdf(wo, wi); });
  }
  // f and pdf together; for the Disney BRDF cheaper than the two calls (one half vector, one set
  // of lobe probabilities), and bit-identical to them.
  EvalPdf eval_pdf(Vec3 wo, Vec3 wi) const {
    return visit([&](const auto& b) { return b.eval_pdf(wo, wi); });
  }

  // f for a batch of pairs as exactly as the kind has it: a `.brdf` file's GLSL (its table is what
  // eval reads), every other kind's eval — what the plots draw (one GL batch per view, not per point).
  void eval_exact(std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> f) const;

  // (η_i/η_o)²: what turns f into the flux a direction pair carries; 1 but through a dielectric.
  float flux_scale(Vec3 wo, Vec3 wi) const;
  // The transmissive BSDF, or null.
  const TransmissiveBsdf* transmissive() const;

  // Whether it promises albedo ≤ 1 (`facet verify` fails it on a gain or, white, on a loss).
  bool energy_conserving() const;
  // The Disney BRDF, or null for the other kinds.
  const DisneyBrdf* disney() const;
  // The `.brdf` file, or null.
  const FileBrdf* file() const;
  // The RGL measured BRDF, or null.
  const RglBrdf* rgl() const;
  // The OpenPBR BRDF, or null.
  const OpenPbrBrdf* openpbr() const;

 private:
  struct OwnedTransmissive {
    std::shared_ptr<const TransmissiveBsdf> bsdf;
    bool inside = false;
    Rgb eval(Vec3 wo, Vec3 wi) const { return view().eval(wo, wi); }
    float pdf(Vec3 wo, Vec3 wi) const { return view().pdf(wo, wi); }
    EvalPdf eval_pdf(Vec3 wo, Vec3 wi) const { return view().eval_pdf(wo, wi); }
    BrdfSample sample(Vec3 wo, Vec2 u, float u_lobe) const { return view().sample(wo, u, u_lobe); }
    TransmissiveView view() const { return {bsdf.get(), inside}; }
  };
  struct OwnedOpenPbr {
    std::shared_ptr<const OpenPbrBrdf> brdf;
    Rgb eval(Vec3 wo, Vec3 wi) const { return brdf->eval(wo, wi); }
    float pdf(Vec3 wo, Vec3 wi) const { return brdf->pdf(wo, wi); }
    EvalPdf eval_pdf(Vec3 wo, Vec3 wi) const { return brdf->eval_pdf(wo, wi); }
    BrdfSample sample(Vec3 wo, Vec2 u, float u_lobe) const { return brdf->sample(wo, u, u_lobe); }
  };
  std::variant<const DisneyBrdf*, DisneyBrdf, LambertBrdf, const MerlBrdf*, TransmissiveView, OwnedTransmissive, const FileBrdf*,
               const RglBrdf*, const OpenPbrBrdf*, OwnedOpenPbr>
      kind_;
};

// The same, in world space: the shading frame is applied here and nowhere else.
struct WorldSample {
  Vec3 wi;          // world, unit
  float cos_i = 0;  // cos θi about the shading normal
  Rgb f, weight;    // as in BrdfSample
  float pdf = 0;
  Lobe lobe = Lobe::none;
  bool valid() const { return pdf > 0; }
};

struct WorldEval {
  Rgb f;
  float pdf = 0;
  float cos_i = 0;  // cos θi about the shading normal
};

class Bsdf {
 public:
  Bsdf() = default;
  Bsdf(const Frame& frame, AnyBrdf brdf) : frame_(frame), brdf_(std::move(brdf)) {}

  const Frame& frame() const { return frame_; }
  Vec3 normal() const { return frame_.n; }
  const AnyBrdf& brdf() const { return brdf_; }

  WorldEval eval_pdf(Vec3 wo_world, Vec3 wi_world) const {
    const Vec3 wo = frame_.to_local(wo_world), wi = frame_.to_local(wi_world);
    const EvalPdf e = brdf_.eval_pdf(wo, wi);
    return {e.f, e.pdf, wi.z};
  }
  float flux_scale(Vec3 wo_world, Vec3 wi_world) const {
    return brdf_.flux_scale(frame_.to_local(wo_world), frame_.to_local(wi_world));
  }
  Rgb eval(Vec3 wo_world, Vec3 wi_world) const { return brdf_.eval(frame_.to_local(wo_world), frame_.to_local(wi_world)); }
  float pdf(Vec3 wo_world, Vec3 wi_world) const { return brdf_.pdf(frame_.to_local(wo_world), frame_.to_local(wi_world)); }
  WorldSample sample(Vec3 wo_world, Vec2 u, float u_lobe) const {
    const BrdfSample s = brdf_.sample(frame_.to_local(wo_world), u, u_lobe);
    if (!s.valid()) return {};
    return {normalize(frame_.to_world(s.wi)), s.wi.z, s.f, s.weight, s.pdf, s.lobe};
  }

 private:
  Frame frame_;
  AnyBrdf brdf_;
};

}  // namespace facet
