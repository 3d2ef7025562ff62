// facet/render/accel.cpp — see accel.h.
#include "facet/render/accel.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "facet/math/frame.h"
#include "facet/math/numeric.h"

namespace facet {

namespace {

// The per-geometry data of a mesh whose hits need a test: its mesh, material and the scene.
struct FilterData {
  const Mesh* mesh;
  const Material* material;
  const Scene* scene;
};

// A uniform number in [0, 1) from the ray and the primitive (SplitMix64 of their bits): the
// stochastic transparency of alphaMode BLEND without state, fresh for every ray of a path.
float hash_uniform(const RTCFilterFunctionNArguments* args, unsigned i, unsigned prim) {
  uint64_t z = prim;
  for (float v : {RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i), RTCRayN_org_z(args->ray, args->N, i),
                  RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i), RTCRayN_dir_z(args->ray, args->N, i)}) {
    uint32_t b;
    std::memcpy(&b, &v, 4);
    z = (z ^ b) * 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
  }
  return float(z >> 40) * 0x1p-24f;
}

// Hits a surface's material says to pass through, for camera, bounce and shadow rays alike:
// the back of a single-sided triangle (glTF doubleSided false), and texels whose alpha masks
// them out (alphaMode MASK) or, with probability 1 − alpha, blends them (alphaMode BLEND).
// Inside an instance, Embree hands the filter the ray in the mesh's object space, where the
// winding normal is computed.
void surface_filter(const RTCFilterFunctionNArguments* args) {
  const FilterData& f = *static_cast<const FilterData*>(args->geometryUserPtr);
  const Mesh& mesh = *f.mesh;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    const uint32_t i0 = mesh.indices[3 * size_t(prim)], i1 = mesh.indices[3 * size_t(prim) + 1], i2 = mesh.indices[3 * size_t(prim) + 2];
    if (!f.material->double_sided) {
      const Vec3 p0 = mesh.positions[i0], p1 = mesh.positions[i1], p2 = mesh.positions[i2];
      const Vec3 d{RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i), RTCRayN_dir_z(args->ray, args->N, i)};
      if (dot(cross(p1 - p0, p2 - p0), d) > 0) {
        args->valid[i] = 0;
        continue;
      }
    }
    if (f.material->alpha_mode == AlphaMode::opaque) continue;
    const float b1 = RTCHitN_u(args->hit, args->N, i), b2 = RTCHitN_v(args->hit, args->N, i);
    const float alpha = surface_alpha(*f.scene, *f.material, mesh, i0, i1, i2, 1.0f - b1 - b2, b1, b2);
    const bool through = f.material->alpha_mode == AlphaMode::mask ? alpha < f.material->alpha_cutoff
                                                                    : hash_uniform(args, i, prim) >= alpha;
    if (through) args->valid[i] = 0;
  }
}

}  // namespace

struct Accel::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<RTCScene> mesh_scenes;
  const Scene* source = nullptr;
  unsigned sphere_geom = RTC_INVALID_GEOMETRY_ID;
  std::vector<int> instance_of_geom;  // top-level geomID → Scene::instances index
  std::vector<std::unique_ptr<FilterData>> filters;
};

Accel::Accel(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.source = &scene;
  m.device = rtcNewDevice(nullptr);
  if (!m.device) throw std::runtime_error(fmt::format("Embree: cannot create a device (error {})", int(rtcGetDeviceError(nullptr))));
  m.scene = rtcNewScene(m.device);
  const float inf = std::numeric_limits<float>::infinity();
  Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
  const auto grow = [&](Vec3 p, float r) {
    lo = {std::min(lo.x, p.x - r), std::min(lo.y, p.y - r), std::min(lo.z, p.z - r)};
    hi = {std::max(hi.x, p.x + r), std::max(hi.y, p.y + r), std::max(hi.z, p.z + r)};
  };

  if (!scene.spheres.empty()) {
    RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                          4 * sizeof(float), scene.spheres.size()));
    for (size_t i = 0; i < scene.spheres.size(); ++i) {
      const Sphere& s = scene.spheres[i];
      v[4 * i] = s.center.x, v[4 * i + 1] = s.center.y, v[4 * i + 2] = s.center.z, v[4 * i + 3] = s.radius;
      grow(s.center, s.radius);
    }
    rtcCommitGeometry(g);
    m.sphere_geom = rtcAttachGeometry(m.scene, g);
    rtcReleaseGeometry(g);
  }
  for (const Mesh& mesh : scene.meshes) {
    RTCScene ms = rtcNewScene(m.device);
    if (mesh.triangle_count() > 0) {
      RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), mesh.positions.size()));
      for (size_t k = 0; k < mesh.positions.size(); ++k)
        v[3 * k] = mesh.positions[k].x, v[3 * k + 1] = mesh.positions[k].y, v[3 * k + 2] = mesh.positions[k].z;
      auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh.triangle_count()));
      std::copy(mesh.indices.begin(), mesh.indices.end(), idx);
      const Material& mat = scene.materials[size_t(mesh.material)];
      if (!mat.double_sided || mat.alpha_mode != AlphaMode::opaque) {
        m.filters.push_back(std::make_unique<FilterData>(FilterData{&mesh, &mat, &scene}));
        rtcSetGeometryUserData(g, m.filters.back().get());
        rtcSetGeometryIntersectFilterFunction(g, surface_filter);
        rtcSetGeometryOccludedFilterFunction(g, surface_filter);
      }
      rtcCommitGeometry(g);
      rtcAttachGeometry(ms, g);
      rtcReleaseGeometry(g);
    }
    rtcCommitScene(ms);
    m.mesh_scenes.push_back(ms);
  }
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& in = scene.instances[i];
    RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, m.mesh_scenes[size_t(in.mesh)]);
    rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, &in.to_world.m[0][0]);
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(m.scene, g);
    rtcReleaseGeometry(g);
    if (m.instance_of_geom.size() <= id) m.instance_of_geom.resize(id + 1, -1);
    m.instance_of_geom[id] = static_cast<int>(i);
    for (const Vec3& p : scene.meshes[size_t(in.mesh)].positions) grow(in.to_world.point(p), 0);
  }
  rtcCommitScene(m.scene);
  if (lo.x <= hi.x) {
    radius_ = std::max(1e-3f, 0.5f * length(hi - lo));
  }
}

