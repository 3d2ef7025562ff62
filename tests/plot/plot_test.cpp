// facet plot: each view writes a valid PNG and SVG of the requested size, the numbers behind each
// view are the BRDF's, and bad output paths are clear errors that leave no file.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "facet/analysis/checks.h"
#include "facet/error.h"
#include "facet/image/texture.h"
#include "facet/plot/axes.h"
#include "facet/plot/common.h"
#include "facet/plot/picture.h"
#include "facet/plot/views.h"
#include "support/files.h"

namespace facet::plot {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

uint32_t be32(const std::string& s, size_t at) {
  return (uint32_t(uint8_t(s[at])) << 24) | (uint32_t(uint8_t(s[at + 1])) << 16) | (uint32_t(uint8_t(s[at + 2])) << 8) |
         uint32_t(uint8_t(s[at + 3]));
}

// PNG: the signature, then IHDR with width and height (big-endian).
void expect_png(const std::string& path, int w, int h) {
  const std::string s = read_file(path);
  ASSERT_GT(s.size(), 33u) << path;
  EXPECT_EQ(s.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(s.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(s, 16), uint32_t(w));
  EXPECT_EQ(be32(s, 20), uint32_t(h));
  EXPECT_EQ(s.substr(s.size() - 8, 4), "IEND");
}

void expect_svg(const std::string& path, int w, int h) {
  const std::string s = read_file(path);
  EXPECT_NE(s.find("<svg"), std::string::npos);
  EXPECT_NE(s.find("width=\"" + std::to_string(w) + "pt\""), std::string::npos);
  EXPECT_NE(s.find("height=\"" + std::to_string(h) + "pt\""), std::string::npos);
  EXPECT_NE(s.find("</svg>"), std::string::npos);
}

std::vector<MaterialSpec> two_materials() {
  MaterialSpec a{"rough", {}, {}, nullptr, nullptr, nullptr, nullptr}, b{"metal", {}, {Model::disney2012, false}, nullptr, nullptr, nullptr, nullptr};
  a.material.roughness = 0.6f;
  b.material.metallic = 1, b.material.roughness = 0.3f, b.material.anisotropic = 0.5f;
  return {a, b};
}

using Draw = std::function<void(const Output&)>;

void check_view(const std::string& name, const Draw& draw) {
  for (const char* ext : {"png", "svg"}) {
    const std::string path = testing::TempDir() + "facet_" + name + "." + ext;
    const std::string csv = testing::TempDir() + "facet_" + name + ".csv";
    std::remove(path.c_str());
    draw({path, 333, 222, csv});
    if (std::string(ext) == "png") expect_png(path, 333, 222);
    else expect_svg(path, 333, 222);
    EXPECT_GT(read_file(csv).size(), 100u);
    std::remove(path.c_str());
    std::remove(csv.c_str());
  }
}

TEST(Plot, EveryViewWritesPngAndSvgOfTheRequestedSize) {
  const auto mats = two_materials();
  check_view("polar", [&](const Output& o) { plot_polar(mats, {}, o); });
  check_view("polar_log_rgb", [&](const Output& o) {
    PolarOptions p;
    p.log = true, p.channels = Channels::rgb, p.times_cos = true;
    plot_polar(mats, p, o);
  });
  SliceOptions so;
  so.resolution = 32;
  check_view("slice", [&](const Output& o) { plot_slice(mats, so, o); });
  LobeOptions lo;
  lo.resolution = 12;
  check_view("lobe", [&](const Output& o) { plot_lobe(mats, lo, o); });
  lo.wireframe = true;
  check_view("lobe_wire", [&](const Output& o) { plot_lobe(mats, lo, o); });
  AlbedoOptions ao;
  ao.samples = 500, ao.step = 15;
  check_view("albedo", [&](const Output& o) { plot_albedo(mats, ao, o); });
  check_view("terms", [&](const Output& o) { plot_terms({}, o); });
  SphereOptions sp;
  sp.resolution = 24, sp.ambient_samples = 4;
  check_view("sphere", [&](const Output& o) { plot_sphere(mats, sp, o); });
}

// The numbers behind the pictures are the BRDF's own.
TEST(Plot, PolarDataIsTheBrdfInThePlaneOfIncidence) {
  const auto mats = two_materials();
  PolarOptions o;
  o.theta_i = 30, o.phi_i = 20, o.step = 5;
  const Table t = polar_data(mats, o);
  ASSERT_EQ(t.rows.size(), 2u * 37u);
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    const MaterialSpec& m = mats[r / 37];
    const Vec3 wo{float(row[1]), float(row[2]), float(row[3])}, wi{float(row[4]), float(row[5]), float(row[6])};
    EXPECT_NEAR(wi.z, std::cos(30 * M_PI / 180), 1e-6);
    // wo lies in the plane of incidence (normal (−sin φi, cos φi, 0)), at polar angle |θ|.
    const double phi = 20 * M_PI / 180;
    EXPECT_NEAR(-std::sin(phi) * wo.x + std::cos(phi) * wo.y, 0.0, 1e-6);
    EXPECT_NEAR(wo.z, std::cos(row[0] * M_PI / 180), 1e-6);
    const Rgb f = DisneyBrdf(m.material, m.options).eval(wo, wi);
    EXPECT_EQ(row[7], f.r);
    EXPECT_EQ(row[9], f.b);
    EXPECT_NEAR(row[13], disney_luminance(f), 1e-6 * (1 + row[13]));
  }
}

// A transmissive material: the polar view sweeps the whole circle and the lobe view the whole
// sphere (the transmitted lobe below), their numbers the BSDF's own; the albedo view splits the flux into reflected and transmitted
// parts that add up to the total, 1 for white glass.
TEST(Plot, TransmissiveMaterialsShowTheLowerHemisphere) {
  MaterialSpec glass = parse_material_inline("specTrans=1,roughness=0.5,ior=1.5,baseColor=1,name=glass");
  const std::vector<MaterialSpec> mats = {glass, two_materials()[0]};
  EXPECT_EQ(polar_span(mats), 180.0);
  EXPECT_EQ(polar_span({two_materials()[0]}), 90.0);
  PolarOptions o;
  o.theta_i = 30, o.step = 5;
  const Table t = polar_data(mats, o);
  ASSERT_EQ(t.rows.size(), 2u * 73u);
  const AnyBrdf b = brdf_of(glass);
  int below = 0;
  for (size_t r = 0; r < 73; ++r) {
    const auto& row = t.rows[r];
    const Vec3 wo{float(row[1]), float(row[2]), float(row[3])}, wi{float(row[4]), float(row[5]), float(row[6])};
    EXPECT_EQ(row[8], b.eval(wo, wi).g);
    below += wo.z < 0 && row[8] > 0;
  }
  EXPECT_GT(below, 20);  // the transmitted lobe is there
  AlbedoOptions a;
  a.white = true, a.samples = 40000, a.step = 30;
  const Table e = albedo_data({glass}, a);
  for (const auto& row : e.rows) {
    EXPECT_NEAR(row[8] + row[9], row[7], 0.02);
    EXPECT_NEAR(row[7], 1.0, 0.02);
    EXPECT_GT(row[9], 0.5);  // ior 1.5: most of the flux goes through
  }
  // The lobe view covers θo to 180° (the transmitted lobe hangs below the horizon).
  LobeOptions lo;
  lo.resolution = 12;
  const Table l = lobe_data(glass, lo);
  ASSERT_EQ(l.rows.size(), size_t(2 * 12 + 1) * size_t(2 * 12 + 1));
  EXPECT_EQ(l.rows.back()[0], 180.0);
  EXPECT_EQ(lobe_data(two_materials()[0], lo).rows.size(), size_t(12 + 1) * size_t(2 * 12 + 1));
  const std::string d = test::temp_dir("plot-glass");
  plot_lobe(mats, lo, {d + "lobe.png", 500, 400, ""});
  EXPECT_TRUE(std::filesystem::exists(d + "lobe.png"));
  plot_polar(mats, o, {d + "polar.png", 500, 400, ""});
  plot_albedo({glass}, a, {d + "albedo.png", 500, 400, ""});
  EXPECT_TRUE(std::filesystem::exists(d + "polar.png"));
  EXPECT_TRUE(std::filesystem::exists(d + "albedo.png"));
}

TEST(Plot, SliceDataMatchesTheHalfDifferenceAngles) {
  SliceOptions o;
  o.resolution = 16, o.phi_d = 60;
  const MaterialSpec m = two_materials()[1];
  const Table t = slice_data(m, o);
  ASSERT_EQ(t.rows.size(), 256u);
  int valid = 0;
  for (const auto& row : t.rows) {
    const Vec3 wo{float(row[3]), float(row[4]), float(row[5])}, wi{float(row[6]), float(row[7]), float(row[8])};
    const Vec3 h = normalize(wo + wi);
    EXPECT_NEAR(std::acos(std::min(1.0f, h.z)) * 180 / M_PI, row[0], 1e-3);
    EXPECT_NEAR(std::acos(std::min(1.0f, dot(wi, h))) * 180 / M_PI, row[1], 1e-3);
    if (!std::isfinite(row[12])) {
      EXPECT_TRUE(wo.z <= 0 || wi.z <= 0);
      continue;
    }
    ++valid;
    EXPECT_EQ(row[9], DisneyBrdf(m.material, m.options).eval(wo, wi).r);
  }
  EXPECT_GT(valid, 150);
}

// Green's cubehelix: black to white, its perceived brightness 0.30 R + 0.59 G + 0.11 B equal to t
// wherever no channel clips, and never decreasing where one does.
TEST(Plot, ColormapIsCubehelixWithBrightnessT) {
  auto brightness = [](Color c) { return 0.30 * c.r + 0.59 * c.g + 0.11 * c.b; };
  EXPECT_NEAR(brightness(colormap(0)), 0, 1e-12);
  EXPECT_NEAR(brightness(colormap(1)), 1, 1e-12);
  double last = -1;
  int exact = 0;
  for (int i = 0; i <= 1000; ++i) {
    const double t = i / 1000.0;
    const Color c = colormap(t);
    const double b = brightness(c);
    EXPECT_GE(b, last - 1e-9) << t;
    last = b;
    if (c.r > 0 && c.r < 1 && c.g > 0 && c.g < 1 && c.b > 0 && c.b < 1) {
      EXPECT_NEAR(b, t, 2e-5) << t;
      ++exact;
    }
  }
  EXPECT_GT(exact, 800);
  // Not a grey ramp: the helix has colour in the middle.
  const Color mid = colormap(0.5);
  EXPECT_GT(std::max({mid.r, mid.g, mid.b}) - std::min({mid.r, mid.g, mid.b}), 0.1);
}

// The slice reads with its defaults: the Disney defaults' values sit mid-scale (median display
// value 0.3–0.9, few saturated), on the linear scale and on the log one. Scaling by the largest
// value (the old display) put the median at 10⁻⁴ — a black picture.
TEST(Plot, SliceTitleMentionsGreyOnlyWhereItIsDrawn) {
  // At φd = 90° every (θh, θd) is above the horizon: no grey pixel, no legend for it; at φd = 0°
  // the corner past θh + θd = 90° has no value (drawn grey), and the title says what grey is.
  const MaterialSpec m = parse_material_inline("roughness=0.3");
  for (float phi_d : {90.0f, 0.0f}) {
    SliceOptions o;
    o.resolution = 32, o.phi_d = phi_d;
    bool missing = false;
    for (const auto& row : slice_data(m, o).rows) missing = missing || !std::isfinite(row[12]);
    EXPECT_EQ(missing, phi_d == 0) << phi_d;
    const std::string title = slice_title(o, missing, 1.0);
    EXPECT_EQ(title.find("grey: below the horizon") != std::string::npos, phi_d == 0) << title;
  }
}

TEST(Plot, SliceDefaultsAreReadable) {
  for (const char* spec : {"name=defaults", "metallic=1,roughness=0.3", "roughness=0.6,sheen=1"}) {
    const MaterialSpec m = parse_material_inline(spec);
    SliceOptions o;
    o.resolution = 64;
    const Table t = slice_data(m, o);
    std::vector<double> v;
    for (const auto& row : t.rows)
      if (std::isfinite(row[12]) && row[12] > 0) v.push_back(row[12]);
    ASSERT_GT(v.size(), 3000u);
    std::sort(v.begin(), v.end());
    const double top = v[size_t(0.99 * double(v.size()))], median = v[v.size() / 2];
    for (bool log : {false, true}) {
      o.log = log;
      int saturated = 0;
      for (double x : v) saturated += slice_display(x, o, top) >= 1.0;
      const double shown = slice_display(median, o, top);
      if (std::string(spec) != "metallic=1,roughness=0.3") {
        EXPECT_GT(shown, 0.3) << spec << " log " << log;
      } else {
        EXPECT_GT(shown, 0.1) << spec;  // a glossy metal is dark away from its highlight, as it should be
      }
      EXPECT_LT(shown, 0.9) << spec << " log " << log;
      EXPECT_LT(saturated, int(v.size() / 4)) << spec << " log " << log;
    }
    EXPECT_LT(median / v.back(), 1e-2) << spec;  // why the largest value is not the scale
  }
  // Exposure and gamma as BRDF Explorer's: (f·2^e)^(1/γ).
  SliceOptions o;
  o.exposure = 2, o.gamma = 2;
  EXPECT_NEAR(slice_display(0.04, o, 1), std::sqrt(0.16), 1e-12);
  EXPECT_EQ(slice_display(0.3, o, 1), 1.0);
  o.log = true;
  EXPECT_NEAR(slice_display(0.01, o, 100), 0.0, 1e-12);
  EXPECT_NEAR(slice_display(1, o, 100), 0.5, 1e-12);
}

// The bounding box of what is drawn (pixels that are not the white background).
struct Ink {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};
Ink ink_of(const std::string& png) {
  const Texture t = read_image(png, false);
  Ink b;
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x) {
      const auto p = t.texel(x, y);
      if (std::min({p[0], p[1], p[2]}) < 0.9f) b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x), b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
    }
  return b;
}

