// A trained RL actor (policies/rl/, PyTorch) as a Policy: every drone runs the same MLP on its
// own features (policies/features.hpp: what the student sees, never privileged state), and flies
// the deterministic action action_scale * tanh(MLP(normalised features)).
//
// Actor files are a versioned little-endian binary (policies/binary_file.hpp):
//   "SWRLACTR" | u32 version | u32 feature layout id (kFeatureLayoutId) |
//   u64 n, n bytes of FeatureLayout YAML | u64 n, n bytes of Frames YAML (the sensors trained on) |
//   u64 n, n bytes of the algorithm's name | u32 activation (0 tanh, 1 relu) |
//   u32 L layers | (L + 1) x u32 sizes (features, hidden..., 3) | f64 action_scale (m/s) |
//   f32 clip | f32 x F feature mean | f32 x F feature std |
//   u64 n, n x f32 parameters (per layer: W, out x in row-major, then b) | u64 XXH3-64 of all before.
// The features are normalised as clamp((x - mean) / std, -clip, clip); hidden layers apply the
// activation, the last layer tanh, times action_scale; engine::limit_command applies the
// experiment's v_max / a_max afterwards.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "policies/features.hpp"
#include "policies/policy.hpp"
#include "policies/weights.hpp"

namespace swarmsim::policies {

inline constexpr char kActorMagic[8] = {'S', 'W', 'R', 'L', 'A', 'C', 'T', 'R'};
inline constexpr std::uint32_t kActorVersion = 1;

enum class Activation : std::uint32_t { kTanh = 0, kRelu = 1 };

struct Actor {
  FeatureLayout layout;
  Frames frames;                // the sensors its features were computed with
  std::string algorithm;        // ppo | sac | ddpg | td3 ..., for the policy's name
  Activation activation = Activation::kTanh;
  std::vector<int> sizes;       // (layers + 1) features, hidden..., 3
  double action_scale = 2.5;    // m/s
  float clip = 10.0f;           // normalised features are clamped to [-clip, clip]
  std::vector<float> mean, std; // (features)
  std::vector<float> params;    // per layer W (out x in, row-major), then b
};

// Parameters an MLP of these sizes holds.
std::size_t actor_parameters(const std::vector<int>& sizes);

// Writes atomically; throws engine::ConfigError naming the file when the shapes disagree.
void save_actor(const std::string& path, const Actor& a);
// Throws engine::ConfigError naming the file when it is missing, foreign, of another version or
// feature layout, truncated, corrupt, or its shapes do not fit together.
Actor load_actor(const std::string& path);

// The deterministic action of one feature vector, in double precision.
class ActorNetwork {
 public:
  explicit ActorNetwork(const Actor& a);
  Eigen::Vector3d operator()(const float* features) const;
  int inputs() const { return int(mean_.size()); }

 private:
  Activation activation_;
  double scale_, clip_;
  Eigen::VectorXd mean_, std_;
  std::vector<Eigen::MatrixXd> w_;
  std::vector<Eigen::VectorXd> b_;
};

class RlActorPolicy : public Policy {
 public:
  explicit RlActorPolicy(const std::string& path);
  std::string name() const override { return "rl:" + actor_.algorithm; }
  bool reads_frames() const override { return true; }
  bool reads_gray() const override { return false; }  // the detections, through ObservationEncoder
  // The sensors it was trained with, and depth frames at least as large as its pooled input.
  void check(const engine::EngineConfig& cfg) const override;
  void begin(const engine::Model& m, std::span<engine::Data* const> episodes) override;
  void act(const engine::Model& m, std::span<engine::Data* const> live) override;

 private:
  Actor actor_;
  std::string source_;
  ActorNetwork net_;
  std::unique_ptr<FeatureEncoder> encoder_;  // on the experiment's gray camera, made by begin()
  std::vector<float> features_;
};

}  // namespace swarmsim::policies
