// Raw-Embree packet reference (the render ceiling): the renderer's rays (same cameras, same
// triangles and drone spheres) traced through the bare API with nothing around them.
// Shared by bench_render.cpp and bench_step.cpp.
#pragma once

#include <embree3/rtcore.h>

#include <algorithm>
#include <string>
#include <vector>

#include "engine/data.hpp"
#include "engine/model.hpp"
#include "engine/render.hpp"

namespace swarmsim::bench {

// Whether the reference holds the drones' spheres. Measured on the forest (5 drones, depth):
// spheres in the static scene run at ~1/4 of the static triangles alone, spheres in a second
// scene traced before it at ~1/5 (Embree's packet path for points is slow), so kNone is the
// ray ceiling and kFlat the fastest bare-API way to trace the drones too.
enum class RawDrones {
  kNone,  // the static obstacles only (also what blocks lines of sight in eq. 1)
  kFlat,  // the spheres in the static scene itself
};

// The static triangles and a sphere at every drone of d; the ground plane z = 0 clips each
// ray's tfar before tracing, as in the engine.
struct RawScene {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;   // static obstacles (and the spheres with kFlat)
  int packet = 16;            // lanes, as the engine's renderer
  bool ground = false;        // the scene has the plane z = 0
  // curves: trunks as native round linear curves instead of the engine's triangles.
  RawScene(const engine::Model& m, const engine::Data& d, RawDrones mode = RawDrones::kFlat,
           bool curves = false) {
    const std::string isa = engine::render_isa(*m.world->render);
    packet = engine::render_packet_width(*m.world->render);
    const std::string cfg = "isa=" + isa + ",frequency_level=" +
                            (isa == "avx512" ? "simd512" : isa == "avx2" ? "simd256" : "simd128") +
                            ",threads=1";
    device = rtcNewDevice(cfg.c_str());
    scene = rtcNewScene(device);
    ground = m.scene.ground;
    engine::Scene tri_scene = m.scene;
    if (curves) tri_scene.cylinders.clear();
    const engine::StaticMesh mesh = engine::tessellate_scene(tri_scene);
    if (curves) {
      const auto& cyl = m.scene.cylinders;
      RTCGeometry c = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
      auto* cv = static_cast<float*>(rtcSetNewGeometryBuffer(c, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                            16, 2 * cyl.size()));
      auto* ci = static_cast<unsigned*>(rtcSetNewGeometryBuffer(c, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT,
                                                               4, cyl.size()));
      for (std::size_t k = 0; k < cyl.size(); ++k) {
        const float r = static_cast<float>(cyl[k].radius);
        const float x = static_cast<float>(cyl[k].x), y = static_cast<float>(cyl[k].y);
        const float seg[8] = {x, y, 0.0f, r, x, y, static_cast<float>(cyl[k].height), r};
        std::copy(seg, seg + 8, cv + 8 * k);
        ci[k] = static_cast<unsigned>(2 * k);
      }
      rtcCommitGeometry(c);
      rtcAttachGeometry(scene, c);
      rtcReleaseGeometry(c);
    }
    if (!mesh.triangles.empty()) {
      RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            12, mesh.vertices.size() / 3));
      std::copy(mesh.vertices.begin(), mesh.vertices.end(), vb);
      auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               12, mesh.triangles.size() / 3));
      std::copy(mesh.triangles.begin(), mesh.triangles.end(), ib);
      rtcCommitGeometry(g);
      rtcAttachGeometry(scene, g);
      rtcReleaseGeometry(g);
    }
    if (mode == RawDrones::kFlat && d.n > 0) {
      RTCGeometry p = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
      auto* pb = static_cast<float*>(rtcSetNewGeometryBuffer(p, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                            16, d.n));
      for (int j = 0; j < d.n; ++j) {
        pb[4 * j] = static_cast<float>(d.pos[j].x());
        pb[4 * j + 1] = static_cast<float>(d.pos[j].y());
        pb[4 * j + 2] = static_cast<float>(d.pos[j].z());
        pb[4 * j + 3] = static_cast<float>(m.cfg.quad.r_body);
      }
      rtcCommitGeometry(p);
      rtcAttachGeometry(scene, p);
      rtcReleaseGeometry(p);
    }
    rtcCommitScene(scene);
  }
  RawScene(const RawScene&) = delete;
  RawScene& operator=(const RawScene&) = delete;
  ~RawScene() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
};

// One camera's rays in 4x4 (or 4x2) pixel tiles; returns the sum of the finite hit distances
// (the depth frame's sum for depth cameras) so the work cannot be optimised away. Ray set-up as
// lean as the engine's: constant fields once per frame, dir = column + v up from
// per-column and per-row tables, branch-free lanes.
template <int N, class RayHit, class Intersect>
double raw_trace(const RawScene& raw, const engine::CameraRays& c, Intersect intersect) {
  constexpr int tw = N == 4 ? 2 : 4, th = N / tw;
  alignas(64) RayHit rh;
  alignas(64) int valid[N];
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (int l = 0; l < N; ++l) {
    rh.ray.org_x[l] = c.org[0], rh.ray.org_y[l] = c.org[1], rh.ray.org_z[l] = c.org[2];
    rh.ray.tnear[l] = c.tnear, rh.ray.time[l] = 0;
    rh.ray.mask[l] = ~0u, rh.ray.id[l] = l, rh.ray.flags[l] = 0;
  }
  const int nx = c.width + tw, ny = c.height + th;
  std::vector<float> col(3 * nx), row(3 * ny);
  for (int px = 0; px < nx; ++px)
    for (int k = 0; k < 3; ++k) col[k * nx + px] = c.col_fwd(px) * c.fwd[k] + c.col_right(px) * c.right[k];
  for (int py = 0; py < ny; ++py)
    for (int k = 0; k < 3; ++k) row[k * ny + py] = c.v(py) * c.up[k];
  const bool ground = raw.ground;
  const float oz = c.org[2], tnear = c.tnear, tfar = c.tfar;
  double sum = 0;
  for (int py0 = 0; py0 < c.height; py0 += th) {
    for (int px0 = 0; px0 < c.width; px0 += tw) {
      for (int y = 0; y < th; ++y) {
        for (int x = 0; x < tw; ++x) {
          const int l = y * tw + x;
          valid[l] = px0 + x < c.width && py0 + y < c.height ? -1 : 0;
          const float dz = col[2 * nx + px0 + x] + row[2 * ny + py0 + y];
          const float tg = -oz / dz;
          rh.ray.dir_x[l] = col[px0 + x] + row[py0 + y];
          rh.ray.dir_y[l] = col[nx + px0 + x] + row[ny + py0 + y];
          rh.ray.dir_z[l] = dz;
          rh.ray.tfar[l] = ground & (tg > tnear) & (tg < tfar) ? tg : tfar;
          rh.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
        }
      }
      intersect(valid, raw.scene, &ctx, &rh);
      for (int l = 0; l < N; ++l) sum += valid[l] && rh.ray.tfar[l] < 1e30f ? rh.ray.tfar[l] : 0.0f;
    }
  }
  return sum;
}

inline double raw_frame(const RawScene& raw, const engine::CameraRays& c) {
  if (raw.packet == 16) return raw_trace<16, RTCRayHit16>(raw, c, rtcIntersect16);
  if (raw.packet == 8) return raw_trace<8, RTCRayHit8>(raw, c, rtcIntersect8);
  return raw_trace<4, RTCRayHit4>(raw, c, rtcIntersect4);
}

}  // namespace swarmsim::bench
