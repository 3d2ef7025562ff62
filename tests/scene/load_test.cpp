// Scene files: the JSON format with every shape, light, environment and texture kind; OBJ + MTL
// with its material mapping and instancing; and every kind of bad input, each a one-line
// InputError naming the file and the place.
#include <gtest/gtest.h>

#include <cmath>

#include "facet/error.h"
#include "facet/image/image.h"
#include "facet/math/numeric.h"
#include "facet/render/integrator.h"
#include "facet/sampling/pcg32.h"
#include "facet/scene/load.h"
#include "support/files.h"

namespace facet {
namespace {

using test::write_text;

int material_named(const Scene& s, const std::string& name) {
  for (size_t i = 0; i < s.materials.size(); ++i)
    if (s.materials[i].spec.name == name) return int(i);
  ADD_FAILURE() << "no material " << name;
  return 0;
}

const char* kCubeObj = R"(# a unit cube, two materials
mtllib cube.mtl
v -1 -1 -1
v 1 -1 -1
v 1 1 -1
v -1 1 -1
v -1 -1 1
v 1 -1 1
v 1 1 1
v -1 1 1
vt 0 0
vt 1 0
vt 1 1
vt 0 1
usemtl red
f 1/1 4/4 3/3 2/2
f 5/1 6/2 7/3 8/4
f 1/1 2/2 6/3 5/4
usemtl lamp
f 4/1 8/2 7/3 3/4
f 1/1 5/2 8/3 4/4
f 2/1 3/2 7/3 6/4
)";
const char* kCubeMtl = R"(newmtl red
Kd 0.8 0.1 0.1
Ns 98
map_Kd checker.png
newmtl lamp
Kd 0 0 0
Ke 2 2 1.5
Pr 0.3
Pm 1
)";

std::string fixture_dir() {
  const std::string d = test::temp_dir("scenes");
  write_text(d + "cube.obj", kCubeObj);
  write_text(d + "cube.mtl", kCubeMtl);
  Image checker(4, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) checker.at(x, y) = Rgb(float((x + y) % 2));
  write_png(d + "checker.png", checker, 0, ToneMap::clamp);
  Image env(8, 4);
  for (Rgb& p : env.pixels) p = Rgb(0.5f, 0.6f, 0.7f);
  write_pfm(d + "env.pfm", env);
  return d;
}