// With height 0 the lobe and slice views are as tall as their content: no empty band (the lobe
// once left 40 % of a 900 × 700 canvas empty) and nothing cut at the edges (its x-axis label was).
TEST(Plot, LobeAndSliceFitTheirCanvas) {
  const auto mats = two_materials();
  const std::string lobe = testing::TempDir() + "facet_fit_lobe.png", slice = testing::TempDir() + "facet_fit_slice.png";
  LobeOptions lo;
  lo.resolution = 24, lo.theta_i = 50;
  plot_lobe(mats, lo, {lobe, 900, 0, ""});
  SliceOptions so;
  so.resolution = 32;
  plot_slice(mats, so, {slice, 900, 0, ""});
  for (const std::string& path : {lobe, slice}) {
    const Texture t = read_image(path, false);
    const Ink b = ink_of(path);
    EXPECT_LT(t.height, 600) << path;
    EXPECT_GT(b.y1 - b.y0, 0.85 * t.height) << path;  // content from the title to the bottom
    EXPECT_GT(b.x0, 2) << path;                        // a margin on both sides: nothing clipped
    EXPECT_LT(b.x1, t.width - 3) << path;
    EXPECT_LT(b.y1, t.height - 3) << path;
    std::remove(path.c_str());
  }
}

TEST(Plot, AlbedoDataOfAWhiteMetalMatchesTheReferenceTable) {
  // REFERENCES.md: single-scattering GGX, separable G, roughness 0.5, E(μ = 1) = 0.91593.
  MaterialSpec m{"metal", {}, {Model::disney2012, false}, nullptr, nullptr, nullptr, nullptr};
  m.material.metallic = 1;
  AlbedoOptions o;
  o.white = true, o.samples = 200000, o.step = 45;
  const Table t = albedo_data({m}, o);
  ASSERT_GE(t.rows.size(), 2u);
  EXPECT_NEAR(t.rows[0][1], 0.91593, 4 * t.rows[0][4] + 1e-3);
}

