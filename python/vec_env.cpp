#include "python/vec_env.hpp"

#include <omp.h>

#include <algorithm>

#include "engine/config_io.hpp"
#include "engine/metrics.hpp"
#include "engine/obstacles.hpp"
#include "engine/rollout.hpp"
#include "engine/step.hpp"
#include "engine/timers.hpp"
#include "experiments/resources.hpp"
#include "experiments/runner.hpp"

namespace swarmsim::python {

namespace {
constexpr const char* kObservationNames[] = {"gray", "depth", "detections", "imu", "direction", "state", "features"};
constexpr int kObservations = 7;
constexpr double kObstacleRange = 20.0;  // m, obstacles farther than this read as none (zero vector)

template <class T>
void put3(std::vector<T>& out, std::size_t at, const engine::Vec3& v) {
  for (int k = 0; k < 3; ++k) out[at + k] = static_cast<T>(v[k]);
}
}  // namespace

Observation observation_named(const std::string& name) {
  for (int k = 0; k < kObservations; ++k)
    if (name == kObservationNames[k]) return static_cast<Observation>(k);
  throw engine::ConfigError("observations: '" + name +
                            "' is not one of: gray, depth, detections, imu, direction, state, features");
}

VecEnv::VecEnv(const experiments::Experiment& e, int num_envs, std::uint64_t seed, int threads,
               const std::vector<std::string>& observations, const std::string& features)
    : e_(e), reads_(kObservations, false), seed_(seed) {
  if (num_envs < 1 || num_envs > 4096) throw engine::ConfigError("num_envs: must be in [1, 4096]");
  if (threads < 0) throw engine::ConfigError("threads: must be >= 0 (0: the OpenMP default)");
  experiments::check_resources(experiments::estimate_envs(e, num_envs), true);
  if (threads > 0) omp_set_num_threads(threads);
  for (const auto& name : observations) reads_[static_cast<int>(observation_named(name))] = true;
  if (!features.empty()) {
    try {
      layout_ = engine::read_config<policies::FeatureLayout>(YAML::Load(features), "features");
    } catch (const YAML::Exception& x) {
      throw engine::ConfigError(std::string("features: unreadable layout: ") + x.what());
    }
  }
  const bool frames = reads(Observation::kGray) || reads(Observation::kDepth) || reads(Observation::kDetections) ||
                      reads(Observation::kFeatures);
  experiments::require_one_swarm_size(e_, "VecEnv");
  m_ = experiments::compile_model(e_, frames, reads(Observation::kGray));
  if (frames && !m_.render_frames)
    throw engine::ConfigError(e_.file + ": key 'sensors.render': never, but frame observations were asked for");
  batch_ = std::make_unique<engine::Batch>(m_, seed, num_envs);
  const std::size_t agents = std::size_t(num_envs) * m_.n_agents;
  const auto& s = m_.cfg.sensors;
  if (reads(Observation::kGray)) final_.gray.resize(agents * s.gray.width * s.gray.height);
  if (reads(Observation::kDepth)) final_.depth.resize(agents * s.depth.width * s.depth.height);
  if (reads(Observation::kDetections)) {
    final_.detections.resize(agents * s.max_detections * engine::kBoxSize);
    final_.count.resize(agents);
  }
  if (reads(Observation::kImu)) final_.imu.resize(agents * engine::kImuSize);
  if (reads(Observation::kFeatures)) features_ = std::make_unique<policies::FeatureEncoder>(layout_, s.gray);
  for (Observations* o : {&obs_, &final_}) {
    if (reads(Observation::kDirection)) o->direction.resize(agents * 3);
    if (reads(Observation::kFeatures)) o->features.resize(agents * feature_size());
    if (reads(Observation::kState)) o->position.resize(agents * 3), o->velocity.resize(agents * 3), o->obstacle.resize(agents * 3);
  }
  reward_.resize(agents);
  terms_.resize(agents * engine::kRewardTerms);
  terminated_.resize(agents);
  truncated_.resize(agents);
  ended_.resize(num_envs);
  seeds_.resize(num_envs);
  started_wall_.resize(num_envs);
  reset(seed);
}

VecEnv::~VecEnv() = default;

bool VecEnv::reads(Observation o) const { return reads_[static_cast<int>(o)]; }

const engine::Scene& VecEnv::scene(int e) const {
  if (e < 0 || e >= num_envs()) throw engine::ConfigError("env: must be in [0, " + std::to_string(num_envs()) + ")");
  return (*batch_)[e].world->scene;
}

void VecEnv::start_episode(int e, std::uint64_t seed) {
  engine::reset(m_, (*batch_)[e], seed);
  seeds_[e] = seed;
  started_wall_[e] = engine::wall_s();
  for (auto& [policy, fresh] : policies_) fresh[e] = 1;
}

void VecEnv::reset(std::optional<std::uint64_t> seed) {
  if (seed) seed_ = *seed;
  for (int e = 0; e < num_envs(); ++e) start_episode(e, seed_ + e);
  next_seed_ = seed_ + num_envs();
  std::fill(ended_.begin(), ended_.end(), 0);
  engine::begin_tick(m_, *batch_);
  for (int e = 0; e < num_envs(); ++e) observe_into(obs_, (*batch_)[e], e, false);
}

ObservationViews VecEnv::obs() const {
  ObservationViews v{};
  if (reads(Observation::kGray)) v.gray = batch_->gray();
  if (reads(Observation::kDepth)) v.depth = batch_->depth();
  if (reads(Observation::kDetections)) v.detections = batch_->detections(), v.count = batch_->detection_count();
  if (reads(Observation::kImu)) v.imu = batch_->imu();
  v.direction = obs_.direction, v.position = obs_.position, v.velocity = obs_.velocity, v.obstacle = obs_.obstacle;
  v.features = obs_.features;
  return v;
}

ObservationViews VecEnv::final_obs() const {
  return {final_.gray, final_.depth, final_.detections, final_.count, final_.imu,
          final_.direction, final_.position, final_.velocity, final_.obstacle, final_.features};
}

void VecEnv::observe_into(Observations& o, const engine::Data& d, int e, bool frames) const {
  const auto& s = m_.cfg.sensors;
  const std::size_t n = m_.n_agents, a0 = std::size_t(e) * n;
  if (frames && reads(Observation::kGray))
    std::copy(d.gray.begin(), d.gray.end(), o.gray.begin() + a0 * s.gray.width * s.gray.height);
  if (frames && reads(Observation::kDepth))
    std::copy(d.depth.begin(), d.depth.end(), o.depth.begin() + a0 * s.depth.width * s.depth.height);
  if (frames && reads(Observation::kDetections)) {
    std::copy(d.detections.begin(), d.detections.end(), o.detections.begin() + a0 * s.max_detections * engine::kBoxSize);
    std::copy(d.detection_count.begin(), d.detection_count.end(), o.count.begin() + a0);
  }
  if (frames && reads(Observation::kImu)) std::copy(d.imu.begin(), d.imu.end(), o.imu.begin() + a0 * engine::kImuSize);
  std::vector<engine::ObstacleRef> near;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t at = 3 * (a0 + i);
    if (reads(Observation::kDirection)) put3(o.direction, at, d.ref_dir[i]);
    if (features_) (*features_)(m_, d, int(i), o.features.data() + (a0 + i) * feature_size());
    if (!reads(Observation::kState)) continue;
    put3(o.position, at, d.pos[i]);
    put3(o.velocity, at, d.vel[i]);
    d.world->obstacles.near(d.world->scene, d.pos[i], kObstacleRange, near);
    const engine::Vec3 to = near.empty() ? engine::Vec3::Zero()
                                         : engine::Vec3(-near[0].distance * engine::obstacle_normal(d.world->scene, near[0], d.pos[i]));
    put3(o.obstacle, at, to);
  }
}

