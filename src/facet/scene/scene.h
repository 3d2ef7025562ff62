// facet/scene/scene.h — what the path tracer renders. World space is right-handed with +y up;
// lengths have no unit, except that punctual lights follow glTF (candela, lux) with 1 unit = 1 m.
//
//   Camera        perspective (vertical field of view) or orthographic (film height), look-at
//   Mesh          triangles in object space: positions, normals, UVs, tangents (xyz + handedness)
//   Instance      a mesh placed by an affine transform; repeated meshes share one BVH (instancing)
//   Sphere        analytic, in world space
//   Material      Disney parameters + model, or Lambertian; textures; emission
//   Light         point, spot, directional (KHR_lights_punctual semantics)
//   Environment   uniform colour, procedural sky, or an equirectangular map with rotation
//   Scene         all of the above; materials[0] exists after finalize()
//   default_scene(), grid_scene(), furnace_grid_scene()   the built-in scenes (docs/renderer.md)
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "facet/bsdf/merl.h"
#include "facet/image/texture.h"
#include "facet/math/color.h"
#include "facet/math/transform.h"
#include "facet/math/vec.h"
#include "facet/scene/material_spec.h"

namespace facet {

struct Ray {
  Vec3 origin, dir;
};

struct Camera {
  enum class Kind { perspective, orthographic } kind = Kind::perspective;
  Vec3 position{0, 0, 5}, look_at{0, 0, 0}, up{0, 1, 0};
  float fov_deg = 40;        // vertical, perspective
  float ortho_height = 2;    // film height in world units, orthographic
  float aspect = 0;          // width / height; 0: the image's
  // A thin lens (perspective only): the lens's radius in scene units (0: a pinhole, everything
  // sharp) and the distance along the view direction to the plane in focus (0: to look_at).
  float aperture_radius = 0;
  float focus_distance = 0;

  // The per-image constants of generate(): computed once per render.
  struct Basis {
    Kind kind;
    Vec3 position, forward, right, up;  // right and up scaled to the film's half extent
    Vec3 lens_u, lens_v;                // the lens's axes scaled to its radius; zero: a pinhole
    float focus = 0;                    // the plane in focus, along forward
    bool thin_lens() const { return lens_u.x != 0 || lens_u.y != 0 || lens_u.z != 0; }
  };
  Basis basis(float image_aspect) const;
  // `lens` ∈ [0, 1)², mapped to the lens's disk (concentric): every ray of one film position
  // passes through the same point of the plane in focus. Unused by a pinhole.
  static Ray generate(const Basis& b, float fx, float fy, Vec2 lens = {0.5f, 0.5f});
  // A ray through film position (fx, fy) ∈ [0, 1]², (0, 0) the top-left corner.
  Ray generate(float fx, float fy, float image_aspect) const { return generate(basis(image_aspect), fx, fy); }
};

struct Mesh {
  std::string name;
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;                   // empty: flat (geometric) normals
  std::vector<Vec2> uvs;                       // TEXCOORD_0; empty: no textures apply
  std::vector<Vec2> uvs1;                      // TEXCOORD_1; empty: TEXCOORD_0 stands in
  std::vector<std::array<float, 4>> colors;    // COLOR_0, linear RGBA; empty: white
  std::vector<std::array<float, 4>> tangents;  // empty: computed from UVs, or a fixed frame
  std::vector<uint32_t> indices;               // three per triangle
  int material = 0;

