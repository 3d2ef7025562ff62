// facet/bake/bake.cpp — `facet bake`: the assets, their folder and manifest, and the check (bake.h).
#include "facet/bake/bake.h"

#include "facet/math/shortest.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/file.h"
#include "facet/image/ktx2.h"
#include "facet/image/texture.h"
#include "facet_ibl_glsl.h"
#include "facet/render/integrator.h"
#include "facet/plot/picture.h"

namespace facet {

namespace {

constexpr const char* kFaceNames[6] = {"px", "nx", "py", "ny", "pz", "nz"};

int level_size(const BakeJob& job, int level) { return std::max(1, job.size >> level); }

Image face_image(const Cubemap& c, int face) {
  Image img(c.size, c.size);
  for (int y = 0; y < c.size; ++y)
    for (int x = 0; x < c.size; ++x) img.at(x, y) = c.at(face, x, y);
  return img;
}

}  // namespace

int bake_source_size(const BakeJob& job, const Environment& env) {
  int n = 1;
  const int want = std::max(job.size, env.map ? env.map->width / 4 : job.size);
  while (n < want) n *= 2;
  return n;
}

int64_t bake_work(const BakeJob& job) {
  int64_t n = 0;
  for (int l = 0; l < job.levels; ++l) n += 6 * int64_t(level_size(job, l));
  return n;
}

void check_bake_job(const BakeJob& job, bool destination) {
  auto range = [](const char* name, long long v, long long lo, long long hi) {
    if (v < lo || v > hi) throw InputError(fmt::format("--{} {}: must be in [{}, {}]", name, v, lo, hi));
  };
  range("size", job.size, 1, 4096);
  range("levels", job.levels, 1, 16);
  range("samples", job.samples, 1, 1 << 16);
  range("irradiance-size", job.irradiance_size, 1, 512);
  range("lut-size", job.lut_size, 2, 1024);
  if ((job.size >> (job.levels - 1)) < 1)
    throw InputError(fmt::format("--levels {} with --size {}: the last level would be smaller than 1 texel (at most {} levels)",
                                 job.levels, job.size, int(std::log2(job.size)) + 1));
  if (!std::isfinite(job.env_rotation)) throw InputError("--env-rotation: must be finite");
  if (!(job.env_strength >= 0) || !std::isfinite(job.env_strength)) throw InputError("--env-strength: must be finite and >= 0");
  if (!destination) return;
  if (job.out_dir.empty()) throw InputError("--out: a folder is needed");
  std::error_code ec;
  if (std::filesystem::exists(job.out_dir, ec) && !std::filesystem::is_directory(job.out_dir, ec))
    throw InputError(fmt::format("{}: exists and is not a folder", job.out_dir));
  const std::filesystem::path parent = std::filesystem::absolute(job.out_dir, ec).parent_path();
  if (!std::filesystem::is_directory(parent, ec)) throw InputError(fmt::format("{}: no such folder", parent.string()));
  if (::access(parent.c_str(), W_OK) != 0) throw InputError(fmt::format("{}: cannot write here", parent.string()));
}

Environment load_bake_environment(const BakeJob& job, std::string* note) {
  return environment_from_file(job.env_path, job.env_rotation, job.env_strength, note);
}

IblAssets bake_assets(const BakeJob& job, const Environment& env, double* seconds) {
  check_bake_job(job, false);
  const auto t0 = std::chrono::steady_clock::now();
  IblAssets a;
  const MipCubemap src(cubemap_from_environment(env, bake_source_size(job, env), job.threads));
  for (int l = 0; l < job.levels; ++l) {
    const float r = level_roughness(l, job.levels);
    a.specular.push_back(prefilter_ggx(src, level_size(job, l), r, job.samples, job.threads, job.progress));
    a.level_roughness.push_back(r);
  }
  if (job.irradiance_cube) a.irradiance = irradiance_cubemap(env, job.irradiance_size, job.threads);
  a.sh = env.map ? project_sh(env, env.map->width, env.map->height) : project_sh(env, 512, 256);
  a.dfg = DfgTable::compute(job.lut_size, job.threads);
  if (seconds) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return a;
}

std::vector<std::string> write_bake(const BakeJob& job, const IblAssets& a) {
  namespace fs = std::filesystem;
  const fs::path dest = fs::absolute(job.out_dir);
  const fs::path staging = dest.parent_path() / fmt::format(".{}.facet-tmp-{}", dest.filename().string(), ::getpid());
  std::error_code ec;
  fs::remove_all(staging, ec);
  if (!fs::create_directory(staging, ec)) throw InputError(fmt::format("{}: cannot create ({})", staging.string(), ec.message()));
  std::vector<std::string> files;
  try {
    auto put = [&](const std::string& name) {
      files.push_back(name);
      return (staging / name).string();
    };
    nlohmann::json levels = nlohmann::json::array();
    for (size_t l = 0; l < a.specular.size(); ++l) {
      nlohmann::json names = nlohmann::json::array();
      for (int f = 0; f < 6; ++f) {
        const std::string name = fmt::format("specular_l{}_{}.exr", l, kFaceNames[f]);
        write_exr(put(name), face_image(a.specular[l], f));
        names.push_back(name);
      }
      levels.push_back({{"level", l}, {"roughness", a.level_roughness[l]}, {"size", a.specular[l].size}, {"faces", names}});
    }
    // The same levels as one KTX2 cube map with its mips, half float (engines' loaders read it
    // as it is): level l is mip l, as the shader samples it.
    const auto cube_levels = [](const std::vector<const Cubemap*>& cubes) {
      Ktx2Image k;
      k.width = k.height = cubes[0]->size, k.faces = 6;
      for (const Cubemap* c : cubes) {
        std::vector<std::vector<float>> faces(6);
        for (int f = 0; f < 6; ++f)
          for (const Rgb& p : c->faces[size_t(f)]) faces[size_t(f)].insert(faces[size_t(f)].end(), {p.r, p.g, p.b, 1.0f});
        k.levels.push_back(std::move(faces));
      }
      return k;
    };
    std::vector<const Cubemap*> spec_levels;
    for (const Cubemap& c : a.specular) spec_levels.push_back(&c);
    write_ktx2(put("specular.ktx2"), cube_levels(spec_levels));
    nlohmann::json irr_entry = "not baked: the shader's diffuse is the SH below (facet bake --irradiance-cube bakes a cube for engines that want one)";
    if (job.irradiance_cube) {
      nlohmann::json irr = nlohmann::json::array();
      for (int f = 0; f < 6; ++f) {
        const std::string name = fmt::format("irradiance_{}.exr", kFaceNames[f]);
        write_exr(put(name), face_image(a.irradiance, f));
        irr.push_back(name);
      }
      write_ktx2(put("irradiance.ktx2"), cube_levels({&a.irradiance}));
      irr_entry = {{"size", a.irradiance.size}, {"faces", irr}, {"ktx2", "irradiance.ktx2"},
                   {"unit", "irradiance E(n) (W/m^2 per unit radiance); divide by pi for diffuse"}};
    }
    const int n = a.dfg.size;
    Image dfg(n, n);
    std::vector<float> burley(size_t(n) * n);
    std::vector<uint16_t> png(size_t(n) * n * 3);
    for (size_t i = 0; i < size_t(n) * n; ++i) {
      const float* p = &a.dfg.rgba[i * 4];
      dfg.pixels[i] = Rgb(p[0], p[1], p[2]);
      burley[i] = p[3];
      for (int c = 0; c < 3; ++c) png[i * 3 + c] = uint16_t(std::lround(std::clamp(p[c], 0.0f, 1.0f) * 65535.0f));
    }
    write_exr(put("dfg.exr"), dfg, {}, {{"A", burley.data(), 1}});
    write_png16(put("dfg.png"), n, n, 3, png);
    {
      Ktx2Image k;
      k.width = k.height = n;
      k.levels = {{std::vector<float>(a.dfg.rgba.begin(), a.dfg.rgba.end())}};
      write_ktx2(put("dfg.ktx2"), k);
    }
    write_file_atomic(put("facet_ibl.glsl"), kFacetIblGlsl);
    nlohmann::json sh = nlohmann::json::array();
    for (const Rgb& c : a.sh.coeffs) sh.push_back({shortest(c.r), shortest(c.g), shortest(c.b)});
    const nlohmann::json manifest = {
        {"generator", "facet bake"},
        {"source", job.env_path},
        {"envRotation", shortest(job.env_rotation)},
        {"envStrength", shortest(job.env_strength)},
        {"cubemap", {{"faceOrder", {"px", "nx", "py", "ny", "pz", "nz"}},
                     {"convention", "OpenGL cube map faces and texel orientation (row 0 is t = 0, as uploaded by "
                                    "glTexImage2D), sampled with world directions in facet's frame (+y up)"},
                     {"format", "OpenEXR, linear Rec. 709 RGB, float"}}},
        {"specular", {{"levels", levels},
                      {"roughnessOfLevel", "roughness = level / (levels - 1); the shader reads level = roughness * (levels - 1)"},
                      {"distribution", "GGX, alpha = roughness^2, prefiltered with n = v = r (split sum), weighted by n.l"},
                      {"samplesPerTexel", job.samples},
                      {"glTextureMaxLevel", int(a.specular.size()) - 1}}},
        {"irradiance", irr_entry},
        {"ktx2", {{"specular", "specular.ktx2"},
                  {"dfg", "dfg.ktx2"},
                  {"format", "KTX 2.0, VK_FORMAT_R16G16B16A16_SFLOAT (linear, alpha 1; dfg: R G B as dfg.exr, A its Burley albedo), "
                             "uncompressed; the cube's mip l is specular level l, faces +x -x +y -y +z -z, rows as glTexImage2D takes them"}}},
        {"sh", {{"coefficients", sh},
                {"order", "(l,m) = (0,0) (1,-1) (1,0) (1,1) (2,-2) (2,-1) (2,0) (2,1) (2,2), real basis, x y z world"},
                {"bands", {shortest(ShIrradiance::kBand[0]), shortest(ShIrradiance::kBand[1]), shortest(ShIrradiance::kBand[2])}},
                {"irradiance", "E(n) = sum_lm band_l L_lm Y_lm(n)"}}},
        {"dfg", {{"size", n},
                 {"exr", "dfg.exr"},
                 {"ktx2", "dfg.ktx2"},
                 {"png", "dfg.png"},
                 {"u", "cos(theta_v) = (i + 0.5) / size"},
                 {"v", "roughness = (j + 0.5) / size (row j)"},
                 {"channels", {{"R", "A = E - E_S: the scale of F0"},
                               {"G", "B = E_S: the bias"},
                               {"B", "E_avg(roughness): the hemispherical mean of E, for the Kulla-Conty colour"},
                               {"A", "disney2012's Burley diffuse albedo with baseColor 1 (EXR only)"}}},
                 {"pngFormat", "16-bit linear RGB (R, G, B above), gAMA 1.0"}}},
        {"shader", "facet_ibl.glsl"},
    };
    write_file_atomic(put("manifest.json"), manifest.dump(2) + "\n");
    // Into place: the old folder (if any) moves aside first, so the destination is whole either way.
    if (fs::exists(dest)) {
      const fs::path old = dest.parent_path() / fmt::format(".{}.facet-old-{}", dest.filename().string(), ::getpid());
      fs::rename(dest, old);
      fs::rename(staging, dest);
      fs::remove_all(old, ec);
    } else {
      fs::rename(staging, dest);
    }
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(staging, ec);
    throw InputError(fmt::format("{}: cannot write ({})", job.out_dir, e.code().message()));
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  return files;
}

// ---- the check -----------------------------------------------------------------------------------

CheckResult check_split_sum(const IblAssets& assets, const Environment& env, const CheckJob& job) {
  constexpr int kSub = 4, kRuns = 4;
  constexpr float kHalf = 1.1f;  // the film's half extent in world units (a unit sphere fills it)
  const int t = job.tile;
  const int cols = int(job.roughness.size()), blocks = int(job.metallic.size());
  CheckResult res;
  res.picture = Image(t * cols, t * 3 * blocks);
  const Vec3 v{0, 0, 1};
  const Rgb background = env.eval(Vec3{0, 0, -1});  // every camera ray of the orthographic view
  for (int b = 0; b < blocks; ++b)
    for (int c = 0; c < cols; ++c) {
      DisneyMaterial m;
      m.metallic = job.metallic[b];
      m.roughness = job.roughness[c];
      m.base_color = m.metallic > 0 ? Rgb(1.0f) : Rgb(0.5f);
      Scene scene;
      scene.add_material("check", m);
      scene.spheres.push_back(Sphere{{0, 0, 0}, 1.0f, 0});
      scene.environment = env;
      scene.camera.kind = Camera::Kind::orthographic;
      scene.camera.position = {0, 0, 5};
      scene.camera.ortho_height = 2 * kHalf;
      scene.finalize("bake --check");
      RenderSettings s;
      s.width = s.height = t;
      s.spp = std::max(1, job.spp / kRuns);
      s.max_depth = 8;
      s.threads = job.threads;
      Image ref(t, t);
      std::vector<double> run_means;
      std::vector<uint8_t> mask(size_t(t) * t);
      std::vector<Rgb> ss(size_t(t) * t), plain(size_t(t) * t);
      for (int y = 0; y < t; ++y)
        for (int x = 0; x < t; ++x) {
          int inside = 0;
          Rgb sum_ss(0.0f), sum_plain(0.0f);
          for (int j = 0; j < kSub; ++j)
            for (int i = 0; i < kSub; ++i) {
              const float fx = (float(x) + (float(i) + 0.5f) / kSub) / float(t), fy = (float(y) + (float(j) + 0.5f) / kSub) / float(t);
              const float px = (2.0f * fx - 1.0f) * kHalf, py = (1.0f - 2.0f * fy) * kHalf;
              const float r2 = px * px + py * py;
              if (r2 < 1.0f) {
                ++inside;
                const Vec3 n{px, py, std::sqrt(1.0f - r2)};
                sum_ss += shade_split_sum(assets, m, n, v);
                sum_plain += shade_split_sum(assets, m, n, v, {false, true});
              } else {
                sum_ss += background, sum_plain += background;
              }
            }
          const size_t k = size_t(y) * t + x;
          mask[k] = inside == kSub * kSub;
          ss[k] = sum_ss / float(kSub * kSub), plain[k] = sum_plain / float(kSub * kSub);
        }
      for (int run = 0; run < kRuns; ++run) {
        s.seed = job.seed + uint64_t(run) * 7919u + uint64_t(b * cols + c) * 104729u;
        const Image img = render(scene, s);
        double sum = 0;
        size_t count = 0;
        for (size_t k = 0; k < img.pixels.size(); ++k) {
          ref.pixels[k] += img.pixels[k] / float(kRuns);
          if (mask[k]) sum += luminance(img.pixels[k]), ++count;
        }
        run_means.push_back(count ? sum / double(count) : 0.0);
      }
      CheckRow row;
      row.roughness = m.roughness, row.metallic = m.metallic, row.base_color = m.base_color;
      double sr = 0, sss = 0, sp = 0, se2 = 0;
      size_t count = 0;
      for (size_t k = 0; k < ref.pixels.size(); ++k) {
        if (!mask[k]) continue;
        const double lr = luminance(ref.pixels[k]), ls = luminance(ss[k]);
        sr += lr, sss += ls, sp += luminance(plain[k]), se2 += (ls - lr) * (ls - lr), ++count;
      }
      if (count > 0 && sr > 0) {
        const double cnt = double(count);
        row.reference = sr / cnt, row.split_sum = sss / cnt, row.plain = sp / cnt;
        row.rel_error = row.split_sum / row.reference - 1.0;
        row.rel_error_plain = row.plain / row.reference - 1.0;
        row.rel_rmse = std::sqrt(se2 / cnt) / row.reference;
        double mean = 0, var = 0;
        for (double r : run_means) mean += r / kRuns;
        for (double r : run_means) var += (r - mean) * (r - mean) / (kRuns - 1);
        row.noise = std::sqrt(var / kRuns) / row.reference;
      }
      res.rows.push_back(row);
      for (int y = 0; y < t; ++y)
        for (int x = 0; x < t; ++x) {
          const size_t k = size_t(y) * t + x;
          const Rgb d = ref.pixels[k] - ss[k];
          res.picture.at(c * t + x, (3 * b) * t + y) = ref.pixels[k];
          res.picture.at(c * t + x, (3 * b + 1) * t + y) = ss[k];
          res.picture.at(c * t + x, (3 * b + 2) * t + y) = Rgb(std::abs(d.r), std::abs(d.g), std::abs(d.b)) * 4.0f;
        }
    }
  return res;
}

void write_check_picture(const std::string& path, const CheckResult& result, const CheckJob& job) {
  plot::PictureLabels labels;
  labels.title = "facet bake --check: the baked split sum against the path tracer";
  labels.column_heading = "roughness";
  for (float r : job.roughness) labels.columns.push_back(fmt::format("{:g}", r));
  for (float m : job.metallic)
    for (const char* what : {"path-traced", "split sum", "|difference| × 4"}) labels.rows.push_back(fmt::format("metallic {:g}: {}", m, what));
  labels.caption = fmt::format("the same environment; references at {} spp", job.spp);
  plot::write_labelled_picture(path, result.picture, labels);
}

}  // namespace facet
