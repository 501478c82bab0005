#include "engine/render.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "engine/failure.hpp"
#include "engine/rng.hpp"

namespace swarmsim::engine {

struct RenderWorld {
  RTCDevice device = nullptr;
  RTCScene statics = nullptr;           // cylinders and boxes: one triangle mesh
  Isa isa = Isa::kAuto;                 // what the device was pinned to
  int packet = 16;                      // lanes per rtcIntersectN
  std::vector<std::uint8_t> tri_gray;   // (triangles) shaded gray of each static triangle
  bool ground = false;                  // the plane z = 0, intersected per ray outside the BVH
  std::uint8_t ground_gray = 0;
  std::uint8_t sky_gray = 0;
  std::uint8_t drone_gray = 0;
  float drone_radius = 0;               // m, every drone's sphere
  RenderWorld() = default;
  RenderWorld(const RenderWorld&) = delete;
  RenderWorld& operator=(const RenderWorld&) = delete;
  ~RenderWorld() {
    if (statics) rtcReleaseScene(statics);
    if (device) rtcReleaseDevice(device);
  }
};

// The drones are spheres intersected per ray beside the static BVH (a handful per camera after
// culling), so an episode needs no Embree scene of its own and nothing is rebuilt per tick.
struct RenderState {
  std::vector<float> centres;      // (n * 3) m, drone positions at the last move_drones()
  std::vector<std::uint64_t> rays;  // (n) rays cast by each agent's cameras since make_render_state
};

void RenderStateDeleter::operator()(RenderState* r) const { delete r; }

namespace {

constexpr unsigned kInvalid = RTC_INVALID_GEOMETRY_ID;

std::uint8_t quantise(double v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
}

void check(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("embree: ") + what + " failed (error " +
                             std::to_string(static_cast<int>(e)) + ")");
}

bool cpu_has(Isa isa) {
  __builtin_cpu_init();
  if (isa == Isa::kAvx512)
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512vl");
  if (isa == Isa::kAvx2) return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return __builtin_cpu_supports("sse4.2");
}

Isa choose_isa(Isa requested) {
  if (requested != Isa::kAuto) {
    if (!cpu_has(requested))
      throw ConfigError(std::string("sensors.isa: this CPU does not support '") + name_of(requested) + "'");
    return requested;
  }
  for (Isa isa : {Isa::kAvx512, Isa::kAvx2, Isa::kSse42})
    if (cpu_has(isa)) return isa;
  throw ConfigError("sensors.isa: the CPU has none of avx512, avx2, sse4.2");
}

// Native packet width and the SIMD frequency level that goes with each ISA (pins the BVH width).
int packet_width(Isa isa) { return isa == Isa::kAvx512 ? 16 : isa == Isa::kAvx2 ? 8 : 4; }
const char* frequency_level(Isa isa) {
  return isa == Isa::kAvx512 ? "simd512" : isa == Isa::kAvx2 ? "simd256" : "simd128";
}

struct MeshBuilder {
  StaticMesh mesh;
  unsigned vertex(const Vec3& p) {
    for (int k = 0; k < 3; ++k) mesh.vertices.push_back(static_cast<float>(p[k]));
    return static_cast<unsigned>(mesh.vertices.size() / 3 - 1);
  }
  // Wound so that the geometric normal points to `outward`.
  void triangle(unsigned a, unsigned b, unsigned c, const Vec3& outward, int material) {
    const Vec3 n = (at(b) - at(a)).cross(at(c) - at(a));
    if (n.dot(outward) < 0) std::swap(b, c);
    mesh.triangles.insert(mesh.triangles.end(), {a, b, c});
    mesh.material.push_back(material);
  }
  void quad(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, const Vec3& outward,
            int material) {
    const unsigned a = vertex(p0), b = vertex(p1), c = vertex(p2), e = vertex(p3);
    triangle(a, b, c, outward, material);
    triangle(a, c, e, outward, material);
  }
  Vec3 at(unsigned v) const {
    return {mesh.vertices[3 * v], mesh.vertices[3 * v + 1], mesh.vertices[3 * v + 2]};
  }
};

// Segments so that the polygon stays within kCylinderTolerance of the circle: vertices sit
// outside and edge midpoints inside by the same amount.
int cylinder_segments(double radius) {
  const double c = 1.0 - 2.0 * kCylinderTolerance / radius;
  if (c <= -1.0) return 8;
  return std::max(8, static_cast<int>(std::ceil(M_PI / std::acos(c))));
}

void add_cylinder(MeshBuilder& b, const Cylinder& cyl) {
  const int n = cylinder_segments(cyl.radius);
  const double ch = std::cos(M_PI / n);
  const double rv = 2.0 * cyl.radius / (1.0 + ch);
  const Vec3 axis(cyl.x, cyl.y, 0.0);
  const unsigned top = b.vertex(axis + Vec3(0, 0, cyl.height));
  std::vector<unsigned> bottom_ring(n), top_ring(n);
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / n;
    const Vec3 r(rv * std::cos(a), rv * std::sin(a), 0.0);
    bottom_ring[k] = b.vertex(axis + r);
    top_ring[k] = b.vertex(axis + r + Vec3(0, 0, cyl.height));
  }
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    const double a = 2.0 * M_PI * (k + 0.5) / n;
    const Vec3 out(std::cos(a), std::sin(a), 0.0);
    b.triangle(bottom_ring[k], bottom_ring[k1], top_ring[k1], out, cyl.material);
    b.triangle(bottom_ring[k], top_ring[k1], top_ring[k], out, cyl.material);
    b.triangle(top, top_ring[k], top_ring[k1], Vec3::UnitZ(), cyl.material);
  }
}