TEST(JsonScene, LoadsEveryKindOfShapeLightEnvironmentAndTexture) {
  const std::string d = fixture_dir();
  const std::string path = write_text(d + "all.json", R"({
    "comment": "every feature once",
    "camera": {"type": "orthographic", "position": [0, 5, 5], "lookAt": [0, 0, 0], "height": 6},
    "render": {"width": 40, "height": 30, "spp": 3, "maxDepth": 5, "filter": "gaussian"},
    "environment": {"type": "map", "file": "env.pfm", "rotation": 90, "strength": 2},
    "materials": {
      "gold": {"baseColor": [1, 0.7, 0.3], "metallic": 1, "roughness": 0.3, "model": "disney2012"},
      "wood": {"baseColorTexture": {"file": "checker.png", "wrap": "mirror", "filter": "nearest"}, "roughness": 0.8},
      "glow": {"emission": [1, 0.5, 0.25], "emissionStrength": 4},
      "matte": {"model": "lambert", "baseColor": [0.5, 0.5, 0.5]}
    },
    "shapes": [
      {"type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "gold"},
      {"type": "rectangle", "center": [0, 0, 0], "u": [5, 0, 0], "v": [0, 0, -5], "material": "wood"},
      {"type": "mesh", "positions": [[0, 3, 0], [1, 3, 0], [0, 3, 1]], "indices": [0, 2, 1], "material": "glow"},
      {"type": "obj", "file": "cube.obj", "transform": {"translate": [3, 1, 0], "scale": 0.5}},
      {"type": "obj", "file": "cube.obj", "transform": {"translate": [-3, 1, 0], "rotate": [0, 1, 0, 45]}, "material": "matte"},
      {"type": "obj", "file": "cube.obj", "transform": {"translate": [0, 1, 3]}}
    ],
    "lights": [
      {"type": "point", "position": [0, 4, 0], "intensity": 10},
      {"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "intensity": [5, 5, 4], "innerAngle": 10, "outerAngle": 20},
      {"type": "directional", "direction": [1, -1, 0], "irradiance": 2}
    ]
  })");
  const LoadedScene ls = load_scene(path);
  const Scene& s = ls.scene;
  EXPECT_TRUE(ls.has_camera);
  EXPECT_EQ(s.camera.kind, Camera::Kind::orthographic);
  EXPECT_FLOAT_EQ(s.camera.ortho_height, 6);
  EXPECT_EQ(ls.hints.width, 40);
  EXPECT_EQ(ls.hints.spp, 3);
  EXPECT_EQ(ls.hints.max_depth, 5);
  EXPECT_EQ(ls.hints.filter, "gaussian");
  EXPECT_EQ(s.environment.kind, Environment::Kind::map);
  EXPECT_FLOAT_EQ(s.environment.strength, 2);
  EXPECT_NEAR(s.environment.eval({0, 1, 0}).g, 1.2f, 1e-5f);
  ASSERT_EQ(s.spheres.size(), 1u);
  // rectangle + mesh + the cube's two material groups twice (with and without the override);
  // the third cube shares the first's meshes (instancing).
  EXPECT_EQ(s.meshes.size(), 6u);
  EXPECT_EQ(s.instances.size(), 8u);
  EXPECT_EQ(s.instances[6].mesh, s.instances[2].mesh);
  EXPECT_EQ(s.instances[7].mesh, s.instances[3].mesh);
  EXPECT_FLOAT_EQ(s.instances[6].to_world.m[2][3], 3.0f);
  EXPECT_EQ(s.lights.size(), 3u);
  EXPECT_NEAR(s.lights[1].cos_outer, std::cos(20 * kPi / 180), 1e-6f);
  EXPECT_NEAR(s.lights[2].direction.x, std::sqrt(0.5f), 1e-6f);
  // Materials: 4 from the file, 2 from the MTL for each of the two loads of the OBJ.
  ASSERT_EQ(s.materials.size(), 8u);
  EXPECT_EQ(s.materials[size_t(material_named(s, "gold"))].spec.options.model, Model::disney2012);
  const Material& wood = s.materials[size_t(material_named(s, "wood"))];
  ASSERT_TRUE(wood.base_color_texture.valid());
  EXPECT_EQ(s.textures[size_t(wood.base_color_texture.index)].wrap_s, Wrap::mirrored_repeat);
  EXPECT_TRUE(s.textures[size_t(wood.base_color_texture.index)].nearest);
  EXPECT_FLOAT_EQ(s.materials[size_t(material_named(s, "glow"))].emission.g, 2.0f);
  EXPECT_TRUE(s.materials[size_t(material_named(s, "matte"))].lambert);
  // The second cube has the "matte" override; the first keeps the MTL's.
  EXPECT_EQ(s.meshes[size_t(s.instances[5].mesh)].material, material_named(s, "matte"));
  EXPECT_EQ(s.meshes[size_t(s.instances[2].mesh)].material, material_named(s, "red"));

  const Material& red = s.materials[size_t(material_named(s, "red"))];
  EXPECT_EQ(red.spec.name, "red");
  EXPECT_NEAR(red.spec.material.roughness, std::pow(2.0 / 100.0, 0.25), 1e-5);  // α² = 2/(Ns + 2)
  EXPECT_TRUE(red.base_color_texture.valid());
  const Material& lamp = s.materials[size_t(material_named(s, "lamp"))];
  EXPECT_FLOAT_EQ(lamp.emission.b, 1.5f);
  EXPECT_FLOAT_EQ(lamp.spec.material.roughness, 0.3f);
  EXPECT_FLOAT_EQ(lamp.spec.material.metallic, 1.0f);

  RenderSettings st;
  st.width = 20, st.height = 15, st.spp = 2;
  RenderStats stats;
  const Image img = render(s, st, &stats);
  double sum = 0;
  for (const Rgb& p : img.pixels) {
    ASSERT_TRUE(is_finite(p));
    sum += p.g;
  }
  EXPECT_GT(sum, 0);
}

// The thin lens: every ray of one film position passes through the pinhole ray's point on the
// plane in focus; the origins fill the lens's disk; a point off that plane is blurred over a
// circle of confusion R·|1 − z/F| wide on its own plane (similar triangles), the closed form.
TEST(Camera, ThinLensRaysMeetOnThePlaneInFocus) {
  Camera c;
  c.position = {0.3f, 1.0f, 5.0f}, c.look_at = {0, 0.5f, 0}, c.fov_deg = 35;
  c.aperture_radius = 0.2f, c.focus_distance = 4.0f;
  const Camera::Basis b = c.basis(1.5f);
  ASSERT_TRUE(b.thin_lens());
  Camera pin = c;
  pin.aperture_radius = 0;
  const Camera::Basis pb = pin.basis(1.5f);
  EXPECT_FALSE(pb.thin_lens());
  double worst_meet = 0, max_r = 0, worst_plane = 0;
  for (float fx : {0.1f, 0.5f, 0.93f})
    for (float fy : {0.2f, 0.5f, 0.8f}) {
      const Ray p = Camera::generate(pb, fx, fy);
      const Vec3 focus = p.origin + p.dir * (4.0f / dot(p.dir, b.forward));
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) {
          const Ray r = Camera::generate(b, fx, fy, {(float(i) + 0.5f) / 8, (float(j) + 0.5f) / 8});
          const Vec3 to = focus - r.origin;
          worst_meet = std::max(worst_meet, double(length(to - r.dir * dot(to, r.dir))));
          max_r = std::max(max_r, double(length(r.origin - c.position)));
          worst_plane = std::max(worst_plane, std::abs(double(dot(r.origin - c.position, b.forward))));
        }
    }
  EXPECT_LT(worst_meet, 2e-5);
  EXPECT_LT(worst_plane, 1e-6);
  EXPECT_GT(max_r, 0.85 * 0.2);  // the grid's outer cells: 7/8 of the radius
  EXPECT_LE(max_r, 0.2 + 1e-6);
  // The lens's edge (concentric map: (1, ½) is the disk's point (1, 0)) through the film's centre:
  // on the plane at depth z the ray is R·|1 − z/F| off the axis.
  const Ray edge = Camera::generate(b, 0.5f, 0.5f, {1.0f, 0.5f});
  for (float z : {1.0f, 2.0f, 8.0f, 20.0f}) {
    const float t = z / dot(edge.dir, b.forward);
    const Vec3 at = edge.origin + edge.dir * t - (c.position + b.forward * z);
    EXPECT_NEAR(length(at), 0.2 * std::abs(1.0 - z / 4.0), 2e-5 * z) << z;
  }
  // Without focusDistance the plane in focus passes through lookAt.
  c.focus_distance = 0;
  EXPECT_NEAR(c.basis(1.5f).focus, length(c.look_at - c.position), 1e-5);
}

