// web/explorer_api.cpp — the C entry points of facet's WebAssembly module (the BRDF explorer,
// docs/explorer.md). Every number the page shows comes through here from the library's own code:
// materials are parsed by parse_material_inline / parse_material_json (scene/material_spec.h), the
// views' numbers are the plot *_data functions (plot/data.cpp), `fx_batch` is the CSV contract of
// `facet brdf eval | sample | pdf | albedo` (analysis/brdf_batch.h) and the lit sphere samples
// the BSDF with its own sampler. Nothing here evaluates a formula itself.
//
// Conventions: a function returning const char* returns "" on success or a one-line error; data
// are left in a per-slot buffer of doubles, read by the page from the module's heap
// (fx_data / fx_rows / fx_cols).
#include <emscripten/emscripten.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "facet/math/shortest.h"
#include "facet/analysis/brdf_batch.h"
#include "facet/bsdf/brdf_file.h"
#include "facet/bsdf/bsdf.h"
#include "facet/bsdf/conversions.h"
#include "facet/bsdf/file_brdf.h"
#include "facet/bsdf/glsl_brdf.h"
#include "facet/bsdf/merl.h"
#include "facet/error.h"
#include "facet/image/image.h"
#include "facet/image/texture.h"
#include "facet/plot/axes.h"
#include "facet/plot/common.h"
#include "facet/plot/views.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"
#include "facet/scene/material_spec.h"

using namespace facet;

namespace {

constexpr int kSlots = 8;
MaterialSpec g_spec[kSlots];
bool g_set[kSlots] = {};
std::string g_error, g_text;
std::vector<double> g_data;
std::vector<unsigned char> g_bytes;
int g_rows = 0, g_cols = 0;

bool slot_ok(int s) { return s >= 0 && s < kSlots && g_set[s]; }

// The material in a slot, for the views; an InputError when the slot holds none.
const MaterialSpec& spec_at(int slot) {
  if (!slot_ok(slot)) throw InputError("no material in that slot");
  return g_spec[slot];
}

// Stores a material in a slot (the page's add, drop and every slider move).
void put(int slot, MaterialSpec spec) {
  if (slot < 0 || slot >= kSlots) throw InputError("material slot out of range");
  g_spec[slot] = std::move(spec);
  g_set[slot] = true;
}

// Flattens a Table's numeric rows (the material label column, when there is one, is left out).
void keep(const plot::Table& t) {
  g_rows = int(t.rows.size());
  g_cols = g_rows ? int(t.rows[0].size()) : 0;
  g_data.clear();
  g_data.reserve(size_t(g_rows) * size_t(g_cols));
  for (const auto& r : t.rows) g_data.insert(g_data.end(), r.begin(), r.end());
}

template <class F>
const char* guarded(F&& f) {
  try {
    f();
    g_error.clear();
  } catch (const std::exception& e) {
    g_error = e.what();
  }
  return g_error.c_str();
}

// A `.brdf` file's GLSL runs in the page's WebGL2 (explorer.js, Module.facetGlsl), called
// synchronously from here: js_glsl_program compiles GlslBrdf::webgl_source (the file's text
// translated to GLSL ES 3.00, bsdf/glsl_es.h) for a slot with its parameters' values, writing the
// compiler's log into `err` on failure; js_glsl_eval evaluates a batch of pairs (xyz floats).
// In a sphere worker there is no evaluator: the worker gets the file's table as a MERL file.
EM_JS(int, js_glsl_program, (int slot, const char* source, const char* uniforms, char* err, int err_size), {
  const g = Module.facetGlsl;
  const e = g ? g.program(slot, UTF8ToString(source), JSON.parse(UTF8ToString(uniforms)))
              : 'no WebGL2 evaluator of .brdf files in this context';
  if (!e) return 0;
  const bytes = new TextEncoder().encode(e).subarray(0, err_size - 1);
  HEAPU8.set(bytes, err);
  HEAPU8[err + bytes.length] = 0;
  return 1;
});
EM_JS(int, js_glsl_eval, (int slot, const float* wo, const float* wi, int n, float* out), {
  const g = Module.facetGlsl;
  if (!g) return 0;
  const at = p => HEAPF32.subarray(p >> 2, (p >> 2) + 3 * n);
  return g.eval(slot, at(wo), at(wi), n, at(out)) ? 1 : 0;
});

// The FileBrdf's exact evaluator: batches of up to 2^20 pairs through the slot's WebGL2 program.
MerlBrdf::BatchEval webgl_eval(int slot, const std::string& path) {
  return [slot, path](std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> f) {
    const size_t n = std::min({wo.size(), wi.size(), f.size()});
    constexpr size_t kBatch = size_t(1) << 20;
    std::vector<float> a, b, out;
    for (size_t start = 0; start < n; start += kBatch) {
      const size_t m = std::min(kBatch, n - start);
      a.resize(3 * m), b.resize(3 * m), out.assign(3 * m, 0.0f);
      for (size_t i = 0; i < m; ++i)
        for (int c = 0; c < 3; ++c) a[3 * i + size_t(c)] = wo[start + i][c], b[3 * i + size_t(c)] = wi[start + i][c];
      if (!js_glsl_eval(slot, a.data(), b.data(), int(m), out.data()))
        throw InputError(path + ": the WebGL2 evaluation of its GLSL failed");
      for (size_t i = 0; i < m; ++i) f[start + i] = Rgb(out[3 * i], out[3 * i + 1], out[3 * i + 2]);
    }
  };
}

const char* param_type(const BrdfParam& p) {
  return p.type == BrdfParam::Type::scalar ? "float" : p.type == BrdfParam::Type::boolean ? "bool" : "color";
}

// The lit sphere (plot::SphereTracer, the estimator of `facet plot sphere`): its environment, the
// tracer for the material of one slot, and the pass just computed. The page runs it in Web Workers,
// one module each, and sums the passes in pass order.
Environment g_env;
bool g_env_map = false;  // g_env lights the sphere; otherwise the uniform ambient does
std::unique_ptr<plot::SphereTracer> g_tracer;
std::vector<float> g_pass;  // RGB per pixel, 0 off the sphere

}  // namespace

