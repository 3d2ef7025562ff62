// facet/scene/scene.cpp — see scene.h.
#include "facet/scene/scene.h"

#include "facet/sampling/warp.h"

#include "facet/bsdf/conversions.h"

#include <cmath>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/image/texture.h"
#include "facet/math/numeric.h"

namespace facet {

Camera::Basis Camera::basis(float image_aspect) const {
  const float a = aspect > 0 ? aspect : image_aspect;
  const Vec3 forward = normalize(look_at - position);
  const Vec3 right = normalize(cross(forward, up));
  const Vec3 true_up = cross(right, forward);
  const float h = kind == Kind::orthographic ? 0.5f * ortho_height : std::tan(0.5f * fov_deg * kPi / 180.0f);
  Basis b{kind, position, forward, right * (h * a), true_up * h, {}, {}, 0};
  if (kind == Kind::perspective && aperture_radius > 0) {
    b.lens_u = right * aperture_radius, b.lens_v = true_up * aperture_radius;
    b.focus = focus_distance > 0 ? focus_distance : dot(look_at - position, forward);
  }
  return b;
}

Ray Camera::generate(const Basis& b, float fx, float fy, Vec2 lens) {
  const float sx = 2.0f * fx - 1.0f, sy = 1.0f - 2.0f * fy;
  if (b.kind == Kind::orthographic) return {b.position + b.right * sx + b.up * sy, b.forward};
  const Vec3 d = b.forward + b.right * sx + b.up * sy;  // d · forward = 1
  if (!b.thin_lens()) return {b.position, normalize(d)};
  // The pinhole ray's point on the plane in focus, seen from a point of the lens.
  const Vec2 p = square_to_disk_concentric(lens);
  const Vec3 origin = b.position + b.lens_u * p.x + b.lens_v * p.y;
  return {origin, normalize(b.position + d * b.focus - origin)};
}

// MikkTSpace's construction (Mikkelsen 2008, the tangent space glTF 2.0 prescribes when a mesh has
// none): each triangle corner contributes its face's UV gradient ∂P/∂u, projected onto the tangent
// plane of the vertex normal, normalised and weighted by the corner's angle; corners are grouped per
// vertex by handedness, and a vertex whose corners disagree (a mirrored UV seam) is split in two.
// glTF's v runs down the image while its normal maps' +y is up, so the bitangent that a map's green
// channel follows is −∂P/∂v: w = sign((n × t) · (−∂P/∂v)).
uint32_t Mesh::duplicate_vertex(uint32_t v) {
  auto copy = [v](auto& attribute) {
    if (!attribute.empty()) attribute.push_back(attribute[v]);
  };
  copy(positions), copy(normals), copy(uvs), copy(uvs1), copy(colors), copy(tangents);
  return static_cast<uint32_t>(positions.size() - 1);
}

void Mesh::compute_tangents(int uv_set) {
  if (!tangents.empty() || uvs.empty() || normals.empty()) return;
  // A copy: duplicate_vertex below appends to the set itself.
  const std::vector<Vec2> uv = uv_set == 1 && !uvs1.empty() ? uvs1 : uvs;
  const size_t n_vertices = positions.size();
  // Per corner: its face's handedness (+1, −1; 0 where the UVs are degenerate).
  std::vector<signed char> corner_sign(indices.size(), 0);
  std::vector<Vec3> corner_tangent(indices.size());
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const uint32_t v[3] = {indices[t], indices[t + 1], indices[t + 2]};
    const Vec3 e1 = positions[v[1]] - positions[v[0]], e2 = positions[v[2]] - positions[v[0]];
    const float du1 = uv[v[1]].x - uv[v[0]].x, dv1 = uv[v[1]].y - uv[v[0]].y;
    const float du2 = uv[v[2]].x - uv[v[0]].x, dv2 = uv[v[2]].y - uv[v[0]].y;
    const float det = du1 * dv2 - du2 * dv1;
    if (!(std::abs(det) > 1e-20f)) continue;
    const Vec3 dp_du = (e1 * dv2 - e2 * dv1) * (1.0f / det), dp_dv = (e2 * du1 - e1 * du2) * (1.0f / det);
    if (!is_finite(dp_du) || !is_finite(dp_dv)) continue;
    for (int c = 0; c < 3; ++c) {
      const Vec3 n = normals[v[c]];
      const Vec3 tp = dp_du - n * dot(n, dp_du);
      if (!(length_squared(tp) > 1e-30f)) continue;
      const Vec3 a = positions[v[(c + 1) % 3]] - positions[v[c]], b = positions[v[(c + 2) % 3]] - positions[v[c]];
      const Vec3 ap = a - n * dot(n, a), bp = b - n * dot(n, b);
      const float la = length(ap), lb = length(bp);
      if (!(la > 0 && lb > 0)) continue;
      const float angle = std::acos(std::clamp(dot(ap, bp) / (la * lb), -1.0f, 1.0f));
      corner_tangent[t + c] = normalize(tp) * angle;
      corner_sign[t + c] = dot(cross(n, tp), dp_dv) > 0 ? -1 : 1;
    }
  }
  // Accumulate per (vertex, handedness); the negative group of a vertex with both gets a copy.
  std::vector<Vec3> sum_pos(n_vertices), sum_neg(n_vertices);
  std::vector<char> has_pos(n_vertices, 0), has_neg(n_vertices, 0);
  for (size_t k = 0; k < indices.size(); ++k) {
    const uint32_t v = indices[k];
    if (corner_sign[k] > 0) sum_pos[v] = sum_pos[v] + corner_tangent[k], has_pos[v] = 1;
    if (corner_sign[k] < 0) sum_neg[v] = sum_neg[v] + corner_tangent[k], has_neg[v] = 1;
  }
  auto finish = [](Vec3 n, Vec3 t, float w) -> std::array<float, 4> {
    t = t - n * dot(n, t);
    // No UV gradient here: any tangent orthogonal to n.
    if (!(length_squared(t) > 1e-20f)) t = std::abs(n.x) < 0.9f ? cross(n, Vec3{1, 0, 0}) : cross(n, Vec3{0, 1, 0});
    t = normalize(t);
    return {t.x, t.y, t.z, w};
  };
  tangents.resize(n_vertices);
  std::vector<uint32_t> split(n_vertices, 0);  // the copy's index for the negative group
  for (size_t v = 0; v < n_vertices; ++v) {
    const Vec3 n = normals[v];
    if (has_pos[v]) {
      tangents[v] = finish(n, sum_pos[v], 1.0f);
      if (has_neg[v]) {
        split[v] = duplicate_vertex(static_cast<uint32_t>(v));
        tangents[split[v]] = finish(n, sum_neg[v], -1.0f);
      }
    } else {
      tangents[v] = finish(n, sum_neg[v], has_neg[v] ? -1.0f : 1.0f);
    }
  }
  for (size_t k = 0; k < indices.size(); ++k)
    if (corner_sign[k] < 0 && split[indices[k]] != 0) indices[k] = split[indices[k]];
}