// What docs/scene-format.md (and docs/images/env-orientation.png) say of a map's orientation: its
// centre u = 0.5 faces −z, ahead of the default camera; −x is u = 0.25, +x 0.75, +z the seam;
// rotation 90 brings −x ahead; and rotation 90 is Blender's default: Cycles looks up
// u = 0.5 − atan2(y, x)/2π in its z-up frame, facet (x, y, z) being Blender's (x, −z, y).
TEST(Environment, OrientationIsAsDocumented) {
  Environment e;
  EXPECT_NEAR(e.to_uv({0, 0, -1}).x, 0.5f, 1e-6f);
  EXPECT_NEAR(e.to_uv({-1, 0, 0}).x, 0.25f, 1e-6f);
  EXPECT_NEAR(e.to_uv({1, 0, 0}).x, 0.75f, 1e-6f);
  EXPECT_NEAR(e.to_uv({0, 1, 0}).y, 0.0f, 1e-6f);
  e.rotation_deg = 90;
  EXPECT_NEAR(e.to_uv({0, 0, -1}).x, 0.25f, 1e-6f);
  Pcg32 rng(5, 1);
  double worst = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 d = normalize(Vec3{rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f});
    const double bx = d.x, by = -d.z;  // Blender's x and y
    double ub = 0.5 - std::atan2(by, bx) / (2 * M_PI);
    ub -= std::floor(ub);
    double du = std::abs(double(e.to_uv(d).x) - ub);
    worst = std::max(worst, std::min(du, 1 - du));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(JsonScene, WithoutACameraTheViewIsFramedOnTheBounds) {
  const std::string d = fixture_dir();
  const LoadedScene ls = load_scene(write_text(d + "nocam.json", R"({"shapes": [{"type": "sphere", "center": [10, 0, 0], "radius": 2}]})"));
  EXPECT_FALSE(ls.has_camera);
  EXPECT_FLOAT_EQ(ls.scene.camera.look_at.x, 10);
  EXPECT_GT(ls.scene.camera.position.z, 5);
  EXPECT_EQ(ls.scene.environment.kind, Environment::Kind::sky);  // the default light
}

// A flat model lying in the xz plane is framed from above (from +z it is edge-on and the image
// was empty); one standing in the xy plane from the front; either way every corner of the bounds
// is inside the view, and a render sees the model in most of its middle.
TEST(Framing, FlatModelsAreSeenFaceOnAndFitTheView) {
  for (const bool lying : {true, false}) {
    Scene s;
    Mesh m;
    m.positions = lying ? std::vector<Vec3>{{-3, 0, -2}, {3, 0, -2}, {3, 0, 2}, {-3, 0, 2}}
                        : std::vector<Vec3>{{-3, -2, 0}, {3, -2, 0}, {3, 2, 0}, {-3, 2, 0}};
    m.indices = {0, 2, 1, 0, 3, 2};
    s.add_mesh(std::move(m));
    frame_camera(s);
    s.finalize("test");
    const Vec3 dir = normalize(s.camera.position - s.camera.look_at);
    if (lying) {
      EXPECT_GT(dir.y, 0.8f) << "from above";
    } else {
      EXPECT_NEAR(dir.z, 1.0f, 1e-5f) << "from the front";
    }
    const Camera::Basis b = s.camera.basis(4.0f / 3.0f);
    for (const Vec3& p : s.meshes[0].positions) {  // each corner's film coordinates within [−1, 1]
      const Vec3 v = p - b.position;
      const float depth = dot(v, b.forward);
      ASSERT_GT(depth, 0);
      EXPECT_LE(std::abs(dot(v, b.right) / length_squared(b.right)) / depth, 1.0f);
      EXPECT_LE(std::abs(dot(v, b.up) / length_squared(b.up)) / depth, 1.0f);
    }
    s.environment.color = Rgb(0.0f);
    s.environment.kind = Environment::Kind::uniform;
    s.lights.push_back({Light::Kind::directional, {}, normalize(Vec3{0, -1, -1}), Rgb(1.0f)});
    RenderSettings st;
    st.width = 32, st.height = 24, st.spp = 1;
    const Image img = render(s, st);
    int lit = 0;
    for (int y = 8; y < 16; ++y)
      for (int x = 8; x < 24; ++x) lit += img.at(x, y).g > 0;
    EXPECT_EQ(lit, 8 * 16) << (lying ? "lying" : "standing");
  }
}

// Each bad file: its text and what the one-line error must say (besides the file name).
struct BadCase {
  const char* name;
  const char* text;
  const char* expect;
};

TEST(JsonScene, BadInputGivesOneLineErrorsNamingFileAndPlace) {
  const std::string d = fixture_dir();
  const BadCase cases[] = {
      {"truncated", R"({"shapes": [{"type": "sphere")", "line 1"},
      {"empty", "", "parse error"},
      {"not json", "shapes: []", "parse error"},
      {"unknown top key", R"({"camra": {}})", "/camra: unknown key \"camra\" (did you mean \"camera\"? known: "},
      {"unknown shape key", R"({"shapes": [{"type": "sphere", "radus": 1}]})", "/shapes/0/radus"},
      {"negative radius", R"({"shapes": [{"type": "sphere", "radius": -1}]})", "/shapes/0/radius"},
      {"overflowing number", R"({"shapes": [{"type": "sphere", "radius": 1e999}]})", "1e999"},
      {"unknown material", R"({"shapes": [{"type": "sphere", "material": "nope"}]})", "no material named \"nope\""},
      {"bad material key", R"({"materials": {"m": {"roughnes": 0.5}}})", "unknown key \"roughnes\" (did you mean \"roughness\"? known: "},
      {"scene material key", R"({"materials": {"m": {"emmission": [1, 1, 1]}}})", "(did you mean \"emission\"? known: "},
      {"one clean list", R"({"materials": {"m": {"zzz": 1}}})", "(known: baseColor_r, baseColor_g, baseColor_b, metallic, "},
      {"lambert with roughness", R"({"materials": {"m": {"model": "lambert", "roughness": 0.3}}})", "/materials/m/roughness: a lambert material takes baseColor"},
      {"material out of range", R"({"materials": {"m": {"roughness": 2}}})", "roughness"},
      {"wrong type", R"({"shapes": [{"type": "sphere", "center": [0, "a", 0]}]})", "/shapes/0/center/1"},
      {"unknown shape", R"({"shapes": [{"type": "torus"}]})", "unknown shape type"},
      {"missing obj", R"({"shapes": [{"type": "obj", "file": "nope.obj"}]})", "/shapes/0/file: "},
      {"missing texture", R"({"materials": {"m": {"baseColorTexture": "nope.png"}}})", "/materials/m/baseColorTexture: "},
      {"missing env", R"({"environment": {"type": "map", "file": "nope.hdr"}})", "/environment/file: "},
      {"bad fov", R"({"camera": {"fov": 200}})", "/camera/fov"},
      {"negative aperture", R"({"camera": {"apertureRadius": -1}})", "/camera/apertureRadius"},
      {"orthographic lens", R"({"camera": {"type": "orthographic", "apertureRadius": 0.1}})", "/camera/apertureRadius: a thin lens needs a perspective camera"},
      {"zero focus", R"({"camera": {"focusDistance": 0}})", "/camera/focusDistance"},
      {"degenerate camera", R"({"camera": {"position": [0, 0, 0], "lookAt": [0, 0, 0]}})", "/camera"},
      {"huge film", R"({"render": {"width": 1000000}})", "/render/width"},
      {"bad index", R"({"shapes": [{"type": "mesh", "positions": [[0,0,0],[1,0,0],[0,1,0]], "indices": [0, 1, 7]}]})", "/shapes/0/indices/2"},
      {"singular transform", R"({"shapes": [{"type": "rectangle", "transform": {"scale": [1, 0, 1]}}]})", "scale"},
      {"no geometry", R"({"lights": [{"type": "point"}]})", "no geometry"},
  };
  for (const BadCase& c : cases) {
    const std::string path = write_text(d + "bad.json", c.text);
    try {
      load_scene(path);
      ADD_FAILURE() << c.name << ": no error";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << c.name << ": " << msg;
      EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << c.name << ": " << msg;
    }
  }
  EXPECT_THROW(load_scene(d + "missing.json"), InputError);
  EXPECT_THROW(load_scene(write_text(d + "scene.txt", "{}")), InputError);
}

TEST(ObjScene, BadFilesAreRefused) {
  const std::string d = fixture_dir();
  const BadCase cases[] = {
      {"index out of range", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "out of range"},
      {"missing mtl", "mtllib nope.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "nope.mtl"},
      {"no faces", "v 0 0 0\n", "no geometry"},
      // A missing texture names the OBJ, the MTL file and line, the material and the statement.
      {"missing texture", "mtllib notex.mtl\nusemtl shiny\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
       "notex.mtl:1: material 'shiny', map_Kd: "},
  };
  write_text(d + "notex.mtl", "newmtl shiny\nmap_Kd gone.png\n");
  for (const BadCase& c : cases) {
    const std::string path = write_text(d + "bad.obj", c.text);
    try {
      load_scene(path);
      ADD_FAILURE() << c.name << ": no error";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("bad.obj"), std::string::npos) << c.name << ": " << msg;
      EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
    }
  }
}

TEST(ObjScene, LoadsOnItsOwnWithAFramedCamera) {
  const std::string d = fixture_dir();
  const LoadedScene ls = load_scene(d + "cube.obj");
  EXPECT_EQ(ls.scene.meshes.size(), 2u);
  size_t triangles = 0;
  for (const Mesh& m : ls.scene.meshes) triangles += m.triangle_count();
  EXPECT_EQ(triangles, 12u);
  EXPECT_FALSE(ls.scene.meshes[0].uvs.empty());
  EXPECT_FALSE(ls.scene.meshes[0].tangents.empty() && !ls.scene.meshes[0].normals.empty());
}

}  // namespace
}  // namespace facet
