// A fixed-length feature vector per agent-step for learners that read flat vectors (the RL
// actors of policies/rl/ and their C++ twin, policies/rl_actor.hpp): what the student sees,
// through the student's own ObservationEncoder and BoxFeatures, laid out as
//   [ IMU (18: v, a, R row-major, direction) | the altitude (1, m, with `altitude`) |
//     `boxes` slots of (box features F, valid flag), the largest boxes first, zero when empty |
//     depth pooled to depth_height x depth_width, m, row-major ]
// Python's VecEnv hands out the same vector (observation "features"), so trainers and the C++
// actor read identical inputs.
#pragma once

#include <vector>

#include "engine/config.hpp"
#include "engine/config_io.hpp"
#include "engine/data.hpp"
#include "engine/model.hpp"
#include "policies/encoder.hpp"
#include "policies/student_config.hpp"

namespace swarmsim::policies {

// Bumped whenever the order or meaning of the features changes; actor files record it.
inline constexpr int kFeatureLayoutId = 1;

struct FeatureLayout {
  int depth_height = 8;                    // px, depth pooled to this (min over blocks by default)
  int depth_width = 8;                     // px
  DepthPool depth_pool = DepthPool::kMin;  // min keeps the nearest obstacle of a block
  DetFeatures det_features = DetFeatures::kBearing;  // bearing: smooth across the panorama's seam
  int boxes = 4;                           // box slots (the swarm's other four drones)
  bool altitude = false;                   // the altitude after the IMU vector, as student.altitude_input
  template <class V>
  void visit(V& v) {
    v("depth_height", depth_height, engine::Range{1, 1024});
    v("depth_width", depth_width, engine::Range{1, 1024});
    v("depth_pool", depth_pool);
    v("det_features", det_features);
    v("boxes", boxes, engine::Range{0, 256});
    v("altitude", altitude);
  }
};

int box_feature_size(const FeatureLayout& l);  // F, per box
int feature_size(const FeatureLayout& l);      // the whole vector

// Agent i's features of an episode, on the experiment's gray camera (the boxes' bearings).
class FeatureEncoder {
 public:
  FeatureEncoder(const FeatureLayout& l, const engine::CameraConfig& gray);
  int size() const { return size_; }
  // Writes size() floats to `out`; throws engine::ConfigError if the depth frame is smaller
  // than the pooled one.
  void operator()(const engine::Model& m, const engine::Data& d, int i, float* out);

 private:
  FeatureLayout layout_;
  int size_;
  ObservationEncoder encoder_;
  BoxFeatures box_features_;
  std::vector<int> order_;  // box indices, largest first
};

}  // namespace swarmsim::policies