SurfaceUv surface_uv(const Mesh& m, uint32_t i0, uint32_t i1, uint32_t i2, float b0, float b1, float b2) {
  SurfaceUv s;
  if (!m.uvs.empty()) s.set[0] = m.uvs[i0] * b0 + m.uvs[i1] * b1 + m.uvs[i2] * b2;
  s.set[1] = m.uvs1.empty() ? s.set[0] : m.uvs1[i0] * b0 + m.uvs1[i1] * b1 + m.uvs1[i2] * b2;
  return s;
}

std::array<float, 4> lookup(const Scene& scene, const TextureSlot& slot, const SurfaceUv& uv) {
  return scene.textures[size_t(slot.index)].lookup(slot.uv(uv));
}

float surface_alpha(const Scene& scene, const Material& mat, const Mesh& m, uint32_t i0, uint32_t i1, uint32_t i2, float b0,
                    float b1, float b2) {
  float a = mat.alpha;
  if (mat.base_color_texture.valid()) a *= lookup(scene, mat.base_color_texture, surface_uv(m, i0, i1, i2, b0, b1, b2))[3];
  if (!m.colors.empty()) a *= m.colors[i0][3] * b0 + m.colors[i1][3] * b1 + m.colors[i2][3] * b2;
  return a;
}

Environment environment_from_file(const std::string& path, float rotation_deg, float strength, std::string* note) {
  return environment_from_map(read_environment_image(path, note), path, rotation_deg, strength);
}

int Scene::add_material(const std::string& name, const DisneyMaterial& m, Rgb emission) {
  Material mat;
  mat.spec = {name, m, {}, nullptr, nullptr, nullptr, nullptr};
  mat.emission = emission;
  materials.push_back(std::move(mat));
  return static_cast<int>(materials.size()) - 1;
}

void Scene::add_mesh(Mesh mesh, const Affine& to_world) {
  meshes.push_back(std::move(mesh));
  instances.push_back({static_cast<int>(meshes.size()) - 1, to_world});
}