extern "C" {

EMSCRIPTEN_KEEPALIVE const char* fx_version() { return FACET_VERSION; }

// A material from the CLI's inline syntax ("roughness=0.3,metallic=1,model=disney2012").
EMSCRIPTEN_KEEPALIVE const char* fx_set_inline(int slot, const char* text) {
  return guarded([&] {
    put(slot, parse_material_inline(text));
  });
}

// A material from a JSON object (a material file, or the output of `facet fit`).
EMSCRIPTEN_KEEPALIVE const char* fx_set_json(int slot, const char* text, const char* source) {
  return guarded([&] {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(std::string(source) + ": not JSON (" + e.what() + ")");
    }
    put(slot, parse_material_json(j, source));
  });
}

// A measured BRDF from a file the page wrote into the module's file system: a MERL .binary table,
// or an RGL .bsdf tensor file (bsdf/rgl.h), by the extension.
EMSCRIPTEN_KEEPALIVE const char* fx_set_merl(int slot, const char* path, const char* name) {
  return guarded([&] {
    MaterialSpec m;
    m.name = name;
    if (is_rgl_path(path)) m.rgl = std::make_shared<const RglBrdf>(RglBrdf::load(path));
    else m.measured = std::make_shared<const MerlBrdf>(MerlBrdf::load(path));
    put(slot, std::move(m));
  });
}

// A BRDF Explorer `.brdf` file the page wrote into the module's file system, with its parameters
// set from `params` (NAME=VALUE lines, the CLI's --param), compiled for WebGL2 and made a FileBrdf:
// the views evaluate its GLSL exactly (AnyBrdf::eval_exact), the albedo and the sphere sample its
// table, built from the GLSL when first needed. A compile error is "<file>:<line>: GLSL: …".
EMSCRIPTEN_KEEPALIVE const char* fx_set_brdf(int slot, const char* path, const char* name, const char* params) {
  return guarded([&] {
    if (slot < 0 || slot >= kSlots) throw InputError("material slot out of range");
    BrdfFile file = load_brdf_file(path);
    std::vector<std::string> lines;
    std::istringstream in(params);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) lines.push_back(line);
    for (const auto& [param, value] : parse_param_assignments(lines)) set_param(file, param, value);
    nlohmann::json uniforms = nlohmann::json::array();
    for (const BrdfParam& p : file.params)
      uniforms.push_back({{"name", p.name}, {"type", param_type(p)}, {"value", {p.value.r, p.value.g, p.value.b}}});
    char err[2048];
    if (js_glsl_program(slot, GlslBrdf::webgl_source(file).c_str(), uniforms.dump().c_str(), err, int(sizeof err)))
      throw InputError(glsl_error_message(err, file));
    MaterialSpec m;
    m.name = name;
    const std::string file_path = file.path;
    m.brdf_file = std::make_shared<const FileBrdf>(std::move(file), webgl_eval(slot, file_path));
    put(slot, std::move(m));
  });
}

