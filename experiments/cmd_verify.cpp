// swarmsim verify: the same experiment on 1 and N threads and split into 2 shards of episodes
// must give identical digests (ARCHITECTURE.md, Determinism); anything else fails loudly.
#include <omp.h>

#include <cstdio>
#include <iostream>

#include "experiments/commands.hpp"
#include "experiments/policy_factory.hpp"
#include "experiments/runner.hpp"

namespace swarmsim::experiments {

namespace {

std::vector<std::string> episode_digests(const Experiment& e, int threads, bool frames) {
  omp_set_num_threads(threads);
  auto policy = make_policy(e, e.policy);
  RunOptions opt;
  opt.frame_digest = frames;
  opt.progress = false;
  std::vector<std::string> out;
  for (const auto& r : run_episodes(e, *policy, opt).episodes) out.push_back(r.digest);
  return out;
}

}  // namespace

void add_verify_command(CLI::App& app) {
  auto o = std::make_shared<ExperimentOptions>();
  auto frames = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("verify", "run an experiment on 1 and N threads and in 2 shards; fail if digests differ");
  add_experiment_options(cmd, *o);
  cmd->add_flag("--frames", *frames, "also render every tick and fold the frames into the digests");
  cmd->callback([o, frames] {
    const Experiment e = load(*o);
    const int threads = o->threads > 1 ? o->threads : 2;
    struct Variant {
      std::string label;
      std::vector<std::string> digests;
    };
    std::vector<Variant> runs;
    runs.push_back({"1 thread", episode_digests(e, 1, *frames)});
    runs.push_back({std::to_string(threads) + " threads", episode_digests(e, threads, *frames)});
    // Two shards of episodes: an episode must not depend on which others share its lockstep batch.
    if (e.episodes >= 2) {
      Experiment first = e, second = e;
      first.episodes = e.episodes / 2;
      second.episodes = e.episodes - first.episodes;
      second.seed = e.seed + first.episodes;
      auto digests = episode_digests(first, 1, *frames);
      const auto rest = episode_digests(second, 1, *frames);
      digests.insert(digests.end(), rest.begin(), rest.end());
      runs.push_back({"2 shards", std::move(digests)});
    }
    int mismatches = 0;
    for (const auto& r : runs) {
      std::printf("verify: %-10s %s\n", r.label.c_str(), engine::combine_digests(r.digests).c_str());
      for (std::size_t k = 0; k < r.digests.size(); ++k)
        if (r.digests[k] != runs[0].digests[k]) {
          std::printf("  episode seed %llu: %s, but %s with 1 thread\n",
                      static_cast<unsigned long long>(e.seed + k), r.digests[k].c_str(), runs[0].digests[k].c_str());
          ++mismatches;
        }
    }
    std::fflush(stdout);
    if (mismatches)
      throw CommandFailed("VERIFY FAILED: " + std::to_string(mismatches) + " episode digest(s) differ between runs of " +
                              o->file + "; the simulation is not reproducible",
                          1);
    std::printf("verify: OK, %d episode(s), identical digests in %zu runs\n", e.episodes, runs.size());
  });
}

}  // namespace swarmsim::experiments