void add_box(MeshBuilder& b, const Box& box) {
  const Vec3 lo = to_vec(box.min), hi = to_vec(box.max);
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      Vec3 corner[4];
      for (int k = 0; k < 4; ++k) {
        corner[k][axis] = side ? hi[axis] : lo[axis];
        corner[k][u] = (k == 1 || k == 2) ? hi[u] : lo[u];
        corner[k][v] = (k >= 2) ? hi[v] : lo[v];
      }
      Vec3 out = Vec3::Zero();
      out[axis] = side ? 1.0 : -1.0;
      b.quad(corner[0], corner[1], corner[2], corner[3], out, box.material);
    }
  }
}

template <int N>
struct Packet;
template <>
struct Packet<16> {
  using RayHit = RTCRayHit16;
  static constexpr int tw = 4, th = 4;  // tile
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect16(valid, s, c, r);
  }
};
template <>
struct Packet<8> {
  using RayHit = RTCRayHit8;
  static constexpr int tw = 4, th = 2;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect8(valid, s, c, r);
  }
};
template <>
struct Packet<4> {
  using RayHit = RTCRayHit4;
  static constexpr int tw = 2, th = 2;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect4(valid, s, c, r);
  }
};

// What a lane's ray hit, when not a drone (drones are their index j >= 0).
enum LaneHit : int { kSky = -1, kGround = -2, kStatic = -3 };

// A drone sphere seen by one camera and a pixel rectangle that holds its image (a drone across
// a panorama's seam has one on either side). No ray outside these rectangles can hit the drone.
struct DroneInView {
  float oc[3];         // m, camera centre minus sphere centre
  int x0, x1, y0, y1;  // px, inclusive
  int j;               // drone index
};

