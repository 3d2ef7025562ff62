// facet/bsdf/transmissive.h — the principled BSDF of a transmissive material (Burley 2015, §3):
// a mix of the opaque principled BRDF and a rough dielectric (dielectric.h),
//
//   f = (1 − t − d)·f_opaque + t·f_dielectric + d·baseColor/π (below),
//   t = specTrans·(1 − metallic),  d = diffTrans·(1 − specTrans)·(1 − metallic) on thin sheets,
//
// each part energy-conserving, so the mix is: a white transmissive material carries exactly the
// flux it receives. Clearcoat and sheen layer the opaque part only (Burley 2015 applies sheen to
// the diffuse alone; facet's coat over glass would need its own transmission tables). The
// dielectric's roughness is isotropic (anisotropic only shapes the opaque specular lobe).
//
//   TransmissiveBsdf(material, options)  per material: the opaque BRDF and both orientations
//                                        of the dielectric (viewer outside, viewer inside)
//   TransmissiveView{bsdf, inside}       one hit's view of it: eval / sample / pdf / eval_pdf in
//                                        the local frame, +z towards the viewer's side
//   is_transmissive(material)
#pragma once

#include "facet/bsdf/dielectric.h"
#include "facet/bsdf/disney.h"

namespace facet {

inline bool is_transmissive(const DisneyMaterial& m) {
  return m.spec_trans > 0 || (m.thin && m.diff_trans > 0);
}

class TransmissiveBsdf {
 public:
  TransmissiveBsdf(const DisneyMaterial& m, const BrdfOptions& o);

  // inside: the viewer is inside the object (the side opposite the geometric normal); the local
  // +z points at the viewer either way.
  EvalPdf eval_pdf(Vec3 wo, Vec3 wi, bool inside) const;
  BrdfSample sample(Vec3 wo, Vec2 u, float u_lobe, bool inside) const;
  // (η_i/η_o)² for a pair through the interface, else 1 (dielectric.h, flux_scale).
  float flux_scale(Vec3 wo, Vec3 wi, bool inside) const;

  const DisneyBrdf& opaque() const { return opaque_; }
  const DisneyMaterial& material() const { return opaque_.material(); }
  float glass_weight() const { return w_glass_; }
  float diffuse_transmission_weight() const { return w_diff_; }
  // Beer–Lambert inside a solid object is the renderer's (scene Material), not the BSDF's.
  bool thin() const { return out_.thin(); }
  // The random-walk reference for clear solid glass (DielectricBsdf::set_walk_reference): false
  // where the material is not all rough dielectric (specTrans 1, metallic 0, not thin).
  bool set_walk_reference();

 private:
  DisneyBrdf opaque_;
  DielectricBsdf out_, in_;  // seen from outside (index 1 on +z) and from inside
  float w_glass_ = 0, w_diff_ = 0;
  Rgb tint_;
};

struct TransmissiveView {
  const TransmissiveBsdf* bsdf = nullptr;
  bool inside = false;

  Rgb eval(Vec3 wo, Vec3 wi) const { return bsdf->eval_pdf(wo, wi, inside).f; }
  float pdf(Vec3 wo, Vec3 wi) const { return bsdf->eval_pdf(wo, wi, inside).pdf; }
  EvalPdf eval_pdf(Vec3 wo, Vec3 wi) const { return bsdf->eval_pdf(wo, wi, inside); }
  BrdfSample sample(Vec3 wo, Vec2 u, float u_lobe) const { return bsdf->sample(wo, u, u_lobe, inside); }
};

}  // namespace facet