  size_t triangle_count() const { return indices.size() / 3; }
  // Per-vertex tangents where there are UVs and normals but no tangents: MikkTSpace's
  // construction (angle-weighted, per handedness; a vertex on a mirrored UV seam is split), from
  // UV set `uv_set` (the one the normal texture reads).
  void compute_tangents(int uv_set = 0);
  // Appends a copy of vertex v (every per-vertex attribute) and returns its index.
  uint32_t duplicate_vertex(uint32_t v);
};

struct Instance {
  int mesh = 0;
  Affine to_world;
};

struct Sphere {
  Vec3 center;
  float radius = 1;
  int material = 0;
};

// A surface point's texture coordinates: TEXCOORD_0 and TEXCOORD_1 (TEXCOORD_0 where a mesh has
// no second set).
struct SurfaceUv {
  Vec2 set[2];
};

struct TextureSlot {
  int index = -1;    // into Scene::textures; −1: none
  int texcoord = 0;  // which UV set: 0 or 1
  // KHR_texture_transform as uv' = (t[0] u + t[1] v + t[2], t[3] u + t[4] v + t[5]).
  std::array<float, 6> transform{1, 0, 0, 0, 1, 0};
  bool valid() const { return index >= 0; }
  Vec2 uv(const SurfaceUv& s) const {
    const Vec2 p = s.set[texcoord == 1 ? 1 : 0];
    return {transform[0] * p.x + transform[1] * p.y + transform[2], transform[3] * p.x + transform[4] * p.y + transform[5]};
  }
  // offset, rotation (radians, counter-clockwise in UV space), scale, in glTF's order T·R·S.
  void set_transform(Vec2 offset, float rotation, Vec2 scale) {
    const float c = std::cos(rotation), s = std::sin(rotation);
    transform = {c * scale.x, s * scale.y, offset.x, -s * scale.x, c * scale.y, offset.y};
  }
};

enum class AlphaMode { opaque, mask, blend };

struct Material {
  MaterialSpec spec;      // name, Disney parameters, model options
  bool lambert = false;   // a Lambertian reflector of albedo base_color (analytic tests)
  bool double_sided = true;  // false (glTF doubleSided false): rays pass through the back face
  // KHR_materials_unlit: the surface shows its base colour (× texture × vertex colour) as
  // radiance and reflects nothing; it is not sampled as a light.
  bool unlit = false;
  // Shadow caustics (render/mnee.h, Cycles' object flags): a smooth glass sphere of this material
  // casts them, a surface of it receives them. JSON castsCaustics / receivesCaustics.
  bool casts_caustics = true;
  bool receives_caustics = true;
  std::shared_ptr<const MerlBrdf> measured;  // a measured BRDF replaces the Disney one
  Rgb emission{0.0f};     // emitted radiance (glTF emissiveFactor × emissive_strength)
  // Beer–Lambert absorption inside a solid transmissive object, per unit length:
  // σ = −ln(attenuationColor)/attenuationDistance (KHR_materials_volume); 0: clear.
  Rgb absorption{0.0f};
  TextureSlot transmission_texture;        // R × specTrans (KHR_materials_transmission)
  TextureSlot base_color_texture;          // RGB multiplies base_color (sRGB-decoded), A the alpha
  TextureSlot metallic_roughness_texture;  // glTF packing: G × roughness, B × metallic
  TextureSlot normal_texture;              // tangent space, glTF convention (+y up in the image)
  float normal_scale = 1;
  TextureSlot emission_texture;            // RGB multiplies emission (sRGB-decoded)
  // KHR_materials_clearcoat / _sheen textures: R × clearcoat, G × the coat's roughness (then
  // clearcoatGloss from it), RGB × the sheen colour, A × the sheen roughness (khr_sheen_*).
  TextureSlot clearcoat_texture, clearcoat_roughness_texture, sheen_color_texture, sheen_roughness_texture;
  float clearcoat_roughness = 0;  // the factor the roughness texture multiplies
  Rgb sheen_color{0.0f};          // the factor the sheen colour texture multiplies
  // The coat's own normal map (clearcoatNormalTexture), in the mesh's tangent space as
  // normal_texture is, with its scale: DisneyMaterial::coat_normal per shading point.
  TextureSlot clearcoat_normal_texture;
  float clearcoat_normal_scale = 1;
  // glTF alphaMode: opaque ignores alpha; mask lets rays through where alpha < alpha_cutoff;
  // blend lets each ray through with probability 1 − alpha (stochastic transparency, exact in
  // expectation). alpha = baseColorFactor[3] × texture A × COLOR_0 A.
  AlphaMode alpha_mode = AlphaMode::opaque;
  float alpha = 1;
  float alpha_cutoff = 0.5f;