// Drones other than `self` that can cover a pixel of `cam` at a depth within (tnear, tfar).
// The part of the sphere's bounding box at depths beyond tnear > 0 lies in front of the camera,
// so it projects into the hull of its corners; without tnear the whole frame is searched.
void drones_in_view(const RenderWorld& w, const RenderState& r, const CameraRays& cam, int self,
                    std::vector<DroneInView>& out) {
  out.clear();
  const double rad = w.drone_radius;
  const int n = static_cast<int>(r.centres.size() / 3);
  for (int j = 0; j < n; ++j) {
    if (j == self) continue;
    const float* c = &r.centres[3 * j];
    double rel[3], x = 0, y = 0, z = 0;
    for (int k = 0; k < 3; ++k) rel[k] = double(c[k]) - cam.org[k];
    for (int k = 0; k < 3; ++k) x += rel[k] * cam.right[k], y += rel[k] * cam.up[k], z += rel[k] * cam.fwd[k];
    // t of the sphere's points: depth z, (cylindrical) the distance rho in the fwd-right plane,
    // or (equirectangular) the distance.
    const double rho = std::hypot(x, z), dist = std::hypot(rho, y);
    const double t = cam.equirectangular ? dist : cam.cylindrical ? rho : z;
    if (t + rad <= cam.tnear || t - rad >= cam.tfar) continue;
    DroneInView v{{static_cast<float>(-rel[0]), static_cast<float>(-rel[1]), static_cast<float>(-rel[2])},
                  0, cam.width - 1, 0, cam.height - 1, j};
    if (cam.tnear <= 0) {
      out.push_back(v);
      continue;
    }
    const double tn = std::max(t - rad, double(cam.tnear)), tf = t + rad;
    double v0, v1;
    if (cam.equirectangular) {  // elevation interval of the sphere's disc
      const double el = std::atan2(y, rho), half = std::asin(std::min(1.0, rad / dist));
      v0 = el - half, v1 = el + half;
    } else {
      v0 = std::min((y - rad) / tn, (y - rad) / tf), v1 = std::max((y + rad) / tn, (y + rad) / tf);
    }
    // u intervals: one, or two where a cylindrical view's azimuth interval crosses +-pi behind
    // the camera (the seam of a panorama), so a drone there costs its own columns only.
    double span[2][2];
    int spans = 1;
    if (cam.cylindrical) {  // azimuth interval of the sphere's disc in the fwd-right plane
      const double az = std::atan2(x, z), half = std::asin(std::min(1.0, rad / rho));
      const double u0 = az - half, u1 = az + half;
      if (rad >= rho) {  // the camera is above or below the disc: every azimuth
        span[0][0] = -cam.half_width, span[0][1] = cam.half_width;
      } else if (u0 < -M_PI || u1 > M_PI) {
        const double shift = u0 < -M_PI ? 2 * M_PI : 0.0;
        span[0][0] = u0 + shift, span[0][1] = M_PI;
        span[1][0] = -M_PI, span[1][1] = u1 + shift - 2 * M_PI;
        spans = 2;
      } else {
        span[0][0] = u0, span[0][1] = u1;
      }
    } else {
      span[0][0] = std::min((x - rad) / tn, (x - rad) / tf), span[0][1] = std::max((x + rad) / tn, (x + rad) / tf);
    }
    // Pixel centres: u(px) = (px + 0.5) du - half_width, v(py) = half_height - (py + 0.5) dv;
    // a pixel left out lies at least half a pixel outside the interval.
    auto px = [](double p, int size) { return static_cast<int>(std::clamp(p - 0.5, -1.0, double(size))); };
    v.y0 = std::max(v.y0, px(std::floor((cam.half_height - v1) / cam.dv), cam.height));
    v.y1 = std::min(v.y1, px(std::ceil((cam.half_height - v0) / cam.dv), cam.height));
    if (v.y0 > v.y1) continue;
    for (int k = 0; k < spans; ++k) {
      DroneInView part = v;
      part.x0 = std::max(v.x0, px(std::floor((span[k][0] + cam.half_width) / cam.du), cam.width));
      part.x1 = std::min(v.x1, px(std::ceil((span[k][1] + cam.half_width) / cam.du), cam.width));
      if (part.x0 <= part.x1) out.push_back(part);
    }
  }
}

// Clips the lanes' rays at the first crossing of the sphere centred `oc` (m) behind the
// origin beyond tnear: tfar and hit[l] = j where it is nearer. Float and branch-free so it
// vectorises; the half chord comes from the closest-approach distance, which keeps its
// precision for far spheres (b^2 - ac would cancel).
template <int N>
void clip_sphere(const float* dx, const float* dy, const float* dz, const float oc[3], float r2,
                 float tnear, int j, float* tfar, int* hit) {
  for (int l = 0; l < N; ++l) {
    const float inv_a = 1.0f / (dx[l] * dx[l] + dy[l] * dy[l] + dz[l] * dz[l]);
    const float tc = -(oc[0] * dx[l] + oc[1] * dy[l] + oc[2] * dz[l]) * inv_a;  // closest approach
    const float lx = oc[0] + tc * dx[l], ly = oc[1] + tc * dy[l], lz = oc[2] + tc * dz[l];
    const float h = r2 - (lx * lx + ly * ly + lz * lz);
    const float half = std::sqrt(std::max(h, 0.0f) * inv_a);
    const float t = tc - half > tnear ? tc - half : tc + half;
    const bool take = (h >= 0.0f) & (t > tnear) & (t < tfar[l]);
    tfar[l] = take ? t : tfar[l];
    hit[l] = take ? j : hit[l];
  }
}