void Scene::finalize(const std::string& source) {
  if (materials.empty()) add_material("default", DisneyMaterial{});
  const auto check_material = [&](int m, const std::string& what) {
    if (m < 0 || m >= int(materials.size()))
      throw InputError(fmt::format("{}: {} refers to material {} of {}", source, what, m, materials.size()));
  };
  for (size_t i = 0; i < meshes.size(); ++i) {
    Mesh& m = meshes[i];
    const std::string what = fmt::format("mesh {} ('{}')", i, m.name);
    check_material(m.material, what);
    if (m.indices.size() % 3 != 0) throw InputError(fmt::format("{}: {} has {} indices, not a multiple of 3", source, what, m.indices.size()));
    for (uint32_t k : m.indices)
      if (k >= m.positions.size()) throw InputError(fmt::format("{}: {} has index {} past its {} vertices", source, what, k, m.positions.size()));
    for (const Vec3& p : m.positions)
      if (!is_finite(p)) throw InputError(fmt::format("{}: {} has a NaN or infinite vertex position", source, what));
    if (!m.normals.empty() && m.normals.size() != m.positions.size()) throw InputError(fmt::format("{}: {} has {} normals for {} vertices", source, what, m.normals.size(), m.positions.size()));
    if (!m.uvs.empty() && m.uvs.size() != m.positions.size()) throw InputError(fmt::format("{}: {} has {} UVs for {} vertices", source, what, m.uvs.size(), m.positions.size()));
    if (!m.uvs1.empty() && m.uvs1.size() != m.positions.size()) throw InputError(fmt::format("{}: {} has {} TEXCOORD_1 UVs for {} vertices", source, what, m.uvs1.size(), m.positions.size()));
    if (!m.uvs1.empty() && m.uvs.empty()) throw InputError(fmt::format("{}: {} has TEXCOORD_1 without TEXCOORD_0", source, what));
    if (!m.colors.empty() && m.colors.size() != m.positions.size()) throw InputError(fmt::format("{}: {} has {} colours for {} vertices", source, what, m.colors.size(), m.positions.size()));
    if (!m.tangents.empty() && m.tangents.size() != m.positions.size()) throw InputError(fmt::format("{}: {} has {} tangents for {} vertices", source, what, m.tangents.size(), m.positions.size()));
    for (Vec3& n : m.normals) {
      const float l = length(n);
      n = l > 0 && std::isfinite(l) ? n / l : Vec3{0, 0, 0};  // zero: use the geometric normal there
    }
    m.compute_tangents(materials[size_t(m.material)].normal_texture.texcoord);
  }
  for (size_t i = 0; i < instances.size(); ++i) {
    const Instance& in = instances[i];
    if (in.mesh < 0 || in.mesh >= int(meshes.size())) throw InputError(fmt::format("{}: instance {} refers to mesh {} of {}", source, i, in.mesh, meshes.size()));
    for (const auto& row : in.to_world.m)
      for (float v : row)
        if (!std::isfinite(v)) throw InputError(fmt::format("{}: instance {} has a NaN or infinite transform", source, i));
    if (!(std::abs(in.to_world.determinant()) > 0)) throw InputError(fmt::format("{}: instance {} has a singular transform", source, i));
  }
  for (size_t i = 0; i < spheres.size(); ++i) {
    check_material(spheres[i].material, fmt::format("sphere {}", i));
    if (!is_finite(spheres[i].center) || !(spheres[i].radius > 0) || !std::isfinite(spheres[i].radius))
      throw InputError(fmt::format("{}: sphere {} needs a finite centre and a positive radius", source, i));
  }
  for (size_t i = 0; i < materials.size(); ++i) {
    const Material& m = materials[i];
    for (const TextureSlot* t : {&m.base_color_texture, &m.metallic_roughness_texture, &m.normal_texture, &m.emission_texture,
                                 &m.clearcoat_texture, &m.clearcoat_roughness_texture, &m.sheen_color_texture,
                                 &m.sheen_roughness_texture, &m.transmission_texture, &m.clearcoat_normal_texture})
      if (t->index >= int(textures.size())) throw InputError(fmt::format("{}: material {} ('{}') refers to texture {} of {}", source, i, m.spec.name, t->index, textures.size()));
    if (!is_finite(m.emission) || min_component(m.emission) < 0) throw InputError(fmt::format("{}: material {} ('{}') has a negative or NaN emission", source, i, m.spec.name));
  }
  for (size_t i = 0; i < lights.size(); ++i) {
    const Light& l = lights[i];
    if (!is_finite(l.intensity) || min_component(l.intensity) < 0 || !is_finite(l.position) || !is_finite(l.direction) ||
        !(length_squared(l.direction) > 0))
      throw InputError(fmt::format("{}: light {} needs a finite position, a non-zero direction and a non-negative intensity", source, i));
  }
  const Camera& c = camera;
  if (!is_finite(c.position) || !is_finite(c.look_at) || !is_finite(c.up) || !(length_squared(c.look_at - c.position) > 0) ||
      !(length_squared(cross(c.look_at - c.position, c.up)) > 0))
    throw InputError(fmt::format("{}: the camera needs distinct position and look_at and an up vector not along the view", source));
  // Derived quantities too: finite inputs can still overflow (a position of 1e19 squares to inf).
  {
    const Camera::Basis b = c.basis(1.0f);
    if (!is_finite(b.forward) || !is_finite(b.right) || !is_finite(b.up) || !(length_squared(b.right) > 0) ||
        std::abs(c.position.x) > 1e15f || std::abs(c.position.y) > 1e15f || std::abs(c.position.z) > 1e15f)
      throw InputError(fmt::format("{}: the camera's position, look_at or up is too large to form a view (|x| ≤ 1e15)", source));
  }
  if (c.kind == Camera::Kind::perspective && !(c.fov_deg > 0 && c.fov_deg < 180)) throw InputError(fmt::format("{}: camera fov {} is not in (0, 180) degrees", source, c.fov_deg));
  if (c.kind == Camera::Kind::orthographic && !(c.ortho_height > 0 && std::isfinite(c.ortho_height))) throw InputError(fmt::format("{}: orthographic camera height {} is not positive", source, c.ortho_height));
  const Environment& e = environment;
  if (!std::isfinite(e.strength) || e.strength < 0 || !std::isfinite(e.rotation_deg)) throw InputError(fmt::format("{}: environment strength must be finite and ≥ 0, rotation finite", source));
  if (e.kind == Environment::Kind::map && (!e.map || e.map->width <= 0)) throw InputError(fmt::format("{}: environment map is missing", source));
}