  bool emissive() const { return max_component(emission) > 0; }
  bool textured() const {
    return base_color_texture.valid() || metallic_roughness_texture.valid() || normal_texture.valid() ||
           emission_texture.valid() || lobe_textured();
  }
  // Whether a texture changes a Disney parameter other than the base colour and metallic-roughness.
  bool lobe_textured() const {
    return clearcoat_texture.valid() || clearcoat_roughness_texture.valid() || sheen_color_texture.valid() ||
           sheen_roughness_texture.valid() || transmission_texture.valid() || clearcoat_normal_texture.valid();
  }
};

struct Light {
  enum class Kind { point, spot, directional } kind = Kind::point;
  Vec3 position{0, 0, 0};
  Vec3 direction{0, -1, 0};  // where a spot or directional light shines towards
  Rgb intensity{1.0f};       // point, spot: W/sr (radiant intensity); directional: irradiance
  float cos_inner = 1, cos_outer = 0;  // spot cone (glTF inner/outer cone angles)
};

struct Environment {
  enum class Kind { uniform, sky, map } kind = Kind::uniform;
  Rgb color{1.0f};  // uniform
  Rgb zenith{0.30f, 0.50f, 1.00f}, horizon{1.00f, 0.95f, 0.88f}, ground{0.22f, 0.20f, 0.18f};
  std::shared_ptr<const Texture> map;  // equirectangular, linear
  std::string map_path;
  float rotation_deg = 0;  // about +y
  float strength = 1.0f;

  Rgb eval(Vec3 dir) const;  // radiance arriving from direction dir (unit)
  // The equirectangular parameterisation: u = ½ + atan2(x, −z)/(2π) (rotated), v = acos(y)/π;
  // u = ½ looks down −z, the default camera direction.
  Vec2 to_uv(Vec3 dir) const;
  Vec3 from_uv(Vec2 uv) const;
  // A map's radiance at (u, v) itself, as eval(from_uv(uv)) gives it without the round trip
  // through the direction (atan2 and acos): the light sampler draws (u, v) first.
  Rgb eval_uv(Vec2 uv) const;
  bool black() const;
};

// An equirectangular map from a file (HDR, EXR, PFM, PNG), 2:1, as an Environment: the bake's
// and the plot sphere's loader. InputError naming the file otherwise.
// `note`: read_environment_image's, for an 8-bit map.
Environment environment_from_file(const std::string& path, float rotation_deg = 0, float strength = 1, std::string* note = nullptr);
// The same from an image already read (`path` names it in errors): environment.cpp, which the
// WebAssembly explorer builds without the other image formats.
Environment environment_from_map(Texture map, const std::string& path, float rotation_deg = 0, float strength = 1);

struct Scene {
  Camera camera;
  std::vector<Mesh> meshes;
  std::vector<Instance> instances;
  std::vector<Sphere> spheres;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Light> lights;
  Environment environment;

  int add_material(const std::string& name, const DisneyMaterial& m, Rgb emission = Rgb(0.0f));
  // Adds a mesh and one identity instance of it.
  void add_mesh(Mesh mesh, const Affine& to_world = Affine::identity());
  // Checks every index and parameter, computes missing tangents, and adds a default material
  // when there is none; throws InputError naming `source` and the offending item.
  void finalize(const std::string& source);
};

// The texture coordinates of a point of triangle (i0, i1, i2) of m at barycentrics (b0, b1, b2).
SurfaceUv surface_uv(const Mesh& m, uint32_t i0, uint32_t i1, uint32_t i2, float b0, float b1, float b2);
// A valid slot's texel at a surface point: its UV set, its transform, its texture's sampler.
std::array<float, 4> lookup(const Scene& scene, const TextureSlot& slot, const SurfaceUv& uv);
// The material's alpha at that point: factor × base colour texture A × COLOR_0 A.
float surface_alpha(const Scene& scene, const Material& mat, const Mesh& m, uint32_t i0, uint32_t i1, uint32_t i2, float b0,
                    float b1, float b2);

Scene default_scene();
Scene grid_scene();          // the metallic × roughness grid under the sky (to look at)
Scene furnace_grid_scene();  // the same grid, base 0.8, in a white furnace (the benchmark's)

}  // namespace facet