TEST(Plot, TermsDataIdentities) {
  TermsOptions o;
  o.roughness = 0.25f, o.f0 = 0.05f;
  const Table t = terms_data(o);
  EXPECT_NEAR(t.rows[0][3], 0.05, 1e-6);  // Schlick at normal incidence is F0
  EXPECT_NEAR(t.rows[0][4], 0.05, 1e-6);  // so is the exact formula, for η from F0
  for (const auto& row : t.rows) {
    EXPECT_NEAR(row[7], row[5] * row[6], 1e-6);  // G = G1·G1 (seed eq. 5)
    EXPECT_GE(row[8], row[7] - 1e-6);           // correlated masks less
    EXPECT_NEAR(row[9], 1.0, 1e-6);             // roughness 0.25 at θd = 0: FD90 = 1, Lambert
    EXPECT_GE(row[13], row[12] - 1e-6);         // and at α = 1
    // α = 1: Λ(θ) = (−1 + √(1 + tan²θ))/2 = (1/cos θ − 1)/2, so G1 = 1/(1 + Λ) = 2 cos θ/(1 + cos θ);
    // the separable G is the product over θi and θv = 45°.
    const double ci = std::cos(row[0] * M_PI / 180), cv = std::cos(M_PI / 4);
    EXPECT_NEAR(row[12], (2 * ci / (1 + ci)) * (2 * cv / (1 + cv)), 2e-5) << row[0];
    // Height-correlated: 1/(1 + Λi + Λv).
    EXPECT_NEAR(row[13], 1 / (1 + (1 / ci - 1) / 2 + (1 / cv - 1) / 2), 2e-5) << row[0];
  }
  // The two G forms part where the picture shows them: α = 1 at grazing.
  EXPECT_GT(t.rows[170][13] - t.rows[170][12], 0.02);
}