// The slot's `.brdf` file: its parameters (name, type, min, max, value) as JSON in fx_text, for
// the page's sliders; "" when the slot holds another kind.
EMSCRIPTEN_KEEPALIVE const char* fx_brdf_params(int slot) {
  g_text.clear();
  if (!slot_ok(slot) || !g_spec[slot].brdf_file) return g_text.c_str();
  const FileBrdf& f = *g_spec[slot].brdf_file;
  nlohmann::json j = {{"name", f.file().name}, {"isotropic", f.isotropic()}, {"params", nlohmann::json::array()}};
  for (const BrdfParam& p : f.file().params)
    j["params"].push_back({{"name", p.name}, {"type", param_type(p)}, {"min", p.min}, {"max", p.max}, {"value", {p.value.r, p.value.g, p.value.b}}});
  g_text = j.dump();
  return g_text.c_str();
}

// The slot's `.brdf` table (its GLSL at the MERL bins' centres) saved as a MERL file at `path`, for
// the sphere's workers; the milliseconds it took in fx_rows.
EMSCRIPTEN_KEEPALIVE const char* fx_brdf_table(int slot, const char* path) {
  return guarded([&] {
    if (!slot_ok(slot) || !g_spec[slot].brdf_file) throw InputError("no .brdf file in that slot");
    const double t0 = emscripten_get_now();
    g_spec[slot].brdf_file->table().save(path);
    g_rows = int(emscripten_get_now() - t0), g_cols = 0;
  });
}

// The slot's material as JSON (material_to_json), for the page's state and for export.
EMSCRIPTEN_KEEPALIVE const char* fx_material_json(int slot) {
  g_text = slot_ok(slot) && !is_measured(g_spec[slot]) && !g_spec[slot].brdf_file ? material_to_json(g_spec[slot]).dump() : "";
  return g_text.c_str();
}

EMSCRIPTEN_KEEPALIVE int fx_transmissive(int slot) {
  return slot_ok(slot) && !is_measured(g_spec[slot]) && !g_spec[slot].brdf_file && is_transmissive(g_spec[slot].material) ? 1 : 0;
}

// `facet brdf <query>` on a CSV text, the same contract and code as the CLI; the output CSV is
// returned by fx_text(). With `slot` ≥ 0 holding a `.brdf` file, `facet brdf <query> --brdf FILE`.
EMSCRIPTEN_KEEPALIVE const char* fx_batch_slot(const char* query, const char* model, const char* csv, int slot) {
  return guarded([&] {
    const std::string q = query;
    const BrdfQuery bq = q == "eval" ? BrdfQuery::eval : q == "pdf" ? BrdfQuery::pdf : q == "sample" ? BrdfQuery::sample : BrdfQuery::albedo;
    if (q != "eval" && q != "pdf" && q != "sample" && q != "albedo") throw InputError("unknown query '" + q + "'");
    BrdfOptions o;
    const bool openpbr = std::string(model) == "openpbr";
    const auto m = openpbr ? std::optional<Model>(Model::principled) : parse_model(model);
    if (!m) throw InputError("unknown model '" + std::string(model) + "'");
    o.model = *m;
    const FileBrdf* file = nullptr;
    if (slot >= 0) {
      file = spec_at(slot).brdf_file.get();
      if (!file) throw InputError("no .brdf file in that slot");
    }
    std::istringstream in(csv);
    std::ostringstream out;
    run_brdf_batch(bq, o, in, "<page>", out, nullptr, {}, file, openpbr);
    g_text = out.str();
  });
}

// The openpbr model's panel: the parameters OpenPbrBrdf reads, from the library's own table
// (openpbr_params), as JSON [{"name", "color", "min", "max", "default": [..]}], the slider range
// the specification's "Norm" range; returned by fx_text().
EMSCRIPTEN_KEEPALIVE const char* fx_openpbr_params() {
  return guarded([&] {
    nlohmann::json list = nlohmann::json::array();
    const OpenPbrMaterial d;
    for (const OpenPbrParam& p : openpbr_params()) {
      if (!p.read) continue;
      const bool colour = p.kind == OpenPbrKind::color;
      nlohmann::json def = nlohmann::json::array();
      for (int c = 0; c < (colour ? 3 : 1); ++c) def.push_back(shortest(get_openpbr_param(d, p.name, c)));
      list.push_back({{"name", std::string(p.name)}, {"color", colour}, {"flag", p.kind == OpenPbrKind::flag},
                      {"min", p.lo_open ? std::max(p.soft_lo, p.lo) : p.soft_lo}, {"max", p.soft_hi}, {"default", def}});
    }
    g_text = list.dump();
  });
}

