// facet/scene/material_spec.cpp — see material_spec.h.
#include "facet/scene/material_spec.h"

#include "facet/math/shortest.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "facet/error.h"
#include "facet/math/from_chars.h"
#include "facet/file.h"
#include "facet/suggest.h"

namespace facet {

namespace {

std::vector<std::string> key_names(std::span<const std::string> extra = {}) {
  std::vector<std::string> names;
  for (MaterialParam p : all_params()) names.emplace_back(param_name(p));
  for (const char* k : {"specTrans", "diffTrans", "ior", "thin", "khrSheenColor", "khrSheenRoughness", "baseColor", "model", "gRemap", "name", "undetermined"})
    names.emplace_back(k);
  names.insert(names.end(), extra.begin(), extra.end());
  return names;
}

float checked_value(double v, const std::string& key, const std::string& where) {
  if (!std::isfinite(v)) throw InputError(fmt::format("{}: {} is not a finite number", where, key));
  if (v < 0.0 || v > 1.0) throw InputError(fmt::format("{}: {} = {} is out of range [0, 1]", where, key, v));
  return static_cast<float>(v);
}

double parse_double(std::string_view text, const std::string& key, const std::string& where) {
  double v = 0;
  const char* begin = text.data();
  if (!text.empty() && *begin == '+') ++begin;
  const auto [ptr, ec] = from_chars_double(begin, text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
    throw InputError(fmt::format("{}: {} = '{}' is not a number", where, key, text));
  return v;
}

// The transmission keys (Burley 2015): specTrans, diffTrans in [0, 1], ior in [1, 3]; thin is
// a flag. False for any other key.
bool set_transmission(MaterialSpec& spec, const std::string& key, double v, const std::string& where) {
  if (key != "specTrans" && key != "diffTrans" && key != "ior") return false;
  if (key != "ior" && !std::isfinite(v)) throw InputError(fmt::format("{}: {} is not a finite number", where, key));
  if (const std::string e = set_extra_material_field(spec.material, key, v); !e.empty()) throw InputError(fmt::format("{}: {}", where, e));
  return true;
}

// disney2012 has no transmission: a transmissive material with it is an error, not a silent
// opaque surface.
void check_model(const MaterialSpec& spec, const std::string& where) {
  if (spec.options.model == Model::disney2012 && (spec.material.spec_trans > 0 || (spec.material.thin && spec.material.diff_trans > 0)))
    throw InputError(fmt::format("{}: specTrans/diffTrans need model principled (disney2012 has no transmission)", where));
}

void set_model(MaterialSpec& spec, const std::string& value, const std::string& where) {
  const auto m = parse_model(value);
  if (!m) throw InputError(fmt::format("{}: model '{}' is unknown (disney2012, principled or openpbr)", where, value));
  spec.options.model = *m;
}

}  // namespace

namespace {

// {"model": "openpbr", "name": ..., OpenPBR's parameters by their own names}.
MaterialSpec parse_openpbr_json(const nlohmann::json& j, const std::string& where, std::span<const std::string> extra_keys) {
  MaterialSpec spec;
  OpenPbrMaterial m;
  for (const auto& [key, value] : j.items()) {
    const std::string at = fmt::format("{}: \"{}\"", where, key);
    if (key == "model") continue;
    if (key == "name") {
      if (!value.is_string()) throw InputError(at + " must be a string");
      spec.name = value.get<std::string>();
      continue;
    }
    const OpenPbrParam* p = find_openpbr_param(key);
    if (!p) {
      std::vector<std::string> names = {"model", "name"};
      for (const OpenPbrParam& q : openpbr_params()) names.emplace_back(q.name);
      names.insert(names.end(), extra_keys.begin(), extra_keys.end());
      // The Disney names a user of the principled model reaches for first, with their OpenPBR kin.
      static const std::pair<std::string_view, std::string_view> kKin[] = {
          {"baseColor", "base_color"}, {"metallic", "base_metalness"}, {"roughness", "specular_roughness"},
          {"anisotropic", "specular_roughness_anisotropy"}, {"specular", "specular_weight"}, {"specularTint", "specular_color"},
          {"clearcoat", "coat_weight"}, {"clearcoatGloss", "coat_roughness"}, {"sheen", "fuzz_weight"}, {"subsurface", "subsurface_weight"},
          {"ior", "specular_ior"}, {"specTrans", "transmission_weight"}};
      for (const auto& [disney, openpbr] : kKin)
        if (key == disney)
          throw InputError(fmt::format("{}: \"{}\" is a Disney parameter; the openpbr model's kin of it is \"{}\"", where, key, openpbr));
      throw InputError(fmt::format("{}: {} (an openpbr material takes OpenPBR Surface's parameter names)", where, unknown_word("key", key, names)));
    }
    std::string e;
    if (p->kind == OpenPbrKind::color) {
      if (!value.is_array() || value.size() != 3 || !value[0].is_number() || !value[1].is_number() || !value[2].is_number())
        throw InputError(at + " must be an array of 3 numbers (linear RGB)");
      for (int c = 0; c < 3 && e.empty(); ++c) e = set_openpbr_param(m, key, value[size_t(c)].get<float>(), c);
    } else if (p->kind == OpenPbrKind::flag) {
      if (!value.is_boolean()) throw InputError(at + " must be true or false");
      e = set_openpbr_param(m, key, value.get<bool>() ? 1.0f : 0.0f);
    } else {
      if (!value.is_number()) throw InputError(at + " must be a number");
      const double v = value.get<double>();
      e = set_openpbr_param(m, key, std::isfinite(v) && std::abs(v) > 3.4e38 ? float(std::copysign(HUGE_VALF, v)) : float(v));
    }
    if (!e.empty()) throw InputError(fmt::format("{}: {}", where, e));
  }
  if (const std::string e = validate_openpbr(m); !e.empty()) throw InputError(fmt::format("{}: {}", where, e));
  spec.openpbr = std::make_shared<const OpenPbrBrdf>(m);
  return spec;
}

}  // namespace

MaterialSpec parse_material_inline(std::string_view text, const BrdfOptions& defaults) {
  const std::string where = fmt::format("material '{}'", text);
  // model=openpbr anywhere: the list is OpenPBR's names, a colour as r/g/b, a flag true or false.
  bool openpbr = false;
  for (size_t at = text.find("model=openpbr"); at != std::string_view::npos; at = text.find("model=openpbr", at + 1)) {
    const size_t end = at + 13;
    openpbr = openpbr || ((at == 0 || text[at - 1] == ',') && (end == text.size() || text[end] == ','));
  }
  if (openpbr) {
    nlohmann::json j = nlohmann::json::object();
    size_t start = 0;
    while (start <= text.size()) {
      const size_t comma = std::min(text.find(',', start), text.size());
      const std::string item(text.substr(start, comma - start));
      start = comma + 1;
      if (item.empty()) continue;
      const size_t eq = item.find('=');
      if (eq == std::string::npos) throw InputError(fmt::format("{}: '{}' is not key=value", where, item));
      const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
      if (key == "model" || key == "name") {
        j[key] = value;
      } else if (value == "true" || value == "false") {
        j[key] = value == "true";
      } else if (value.find('/') != std::string::npos) {
        nlohmann::json rgb = nlohmann::json::array();
        size_t s = 0;
        while (s <= value.size()) {
          const size_t slash = std::min(value.find('/', s), value.size());
          rgb.push_back(parse_double(std::string_view(value).substr(s, slash - s), key, where));
          s = slash + 1;
        }
        j[key] = rgb;
      } else {
        j[key] = parse_double(value, key, where);
      }
    }
    return parse_openpbr_json(j, where, {});
  }
  MaterialSpec spec;
  spec.options = defaults;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view item = text.substr(start, comma - start);
    start = comma + 1;
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos)
      throw InputError(fmt::format("{}: '{}' is not key=value", where, item));
    const std::string key(item.substr(0, eq));
    const std::string_view value = item.substr(eq + 1);
    if (key == "name") {
      spec.name = std::string(value);
    } else if (key == "model") {
      set_model(spec, std::string(value), where);
    } else if (key == "gRemap") {
      if (value != "0" && value != "1" && value != "true" && value != "false")
        throw InputError(fmt::format("{}: gRemap = '{}' must be true or false", where, value));
      spec.options.g_remap = value == "1" || value == "true";
    } else if (key == "baseColor" || key == "khrSheenColor") {
      // r/g/b, or one grey value
      std::vector<float> c;
      for (size_t p = 0; p <= value.size();) {
        const size_t slash = std::min(value.find('/', p), value.size());
        c.push_back(checked_value(parse_double(value.substr(p, slash - p), key, where), key, where));
        p = slash + 1;
      }
      if (c.size() == 1) c = {c[0], c[0], c[0]};
      if (c.size() != 3) throw InputError(fmt::format("{}: {} = '{}' must be r/g/b or one value", where, key, value));
      (key == "baseColor" ? spec.material.base_color : spec.material.khr_sheen_color) = {c[0], c[1], c[2]};
    } else if (key == "khrSheenRoughness") {
      spec.material.khr_sheen_roughness = checked_value(parse_double(value, key, where), key, where);
    } else if (key == "thin") {
      if (value != "0" && value != "1" && value != "true" && value != "false")
        throw InputError(fmt::format("{}: thin = '{}' must be true or false", where, value));
      spec.material.thin = value == "1" || value == "true";
    } else if (const auto param = param_from_name(key)) {
      set_param(spec.material, *param, checked_value(parse_double(value, key, where), key, where));
    } else if (key == "specTrans" || key == "diffTrans" || key == "ior") {
      set_transmission(spec, key, parse_double(value, key, where), where);
    } else {
      throw InputError(fmt::format("{}: {}", where, unknown_word("key", key, key_names())));
    }
  }
  check_model(spec, where);
  return spec;
}