Scene default_scene() {
  Scene s;
  s.camera.position = {0.0f, 2.2f, 10.5f};
  s.camera.look_at = {0.0f, 1.25f, 0.0f};
  s.camera.fov_deg = 30;
  s.environment.kind = Environment::Kind::sky;

  auto add = [&](const char* name, DisneyMaterial m) { return s.add_material(name, m); };
  // Row 0 (top): gold, metallic 1; row 1: red dielectric; roughness 0 … 1 across.
  const int columns = 6;
  for (int row = 0; row < 2; ++row) {
    for (int c = 0; c < columns; ++c) {
      DisneyMaterial m;
      m.roughness = float(c) / float(columns - 1);
      m.metallic = row == 0 ? 1.0f : 0.0f;
      m.base_color = row == 0 ? Rgb(1.0f, 0.71f, 0.29f) : Rgb(0.65f, 0.05f, 0.04f);
      const int id = add(row == 0 ? "gold" : "red plastic", m);
      s.spheres.push_back({{(float(c) - 2.5f) * 1.05f, 2.55f - 1.05f * float(row), 0.0f}, 0.45f, id});
    }
  }
  // Row 2: the other lobes.
  DisneyMaterial cc;
  cc.base_color = {0.05f, 0.15f, 0.6f}, cc.roughness = 0.6f, cc.clearcoat = 1.0f;
  DisneyMaterial sheen;
  sheen.base_color = {0.35f, 0.08f, 0.3f}, sheen.roughness = 1.0f, sheen.sheen = 1.0f;
  DisneyMaterial ss;
  ss.base_color = {0.9f, 0.6f, 0.45f}, ss.roughness = 0.5f, ss.subsurface = 1.0f;
  DisneyMaterial aniso;
  aniso.base_color = {0.9f, 0.9f, 0.9f}, aniso.metallic = 1.0f, aniso.roughness = 0.35f, aniso.anisotropic = 1.0f;
  DisneyMaterial tint;
  tint.base_color = {0.2f, 0.6f, 0.2f}, tint.roughness = 0.3f, tint.specular = 1.0f, tint.specular_tint = 1.0f;
  DisneyMaterial white;
  white.base_color = Rgb(0.8f), white.roughness = 1.0f;
  const std::pair<const char*, DisneyMaterial> row2[] = {{"clearcoat", cc}, {"sheen", sheen}, {"subsurface", ss},
                                                         {"anisotropic", aniso}, {"specular tint", tint}, {"white rough", white}};
  for (int c = 0; c < columns; ++c)
    s.spheres.push_back({{(float(c) - 2.5f) * 1.05f, 0.45f, 0.0f}, 0.45f, add(row2[c].first, row2[c].second)});

  // In front, on the floor: glass (Burley 2015's specTrans, principled only) — smooth, rough
  // (frosted), and solid amber glass that tints by the length of its path through it
  // (Beer–Lambert: a third of the light left after 0.4 units in blue, most in red).
  DisneyMaterial glass;
  glass.base_color = Rgb(1.0f), glass.spec_trans = 1.0f, glass.roughness = 0.0f, glass.ior = 1.5f;
  DisneyMaterial frosted = glass;
  frosted.roughness = 0.35f;
  const int amber = add("amber glass", glass);
  s.materials[size_t(amber)].absorption = absorption_from_attenuation({0.85f, 0.45f, 0.12f}, 0.4f);
  const std::pair<float, int> front[] = {{-2.1f, add("clear glass", glass)}, {0.0f, add("frosted glass", frosted)}, {2.1f, amber}};
  for (const auto& [x, id] : front) s.spheres.push_back({{x, 0.4f, 1.7f}, 0.4f, id});

  // The ground: a large grey quad at y = 0.
  DisneyMaterial floor;
  floor.base_color = Rgb(0.35f), floor.roughness = 0.7f;
  Mesh ground;
  ground.name = "floor";
  const float g = 40.0f;
  ground.positions = {{-g, 0, -g}, {g, 0, -g}, {g, 0, g}, {-g, 0, g}};
  ground.indices = {0, 2, 1, 0, 3, 2};
  ground.material = add("floor", floor);
  s.add_mesh(std::move(ground));

  // The area light: a warm 3 × 1.5 rectangle above and in front of the grid, facing down.
  Mesh panel;
  panel.name = "area light";
  panel.positions = {{-1.5f, 6.0f, 2.25f}, {1.5f, 6.0f, 2.25f}, {1.5f, 6.0f, 3.75f}, {-1.5f, 6.0f, 3.75f}};
  panel.indices = {0, 1, 2, 0, 2, 3};
  DisneyMaterial black;
  black.base_color = Rgb(0.0f), black.specular = 0;
  panel.material = s.add_material("area light", black, Rgb(16.0f, 14.4f, 12.3f));
  s.add_mesh(std::move(panel));
  s.finalize("built-in default scene");
  return s;
}