// The principled and disney2012 models' fields, as fx_openpbr_params lists OpenPBR's: the thirteen
// Disney parameters (baseColor a colour) and every field the batch doors take besides them
// (extra_material_fields: transmission, thin, glTF's sheen layer), with their ranges and defaults.
EMSCRIPTEN_KEEPALIVE const char* fx_disney_params() {
  return guarded([&] {
    nlohmann::json list = nlohmann::json::array();
    const DisneyMaterial d;
    list.push_back({{"name", "baseColor"}, {"color", true}, {"flag", false}, {"min", 0}, {"max", 1},
                    {"default", {shortest(d.base_color.r), shortest(d.base_color.g), shortest(d.base_color.b)}}});
    for (MaterialParam p : all_params()) {
      const std::string_view name = param_name(p);
      if (name.starts_with("baseColor")) continue;
      list.push_back({{"name", std::string(name)}, {"color", false}, {"flag", false}, {"min", 0}, {"max", 1}, {"default", {shortest(get_param(d, p))}}});
    }
    for (std::string_view name : extra_material_fields()) {
      const bool channel = name.ends_with("_r") || name.ends_with("_g") || name.ends_with("_b");
      if (channel && !name.ends_with("_r")) continue;
      const std::string base(channel ? name.substr(0, name.size() - 2) : name);
      const FieldRange r = extra_material_field_range(name);
      nlohmann::json def = nlohmann::json::array();
      for (const char* ch : channel ? std::vector<const char*>{"_r", "_g", "_b"} : std::vector<const char*>{""})
        def.push_back(shortest(float(get_extra_material_field(d, base + ch))));
      list.push_back({{"name", base}, {"color", channel}, {"flag", r.flag}, {"min", r.lo}, {"max", r.hi}, {"default", def}});
    }
    g_text = list.dump();
  });
}

EMSCRIPTEN_KEEPALIVE const char* fx_batch(const char* query, const char* model, const char* csv) {
  return fx_batch_slot(query, model, csv, -1);
}
EMSCRIPTEN_KEEPALIVE const char* fx_text() { return g_text.c_str(); }
// The views' numbers (plot/views.h), one material each: the page overlays them.
EMSCRIPTEN_KEEPALIVE const char* fx_polar(int slot, double theta_i, double step, int times_cos) {
  return guarded([&] {
    plot::PolarOptions o;
    o.theta_i = float(theta_i), o.step = float(step), o.times_cos = times_cos != 0;
    keep(plot::polar_data({spec_at(slot)}, o));
  });
}

EMSCRIPTEN_KEEPALIVE const char* fx_albedo(int slot, double step, int samples, int white) {
  return guarded([&] {
    plot::AlbedoOptions o;
    o.step = float(step), o.samples = samples, o.white = white != 0;
    keep(plot::albedo_data({spec_at(slot)}, o));
  });
}

EMSCRIPTEN_KEEPALIVE const char* fx_lobe(int slot, double theta_i, int resolution) {
  return guarded([&] {
    plot::LobeOptions o;
    o.theta_i = float(theta_i), o.resolution = resolution;
    keep(plot::lobe_data(spec_at(slot), o));
  });
}

// The seed's terms (eqs. 3–9) for the slot's roughness, specular F0 and clearcoat gloss.
EMSCRIPTEN_KEEPALIVE const char* fx_terms(int slot, double theta_v) {
  return guarded([&] {
    plot::TermsOptions o;
    const DisneyMaterial& m = spec_at(slot).material;
    o.roughness = m.roughness, o.clearcoat_gloss = m.clearcoat_gloss, o.theta_v = float(theta_v);
    o.f0 = f0_from_specular(m.specular);
    keep(plot::terms_data(o));
  });
}

