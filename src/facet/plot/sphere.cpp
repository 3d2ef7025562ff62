// facet/plot/sphere.cpp — the material-ball view: an orthographic sphere per material (computed by
// sphere_data, sphere_trace.cpp), tone mapped by the renderer's curve (Khronos PBR Neutral) and
// sRGB-encoded, as `facet render` writes its PNGs.
#include <algorithm>
#include <cctype>
#include <filesystem>

#include <fmt/format.h>

#include "facet/image/image.h"
#include "facet/plot/common.h"

namespace facet::plot {

namespace {

constexpr Color kBackground{41 / 255.0, 41 / 255.0, 41 / 255.0};  // a byte exactly: the spheres' pictures match it

}  // namespace

void plot_sphere(const std::vector<MaterialSpec>& materials, const SphereOptions& o, const Output& out) {
  Canvas c(out.path, out.width, out.height);
  const double W = out.width, H = out.height;
  c.rect(0, 0, W, H, kBackground);
  const size_t k = materials.size();
  const size_t cols = std::min<size_t>(k, std::max<size_t>(1, static_cast<size_t>(std::ceil(std::sqrt(k * W / H)))));
  const size_t rows = (k + cols - 1) / cols;
  const double cell_w = W / cols, cell_h = (H - 30) / rows;
  const double side = std::max(8.0, std::min(cell_w, cell_h - 26) * 0.92);
  // Rendered at twice the drawn size and filtered down: an antialiased silhouette.
  const int res = o.resolution > 0 ? o.resolution : std::max(8, 2 * static_cast<int>(side));
  const double gain = std::pow(2.0, o.exposure);
  Table all;
  for (size_t mi = 0; mi < k; ++mi) {
    const Table t = sphere_data(materials[mi], o, res);
    all.columns = {"material"};
    all.columns.insert(all.columns.end(), t.columns.begin(), t.columns.end());
    std::vector<uint8_t> rgb(size_t(res) * res * 3);
    for (size_t i = 0; i < rgb.size(); i += 3) rgb[i] = rgb[i + 1] = rgb[i + 2] = to_byte(kBackground.r);
    for (const auto& row : t.rows) {
      uint8_t* p = &rgb[(size_t(row[1]) * res + size_t(row[0])) * 3];
      const Rgb mapped = tone_map(Rgb(float(gain * row[11]), float(gain * row[12]), float(gain * row[13])), ToneMap::neutral);
      for (int ch = 0; ch < 3; ++ch) p[ch] = to_byte(srgb_from_linear(mapped[ch]));
      all.labels.push_back(materials[mi].name);
      all.rows.push_back(row);
    }
    const double x0 = cell_w * (mi % cols) + (cell_w - side) / 2, y0 = 30 + cell_h * (mi / cols) + 4;
    c.image(rgb, res, res, x0, y0, side, side, true);
    c.text({x0 + side / 2, y0 + side + 18}, materials[mi].name, 12, {0.92, 0.92, 0.94}, Align::center);
  }
  // The title on one line while it fits, else the light and the environment on two.
  const Environment* env = o.environment;
  const std::string light = fmt::format("directional light θ = {:g}°, φ = {:g}° (E = {:g})", o.light_theta, o.light_phi, o.light_intensity);
  std::string sky = env ? fmt::format("environment {}", std::filesystem::path(env->map_path).filename().string())
                        : fmt::format("uniform environment L = {:g}", o.ambient);
  if (env && env->rotation_deg != 0) sky += fmt::format(" rotated {:g}°", env->rotation_deg);
  if (env && env->strength != 1) sky += fmt::format(" × {:g}", env->strength);
  auto capitalised = [](std::string t) {
    t[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(t[0])));
    return t;
  };
  const std::string title = capitalised(o.light_intensity > 0 ? light + " + " + sky : sky);
  const Color text{0.92, 0.92, 0.94};
  if (c.text_width(title, 12.5, true) <= W - 12) {
    c.text({W / 2, 20}, title, 12.5, text, Align::center, 0, true);
  } else {
    const std::vector<std::string> lines =
        o.light_intensity > 0 ? std::vector<std::string>{capitalised(light), "+ " + sky} : std::vector<std::string>{title};
    double size = 11;
    for (const std::string& l : lines) size = std::min(size, 11 * (W - 12) / std::max(1.0, c.text_width(l, 11, true)));
    for (size_t i = 0; i < lines.size(); ++i)
      c.text({W / 2, lines.size() == 1 ? 20.0 : 12.0 + 13.0 * double(i)}, lines[i], size, text, Align::center, 0, true);
  }
  finish(c, all, out);
}

std::pair<int, int> sphere_default_size(size_t materials) {
  const size_t n = std::max<size_t>(1, materials);
  // The layout above draws a sphere 0.92 of its cell, the cell 26 pixels taller for the name.
  const int side = n == 1 ? 440 : n == 2 ? 380 : 300, cell = static_cast<int>(std::ceil(side / 0.92));
  return {static_cast<int>(std::min<size_t>(n, 4)) * cell, static_cast<int>((n + 3) / 4) * (cell + 26) + 30};
}

}  // namespace facet::plot