TEST(Plot, ALogAxisEndsAtTheFirstRoundValueAboveTheData) {
  // polar --log's outer ring: max 14.1 reaches 20 (it ended at 100, its outer decade empty).
  EXPECT_DOUBLE_EQ(log_axis_top(14.1), 20);
  EXPECT_DOUBLE_EQ(log_axis_top(20), 20);
  EXPECT_DOUBLE_EQ(log_axis_top(0.3), 0.5);
  EXPECT_DOUBLE_EQ(log_axis_top(1), 1);
  EXPECT_DOUBLE_EQ(log_axis_top(99), 100);
  EXPECT_DOUBLE_EQ(log_axis_top(501), 1000);
}

TEST(Plot, LogAxesLabelDecadesInOneStyle) {
  EXPECT_EQ(decade_label(5), "10⁵");
  EXPECT_EQ(decade_label(-3), "10⁻³");
  EXPECT_EQ(decade_label(0), "10⁰");
  EXPECT_EQ(decade_label(12), "10¹²");
}

TEST(Plot, SphereDataIsLitByTheBrdf) {
  MaterialSpec m = two_materials()[0];
  SphereOptions o;
  o.ambient = 0;
  const Table t = sphere_data(m, o, 16);
  ASSERT_GT(t.rows.size(), 150u);  // ≈ π/4 of 256 pixels
  for (const auto& row : t.rows) {
    const Vec3 wo{float(row[2]), float(row[3]), float(row[4])}, wl{float(row[5]), float(row[6]), float(row[7])};
    const Rgb f = DisneyBrdf(m.material, m.options).eval(wo, wl);
    EXPECT_EQ(row[8], f.r);
    EXPECT_NEAR(row[11], f.r * o.light_intensity * std::max(0.0f, wl.z), 1e-6);
  }
}

