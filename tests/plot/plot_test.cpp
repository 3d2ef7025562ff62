// facet plot: each view writes a valid PNG and SVG of the requested size, the numbers behind each
// view are the BRDF's, and bad output paths are clear errors that leave no file.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "facet/analysis/checks.h"
#include "facet/error.h"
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
  MaterialSpec a{"rough", {}, {}, nullptr}, b{"metal", {}, {Model::disney2012, false}, nullptr};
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

TEST(Plot, AlbedoDataOfAWhiteMetalMatchesTheReferenceTable) {
  // REFERENCES.md: single-scattering GGX, separable G, roughness 0.5, E(μ = 1) = 0.91593.
  MaterialSpec m{"metal", {}, {Model::disney2012, false}, nullptr};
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
  }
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