MaterialSpec parse_material_json(const nlohmann::json& j, const std::string& where, const BrdfOptions& defaults,
                                 std::span<const std::string> extra_keys) {
  if (!j.is_object()) throw InputError(fmt::format("{}: a material must be a JSON object", where));
  if (j.contains("model") && j["model"].is_string() && j["model"].get<std::string>() == "openpbr")
    return parse_openpbr_json(j, where, extra_keys);
  MaterialSpec spec;
  spec.options = defaults;
  for (const auto& [key, value] : j.items()) {
    const std::string at = fmt::format("{}: \"{}\"", where, key);
    if (key == "name") {
      if (!value.is_string()) throw InputError(at + " must be a string");
      spec.name = value.get<std::string>();
    } else if (key == "undetermined") {
      // facet fit's note of the parameters its data did not determine: information, not a setting.
      if (!value.is_array()) throw InputError(at + " must be an array of parameter names");
    } else if (key == "model") {
      if (!value.is_string()) throw InputError(at + " must be a string");
      set_model(spec, value.get<std::string>(), where);
    } else if (key == "gRemap") {
      if (!value.is_boolean()) throw InputError(at + " must be true or false");
      spec.options.g_remap = value.get<bool>();
    } else if (key == "baseColor" || key == "khrSheenColor") {
      if (!value.is_array() || value.size() != 3 || !value[0].is_number() || !value[1].is_number() || !value[2].is_number())
        throw InputError(at + " must be an array of 3 numbers (linear RGB)");
      (key == "baseColor" ? spec.material.base_color : spec.material.khr_sheen_color) = {
          checked_value(value[0].get<double>(), key, where), checked_value(value[1].get<double>(), key, where),
          checked_value(value[2].get<double>(), key, where)};
    } else if (key == "khrSheenRoughness") {
      if (!value.is_number()) throw InputError(at + " must be a number");
      spec.material.khr_sheen_roughness = checked_value(value.get<double>(), key, where);
    } else if (key == "thin") {
      if (!value.is_boolean()) throw InputError(at + " must be true or false");
      spec.material.thin = value.get<bool>();
    } else if (const auto param = param_from_name(key)) {
      if (!value.is_number()) throw InputError(at + " must be a number");
      set_param(spec.material, *param, checked_value(value.get<double>(), key, where));
    } else if (key == "specTrans" || key == "diffTrans" || key == "ior") {
      if (!value.is_number()) throw InputError(at + " must be a number");
      set_transmission(spec, key, value.get<double>(), where);
    } else {
      throw InputError(fmt::format("{}: {}", where, unknown_word("key", key, key_names(extra_keys))));
    }
  }
  check_model(spec, where);
  return spec;
}