// Under a constant environment map the map's estimator (BRDF and map samples, MIS) gives what
// the uniform ambient gives: the same integral by another route. White principled: the radiance
// of the map itself (the furnace).
TEST(Plot, SphereUnderAConstantMapIsTheUniformAmbient) {
  Environment map;
  map.kind = Environment::Kind::map;
  Texture tex;
  tex.width = 64, tex.height = 32, tex.wrap_t = Wrap::clamp_to_edge;
  tex.texels.assign(size_t(64) * 32 * 4, 0.5f);
  map.map = std::make_shared<Texture>(tex);
  for (const char* spec : {"roughness=0.6,baseColor=0.8/0.5/0.2", "metallic=1,roughness=0.3,anisotropic=0.7", "baseColor=1,roughness=0.5,clearcoat=1"}) {
    const MaterialSpec m = parse_material_inline(spec);
    SphereOptions o;
    o.light_intensity = 0, o.ambient = 0.5f, o.ambient_samples = 16;
    const Table uniform = sphere_data(m, o, 24);
    o.environment = &map;
    const Table mapped = sphere_data(m, o, 24);
    ASSERT_EQ(uniform.rows.size(), mapped.rows.size());
    double a = 0, b = 0;
    for (size_t i = 0; i < uniform.rows.size(); ++i)
      for (int ch = 11; ch < 14; ++ch) a += uniform.rows[i][ch], b += mapped.rows[i][ch];
    EXPECT_NEAR(b / a, 1.0, 0.01) << spec;
    if (std::string(spec).rfind("baseColor=1", 0) == 0) {
      EXPECT_NEAR(b / double(3 * mapped.rows.size()), 0.5, 0.005) << spec;
    }
  }
}

