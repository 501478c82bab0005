// Student weight files: a versioned little-endian binary that carries everything needed to
// rebuild the network (architecture, output_scale, input normalisation), then the parameters and an
// XXH3-64 checksum. Layout (version 2):
//   "SWSTUDNT" | u32 version | u64 n, n bytes of StudentConfig YAML |
//   u64 n, n bytes of Frames YAML (n = 0: not recorded) | f64 output_scale |
//   f32 x (2F + 2 + 2I) InputStats (box mean F, box std F, depth mean, depth std, imu mean I,
//   imu std I; F = nn::box_features(config), 4 unless det_features is bearing; I =
//   nn::imu_inputs(config), 18, or 19 with the altitude) |
//   u64 n, n x f32 parameters (order of nn::Network's allocation) | u64 XXH3-64 of all before.
// Version 1 files (no Frames block) still load, with the frames not recorded.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/config.hpp"
#include "policies/nn/sample.hpp"
#include "policies/student_config.hpp"

namespace swarmsim::policies {

inline constexpr char kWeightsMagic[8] = {'S', 'W', 'S', 'T', 'U', 'D', 'N', 'T'};
inline constexpr std::uint32_t kWeightsVersion = 2;

// What a student's inputs were rendered and detected with: its boxes and depth only mean the same
// under these. Files written before the sensor keys were recorded hold only the cameras; their
// other keys read as the defaults, the settings every student of those files was trained with.
// The noise keys are not recorded: evaluating a student under noise it was not trained on is a
// study one may want.
struct Frames {
  engine::CameraConfig gray;
  engine::CameraConfig depth;
  double max_range = engine::SensorConfig{}.max_range;           // m, the depth clip
  int max_detections = engine::SensorConfig{}.max_detections;    // K, boxes per frame
  int min_box_pixels = engine::SensorConfig{}.min_box_pixels;    // px, smallest box detected
  engine::Triple mount = engine::SensorConfig{}.mount;           // m, camera offset, body frame
  double mount_pitch_deg = engine::SensorConfig{}.mount_pitch_deg;  // deg
  template <class V>
  void visit(V& v) {
    v("gray", gray);
    v("depth", depth);
    v("max_range", max_range);
    v("max_detections", max_detections);
    v("min_box_pixels", min_box_pixels);
    v("mount", mount);
    v("mount_pitch_deg", mount_pitch_deg);
  }
};
Frames frames_of(const engine::SensorConfig& s);
// Throws engine::ConfigError naming `source` and the first sensors key of Frames where
// `experiment` differs from what the `who` (student, RL actor) was trained on.
void check_frames(const Frames& trained, const engine::SensorConfig& experiment, const std::string& source,
                  const std::string& who = "student");

struct Weights {
  StudentConfig config;       // architecture (and the training settings it was made with)
  double output_scale = 3.0;  // m/s, the network outputs tanh * output_scale
  InputStats stats;
  std::vector<float> params;  // (nn::Network(config, output_scale).size())
  std::optional<Frames> frames;  // the cameras of its training data (absent in version 1 files)
};

// The statistics as the file stores them: box mean, box std, depth mean, depth std, IMU mean, IMU std.
std::vector<float> pack_stats(const InputStats& s);

// Writes atomically (temporary file + rename); throws engine::ConfigError naming the file.
void save_weights(const std::string& path, const Weights& w);
// Throws engine::ConfigError naming the file when it is missing, truncated, corrupt, of another
// version, or its parameter count does not match its architecture; and, when `expect` is given,
// when its architecture differs from *expect (training settings are not compared).
Weights load_weights(const std::string& path, const StudentConfig* expect = nullptr);

}  // namespace swarmsim::policies