// Traces every pixel of agent `self`'s camera `cam` in coherent tiles; on_tile(rayhit, hit,
// px0, py0) sees each packet, lane l covering pixel (px0 + l % tw, py0 + l / tw) when that lies
// inside the image, hit[l] a LaneHit or a drone index, rayhit.ray.tfar the depth along the axis,
// rayhit.hit.primID 0 unless a triangle was hit. `drones_only`: only the tiles that meet a
// drone's rectangle, which are the only ones a drone can show in; each is the same packet as in
// the whole frame, so its pixels are the same bits. Returns the number of pixels traced.
template <int N, class OnTile>
long trace_tiles(const RenderWorld& w, const RenderState& r, const CameraRays& cam, int self,
                 bool drones_only, OnTile&& on_tile) {
  using P = Packet<N>;
  alignas(64) typename P::RayHit rh;
  alignas(64) int valid[N];
  alignas(64) int hit[N];
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  std::vector<DroneInView> seen;
  drones_in_view(w, r, cam, self, seen);
  std::vector<const DroneInView*> band;  // drones overlapping the current row of tiles
  const float r2 = w.drone_radius * w.drone_radius;
  // Embree writes only tfar and the hit: the other fields are set once per frame.
  for (int l = 0; l < N; ++l) {
    rh.ray.org_x[l] = cam.org[0];
    rh.ray.org_y[l] = cam.org[1];
    rh.ray.org_z[l] = cam.org[2];
    rh.ray.tnear[l] = cam.tnear;
    rh.ray.time[l] = 0.0f;
    rh.ray.mask[l] = 0xffffffffu;
    rh.ray.id[l] = static_cast<unsigned>(l);
    rh.ray.flags[l] = 0;
  }
  // dir = row_scale column + row_up up, tabulated per column and per row (padded to whole
  // tiles; lanes outside the image are traced invalid). The scale is 1 but for equirectangular.
  const int nx = cam.width + P::tw, ny = cam.height + P::th;
  std::vector<float> col(3 * static_cast<std::size_t>(nx)), row(3 * static_cast<std::size_t>(ny));
  std::vector<float> scale(static_cast<std::size_t>(ny));
  for (int px = 0; px < nx; ++px)
    for (int k = 0; k < 3; ++k) col[k * nx + px] = cam.col_fwd(px) * cam.fwd[k] + cam.col_right(px) * cam.right[k];
  for (int py = 0; py < ny; ++py) {
    scale[py] = cam.row_scale(py);
    for (int k = 0; k < 3; ++k) row[k * ny + py] = cam.row_up(py) * cam.up[k];
  }
  // The ground is the plane z = 0: clipping tfar there spares the BVH every node behind it.
  const bool ground = w.ground;
  const float oz = cam.org[2], tnear = cam.tnear, tfar = cam.tfar;
  alignas(64) int all_valid[N];
  std::fill(all_valid, all_valid + N, -1);
  long traced = 0;
  for (int py0 = 0; py0 < cam.height; py0 += P::th) {
    band.clear();
    for (const auto& v : seen)
      if (v.y1 >= py0 && v.y0 < py0 + P::th) band.push_back(&v);
    if (drones_only && band.empty()) continue;
    const float *rx = &row[py0], *ry = &row[ny + py0], *rz = &row[2 * ny + py0], *rs = &scale[py0];
    for (int px0 = 0; px0 < cam.width; px0 += P::tw) {
      if (drones_only && std::none_of(band.begin(), band.end(), [&](const DroneInView* v) {
            return v->x1 >= px0 && v->x0 < px0 + P::tw;
          }))
        continue;
      const float *cx = &col[px0], *cy = &col[nx + px0], *cz = &col[2 * nx + px0];
      const bool whole = px0 + P::tw <= cam.width && py0 + P::th <= cam.height;
      traced += whole ? N : (std::min(P::tw, cam.width - px0) * std::min(P::th, cam.height - py0));
      if (!whole)
        for (int l = 0; l < N; ++l)
          valid[l] = px0 + l % P::tw < cam.width && py0 + l / P::tw < cam.height ? -1 : 0;
      // Branch-free rows of tw lanes, so the compiler vectorises them.
      for (int y = 0; y < P::th; ++y) {
        for (int x = 0; x < P::tw; ++x) {
          const int l = y * P::tw + x;
          const float dz = rs[y] * cz[x] + rz[y];
          const float tg = -oz / dz;  // NaN or inf when parallel: never taken
          const bool on_ground = ground & (tg > tnear) & (tg < tfar);
          rh.ray.dir_x[l] = rs[y] * cx[x] + rx[y];
          rh.ray.dir_y[l] = rs[y] * cy[x] + ry[y];
          rh.ray.dir_z[l] = dz;
          rh.ray.tfar[l] = on_ground ? tg : tfar;
          rh.hit.geomID[l] = kInvalid;
          rh.hit.primID[l] = 0;  // so per-triangle tables can be read without a branch
          hit[l] = on_ground ? kGround : kSky;
        }
      }
      for (const DroneInView* v : band)
        if (v->x1 >= px0 && v->x0 < px0 + P::tw)
          clip_sphere<N>(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z, v->oc, r2, tnear, v->j, rh.ray.tfar, hit);
      P::intersect(whole ? all_valid : valid, w.statics, &ctx, &rh);
      for (int l = 0; l < N; ++l) hit[l] = rh.hit.geomID[l] != kInvalid ? kStatic : hit[l];
      on_tile(rh, hit, px0, py0);
    }
  }
  return traced;
}

