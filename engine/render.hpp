// Embree ray casting of gray and depth frames from each drone's forward camera.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/data.hpp"
#include "engine/model.hpp"

namespace swarmsim::engine {

// Device (pinned ISA) and the static obstacles of one World (every episode's of a fixed scene).
std::shared_ptr<const RenderWorld> build_render_world(const EngineConfig& cfg, const Scene& scene);
// The ISA the device was pinned to ("avx2", ...); part of every digest report.
std::string render_isa(const RenderWorld& world);
// The gray value of a drone pixel: what the detector looks for.
std::uint8_t render_drone_gray(const RenderWorld& world);
// Scene::albedo index of the drones. Drones are lit uniformly (their markers glow), so their
// gray value is their albedo and no shaded obstacle may share it: the detector relies on that.
inline constexpr int kDroneMaterial = 3;
inline constexpr int kGroundMaterial = 0;  // Scene::albedo index of the ground plane z = 0

// Lanes per ray packet the renderer traces (16 with avx512, else 8 or 4).
int render_packet_width(const RenderWorld& world);

// Per-episode state: one sphere per drone, intersected per ray beside the shared static BVH
// (each camera tests only the drones whose image rectangle covers the tile).
std::unique_ptr<RenderState, RenderStateDeleter> make_render_state(const Model& m, int n_agents);
void move_drones(const Model& m, Data& d);        // episode-level, once per tick before rendering
// Fills d.gray, d.depth for agent i. With m.gray_drones_only the gray camera casts only the tiles
// a drone can show in and the rest of d.gray is sky: the drone pixels, hence the detections, are
// those of the whole frame.
void render_agent(const Model& m, Data& d, int i);
void render_gray(const Model& m, Data& d, int i);  // the two halves of render_agent
void render_depth(const Model& m, Data& d, int i);
// Gray and depth rays cast by all agents of `d` since the episode's render state was made.
std::uint64_t rays_cast(const Data& d);

// Ground truth for scoring the detector only: the drone index each gray pixel of agent i
// shows (-1 for anything else), traced on the scene of the last move_drones().
void render_drone_ids(const Model& m, const Data& d, int i, std::vector<int>& ids);

// Camera of one agent in world coordinates. Pixel (px, py) looks along
// col_fwd(px) * fwd + col_right(px) * right + v(py) * up. Pinhole: u is the tangent-plane
// coordinate, the column is fwd + u right, and the ray parameter t is the depth along the optical
// axis. Cylindrical (wide angle, up to 360 deg): u is the azimuth from fwd, the column is
// cos u fwd + sin u right, rows are linear in elevation tangent, and t is the distance in the
// fwd-right plane. The column is never shorter than 1, so t <= distance along the ray.
// Equirectangular (a full sphere): columns as cylindrical, v is the elevation, the ray is
// cos v column + sin v up, a unit vector, and t is the distance along it.
struct CameraRays {
  float org[3];      // m, camera centre
  float fwd[3];      // unit optical axis
  float right[3];    // unit image x
  float up[3];       // unit image -y (row 0 is the top)
  float half_width = 1;   // tan(hfov / 2), or hfov / 2 in rad when cylindrical
  float half_height = 1;   // half_width * height / width (square pixels; at the horizon when cylindrical)
  int width = 1;     // px
  int height = 1;    // px
  bool cylindrical = false;      // columns at equal azimuth steps (also when equirectangular)
  bool equirectangular = false;  // rows at equal elevation steps, v in rad
  float tnear = 0;   // m along t: skips the agent's own body sphere
  float tfar = 0;    // m along t: max_range for depth, infinity for gray
  float du = 1;      // 2 half_width / width: u step per pixel
  float dv = 1;      // 2 half_height / height: v step per pixel
  float u(int px) const { return (static_cast<float>(px) + 0.5f) * du - half_width; }
  float v(int py) const { return half_height - (static_cast<float>(py) + 0.5f) * dv; }
  float col_fwd(int px) const { return cylindrical ? std::cos(u(px)) : 1.0f; }
  float col_right(int px) const { return cylindrical ? std::sin(u(px)) : u(px); }
  float row_scale(int py) const { return equirectangular ? std::cos(v(py)) : 1.0f; }  // of the column
  float row_up(int py) const { return equirectangular ? std::sin(v(py)) : v(py); }
};
// The unit direction (forward, right, up) in the camera frame of `c` through the continuous image
// point (x, y), both in [0, 1] from the top-left corner: the ray CameraRays gives the pixel there.
Vec3 image_direction(const CameraConfig& c, double x, double y);
CameraRays gray_camera(const Model& m, const Data& d, int i);
CameraRays depth_camera(const Model& m, const Data& d, int i);

// The static obstacles as the triangles the renderer traces (cylinders tessellated so the
// surface is within `kCylinderTolerance` of the true one). The ground is not among them: rays
// meet the plane z = 0 analytically.
inline constexpr double kCylinderTolerance = 0.005;  // m, radial
struct StaticMesh {
  std::vector<float> vertices;        // (nv * 3) m, world frame
  std::vector<unsigned> triangles;    // (nt * 3) vertex indices, counter-clockwise seen from outside
  std::vector<int> material;          // (nt) index into Scene::albedo
};
StaticMesh tessellate_scene(const Scene& scene);

}  // namespace swarmsim::engine