Accel::~Accel() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  for (RTCScene s : impl_->mesh_scenes) rtcReleaseScene(s);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

Hit Accel::intersect(const Ray& ray, float tmin) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = ray.origin.x, rh.ray.org_y = ray.origin.y, rh.ray.org_z = ray.origin.z;
  rh.ray.dir_x = ray.dir.x, rh.ray.dir_y = ray.dir.y, rh.ray.dir_z = ray.dir.z;
  rh.ray.tnear = tmin;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xffffffffu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  Hit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.t = rh.ray.tfar;
  const Scene& s = *impl_->source;
  h.prim = int(rh.hit.primID);
  if (rh.hit.instID[0] == RTC_INVALID_GEOMETRY_ID) {
    const Sphere& sp = s.spheres[rh.hit.primID];
    h.p = ray.origin + ray.dir * h.t;
    h.ng = h.ns = normalize(h.p - sp.center);  // exact, rather than Embree's single-precision Ng
    h.p = sp.center + h.ng * sp.radius;
    const Vec3 t = cross(Vec3{0, 1, 0}, h.ng);  // along the parallels
    h.tangent = length_squared(t) > 1e-12f ? normalize(t) : Vec3{1, 0, 0};
    h.material = sp.material;
    if (s.materials[size_t(sp.material)].textured()) {  // the inverse trigonometry only where needed
      h.uv.set[0] = {0.5f + std::atan2(h.ng.x, h.ng.z) * 0.5f * kInvPi, std::acos(std::clamp(h.ng.y, -1.0f, 1.0f)) * kInvPi};
      h.uv.set[1] = h.uv.set[0];
    }
    return h;
  }
  h.instance = impl_->instance_of_geom[rh.hit.instID[0]];
  const Instance& in = s.instances[size_t(h.instance)];
  const Mesh& mesh = s.meshes[size_t(in.mesh)];
  const uint32_t i0 = mesh.indices[3 * size_t(h.prim)], i1 = mesh.indices[3 * size_t(h.prim) + 1], i2 = mesh.indices[3 * size_t(h.prim) + 2];
  const float b1 = rh.hit.u, b2 = rh.hit.v, b0 = 1.0f - b1 - b2;
  const Vec3 p0 = mesh.positions[i0], p1 = mesh.positions[i1], p2 = mesh.positions[i2];
  h.p = in.to_world.point(p0 * b0 + p1 * b1 + p2 * b2);
  const Vec3 ng_obj = cross(p1 - p0, p2 - p0);
  h.ng = normalize(in.to_world.normal(ng_obj));
  h.ns = h.ng;
  if (!mesh.normals.empty()) {
    const Vec3 n = mesh.normals[i0] * b0 + mesh.normals[i1] * b1 + mesh.normals[i2] * b2;
    const Vec3 nw = in.to_world.normal(n);
    if (length_squared(nw) > 1e-20f) h.ns = normalize(nw);
  }
  h.uv = surface_uv(mesh, i0, i1, i2, b0, b1, b2);
  if (!mesh.colors.empty())
    for (size_t c = 0; c < 4; ++c) h.color[c] = mesh.colors[i0][c] * b0 + mesh.colors[i1][c] * b1 + mesh.colors[i2][c] * b2;
  Vec3 t;
  if (!mesh.tangents.empty()) {
    const auto& a = mesh.tangents[i0];
    const auto& b = mesh.tangents[i1];
    const auto& c = mesh.tangents[i2];
    t = in.to_world.vector(Vec3{a[0], a[1], a[2]} * b0 + Vec3{b[0], b[1], b[2]} * b1 + Vec3{c[0], c[1], c[2]} * b2);
    h.tangent_sign = a[3] < 0 ? -1.0f : 1.0f;
  } else {
    t = in.to_world.vector(p1 - p0);  // a fixed direction in the triangle
  }
  t = t - h.ns * dot(t, h.ns);
  h.tangent = length_squared(t) > 1e-20f ? normalize(t) : Frame::from_normal(h.ns).s;
  h.material = mesh.material;
  return h;
}

bool Accel::occluded(Vec3 origin, Vec3 dir, float tmin, float tmax) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r{};
  r.org_x = origin.x, r.org_y = origin.y, r.org_z = origin.z;
  r.dir_x = dir.x, r.dir_y = dir.y, r.dir_z = dir.z;
  r.tnear = tmin;
  r.tfar = tmax;
  r.mask = 0xffffffffu;
  rtcOccluded1(impl_->scene, &ctx, &r);
  return r.tfar < 0;  // Embree sets tfar to −inf on a hit
}

}  // namespace facet