// Calls f(lane, pixel index) for the lanes of the tile at (px0, py0) that lie inside the image.
template <int N, class F>
void for_pixels(const CameraRays& cam, int px0, int py0, F&& f) {
  using P = Packet<N>;
  const int width = cam.width;  // a local: byte stores through f could alias cam
  if (px0 + P::tw <= width && py0 + P::th <= cam.height) {  // fixed bounds: unrolled
    for (int y = 0; y < P::th; ++y)
      for (int x = 0; x < P::tw; ++x) f(y * P::tw + x, (py0 + y) * width + px0 + x);
    return;
  }
  const int xe = std::min(P::tw, width - px0), ye = std::min(P::th, cam.height - py0);
  for (int y = 0; y < ye; ++y)
    for (int x = 0; x < xe; ++x) f(y * P::tw + x, (py0 + y) * width + px0 + x);
}

// Runs f.template operator()<N>() with the world's packet width.
template <class F>
void with_packet(const RenderWorld& w, F&& f) {
  if (w.packet == 16) f.template operator()<16>();
  else if (w.packet == 8) f.template operator()<8>();
  else f.template operator()<4>();
}

CameraRays make_camera(const Model& m, const Data& d, int i, const CameraConfig& c, float tfar) {
  const auto& s = m.cfg.sensors;
  const Mat3 r = d.att[i].toRotationMatrix();
  const double pitch = s.mount_pitch_deg * M_PI / 180.0;
  const Vec3 mount = to_vec(s.mount);
  const Vec3 org = d.pos[i] + r * mount;
  const Vec3 fwd = r * Vec3(std::cos(pitch), 0.0, -std::sin(pitch));
  const Vec3 up = r * Vec3(std::sin(pitch), 0.0, std::cos(pitch));
  const Vec3 right = r * Vec3(0.0, -1.0, 0.0);
  CameraRays cam;
  for (int k = 0; k < 3; ++k) {
    cam.org[k] = static_cast<float>(org[k]);
    cam.fwd[k] = static_cast<float>(fwd[k]);
    cam.right[k] = static_cast<float>(right[k]);
    cam.up[k] = static_cast<float>(up[k]);
  }
  cam.width = c.width;
  cam.height = c.height;
  cam.equirectangular = c.projection == Projection::kEquirectangular;
  cam.cylindrical = c.projection != Projection::kPinhole;
  cam.half_width = static_cast<float>(c.half_width());
  cam.half_height = cam.half_width * static_cast<float>(c.height) / static_cast<float>(c.width);
  cam.du = 2.0f * cam.half_width / static_cast<float>(c.width);
  cam.dv = 2.0f * cam.half_height / static_cast<float>(c.height);
  // Any ray leaves the own body sphere within r_body + |mount| of the camera.
  cam.tnear = static_cast<float>(m.cfg.quad.r_body + mount.norm());
  cam.tfar = tfar;
  return cam;
}