void VecEnv::step(std::span<const double> actions) {
  const int E = num_envs(), N = m_.n_agents;
  if (actions.size() != std::size_t(E) * N * 3)
    throw engine::ConfigError("actions: expected shape (" + std::to_string(E) + ", " + std::to_string(N) +
                              ", 3), got " + std::to_string(actions.size()) + " values");
  std::vector<engine::AgentBefore> before(std::size_t(E) * N);
  for (int e = 0; e < E; ++e) {
    engine::Data& d = (*batch_)[e];
    for (int i = 0; i < N; ++i) {
      const double* a = actions.data() + 3 * (std::size_t(e) * N + i);
      d.action[i] = engine::Vec3(a[0], a[1], a[2]);
      before[std::size_t(e) * N + i] = engine::agent_before(d, i);
    }
  }
  engine::end_tick(m_, *batch_);
  for (int e = 0; e < E; ++e) {
    engine::Data& d = (*batch_)[e];
    for (int i = 0; i < N; ++i) {
      const std::size_t k = std::size_t(e) * N + i;
      const auto t = engine::reward_terms(m_, d, i, before[k]);
      reward_[k] = 0;
      for (int r = 0; r < engine::kRewardTerms; ++r) terms_[r * std::size_t(E) * N + k] = t[r], reward_[k] += t[r];
      // An agent's own MDP ends when it crashes or the swarm arrives. An episode stopped by another
      // agent's crash, or by t_max, is cut short for the rest: a survivor whose episode ended at a
      // neighbour's crash must not learn that the crash spared it the route's remaining cost.
      terminated_[k] = (d.crashed[i] && !before[k].crashed) || (d.done && d.success);
      truncated_[k] = d.done && !terminated_[k];
    }
    ended_[e] = d.done;
    if (!d.done) continue;
    finished_.push_back({d.seed, engine::episode_metrics(m_, d), engine::wall_s() - started_wall_[e], d.digest.hex()});
    engine::observe(m_, d);  // the terminal observation (the episode's metrics are taken already)
    observe_into(final_, d, e, true);
    start_episode(e, next_seed_++);
  }
  engine::begin_tick(m_, *batch_);
  for (int e = 0; e < E; ++e) observe_into(obs_, (*batch_)[e], e, false);
}