// Spheres of radius 0.4 at x = col − 2, y = 2 − row, z = 0; rows metallic 0, .25, .5, .75, 1;
// columns roughness .1, .3, .5, .7, .9; base colour 0.8; a uniform white environment of strength
// 1 and nothing else; the camera at (0, 0, 10) looking down −z with a 30° field of view.
namespace {

// 5 × 5 spheres, metallic 0 → 1 down the rows, roughness 0.1 → 0.9 across.
Scene sphere_grid(Rgb base_color, const char* name) {
  Scene s;
  s.camera.position = {0, 0, 10};
  s.camera.look_at = {0, 0, 0};
  s.camera.fov_deg = 30;
  for (int row = 0; row < 5; ++row)
    for (int col = 0; col < 5; ++col) {
      DisneyMaterial m;
      m.base_color = base_color;
      m.metallic = 0.25f * float(row);
      m.roughness = 0.1f + 0.2f * float(col);
      s.spheres.push_back({{float(col) - 2.0f, 2.0f - float(row), 0.0f}, 0.4f, s.add_material(name, m)});
    }
  return s;
}

}  // namespace

Scene grid_scene() {
  // To look at: a gold base colour under the procedural sky, whose bright horizon, blue zenith
  // and dark ground show in each sphere's reflection as sharp or as blurred as its roughness, and
  // the metallic rows turn from an orange-yellow plastic (white highlights) to gold (coloured ones).
  Scene s = sphere_grid(Rgb(1.0f, 0.71f, 0.29f), "grid");
  s.environment.kind = Environment::Kind::sky;
  s.finalize("built-in grid scene");
  return s;
}

Scene furnace_grid_scene() {
  // The benchmark's (bench/render_bench.py, bench/grid_cycles.py): a white furnace, where an
  // energy-conserving white sphere vanishes into the background — what it measures.
  Scene s = sphere_grid(Rgb(0.8f), "grid");
  s.environment.kind = Environment::Kind::uniform;
  s.environment.color = Rgb(1.0f);
  s.finalize("built-in furnace grid scene");
  return s;
}

}  // namespace facet
