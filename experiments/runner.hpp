// Runs the episodes of an experiment with one policy, in lockstep batches of
// `parallel_episodes` (per swarm size when the scene draws it), and gathers metrics, digests and
// trajectories.
#pragma once

#include <string>
#include <vector>

#include "engine/model.hpp"
#include "experiments/experiment.hpp"
#include "experiments/results.hpp"
#include "policies/policy.hpp"

namespace swarmsim::experiments {

struct RunOptions {
  bool trajectories = false;   // keep one CSV per episode
  bool frame_digest = false;   // render every tick and fold gray + depth into the digests
  bool progress = true;        // on stderr: a line per finished episode, and every 30 s
  std::string label = "run";   // prefix of the progress lines
  // When set, each episode's traj_<seed>.csv and scene_<seed>.yaml go to this folder as the
  // episode ends, not into RunOutput: a run stopped part-way keeps its finished episodes'.
  std::string episode_dir;
};

struct RunOutput {
  std::vector<EpisodeResult> episodes;    // in seed order
  std::vector<std::string> trajectories;  // CSV text per episode (when asked for; empty with episode_dir)
  std::vector<std::string> scenes;        // YAML of each episode's scene when drawn per episode (same)
  std::string digest;                     // all episodes' digests folded in order
  std::string isa;                        // Embree ISA when frames were rendered
};

engine::Model compile_model(const Experiment& e, bool policy_reads_frames, bool gray_read, bool force_render = false);
// The experiment restricted to the swarm size its scene draws for this seed (itself when the
// size is fixed): what a single-episode command (render, video) compiles.
Experiment with_swarm_size_of(const Experiment& e, std::uint64_t seed);
// ConfigError naming the key when the scene draws the swarm size: `what` (a command, the
// Python VecEnv) steps episodes of one size in lockstep.
void require_one_swarm_size(const Experiment& e, const std::string& what);
RunOutput run_episodes(const Experiment& e, policies::Policy& policy, const RunOptions& opt);

// Runs with the experiment's policy and writes config.yaml, trajectories, scene_<seed>.yaml (a scene
// drawn per episode), digest.txt and metrics.json (last) into `out`; the policy is built before
// anything is written.
std::vector<EpisodeResult> run_into(const Experiment& e, const std::string& out, bool trajectories,
                                    const std::string& label);

}  // namespace swarmsim::experiments