policies::Policy& VecEnv::registered(policies::Policy& p) {
  auto it = std::find_if(policies_.begin(), policies_.end(), [&](const auto& x) { return x.first == &p; });
  if (it == policies_.end()) {
    p.check(m_.cfg);
    policies_.push_back({&p, std::vector<std::uint8_t>(num_envs(), 1)});
    it = std::prev(policies_.end());
  }
  std::vector<engine::Data*> fresh;
  for (int e = 0; e < num_envs(); ++e)
    if (it->second[e]) fresh.push_back(&(*batch_)[e]), it->second[e] = 0;
  if (!fresh.empty()) p.begin(m_, fresh);
  return p;
}

void VecEnv::act(policies::Policy& policy, std::span<double> out) {
  if (policy.reads_frames() && !m_.render_frames)
    throw engine::ConfigError("policy " + policy.name() + " reads frames: ask for gray, depth or detections observations");
  if (policy.reads_gray() && m_.gray_drones_only)
    throw engine::ConfigError("policy " + policy.name() + " reads the gray frame: ask for the gray observation");
  registered(policy).act(m_, batch_->all());
  for (int e = 0; e < num_envs(); ++e)
    for (int i = 0; i < m_.n_agents; ++i)
      for (int c = 0; c < 3; ++c) out[3 * (std::size_t(e) * m_.n_agents + i) + c] = (*batch_)[e].action[i][c];
}

void VecEnv::expert_actions(std::span<double> out) {
  if (!expert_) expert_ = std::make_unique<expert::ExpertPolicy>(e_.expert);
  registered(*expert_);
  const auto plans = expert_->plan(m_, batch_->all());
  for (int e = 0; e < num_envs(); ++e)
    for (int i = 0; i < m_.n_agents; ++i)
      for (int c = 0; c < 3; ++c) out[3 * (std::size_t(e) * m_.n_agents + i) + c] = plans[e][i].command[c];
}

}  // namespace swarmsim::python
