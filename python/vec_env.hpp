// The batched environment behind `swarmsim.VecEnv`: E episodes of N drones stepped in lockstep
// through engine::begin_tick / end_tick, in the Gymnasium 1.x shape with same-step autoreset.
// Plain C++ (no Python types), so the module's bindings stay thin.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/batch.hpp"
#include "engine/model.hpp"
#include "engine/reward.hpp"
#include "experiments/experiment.hpp"
#include "experiments/results.hpp"
#include "expert/expert_policy.hpp"
#include "policies/features.hpp"
#include "policies/policy.hpp"

namespace swarmsim::python {

// The observations a VecEnv can hand out, by name.
enum class Observation { kGray, kDepth, kDetections, kImu, kDirection, kState, kFeatures };
Observation observation_named(const std::string& name);  // ConfigError for an unknown name

// Observations, one slice per (env, agent), of the requested kinds (the others are empty).
template <template <class> class Buf>
struct ObservationsOf {
  Buf<std::uint8_t> gray;       // (E * N * H * W)
  Buf<float> depth;             // (E * N * H * W) m
  Buf<float> detections;        // (E * N * K * 4) [x, y, size_x, size_y], zero past the count
  Buf<std::int32_t> count;      // (E * N) valid boxes
  Buf<float> imu;               // (E * N * 18) v, a, R row-major, direction
  Buf<float> direction;         // (E * N * 3) unit vector to the current waypoint
  Buf<double> position;         // (E * N * 3) m, world frame (privileged)
  Buf<double> velocity;         // (E * N * 3) m/s (privileged)
  Buf<double> obstacle;         // (E * N * 3) m, to the nearest obstacle surface point (privileged; 0 without one)
  Buf<float> features;          // (E * N * F) policies::FeatureEncoder's vector (what the RL actor reads)
};
template <class T>
using Vector = std::vector<T>;
template <class T>
using View = std::span<const T>;
// Owned copies (the terminal observations), and views (the current ones: the frames and IMU
// are the Batch's own buffers, where the engine renders them; nothing is copied per step).
using Observations = ObservationsOf<Vector>;
using ObservationViews = ObservationsOf<View>;


class VecEnv {
 public:
  // `features`: the policies::FeatureLayout of the "features" observation, as YAML (empty: defaults).
  VecEnv(const experiments::Experiment& e, int num_envs, std::uint64_t seed, int threads,
         const std::vector<std::string>& observations, const std::string& features = "");
  ~VecEnv();

  // Every env starts a new episode: env k from seed + k (the seed given, else the last one),
  // later episodes take seed + E, seed + E + 1, ... in the order they start.
  void reset(std::optional<std::uint64_t> seed = std::nullopt);
  // Flies `actions` (E * N * 3 desired velocities, m/s, limited by v_max / a_max as in the CLI)
  // for one tick; rewards and flags describe that tick. Envs whose episode ended are reset at
  // once (same-step autoreset): their terminal observation goes to final_obs, and the
  // observations are already the new episode's.
  void step(std::span<const double> actions);

  // The actions a C++ policy (goal, flocking, expert, student) chooses for the current observations.
  void act(policies::Policy& policy, std::span<double> out);
  // The privileged NMPC expert's command for every agent at the current state.
  void expert_actions(std::span<double> out);

  int num_envs() const { return batch_->size(); }
  int num_agents() const { return m_.n_agents; }
  const engine::Model& model() const { return m_; }
  bool reads(Observation o) const;
  const policies::FeatureLayout& feature_layout() const { return layout_; }
  int feature_size() const { return policies::feature_size(layout_); }
  // The current observations; valid until the next reset() or step() overwrites them.
  ObservationViews obs() const;
  ObservationViews final_obs() const;  // copies of the terminal ones, for the envs with ended[e]
  const std::vector<double>& reward() const { return reward_; }                  // (E * N)
  const std::vector<double>& reward_terms() const { return terms_; }            // (kRewardTerms * E * N)
  const std::vector<std::uint8_t>& terminated() const { return terminated_; }   // (E * N)
  const std::vector<std::uint8_t>& truncated() const { return truncated_; }     // (E * N)
  const std::vector<std::uint8_t>& ended() const { return ended_; }             // (E) the episode ended on the last step
  const std::vector<std::uint64_t>& episode_seed() const { return seeds_; }     // (E) of the current episodes
  // The scene env e's current episode flies: its own draw when the scene is drawn per episode.
  const engine::Scene& scene(int e) const;
  // The episodes finished so far, in the order they finished (metrics.json's entries).
  const std::vector<experiments::EpisodeResult>& finished() const { return finished_; }

 private:
  // The derived observations (direction, state) of env e into `o`; with `frames`, also copies
  // of its frames and IMU (the terminal observation, before the reset overwrites them).
  void observe_into(Observations& o, const engine::Data& d, int e, bool frames) const;
  void start_episode(int e, std::uint64_t seed);
  policies::Policy& registered(policies::Policy& p);

  experiments::Experiment e_;
  engine::Model m_;
  std::unique_ptr<engine::Batch> batch_;
  std::vector<bool> reads_;
  policies::FeatureLayout layout_;
  std::unique_ptr<policies::FeatureEncoder> features_;  // with the features observation
  std::uint64_t seed_ = 0, next_seed_ = 0;
  std::vector<std::uint64_t> seeds_;
  std::vector<double> started_wall_;  // s, when each env's episode started
  Observations obs_, final_;
  std::vector<double> reward_, terms_;
  std::vector<std::uint8_t> terminated_, truncated_, ended_;
  std::vector<experiments::EpisodeResult> finished_;
  // Policies that acted on this env, each with the slots whose episode they have not begun.
  std::vector<std::pair<policies::Policy*, std::vector<std::uint8_t>>> policies_;
  std::unique_ptr<expert::ExpertPolicy> expert_;
};

}  // namespace swarmsim::python