// The θh × θd slice as an RGBA image (res × res, θd up), coloured as `facet plot slice` colours
// it: slice_display's linear (f·2^exposure)^(1/gamma) (or log, four decades below the 99th
// percentile) through the same cubehelix map; cells outside the hemisphere are grey.
EMSCRIPTEN_KEEPALIVE const char* fx_slice_rgba(int slot, double phi_d, int resolution, double exposure, double gamma, int log) {
  return guarded([&] {
    if (resolution < 2 || resolution > 1024) throw InputError("slice resolution out of range [2, 1024]");
    plot::SliceOptions o;
    o.phi_d = float(phi_d), o.resolution = resolution, o.exposure = float(exposure), o.gamma = float(gamma), o.log = log != 0;
    const plot::Table t = plot::slice_data(spec_at(slot), o);
    std::vector<double> values;
    values.reserve(t.rows.size());
    for (const auto& r : t.rows) values.push_back(r.back());
    const double top = plot::slice_log_top(std::move(values));
    g_bytes.assign(size_t(resolution) * size_t(resolution) * 4, 255);
    for (int j = 0; j < resolution; ++j)
      for (int i = 0; i < resolution; ++i) {
        const double value = t.rows[size_t(j) * size_t(resolution) + size_t(i)].back();
        unsigned char* px = &g_bytes[(size_t(resolution - 1 - j) * size_t(resolution) + size_t(i)) * 4];
        if (std::isnan(value)) {
          px[0] = px[1] = px[2] = 90;
          continue;
        }
        const plot::Color c = plot::colormap(plot::slice_display(value, o, top));
        px[0] = plot::to_byte(c.r), px[1] = plot::to_byte(c.g), px[2] = plot::to_byte(c.b);
      }
    g_rows = resolution, g_cols = resolution;
    // The colour bar, as plot_slice draws it: the map's colours bottom to top and the labels.
    nlohmann::json bar = nlohmann::json::array(), ticks = nlohmann::json::array();
    for (int k = 0; k < 64; ++k) {
      const plot::Color c = plot::colormap((k + 0.5) / 64);
      bar.push_back({plot::to_byte(c.r), plot::to_byte(c.g), plot::to_byte(c.b)});
    }
    for (const auto& [v, t] : plot::slice_colorbar_ticks(o, top, 0.09)) ticks.push_back({t, plot::tick_label(v)});
    g_text = nlohmann::json{{"bar", bar}, {"ticks", ticks}}.dump();
  });
}
EMSCRIPTEN_KEEPALIVE const unsigned char* fx_bytes() { return g_bytes.data(); }

// ns per DisneyBrdf::eval call on the slot's material, timed in the module over n calls on the
// directions bench/bench_brdf.cpp uses (4096 cosine-distributed pairs from Pcg32(1)), so that the
// figure sits beside the native BM_eval's.
EMSCRIPTEN_KEEPALIVE double fx_bench_eval(int slot, int n) {
  if (!slot_ok(slot) || is_measured(g_spec[slot]) || n <= 0) return -1;
  const DisneyBrdf brdf(g_spec[slot].material, g_spec[slot].options);
  constexpr int kInputs = 4096;
  std::vector<Vec3> wo, wi;
  Pcg32 rng(1);
  for (int i = 0; i < kInputs; ++i) {
    wo.push_back(square_to_cosine_hemisphere({rng.next_float(), rng.next_float()}));
    wi.push_back(square_to_cosine_hemisphere({rng.next_float(), rng.next_float()}));
    rng.next_float(), rng.next_float(), rng.next_float();  // the bench's u and ul, drawn in the same order
  }
  volatile float sink = 0;
  const double t0 = emscripten_get_now();
  for (int k = 0; k < n; ++k) sink = sink + brdf.eval(wo[size_t(k & (kInputs - 1))], wi[size_t(k & (kInputs - 1))]).g;
  return (emscripten_get_now() - t0) * 1e6 / n;
}

// The sphere's environment: "uniform" (none: the ambient radiance of fx_sphere_begin), "sky"
// (the renderer's procedural sky), or "map": a Radiance .hdr file in the module's file system,
// read by the renderer's reader (image/hdr.cpp) and sampled by its EnvironmentSampler.
EMSCRIPTEN_KEEPALIVE const char* fx_sphere_env(const char* kind, const char* path, double rotation_deg, double strength) {
  return guarded([&] {
    const std::string k = kind;
    g_tracer.reset();  // it points at the environment
    if (k == "uniform") {
      g_env_map = false;
      return;
    }
    if (k == "sky") {
      g_env = Environment{};
      g_env.kind = Environment::Kind::sky;
      g_env.rotation_deg = float(rotation_deg), g_env.strength = float(strength);
    } else if (k == "map") {
      g_env = environment_from_map(read_hdr(path), path, float(rotation_deg), float(strength));
    } else {
      throw InputError("unknown environment kind '" + k + "' (uniform, sky or map)");
    }
    g_env_map = true;
  });
}