const RenderWorld& world(const World& w) {
  if (!w.render) throw std::logic_error("render: the model was compiled without frames");
  return *w.render;
}

}  // namespace

StaticMesh tessellate_scene(const Scene& scene) {
  MeshBuilder b;
  for (const auto& c : scene.cylinders) add_cylinder(b, c);
  for (const auto& box : scene.boxes) add_box(b, box);
  return std::move(b.mesh);
}

std::shared_ptr<const RenderWorld> build_render_world(const EngineConfig& cfg, const Scene& scene) {
  const auto& s = cfg.sensors;
  const auto& albedo = scene.albedo;
  if (static_cast<int>(albedo.size()) <= kDroneMaterial)
    throw ConfigError("scene '" + scene.name + "': albedo needs an entry for every material up to " +
                      std::to_string(kDroneMaterial) + " (drone)");
  const Vec3 light = to_vec(s.light);
  if (light.norm() < 1e-9) throw ConfigError("sensors.light: direction must not be zero");
  const Vec3 l = light.normalized();

  auto w = std::make_shared<RenderWorld>();
  w->isa = choose_isa(s.isa);
  w->packet = packet_width(w->isa);
  // One build thread: builds are small and their result must not depend on scheduling.
  const std::string config =
      std::string("isa=") + name_of(w->isa) + ",frequency_level=" + frequency_level(w->isa) + ",threads=1";
  w->device = rtcNewDevice(config.c_str());
  if (!w->device) throw std::runtime_error("embree: rtcNewDevice(\"" + config + "\") failed");
  w->sky_gray = quantise(s.sky);
  w->drone_gray = quantise(albedo[kDroneMaterial]);
  w->drone_radius = static_cast<float>(cfg.quad.r_body);
  if (w->sky_gray == w->drone_gray)
    throw ConfigError("sensors.sky: equals the drone albedo; the detector could not tell them apart");

  auto shaded = [&](int mat, const Vec3& n) {
    if (mat < 0 || mat >= static_cast<int>(albedo.size()))
      throw ConfigError("scene '" + scene.name + "': material " + std::to_string(mat) +
                        " has no albedo entry");
    const std::uint8_t g = quantise(albedo[mat] * (s.ambient + (1.0 - s.ambient) * std::max(0.0, n.dot(l))));
    if (g == w->drone_gray)
      throw ConfigError("scene '" + scene.name + "': material " + std::to_string(mat) +
                        " shades to the drone's gray value; choose a distinct drone albedo");
    return g;
  };
  w->ground = scene.ground;
  if (w->ground) w->ground_gray = shaded(kGroundMaterial, Vec3::UnitZ());

  const StaticMesh mesh = tessellate_scene(scene);
  const std::size_t nt = mesh.material.size();
  w->tri_gray.resize(std::max<std::size_t>(nt, 1));  // read at primID 0 even without triangles
  for (std::size_t t = 0; t < nt; ++t) {
    auto vtx = [&](int k) {
      const unsigned v = mesh.triangles[3 * t + k];
      return Vec3(mesh.vertices[3 * v], mesh.vertices[3 * v + 1], mesh.vertices[3 * v + 2]);
    };
    w->tri_gray[t] = shaded(mesh.material[t], (vtx(1) - vtx(0)).cross(vtx(2) - vtx(0)).normalized());
  }

  w->statics = rtcNewScene(w->device);
  if (nt > 0) {  // a scene of ground only has no triangles
    RTCGeometry g = rtcNewGeometry(w->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size() / 3));
    std::copy(mesh.vertices.begin(), mesh.vertices.end(), vb);
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
    std::copy(mesh.triangles.begin(), mesh.triangles.end(), ib);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(w->statics, g, 0);
    rtcReleaseGeometry(g);
  }
  rtcSetSceneBuildQuality(w->statics, RTC_BUILD_QUALITY_MEDIUM);
  rtcCommitScene(w->statics);
  check(w->device, "static scene build");
  return w;
}

std::string render_isa(const RenderWorld& world) { return name_of(world.isa); }
std::uint8_t render_drone_gray(const RenderWorld& world) { return world.drone_gray; }
int render_packet_width(const RenderWorld& world) { return world.packet; }