// The explorer's progressive sphere: passes are independent sample sets (seeded by pixel and pass),
// sphere_data with passes = k is their mean in pass order (what the page's worker sum gives), and
// the mean converges: the white principled furnace (E = 1 under radiance 0.5) is closer to 0.5
// after 16 passes than after 1, by about the √16 of independent passes, and its mean is the furnace's.
TEST(Plot, SpherePassesAreIndependentSampleSetsAveraged) {
  const MaterialSpec m = parse_material_inline("baseColor=1,metallic=1,roughness=0.7,anisotropic=0.5");
  SphereOptions o;
  o.light_intensity = 0, o.ambient = 0.5f, o.ambient_samples = 4;
  const int res = 24;
  const SphereTracer tracer(m, o, res);
  o.passes = 3;
  const Table t = sphere_data(m, o, res);
  size_t row = 0, differ = 0;
  for (int py = 0; py < res; ++py)
    for (int px = 0; px < res; ++px) {
      SpherePixel p[3];
      if (!tracer.pixel(px, py, 0, &p[0])) {
        EXPECT_FALSE(SphereTracer::on_sphere(px, py, res));
        continue;
      }
      EXPECT_TRUE(SphereTracer::on_sphere(px, py, res));
      tracer.pixel(px, py, 1, &p[1]);
      tracer.pixel(px, py, 2, &p[2]);
      differ += p[0].L.g != p[1].L.g;
      const Rgb mean = (p[0].L + p[1].L + p[2].L) / 3.0f;
      ASSERT_LT(row, t.rows.size());
      EXPECT_EQ(t.rows[row][0], px);
      EXPECT_EQ(t.rows[row][1], py);
      EXPECT_EQ(float(t.rows[row][12]), mean.g);
      ++row;
    }
  EXPECT_EQ(row, t.rows.size());
  EXPECT_GT(differ, row * 9 / 10);  // other random numbers each pass
  double mean16 = 0;
  const auto rms_error = [&](int passes) {
    o.passes = passes;
    const Table u = sphere_data(m, o, res);
    double e = 0;
    mean16 = 0;
    for (const auto& r : u.rows) e += (r[12] - 0.5) * (r[12] - 0.5), mean16 += r[12] / double(u.rows.size());
    return std::sqrt(e / double(u.rows.size()));
  };
  const double one = rms_error(1), sixteen = rms_error(16);  // measured 0.090 and 0.022
  EXPECT_GT(one, 0.0);
  EXPECT_LT(sixteen, 0.4 * one) << one << " " << sixteen;
  EXPECT_NEAR(mean16, 0.5, 0.005);  // no bias: the furnace
}

// The default picture of one material is a material ball to look at (the sphere ≥ 400 pixels
// across), and its title is not cut, nor on a narrow 260-pixel one.
TEST(Plot, SphereTitleFitsOneMaterial) {
  const auto [w1, h1] = sphere_default_size(1);
  EXPECT_GE(std::min(w1, h1 - 56), 440);
  EXPECT_EQ(sphere_default_size(5).first, 4 * 327);
  const std::string path = testing::TempDir() + "facet_sphere_one.png";
  SphereOptions o;
  o.resolution = 16, o.ambient_samples = 1;
  plot_sphere({two_materials()[0]}, o, {path, 260, 320, ""});
  const Texture t = read_image(path, false);
  int x0 = t.width, x1 = -1;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < t.width; ++x)
      if (t.texel(x, y)[0] > 0.5f) x0 = std::min(x0, x), x1 = std::max(x1, x);
  ASSERT_GE(x1, 0);  // there is a title
  EXPECT_GT(x0, 1);
  EXPECT_LT(x1, t.width - 2);
  std::remove(path.c_str());
}

// The legend goes where it hides no curve: with lines along the top and the bottom of the frame
// (the albedo plot's E = 1 and a glass's reflectance), into the free middle; with the top free,
// to the top right.
TEST(Plot, LegendHidesNoCurve) {
  Canvas c(testing::TempDir() + "facet_legend.png", 400, 300);
  const std::vector<LegendEntry> entries{{"a curve", palette(0)}, {"another", palette(1), Dash::dotted}};
  const std::vector<double> xs{0, 0.5, 1};
  {
    XYPlot p(c, 0, 0, 400, 300, {0, 1, false, "x"}, {0, 1, false, "y"}, "t");
    p.draw_frame();
    p.hline(0.95, kMuted, true);
    p.series(xs, {0.05, 0.1, 0.05}, palette(0));
    const Point at = p.legend(entries), top_left = p.to_px(0, 1), bottom_right = p.to_px(1, 0);
    EXPECT_GT(at.y, p.to_px(0, 0.95).y);  // below the reference line
    EXPECT_LT(at.y + 2 * 17 + 8, p.to_px(0, 0.1).y);  // above the curve
    EXPECT_GT(at.y - top_left.y, 20);
    EXPECT_LT(at.x, bottom_right.x);
  }
  {
    XYPlot p(c, 0, 0, 400, 300, {0, 1, false, "x"}, {0, 1, false, "y"}, "t");
    p.series(xs, {0.05, 0.1, 0.05}, palette(0));
    const Point at = p.legend(entries);
    EXPECT_NEAR(at.y, p.to_px(0, 1).y + 8, 1e-9);  // the first corner: top right
    EXPECT_GT(at.x, p.to_px(0.5, 0).x);
  }
}

