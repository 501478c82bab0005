// The command line as a user meets it: exit codes, messages, files written (and not written).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/config_io.hpp"
#include "experiments/experiment.hpp"
#include "experiments/policy_factory.hpp"
#include "experiments/runner.hpp"

namespace swarmsim::experiments {
namespace {

namespace fs = std::filesystem;
const std::string kSrc = SWARMSIM_SOURCE_DIR;
const std::string kCli = std::string(SWARMSIM_BINARY_DIR) + "/experiments/swarmsim";

struct Result {
  int code;
  std::string output;  // stdout + stderr
};

Result swarmsim(const std::string& args) {
  const std::string cmd = kCli + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("swarmsim_cli_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kShort = " --set sim.t_max=3 ";

// With episode_dir, each episode's trajectory is written as the episode ends (a run stopped
// part-way keeps them) and not kept in memory; the files hold what RunOutput would have.
TEST(Runner, EpisodeDirWritesEachTrajectoryAsItsEpisodeEnds) {
  const Experiment e = load_experiment(kSrc + "/tests/experiments/tiny.yaml", {"episodes=2", "seed=7", "sim.t_max=2"});
  RunOptions opt;
  opt.trajectories = true;
  opt.progress = false;
  auto p = make_policy(e, e.policy);
  const RunOutput kept = run_episodes(e, *p, opt);
  const fs::path out = temp_dir("episode_dir");
  opt.episode_dir = out.string();
  p = make_policy(e, e.policy);
  const RunOutput written = run_episodes(e, *p, opt);
  EXPECT_EQ(written.digest, kept.digest);
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_GT(kept.trajectories[k].size(), 100u);
    EXPECT_TRUE(written.trajectories[k].empty());
    EXPECT_EQ(read(out / ("traj_" + std::to_string(7 + k) + ".csv")), kept.trajectories[k]);
  }
}

TEST(Cli, RunWritesConfigMetricsDigestAndTrajectories) {
  const auto out = temp_dir("run");
  const auto r = swarmsim("run " + kSrc + "/experiments/forest.yaml" + kShort + "--episodes 2 --seed 4 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("episode 2/2"), std::string::npos);  // progress lines
  const auto metrics = nlohmann::json::parse(read(out / "metrics.json"));
  ASSERT_EQ(metrics["episodes"].size(), 2u);
  for (const char* key : {"seed", "d_min_obs", "d_min_uav", "d_g", "phi_order", "speed", "success",
                          "crashes", "crash_log", "expert_failures", "sim_time_s", "wall_time_s"})
    EXPECT_TRUE(metrics["episodes"][0].contains(key)) << key;
  EXPECT_TRUE(metrics["summary"].contains("first_crash"));
  EXPECT_EQ(metrics["episodes"][1]["seed"], 5);
  EXPECT_EQ(metrics["summary"]["episodes"], 2);
  EXPECT_TRUE(fs::exists(out / "traj_4.csv"));
  EXPECT_TRUE(fs::exists(out / "traj_5.csv"));
  // The resolved config runs again and gives the same digest.
  const auto again = temp_dir("run_again");
  ASSERT_EQ(swarmsim("run " + (out / "config.yaml").string() + " --out " + again.string()).code, 0);
  EXPECT_EQ(read(out / "digest.txt"), read(again / "digest.txt"));
}

TEST(Cli, DigestIsReproducibleAndSeedSensitive) {
  const std::string base = "digest " + kSrc + "/experiments/street.yaml" + kShort;
  const auto a = swarmsim(base + "--seed 1"), b = swarmsim(base + "--seed 1 --threads 1");
  const auto c = swarmsim(base + "--seed 2");
  ASSERT_EQ(a.code, 0) << a.output;
  EXPECT_EQ(a.output.size(), 33u);  // 32 hex digits and a newline
  EXPECT_EQ(a.output, b.output);
  EXPECT_NE(a.output, c.output);
}

TEST(Cli, BadInputExitsTwoWithFileAndKeyAndKeepsEarlierResults) {
  const auto out = temp_dir("bad");
  ASSERT_EQ(swarmsim("run " + kSrc + "/experiments/street.yaml" + kShort + "--out " + out.string()).code, 0);
  const std::string before = read(out / "metrics.json");

  auto r = swarmsim("run " + kSrc + "/experiments/street.yaml --set limits.v_maks=3 --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("street.yaml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("limits.v_maks"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;

  r = swarmsim("run " + kSrc + "/experiments/street.yaml --set limits.v_max=-2 --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("out of range"), std::string::npos) << r.output;

  r = swarmsim("run " + kSrc + "/experiments/street.yaml --policy teleport --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("teleport"), std::string::npos) << r.output;

  r = swarmsim("run /nonexistent.yaml --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("/nonexistent.yaml"), std::string::npos) << r.output;

  const auto broken = out / "broken.yaml";
  std::ofstream(broken) << "scene: ../nowhere.yaml\nseed: [1\n";
  r = swarmsim("run " + broken.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("broken.yaml:"), std::string::npos) << r.output;

  EXPECT_EQ(read(out / "metrics.json"), before);
}

// metrics.json logs every crash (agent, time, what it hit) and counts episodes by their first.
TEST(Cli, CrashesAreLoggedWithWhatTheyHit) {
  const auto out = temp_dir("crash_log");
  // goal flies straight at the first point: the street's drones meet the buildings or each other.
  const auto r = swarmsim("run " + kSrc + "/experiments/street.yaml --policy goal --episodes 3 --set sim.t_max=40 --out " +
                          out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto metrics = nlohmann::json::parse(read(out / "metrics.json"));
  int first = 0, crashed_episodes = 0;
  for (const char* hit : {"ground", "obstacle", "drone"}) first += metrics["summary"]["first_crash"][hit].get<int>();
  for (const auto& e : metrics["episodes"]) {
    const auto& log = e["crash_log"];
    EXPECT_EQ(log.size(), e["crashes"].get<std::size_t>()) << e.dump();
    crashed_episodes += !log.empty();
    if (!log.empty()) {  // the episode's progress line names its first crash
      char line[128];
      std::snprintf(line, sizeof line, "seed %llu: crash (agent %d hit %s at %.1f s)",
                    e["seed"].get<unsigned long long>(), log[0]["agent"].get<int>(),
                    log[0]["hit"].get<std::string>().c_str(), log[0]["t"].get<double>());
      EXPECT_NE(r.output.find(line), std::string::npos) << line << "\n" << r.output;
    }
    double last = 0;
    for (const auto& c : log) {
      EXPECT_TRUE(c["hit"] == "ground" || c["hit"] == "obstacle" || c["hit"] == "drone") << c.dump();
      EXPECT_GE(c["t"].get<double>(), last);
      EXPECT_LE(c["t"].get<double>(), e["sim_time_s"].get<double>());
      last = c["t"].get<double>();
    }
  }
  EXPECT_GT(crashed_episodes, 0) << metrics.dump();
  EXPECT_EQ(first, crashed_episodes);
}

// failure: metrics.json names the failed drones and says they are left out; bad keys exit 2.
TEST(Cli, FailedDronesAreListedInMetricsAndBadFailureKeysExitTwo) {
  const auto out = temp_dir("failure");
  const std::string run = "run " + kSrc + "/experiments/forest.yaml --policy goal --out " + out.string() + kShort;
  auto r = swarmsim(run + "--set failure.count=2 --set failure.t_min=1 --set failure.t_max=2 --set failure.mode=fall");
  ASSERT_EQ(r.code, 0) << r.output;
  auto metrics = nlohmann::json::parse(read(out / "metrics.json"));
  const auto& failed = metrics["episodes"][0]["failed_agents"];
  ASSERT_EQ(failed.size(), 2u) << metrics.dump();
  for (const auto& f : failed) {
    EXPECT_GE(f["t"].get<double>(), 1.0);
    EXPECT_LE(f["t"].get<double>(), 2.0);
    EXPECT_EQ(f["mode"], "fall");
  }
  EXPECT_TRUE(metrics["summary"].contains("failed_agents"));
  // The trajectory's last column is the FailState: 1 falling, 2 down (engine/failure.hpp).
  std::istringstream traj(read(out / "traj_0.csv"));
  std::string line;
  std::getline(traj, line);
  EXPECT_EQ(line.substr(line.rfind(',') + 1), "failed");
  int failed_rows = 0;
  while (std::getline(traj, line)) failed_rows += line.back() == '1' || line.back() == '2';
  EXPECT_GT(failed_rows, 0);
  ASSERT_EQ(swarmsim(run).code, 0);  // off: the files are as before
  metrics = nlohmann::json::parse(read(out / "metrics.json"));
  EXPECT_FALSE(metrics["episodes"][0].contains("failed_agents"));
  EXPECT_FALSE(metrics["summary"].contains("failed_agents"));

  for (const auto& [set, key] : std::vector<std::pair<std::string, std::string>>{
           {"failure.t_min=5 --set failure.t_max=4", "failure.t_max"},
           {"failure.t_min=-1", "failure.t_min"},
           {"faults.frame_drop=1.5", "faults.frame_drop"},
           {"wind.gust_length=0", "wind.gust_length"}}) {
    r = swarmsim(run + "--set " + set);
    EXPECT_EQ(r.code, 2) << set;
    EXPECT_NE(r.output.find("forest.yaml"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(key), std::string::npos) << r.output;
  }
  r = swarmsim(run + "--set failure.count=5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("failure.count"), std::string::npos) << r.output;
}

// A student refuses cameras it was not trained on before anything is written.
TEST(Cli, StudentOnOtherCamerasExitsTwoAndWritesNothing) {
  const fs::path out = temp_dir("cameras") / "eval";
  const std::string weights = kSrc + "/policies/models/forest.weights";
  const auto r = swarmsim("eval " + kSrc + "/experiments/forest.yaml --policy student:" + weights +
                          " --set sensors.depth.width=256 --episodes 1 --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("sensors.depth.width: the experiment has 256"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(weights), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// Issue 30: valid but absurd requests are refused before anything runs or is written.
TEST(Cli, AbsurdMemoryIsRefusedWithTheEstimateAndTheMachinesMemory) {
  const auto out = temp_dir("absurd_memory");
  const auto r = swarmsim("eval " + kSrc + "/experiments/street.yaml --set sensors.gray.width=8192 "
                          "--set sensors.gray.height=8192 --set parallel_episodes=4096 --episodes 4096 --out " +
                          (out / "run").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("this needs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("GiB of memory"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the machine has"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "run"));
}

TEST(Cli, YearsOfSimulationNeedYes) {
  const auto out = temp_dir("absurd_time");
  const std::string years = "run " + kSrc + "/experiments/forest.yaml --set trajectories=false --set sim.t_max=100000 --episodes 100000 ";
  auto r = swarmsim(years + "--out " + (out / "run").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("days"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--yes"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "run"));
  // A sweep adds its cells up: 60 cells of a 1-day run each.
  std::ofstream(out / "sweep.yaml") << "base: " << kSrc << "/experiments/forest.yaml\n"
                                    << "set: {sim.t_max: 100000, episodes: 2000, trajectories: false}\ngrid: {seed: 'range(0,60)'}\n";
  r = swarmsim("sweep " + (out / "sweep.yaml").string() + " --out " + (out / "sweep").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--yes"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "sweep"));
  // DAgger: thousands of expert-labelled episodes.
  std::ofstream(out / "dagger.yaml") << "experiment: " << kSrc << "/experiments/forest.yaml\n"
                                     << "set: [sim.t_max=100000]\niterations: 999\nepisodes: 999\n";
  r = swarmsim("train " + (out / "dagger.yaml").string() + " --out " + (out / "train").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(r.output.find("--yes") != std::string::npos || r.output.find("the machine has") != std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out / "train"));
}

TEST(Experiment, OverridesApplyInOrderAndFlagsWin) {
  const auto e = load_experiment(kSrc + "/experiments/forest.yaml",
                                 {"limits.v_max=4", "limits.v_max=5", "seed=3", "flocking.k_rep=1.25"});
  EXPECT_EQ(e.engine.limits.v_max, 5);
  EXPECT_EQ(e.seed, 3u);
  EXPECT_EQ(e.flocking.k_rep, 1.25);
  EXPECT_EQ(e.scene.cylinders.size(), 49u);
  // The resolved YAML carries the scene inline and reloads to the same config.
  const auto dir = temp_dir("resolved");
  std::ofstream(dir / "config.yaml") << resolved_yaml(e);
  const auto back = load_experiment((dir / "config.yaml").string());
  EXPECT_EQ(resolved_yaml(back), resolved_yaml(e));
}

TEST(Experiment, InlineSceneAndMissingSceneFile) {
  const auto dir = temp_dir("inline");
  std::ofstream(dir / "a.yaml") << "scene: {starts: [[0, 0, 2]], waypoints: [[0, 9, 2]]}\npolicy: goal\n";
  EXPECT_EQ(load_experiment((dir / "a.yaml").string()).scene.starts.size(), 1u);
  std::ofstream(dir / "b.yaml") << "policy: goal\nscene: missing.yaml\n";
  try {
    load_experiment((dir / "b.yaml").string());
    FAIL() << "expected a ConfigError";
  } catch (const engine::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("b.yaml:2"), std::string::npos) << e.what();
  }
}

// A forest drawn per episode (Scene::per_episode), three seconds of goal seeking.
const std::string kDrawnForest =
    "scene:\n"
    "  name: drawn\n"
    "  per_episode: true\n"
    "  starts: [[20, -5, 3], [22, -5, 3]]\n"
    "  waypoints: [[20, 70, 3]]\n"
    "  random_forest: {enabled: true, density: [0.01, 0.02], seed: 2, keep_clear: [[21, -5, 4]]}\n"
    "policy: goal\n"
    "trajectories: true\n"
    "sensors: {gray: {width: 64, height: 32}, depth: {width: 32, height: 32}}\n"
    "sim: {t_max: 3}\n";

TEST(Cli, DrawnScenesAreWrittenPerEpisodeAndReplayAlone) {
  const auto dir = temp_dir("drawn");
  std::ofstream(dir / "exp.yaml") << kDrawnForest;
  const auto r = swarmsim("run " + (dir / "exp.yaml").string() + " --episodes 3 --seed 10 --out " + (dir / "all").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto metrics = nlohmann::json::parse(read(dir / "all" / "metrics.json"));
  std::set<std::string> forests;
  for (int seed : {10, 11, 12}) {
    const auto scene = YAML::LoadFile((dir / "all" / ("scene_" + std::to_string(seed) + ".yaml")).string());
    EXPECT_FALSE(scene["per_episode"].as<bool>());
    EXPECT_GT(scene["cylinders"].size(), 20u);
    forests.insert(read(dir / "all" / ("scene_" + std::to_string(seed) + ".yaml")));
  }
  EXPECT_EQ(forests.size(), 3u);  // every episode its own forest
  // Episode 11 alone, and the run again from its resolved config.yaml, fly the same forest.
  const auto one = swarmsim("run " + (dir / "exp.yaml").string() + " --episodes 1 --seed 11 --out " + (dir / "one").string());
  ASSERT_EQ(one.code, 0) << one.output;
  EXPECT_EQ(nlohmann::json::parse(read(dir / "one" / "metrics.json"))["episodes"][0]["digest"], metrics["episodes"][1]["digest"]);
  EXPECT_EQ(read(dir / "one" / "scene_11.yaml"), read(dir / "all" / "scene_11.yaml"));
  const auto again = swarmsim("run " + (dir / "all" / "config.yaml").string() + " --out " + (dir / "again").string());
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(read(dir / "again" / "digest.txt"), read(dir / "all" / "digest.txt"));
  // 1 thread, N threads and 2 shards agree; render shows the episode's own forest.
  const auto verify = swarmsim("verify " + (dir / "exp.yaml").string() + " --set episodes=3 --set seed=10");
  EXPECT_EQ(verify.code, 0) << verify.output;
  const auto render = swarmsim("render " + (dir / "exp.yaml").string() + " --seed 11 --step 2 --agent 0 --out " + (dir / "render").string());
  ASSERT_EQ(render.code, 0) << render.output;
  EXPECT_EQ(read(dir / "render" / "scene.yaml"), read(dir / "all" / "scene_11.yaml"));
}

// The swarm size drawn per episode: each size runs in its own lockstep batches (its own Model).
TEST(Cli, SwarmSizeRangesDrawTheSizePerEpisode) {
  const auto dir = temp_dir("drawn_size");
  std::string text = kDrawnForest;
  text.replace(text.find("  starts:"), 0,
               "  random_starts: {enabled: true, count: [2, 5], region_min: [14, -8, 3], region_max: [28, -2, 3]}\n");
  std::ofstream(dir / "exp.yaml") << text;
  const auto r = swarmsim("run " + (dir / "exp.yaml").string() + " --episodes 8 --seed 10 --out " + (dir / "all").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto metrics = nlohmann::json::parse(read(dir / "all" / "metrics.json"));
  std::set<std::size_t> sizes;
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(metrics["episodes"][k]["seed"], 10 + k);  // seed order, whatever order the sizes ran in
    const auto scene = YAML::LoadFile((dir / "all" / ("scene_" + std::to_string(10 + k) + ".yaml")).string());
    sizes.insert(scene["starts"].size());
  }
  EXPECT_GE(sizes.size(), 2u);
  EXPECT_GE(*sizes.begin(), 2u);
  EXPECT_LE(*sizes.rbegin(), 5u);
  for (int seed : {12, 15}) {  // alone, an episode draws its size and flies the same
    const auto one = swarmsim("run " + (dir / "exp.yaml").string() + " --episodes 1 --seed " + std::to_string(seed) +
                              " --out " + (dir / ("one" + std::to_string(seed))).string());
    ASSERT_EQ(one.code, 0) << one.output;
    EXPECT_EQ(nlohmann::json::parse(read(dir / ("one" + std::to_string(seed)) / "metrics.json"))["episodes"][0]["digest"],
              metrics["episodes"][seed - 10]["digest"]);
  }
  const auto verify = swarmsim("verify " + (dir / "exp.yaml").string() + " --set episodes=8 --set seed=10");
  EXPECT_EQ(verify.code, 0) << verify.output;
  std::ofstream(dir / "dagger.yaml") << "experiment: exp.yaml\n";
  const auto train = swarmsim("train " + (dir / "dagger.yaml").string() + " --out " + (dir / "train").string());
  EXPECT_EQ(train.code, 2) << train.output;
  EXPECT_NE(train.output.find("key 'scene.random_starts.count': swarmsim train steps one swarm size"), std::string::npos)
      << train.output;
}

TEST(Cli, BadSceneRangeExitsTwoNamingFileAndKey) {
  const auto dir = temp_dir("bad_range");
  std::string text = kDrawnForest;
  text.replace(text.find("[0.01, 0.02]"), 12, "[0.02, 0.01]");
  std::ofstream(dir / "exp.yaml") << text;
  const auto r = swarmsim("run " + (dir / "exp.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("exp.yaml (scene):6: key 'random_forest.density': min 0.02 exceeds max 0.01"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "config.yaml"));
}

// `--set scene.KEY=V` reaches into a scene given as a file; its messages name that file.
TEST(Experiment, SceneKeysOverrideASceneFile) {
  const std::string forest = kSrc + "/experiments/forest.yaml";
  const auto e = load_experiment(forest, {"scene.acceptance_radius=2.5"});
  EXPECT_EQ(e.scene.acceptance_radius, 2.5);
  EXPECT_EQ(e.scene.cylinders.size(), 49u);
  EXPECT_EQ(load_experiment(forest).scene.acceptance_radius, 3.0);
  // A scene file given after edits of the scene is still the one edited.
  const auto drawn = load_experiment(forest, {"scene.random_forest.density=0.005", "scene=../scenes/forest_random.yaml"});
  EXPECT_TRUE(drawn.scene.per_episode);
  EXPECT_EQ(drawn.scene.random_forest.density.hi, 0.005);
  try {
    load_experiment(forest, {"scene.random_forest.density=[0.02, 0.01]", "scene.random_forest.enabled=true"});
    ADD_FAILURE() << "a range with min above max was accepted";
  } catch (const engine::ConfigError& err) {
    const std::string msg = err.what();
    EXPECT_NE(msg.find("scenes/forest.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find("key 'random_forest.density': min 0.02 exceeds max 0.01"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace swarmsim::experiments