MaterialSpec load_material_file(const std::string& path, const BrdfOptions& defaults) {
  const std::string text = read_input_file(path, "material file", kMaxTextBytes);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // e.what() reads "[json.exception.parse_error.101] parse error at line L, column C: ..."
    std::string msg = e.what();
    const size_t at = msg.find("parse error");
    throw InputError(fmt::format("{}: {}", path, at == std::string::npos ? msg : msg.substr(at)));
  }
  MaterialSpec spec = parse_material_json(j, path, defaults);
  if (spec.name.empty()) {
    const size_t slash = path.find_last_of('/');
    spec.name = path.substr(slash == std::string::npos ? 0 : slash + 1);
    if (spec.name.size() > 5) spec.name.resize(spec.name.size() - 5);  // drop ".json"
  }
  return spec;
}

MaterialSpec parse_material_argument(const std::string& arg, const BrdfOptions& defaults) {
  if (arg.size() > 5 && arg.compare(arg.size() - 5, 5, ".json") == 0) return load_material_file(arg, defaults);
  MaterialSpec spec = parse_material_inline(arg, defaults);
  if (spec.name.empty()) spec.name = arg.empty() ? "defaults" : arg;
  return spec;
}

nlohmann::json material_to_json(const MaterialSpec& spec) {
  nlohmann::json j;
  if (!spec.name.empty()) j["name"] = spec.name;
  if (spec.openpbr) {
    j["model"] = "openpbr";
    const OpenPbrMaterial& m = spec.openpbr->material();
    for (const OpenPbrParam& p : openpbr_params()) {
      const std::string name(p.name);
      if (p.kind == OpenPbrKind::color)
        j[name] = {shortest(get_openpbr_param(m, p.name, 0)), shortest(get_openpbr_param(m, p.name, 1)), shortest(get_openpbr_param(m, p.name, 2))};
      else if (p.kind == OpenPbrKind::flag)
        j[name] = get_openpbr_param(m, p.name) != 0;
      else
        j[name] = shortest(get_openpbr_param(m, p.name));
    }
    return j;
  }
  j["model"] = std::string(model_name(spec.options.model));
  if (spec.options.g_remap) j["gRemap"] = true;
  const DisneyMaterial& m = spec.material;
  j["baseColor"] = {shortest(m.base_color.r), shortest(m.base_color.g), shortest(m.base_color.b)};
  for (MaterialParam p : all_params()) {
    if (p == MaterialParam::base_color_r || p == MaterialParam::base_color_g || p == MaterialParam::base_color_b) continue;
    j[std::string(param_name(p))] = shortest(get_param(m, p));
  }
  if (max_component(m.khr_sheen_color) > 0) {
    j["khrSheenColor"] = {shortest(m.khr_sheen_color.r), shortest(m.khr_sheen_color.g), shortest(m.khr_sheen_color.b)};
    j["khrSheenRoughness"] = shortest(m.khr_sheen_roughness);
  }
  if (is_transmissive(m)) {
    j["specTrans"] = shortest(m.spec_trans), j["diffTrans"] = shortest(m.diff_trans), j["ior"] = shortest(m.ior);
    if (m.thin) j["thin"] = true;
  }
  return j;
}

