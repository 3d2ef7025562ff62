// bench/trace_bench.cpp — facet's ray tracing layer against raw Embree on the same scene and the
// same rays (issue 19's "rays/s against raw Embree rtcIntersect1").
//
//   trace_bench SCENE [--size N] [--spp N] [--seed N]
//
// Loads SCENE with facet's loader, then builds two acceleration structures over its geometry:
// facet's Accel (render/accel.h: every mesh its own BVH placed by instances, spheres as
// sphere points) and raw Embree 3 scenes in two layouts: a mesh drawn once attached directly to
// the top level in world space, a mesh drawn several times placed by instances of one BVH (what
// an Embree program would first write), and every mesh instanced (facet's layout, which measured
// faster here); the spheres as sphere points; default build quality; no filter functions
// (so scenes whose materials are single-sided or alpha-tested are refused: facet must filter
// those hits and the two would not trace the same rays). The ray stream is a path tracer's
// first two segments: N x N x spp camera rays (the scene's camera, jittered) and, from each first
// hit, a cosine-distributed bounce (Pcg32, fixed seed). Both trace the whole stream on one thread
// (rtcIntersect1; Accel::intersect, which also builds the Hit's surface attributes); prints each
// one's rays/s, facet's against the faster raw layout, that the nearest hits agree, and the
// build times.
#include <embree3/rtcore.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "facet/math/frame.h"
#include "facet/render/accel.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"
#include "facet/scene/load.h"

namespace {

using namespace facet;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct RawEmbree {
  RTCDevice device = rtcNewDevice(nullptr);
  RTCScene top = rtcNewScene(device);
  std::vector<RTCScene> blas;

  // flat: a mesh drawn once goes into the top level in world space (no instance); otherwise every
  // mesh is its own BVH placed by instances, as facet's Accel does.
  RawEmbree(const Scene& s, bool flat) {
    std::vector<int> uses(s.meshes.size(), 0);
    for (const Instance& in : s.instances) ++uses[size_t(in.mesh)];
    const auto triangles = [&](RTCScene target, const Mesh& m) {
      RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, m.positions.data(), 0, sizeof(Vec3), m.positions.size());
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, m.indices.data(), 0, 3 * sizeof(uint32_t), m.triangle_count());
      rtcCommitGeometry(g);
      rtcAttachGeometry(target, g);
      rtcReleaseGeometry(g);
    };
    for (size_t k = 0; k < s.meshes.size(); ++k) {
      if (uses[k] > 1 || !flat) {
        RTCScene b = rtcNewScene(device);
        triangles(b, s.meshes[k]);
        rtcCommitScene(b);
        blas.push_back(b);
      } else {
        blas.push_back(nullptr);
      }
    }
    for (const Instance& in : s.instances) {
      const Mesh& m = s.meshes[size_t(in.mesh)];
      if (blas[size_t(in.mesh)]) {
        RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
        rtcSetGeometryInstancedScene(g, blas[size_t(in.mesh)]);
        rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, &in.to_world.m[0][0]);
        rtcCommitGeometry(g);
        rtcAttachGeometry(top, g);
        rtcReleaseGeometry(g);
      } else {
        // Drawn once: its triangles go to the top level, in world space.
        Mesh world = m;
        for (Vec3& p : world.positions) p = in.to_world.point(p);
        baked.push_back(std::move(world));
        triangles(top, baked.back());
      }
    }
    if (!s.spheres.empty()) {
      RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), s.spheres.size()));
      for (size_t i = 0; i < s.spheres.size(); ++i)
        v[4 * i] = s.spheres[i].center.x, v[4 * i + 1] = s.spheres[i].center.y, v[4 * i + 2] = s.spheres[i].center.z, v[4 * i + 3] = s.spheres[i].radius;
      rtcCommitGeometry(g);
      rtcAttachGeometry(top, g);
      rtcReleaseGeometry(g);
    }
    rtcCommitScene(top);
  }
  ~RawEmbree() {
    rtcReleaseScene(top);
    for (RTCScene b : blas)
      if (b) rtcReleaseScene(b);
    rtcReleaseDevice(device);
  }
  float intersect(const Ray& r, float tmin) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh{};
    rh.ray.org_x = r.origin.x, rh.ray.org_y = r.origin.y, rh.ray.org_z = r.origin.z;
    rh.ray.dir_x = r.dir.x, rh.ray.dir_y = r.dir.y, rh.ray.dir_z = r.dir.z;
    rh.ray.tnear = tmin;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xffffffffu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(top, &ctx, &rh);
    return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? -1.0f : rh.ray.tfar;
  }
  std::vector<Mesh> baked;  // moved meshes keep their buffers: the shared pointers stay valid
};