std::unique_ptr<RenderState, RenderStateDeleter> make_render_state(const Model& m, int n_agents) {
  world(*m.world);
  std::unique_ptr<RenderState, RenderStateDeleter> r(new RenderState);
  r->centres.assign(3 * static_cast<std::size_t>(n_agents), 0.0f);
  r->rays.assign(static_cast<std::size_t>(n_agents), 0);
  for (int j = 0; j < n_agents; ++j) r->centres[3 * j + 2] = -1e6f;  // parked far below ground until moved
  return r;
}

std::uint64_t rays_cast(const Data& d) {
  return d.render ? std::accumulate(d.render->rays.begin(), d.render->rays.end(), std::uint64_t{0}) : 0;
}

void move_drones(const Model& m, Data& d) {
  std::vector<float>& c = d.render->centres;
  for (std::size_t j = 0; j < c.size() / 3; ++j)
    for (int k = 0; k < 3; ++k) c[3 * j + k] = static_cast<float>(d.pos[j][k]);
  for (int j = 0; j < d.n; ++j)
    if (gone(d, j)) c[3 * j + 2] = -1e6f;  // parked far below the ground like an unmoved drone
}

Vec3 image_direction(const CameraConfig& c, double x, double y) {
  const bool cylindrical = c.projection != Projection::kPinhole,
             equirectangular = c.projection == Projection::kEquirectangular;
  const double u = (2.0 * x - 1.0) * c.half_width(), v = (1.0 - 2.0 * y) * c.half_height();
  const double col_f = cylindrical ? std::cos(u) : 1.0, col_r = cylindrical ? std::sin(u) : u;
  const double scale = equirectangular ? std::cos(v) : 1.0, up = equirectangular ? std::sin(v) : v;
  const double f = scale * col_f, r = scale * col_r, norm = std::sqrt(f * f + r * r + up * up);
  return Vec3(f / norm, r / norm, up / norm);
}

CameraRays gray_camera(const Model& m, const Data& d, int i) {
  return make_camera(m, d, i, m.cfg.sensors.gray, std::numeric_limits<float>::infinity());
}

CameraRays depth_camera(const Model& m, const Data& d, int i) {
  return make_camera(m, d, i, m.cfg.sensors.depth, static_cast<float>(m.cfg.sensors.max_range));
}

void render_agent(const Model& m, Data& d, int i) {
  render_gray(m, d, i);
  render_depth(m, d, i);
}

namespace {

// The gray frame of camera gc on the drones of r into `gray`; returns the rays cast.
std::uint64_t trace_gray(const Model& m, const RenderWorld& w, const RenderState& r, const CameraRays& gc, int i,
                         std::uint8_t* gray) {
  const std::uint8_t* tri_gray = w.tri_gray.data();
  const std::uint8_t drone = w.drone_gray, ground = w.ground_gray, sky = w.sky_gray;
  // Pixels left untraced read as sky: not a drone, which is all the detector asks of them.
  if (m.gray_drones_only) std::fill_n(gray, static_cast<std::size_t>(gc.width) * gc.height, sky);
  std::uint64_t rays = 0;
  with_packet(w, [&]<int N>() {
    using P = Packet<N>;
    rays = trace_tiles<N>(w, r, gc, i, m.gray_drones_only,
                          [&](const typename P::RayHit& rh, const int* hit, int px0, int py0) {
      alignas(64) std::uint8_t g[N];  // shaded first: byte stores into the frame alias everything
      for (int l = 0; l < N; ++l) {
        const std::uint8_t tri = tri_gray[rh.hit.primID[l]];
        g[l] = hit[l] >= 0 ? drone : hit[l] == kStatic ? tri : hit[l] == kGround ? ground : sky;
      }
      for_pixels<N>(gc, px0, py0, [&](int l, int p) { gray[p] = g[l]; });
    });
  });
  return rays;
}

// sensors.exposure: the mean of blur_samples frames at sub-frame instants spread over the
// exposure, which ends at the tick; every drone (the camera's own too) is moved back along its
// velocity to each instant, and the camera turned back by its body rates (a yaw glance smears
// the whole frame). Other drones are spheres: their attitudes do not show.
void trace_blurred_gray(const Model& m, Data& d, int i, std::uint8_t* gray) {
  const auto& s = m.cfg.sensors;
  const CameraRays now = gray_camera(m, d, i);
  const std::size_t px = static_cast<std::size_t>(now.width) * now.height;
  thread_local std::vector<std::uint32_t> sum;
  thread_local std::vector<std::uint8_t> sample;
  sum.assign(px, 0);
  sample.resize(px);
  RenderState at{d.render->centres, {}};
  const Vec3 spin = d.att[i] * d.rate[i];  // rad/s, world frame
  const Vec3 mount = d.att[i] * to_vec(s.mount);
  for (int k = 0; k < s.blur_samples; ++k) {
    const double before = s.exposure * (k + 0.5) / s.blur_samples;  // s before the tick
    for (int j = 0; j < d.n; ++j)
      for (int a = 0; a < 3; ++a)
        if (d.render->centres[3 * j + 2] > -1e5f)  // parked drones stay parked
          at.centres[3 * j + a] = static_cast<float>(d.pos[j][a] - before * d.vel[j][a]);
    const Mat3 back = spin.norm() > 0 ? Mat3(Eigen::AngleAxisd(-before * spin.norm(), spin.normalized()))
                                      : Mat3::Identity();
    const auto turned = [&](const float* v) { return Vec3(back * Vec3(v[0], v[1], v[2])); };
    const Vec3 org = d.pos[i] - before * d.vel[i] + back * mount;
    const Vec3 fwd = turned(now.fwd), right = turned(now.right), up = turned(now.up);
    CameraRays cam = now;
    for (int a = 0; a < 3; ++a) {
      cam.org[a] = static_cast<float>(org[a]);
      cam.fwd[a] = static_cast<float>(fwd[a]);
      cam.right[a] = static_cast<float>(right[a]);
      cam.up[a] = static_cast<float>(up[a]);
    }
    d.render->rays[i] += trace_gray(m, world(*d.world), at, cam, i, sample.data());
    for (std::size_t p = 0; p < px; ++p) sum[p] += sample[p];
  }
  const std::uint32_t n = static_cast<std::uint32_t>(s.blur_samples);
  for (std::size_t p = 0; p < px; ++p) gray[p] = static_cast<std::uint8_t>((2 * sum[p] + n) / (2 * n));  // rounded
}

}  // namespace

