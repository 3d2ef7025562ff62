// facet/scene/material_spec.h — a material as users write it: a JSON object (files, scenes, the
// output of `facet fit`) or an inline "key=value,key=value" list on the command line.
//
//   MaterialSpec                    name, Disney parameters, model options; or a measured BRDF
//   brdf_of(spec)                   the spec's BRDF as the closed value type (bsdf.h)
//   parse_material_inline(text)     "roughness=0.3,metallic=1,baseColor=0.9/0.6/0.2,model=disney2012,name=gold"
//   parse_material_json(j, where)   {"name": ..., "model": ..., "gRemap": false, "baseColor": [r, g, b],
//                                    "metallic": ..., ...}; parameter names as in the CSV contract;
//                                   with "model": "openpbr", OpenPBR Surface's own names instead
//                                   ("base_color": [r, g, b], "specular_roughness": ..., colours as
//                                   arrays, "geometry_thin_walled" a boolean; openpbr.h)
//   load_material_file(path)        a JSON file holding one such object
//   material_to_json(spec)          the inverse, for printing
// Every error is an InputError naming the source and the key. baseColor is linear RGB.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "facet/bsdf/bsdf.h"

namespace facet {

struct MaterialSpec {
  std::string name;
  DisneyMaterial material;
  BrdfOptions options;
  std::shared_ptr<const MerlBrdf> measured;  // when set, replaces the Disney model
  std::shared_ptr<const FileBrdf> brdf_file;  // a BRDF Explorer .brdf file: when set, likewise
  std::shared_ptr<const RglBrdf> rgl;          // an RGL measured BRDF (.bsdf): when set, likewise
  // "model": "openpbr": the OpenPBR Surface parameters (OpenPBR's own names) and their BRDF.
  std::shared_ptr<const OpenPbrBrdf> openpbr;
};

// The material fields of the batch doors (CSV columns, Python's structured arrays) besides the
// thirteen Disney parameters: specTrans, diffTrans (in [0, 1]), ior (in [1, 3]), thin (0 or 1),
// khrSheenColor_r, _g, _b and khrSheenRoughness (in [0, 1]). set_extra_material_field returns ""
// once set, else what is wrong ("ior = 5 is out of range [1, 3]").
std::span<const std::string_view> extra_material_fields();
std::string set_extra_material_field(DisneyMaterial& m, std::string_view name, double v);
// An extra field's value (thin as 0 or 1) and its range ([lo, hi]; `flag`: only lo or hi), the
// one place set_extra_material_field checks against, and what the explorer's controls span.
double get_extra_material_field(const DisneyMaterial& m, std::string_view name);
struct FieldRange {
  double lo = 0, hi = 1;
  bool flag = false;
};
FieldRange extra_material_field_range(std::string_view name);

// Whether the spec is measured data (MERL or RGL): no Disney parameters, no material columns.
inline bool is_measured(const MaterialSpec& spec) { return spec.measured || spec.rgl; }
// The BRDF of a spec: the measured or .brdf one it refers to, or its Disney BRDF (built here, owned).
AnyBrdf brdf_of(const MaterialSpec& spec);

// `defaults`: the model options of a material that names none (the CLI's --model).
MaterialSpec parse_material_inline(std::string_view text, const BrdfOptions& defaults = {});
// `extra_keys`: the keys a caller reads itself (a scene's textures, emission, …), listed and
// suggested with the material's own when a key is unknown.
MaterialSpec parse_material_json(const nlohmann::json& j, const std::string& where, const BrdfOptions& defaults = {},
                                 std::span<const std::string> extra_keys = {});
MaterialSpec load_material_file(const std::string& path, const BrdfOptions& defaults = {});
// An argument that ends in ".json" is a file, anything else an inline list.
MaterialSpec parse_material_argument(const std::string& arg, const BrdfOptions& defaults = {});
nlohmann::json material_to_json(const MaterialSpec& spec);

}  // namespace facet