int fail(const std::string& m) {
  std::fprintf(stderr, "trace_bench: %s\n", m.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return fail("usage: trace_bench SCENE [--size N] [--spp N] [--seed N]");
  int size = 256, spp = 4;
  uint64_t seed = 1;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const long v = std::strtol(argv[i + 1], nullptr, 10);
    if (v <= 0 || v > 1 << 16) return fail(k + ": expected a positive integer, got " + argv[i + 1]);
    if (k == "--size") size = int(v);
    else if (k == "--spp") spp = int(v);
    else if (k == "--seed") seed = uint64_t(v);
    else return fail("unknown option " + k);
  }
  try {
    auto t0 = Clock::now();
    LoadedScene ls = load_scene(argv[1]);
    const double load_s = since(t0);
    Scene& scene = ls.scene;
    for (const Material& m : scene.materials)
      if (!m.double_sided || m.alpha_mode != AlphaMode::opaque)
        return fail(std::string(argv[1]) + ": material '" + m.spec.name + "' is single-sided or alpha-tested: facet filters its hits, raw Embree would not");
    t0 = Clock::now();
    const Accel accel(scene);
    const double facet_build_s = since(t0);
    t0 = Clock::now();
    auto raw = std::make_unique<RawEmbree>(scene, true);
    const double raw_build_s = since(t0);
    auto raw_instanced = std::make_unique<RawEmbree>(scene, false);

    // The ray stream: camera rays, then a cosine bounce from each first hit (found by facet).
    Pcg32 rng(seed);
    const Camera::Basis basis = scene.camera.basis(1.0f);
    std::vector<Ray> rays;
    std::vector<float> tmins;
    rays.reserve(size_t(size) * size * spp * 2);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        for (int s = 0; s < spp; ++s) {
          const float fx = (float(x) + rng.next_float()) / float(size), fy = (float(y) + rng.next_float()) / float(size);
          const Ray r = Camera::generate(basis, fx, fy);
          rays.push_back(r);
          tmins.push_back(0.0f);
          const Hit h = accel.intersect(r, 0.0f);
          if (!h.valid()) continue;
          const Vec3 n = dot(h.ng, r.dir) < 0 ? h.ng : -h.ng;
          const Vec3 d = Frame::from_normal(n).to_world(square_to_cosine_hemisphere({rng.next_float(), rng.next_float()}));
          rays.push_back({h.p, d});
          tmins.push_back(1e-4f * std::max(1.0f, length(h.p)));
        }

    // Agreement: the nearest distance, ray by ray.
    size_t differ = 0, hits = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      const float a = accel.intersect(rays[i], tmins[i]).t, b = raw->intersect(rays[i], tmins[i]), c = raw_instanced->intersect(rays[i], tmins[i]);
      hits += b >= 0;
      const auto same = [](float x, float y) { return (x >= 0) == (y >= 0) && std::abs(x - y) <= 1e-3f * std::max(1.0f, std::abs(y)); };
      if (!same(a, b) || !same(c, b)) ++differ;
    }

    double best_flat = 1e30, best_inst = 1e30, best_facet = 1e30;
    volatile float sink = 0;
    for (int rep = 0; rep < 3; ++rep) {
      t0 = Clock::now();
      float acc = 0;
      for (size_t i = 0; i < rays.size(); ++i) acc += raw->intersect(rays[i], tmins[i]);
      best_flat = std::min(best_flat, since(t0));
      t0 = Clock::now();
      for (size_t i = 0; i < rays.size(); ++i) acc += raw_instanced->intersect(rays[i], tmins[i]);
      best_inst = std::min(best_inst, since(t0));
      t0 = Clock::now();
      for (size_t i = 0; i < rays.size(); ++i) acc += accel.intersect(rays[i], tmins[i]).t;
      best_facet = std::min(best_facet, since(t0));
      sink = sink + acc;
    }
    size_t drawn = 0;
    for (const Instance& in : scene.instances) drawn += scene.meshes[size_t(in.mesh)].triangle_count();
    std::printf("scene %s: %zu triangles drawn, %zu spheres; loaded in %.2f s\n", argv[1], drawn, scene.spheres.size(), load_s);
    std::printf("build: facet Accel %.2f s, raw Embree %.2f s\n", facet_build_s, raw_build_s);
    std::printf("rays: %zu (%d x %d x %d camera rays and their first bounces), %zu hit; %zu nearest hits differ\n", rays.size(), size, size, spp,
                hits, differ);
    const double best_raw = std::min(best_flat, best_inst);
    std::printf("one thread: raw rtcIntersect1 %.3g rays/s (unique meshes in the top level %.3g, every mesh instanced %.3g), "
                "facet Accel::intersect %.3g rays/s: %.0f %% of the faster raw\n",
                double(rays.size()) / best_raw, double(rays.size()) / best_flat, double(rays.size()) / best_inst,
                double(rays.size()) / best_facet, 100.0 * best_raw / best_facet);
    std::printf("TRACE_BENCH raw_rays_per_s %.6g facet_rays_per_s %.6g differ %zu\n", double(rays.size()) / best_raw, double(rays.size()) / best_facet,
                differ);
    return differ * 1000 > rays.size() ? 1 : 0;
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}