void render_gray(const Model& m, Data& d, int i) {
  std::uint8_t* gray = gray_of(m, d, i).data();
  if (m.cfg.sensors.exposure > 0) return trace_blurred_gray(m, d, i, gray);
  d.render->rays[i] += trace_gray(m, world(*d.world), *d.render, gray_camera(m, d, i), i, gray);
}

void render_depth(const Model& m, Data& d, int i) {
  const RenderWorld& w = world(*d.world);
  const auto& s = m.cfg.sensors;
  const CameraRays dc = depth_camera(m, d, i);
  const std::span<float> frame = depth_of(m, d, i);
  float* depth = frame.data();
  const std::size_t npx = frame.size();
  with_packet(w, [&]<int N>() {
    using P = Packet<N>;
    d.render->rays[i] += trace_tiles<N>(w, *d.render, dc, i, false,
                                        [&](const typename P::RayHit& rh, const int*, int px0, int py0) {
      // A miss leaves tfar at the ground or max_range.
      for_pixels<N>(dc, px0, py0, [&](int l, int p) { depth[p] = rh.ray.tfar[l]; });
    });
  });
  if (s.depth_noise > 0) {
    const RngKey key{d.seed, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(d.step),
                     Stream::kDepthNoise};
    const float far = static_cast<float>(s.max_range);
    for (std::size_t p = 0; p < npx; ++p) {
      const double noisy = depth[p] * (1.0 + s.depth_noise * normal(key, p));
      depth[p] = std::clamp(static_cast<float>(noisy), 0.0f, far);
    }
  }
}

void render_drone_ids(const Model& m, const Data& d, int i, std::vector<int>& ids) {
  const RenderWorld& w = world(*d.world);
  const CameraRays gc = gray_camera(m, d, i);
  ids.assign(static_cast<std::size_t>(gc.width) * gc.height, -1);
  with_packet(w, [&]<int N>() {
    using P = Packet<N>;
    trace_tiles<N>(w, *d.render, gc, i, false, [&](const typename P::RayHit&, const int* hit, int px0, int py0) {
      for_pixels<N>(gc, px0, py0, [&](int l, int p) {
        if (hit[l] >= 0) ids[p] = hit[l];
      });
    });
  });
}

}  // namespace swarmsim::engine