// A labelled picture (bake --check, fit --compare) is the picture pixel for pixel, with its
// texts in the margins: light pixels left of the picture (row names), above it (title, column
// names) and below (caption), none where there is no label.
TEST(Plot, LabelledPictureKeepsThePixelsAndDrawsItsLabels) {
  Image img(60, 40);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 60; ++x) img.at(x, y) = Rgb(x < 30 ? 0.0f : 0.18f);
  const std::string path = testing::TempDir() + "facet_labelled.png";
  auto bright_in = [](const Texture& t, int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += t.texel(x, y)[0] > 0.5f;
    return n;
  };
  write_labelled_picture(path, img, {"", "", {}, {}, ""});
  const Texture bare = read_image(path, false);
  ASSERT_EQ(bare.width, 64);
  write_labelled_picture(path, img, {"A title", "roughness", {"0", "1"}, {"row one", "row two"}, "a caption"});
  const Texture t = read_image(path, false);
  ASSERT_GT(t.width, 100);
  // Find the picture by its right half's colour, as write_png encodes it.
  const float grey = float(to_byte(srgb_from_linear(tone_map(Rgb(0.18f), ToneMap::neutral)[0]))) / 255.0f;
  int px = -1, py = -1;
  auto grey_run = [&](int x, int y) {  // 30 pixels of it: not a text's antialiased edge
    for (int k = 0; k < 30; ++k)
      if (x + k >= t.width || std::abs(t.texel(x + k, y)[0] - grey) > 1e-3f) return false;
    return true;
  };
  for (int y = 0; y < t.height && px < 0; ++y)
    for (int x = 0; x < t.width; ++x)
      if (grey_run(x, y)) {
        px = x - 30, py = y;
        break;
      }
  ASSERT_GE(px, 0);
  EXPECT_NEAR(t.texel(px + 10, py + 20)[0], 0.0f, 1e-6f);  // the left half, unchanged
  EXPECT_GT(bright_in(t, 0, py, px - 2, py + 40), 10);     // row names
  EXPECT_GT(bright_in(t, px, 0, px + 60, py - 2), 10);     // title, heading, column names
  EXPECT_GT(bright_in(t, 0, py + 42, t.width, t.height), 5);  // caption
  EXPECT_EQ(bright_in(t, px + 62, py, t.width, py + 40), 0);  // nothing right of the picture
  std::remove(path.c_str());
}

TEST(Plot, CsvQuotesLabelsWithCommas) {
  Table t;
  t.columns = {"material", "x"};
  t.labels = {"roughness=0.3,metallic=1", "plain"};
  t.rows = {{1.5}, {2}};
  EXPECT_EQ(t.to_csv(), "material,x\n\"roughness=0.3,metallic=1\",1.5\nplain,2\n");
}

TEST(Plot, BadOutputsAreErrorsAndLeaveNoFile) {
  const auto mats = two_materials();
  EXPECT_THROW(plot_polar(mats, {}, {testing::TempDir() + "x.jpg", 300, 200, ""}), InputError);
  EXPECT_THROW(plot_polar(mats, {}, {testing::TempDir() + "x.png", 8, 200, ""}), InputError);
  EXPECT_THROW(plot_polar(mats, {}, {testing::TempDir() + "x.png", 300, 100000, ""}), InputError);
  EXPECT_THROW(plot_polar(mats, {}, {"/nonexistent/dir/x.png", 300, 200, ""}), InputError);
  EXPECT_THROW(plot_polar(mats, {}, {"/nonexistent/dir/x.svg", 300, 200, ""}), InputError);
  std::ifstream none(testing::TempDir() + "x.png");
  EXPECT_FALSE(none.good());
}

}  // namespace
}  // namespace facet::plot