std::span<const std::string_view> extra_material_fields() {
  static constexpr std::string_view kNames[] = {"specTrans", "diffTrans", "ior", "thin", "khrSheenColor_r", "khrSheenColor_g", "khrSheenColor_b",
                                                "khrSheenRoughness"};
  return kNames;
}

FieldRange extra_material_field_range(std::string_view name) {
  if (name == "ior") return {1, 3, false};
  if (name == "thin") return {0, 1, true};
  return {0, 1, false};
}

std::string set_extra_material_field(DisneyMaterial& m, std::string_view name, double v) {
  const auto known = extra_material_fields();
  if (std::find(known.begin(), known.end(), name) == known.end()) return fmt::format("'{}' is not a material field", name);
  const FieldRange r = extra_material_field_range(name);
  if (r.flag && v != r.lo && v != r.hi) return fmt::format("{} = {} must be {} or {}", name, v, r.lo, r.hi);
  if (!(v >= r.lo && v <= r.hi)) return fmt::format("{} = {} is out of range [{}, {}]", name, v, r.lo, r.hi);
  const float f = float(v);
  if (name == "ior") m.ior = f;
  else if (name == "thin") m.thin = v == r.hi;
  else if (name == "specTrans") m.spec_trans = f;
  else if (name == "diffTrans") m.diff_trans = f;
  else if (name == "khrSheenColor_r") m.khr_sheen_color.r = f;
  else if (name == "khrSheenColor_g") m.khr_sheen_color.g = f;
  else if (name == "khrSheenColor_b") m.khr_sheen_color.b = f;
  else m.khr_sheen_roughness = f;  // khrSheenRoughness, the last of the list
  return "";
}

double get_extra_material_field(const DisneyMaterial& m, std::string_view name) {
  if (name == "ior") return m.ior;
  if (name == "thin") return m.thin ? 1 : 0;
  if (name == "specTrans") return m.spec_trans;
  if (name == "diffTrans") return m.diff_trans;
  if (name == "khrSheenColor_r") return m.khr_sheen_color.r;
  if (name == "khrSheenColor_g") return m.khr_sheen_color.g;
  if (name == "khrSheenColor_b") return m.khr_sheen_color.b;
  if (name == "khrSheenRoughness") return m.khr_sheen_roughness;
  throw std::invalid_argument(fmt::format("'{}' is not a material field", name));
}

AnyBrdf brdf_of(const MaterialSpec& spec) {
  if (spec.openpbr) return AnyBrdf(spec.openpbr.get());
  if (spec.measured) return AnyBrdf(spec.measured.get());
  if (spec.rgl) return AnyBrdf(spec.rgl.get());
  if (spec.brdf_file) return AnyBrdf(spec.brdf_file.get());
  if (is_transmissive(spec.material)) return AnyBrdf(std::make_shared<const TransmissiveBsdf>(spec.material, spec.options));
  return AnyBrdf(DisneyBrdf(spec.material, spec.options));
}

}  // namespace facet