// The tracer for the slot's material at `resolution`² pixels, with `samples` stratified BSDF
// samples a pass (each with a map sample under a map), the directional light (θ, φ in the view
// frame, irradiance `light`) and, without a map, a uniform environment of radiance `ambient`.
EMSCRIPTEN_KEEPALIVE const char* fx_sphere_begin(int slot, int resolution, double light_theta, double light_phi, double light,
                                                 double ambient, int samples) {
  return guarded([&] {
    if (resolution < 8 || resolution > 2048) throw InputError("sphere resolution out of range [8, 2048]");
    if (samples < 1 || samples > 4096) throw InputError("sphere samples out of range [1, 4096]");
    plot::SphereOptions o;
    o.light_theta = float(light_theta), o.light_phi = float(light_phi), o.light_intensity = float(light);
    o.ambient = float(ambient), o.ambient_samples = samples;
    o.environment = g_env_map ? &g_env : nullptr;
    g_tracer = std::make_unique<plot::SphereTracer>(spec_at(slot), o, resolution);
    g_pass.assign(size_t(resolution) * size_t(resolution) * 3, 0.0f);
  });
}

// Pass `pass` of rows [row0, row1) into the pass buffer (fx_sphere_buffer): the radiance estimates
// SphereTracer::pixel gives `facet plot sphere` for that pass.
EMSCRIPTEN_KEEPALIVE const char* fx_sphere_pass(int pass, int row0, int row1) {
  return guarded([&] {
    if (!g_tracer) throw InputError("no sphere: fx_sphere_begin first");
    const int res = g_tracer->resolution();
    for (int py = std::max(0, row0); py < std::min(res, row1); ++py)
      for (int px = 0; px < res; ++px) {
        plot::SpherePixel p;
        float* out = &g_pass[(size_t(py) * size_t(res) + size_t(px)) * 3];
        if (g_tracer->pixel(px, py, pass, &p)) out[0] = p.L.r, out[1] = p.L.g, out[2] = p.L.b;
      }
  });
}
EMSCRIPTEN_KEEPALIVE float* fx_sphere_buffer() { return g_pass.data(); }

// The picture of `passes` summed passes (`sum`: RGB floats, resolution² pixels, in the module's
// heap): their mean, as sphere_data takes it, times 2^exposure, through the renderer's tone curve
// (Khronos PBR Neutral) and sRGB encoding, as `facet plot sphere` draws it; off the sphere the
// background grey `background` (0–1). RGBA in fx_bytes; the mean's RGB in fx_data when `keep_mean`.
EMSCRIPTEN_KEEPALIVE const char* fx_sphere_rgba(const float* sum, int resolution, int passes, double exposure, double background,
                                                int keep_mean) {
  return guarded([&] {
    if (resolution < 1 || passes < 1) throw InputError("sphere picture: no passes");
    const float gain = float(std::pow(2.0, exposure));
    const size_t n = size_t(resolution) * size_t(resolution);
    g_bytes.assign(n * 4, 255);
    if (keep_mean) g_data.assign(n * 3, 0.0);
    for (int py = 0; py < resolution; ++py)
      for (int px = 0; px < resolution; ++px) {
        const size_t i = size_t(py) * size_t(resolution) + size_t(px);
        unsigned char* out = &g_bytes[i * 4];
        if (!plot::SphereTracer::on_sphere(px, py, resolution)) {
          out[0] = out[1] = out[2] = plot::to_byte(background);
          continue;
        }
        const Rgb mean = Rgb(sum[3 * i], sum[3 * i + 1], sum[3 * i + 2]) / float(passes);
        if (keep_mean) g_data[3 * i] = mean.r, g_data[3 * i + 1] = mean.g, g_data[3 * i + 2] = mean.b;
        const Rgb mapped = tone_map(mean * gain, ToneMap::neutral);
        for (int ch = 0; ch < 3; ++ch) out[ch] = plot::to_byte(srgb_from_linear(mapped[ch]));
      }
    g_rows = keep_mean ? int(n) : 0, g_cols = keep_mean ? 3 : 0;
  });
}

EMSCRIPTEN_KEEPALIVE const double* fx_data() { return g_data.data(); }
EMSCRIPTEN_KEEPALIVE int fx_rows() { return g_rows; }
EMSCRIPTEN_KEEPALIVE int fx_cols() { return g_cols; }

}  // extern "C"
