// Sharding: --shard and the Slurm array variables partition the cells, and a sharded sweep gives
// the same merged results and digests as one process; reruns skip finished cells.
#include "experiments/shard.hpp"

#include <map>
#include <set>

#include <gtest/gtest.h>

#include "engine/config_io.hpp"
#include "experiments/collect.hpp"
#include "experiments/slurm.hpp"
#include "experiments/sweep.hpp"
#include "sweep_fixtures.hpp"

namespace swarmsim::experiments {
namespace {

using engine::ConfigError;
using testing::read;
using testing::swarmsim;
using testing::test_dir;
using testing::tiny_experiment;
using testing::write;
namespace fs = std::filesystem;

Getenv fake_env(std::map<std::string, std::string> vars) {
  auto shared = std::make_shared<std::map<std::string, std::string>>(std::move(vars));
  return [shared](const char* name) -> const char* {
    const auto it = shared->find(name);
    return it == shared->end() ? nullptr : it->second.c_str();
  };
}

TEST(Shard, ParsesKOverN) {
  const Shard s = parse_shard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  for (const char* bad : {"5/5", "1/0", "-1/3", "1", "a/b", "1/2/3", ""}) EXPECT_THROW(parse_shard(bad), ConfigError) << bad;
}

TEST(Shard, PartitionsAreDisjointAndCoverEveryCell) {
  for (int n = 1; n <= 6; ++n) {
    std::vector<int> owner(23, -1);
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < 23; ++i)
        if (Shard{k, n}.owns(i)) {
          EXPECT_EQ(owner[i], -1) << "cell " << i << " in two shards of " << n;
          owner[i] = k;
        }
    for (int i = 0; i < 23; ++i) EXPECT_EQ(owner[i], i % n);
  }
}

TEST(Shard, SlurmArrayVariables) {
  EXPECT_FALSE(slurm_array_shard(fake_env({})).has_value());
  auto s = slurm_array_shard(fake_env({{"SLURM_ARRAY_TASK_ID", "5"}, {"SLURM_ARRAY_TASK_MIN", "3"},
                                       {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->index, 2);
  EXPECT_EQ(s->count, 4);
  s = slurm_array_shard(fake_env({{"SLURM_ARRAY_TASK_ID", "6"}, {"SLURM_ARRAY_TASK_MIN", "0"},
                                  {"SLURM_ARRAY_TASK_STEP", "3"}, {"SLURM_ARRAY_TASK_COUNT", "3"}}));
  EXPECT_EQ(s->index, 2);
  EXPECT_THROW(slurm_array_shard(fake_env({{"SLURM_ARRAY_TASK_ID", "1"}})), ConfigError);
  EXPECT_THROW(slurm_array_shard(fake_env({{"SLURM_ARRAY_TASK_ID", "9"}, {"SLURM_ARRAY_TASK_COUNT", "4"}})), ConfigError);
  EXPECT_THROW(slurm_array_shard(fake_env({{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "4"}})), ConfigError);

  const MpiSession mpi;  // one process: the array shard passes through unchanged
  const Shard e = environment_shard(fake_env({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "3"}}), mpi);
  EXPECT_EQ(e.index, 1);
  EXPECT_EQ(e.count, 3);
  EXPECT_EQ(environment_shard(fake_env({}), mpi).count, 1);
}

// results.csv without the wall-time column, which is the only thing allowed to differ.
std::string without_wall_time(const std::string& csv) {
  std::string out;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    f.erase(f.end() - 2);
    for (const auto& x : f) out += x + ",";
    out += "\n";
  }
  return out;
}

TEST(Shard, ShardedSweepMatchesOneProcessAndResumes) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "s.yaml", "base: tiny.yaml\nset: {episodes: 2}\ngrid:\n  policy: [goal, flocking]\n  seed: [0, 5]\n");
  const std::string sweep = (dir / "s.yaml").string();
  swarmsim({"sweep", sweep, "--out", (dir / "one").string()});
  swarmsim({"sweep", sweep, "--out", (dir / "three").string(), "--shard", "1/3"});
  // Of the 4 cells, shard 1 of 3 owns cell 1 only.
  EXPECT_TRUE(fs::exists(dir / "three/policy-goal__seed-5/metrics.json"));
  EXPECT_FALSE(fs::exists(dir / "three/policy-goal__seed-0"));
  EXPECT_FALSE(fs::exists(dir / "three/policy-flocking__seed-5"));
  swarmsim({"sweep", sweep, "--out", (dir / "three").string(), "--shard", "0/3"});
  swarmsim({"sweep", sweep, "--out", (dir / "three").string(), "--shard", "2/3"});

  const auto one = collect_cells({(dir / "one").string()});
  const auto three = collect_cells({(dir / "three").string()});
  ASSERT_EQ(one.size(), 4u);
  ASSERT_EQ(three.size(), 4u);
  EXPECT_EQ(results_markdown(one), results_markdown(three));
  EXPECT_EQ(without_wall_time(results_csv(one)), without_wall_time(results_csv(three)));
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].index, int(i));
    EXPECT_EQ(read(fs::path(one[i].dir) / "digest.txt"), read(fs::path(three[i].dir) / "digest.txt"));
    EXPECT_EQ(read(fs::path(one[i].dir) / "config.yaml"), read(fs::path(three[i].dir) / "config.yaml"));
  }
  EXPECT_EQ(one[3].episodes.size(), 2u);
  EXPECT_EQ(one[3].episodes[1].seed, 6u);

  // A rerun skips finished cells (their files stay untouched) and redoes the one whose results are gone.
  const fs::path kept = dir / "one/policy-goal__seed-0/metrics.json";
  const fs::path lost = dir / "one/policy-flocking__seed-5/metrics.json";
  const auto kept_time = fs::last_write_time(kept);
  const std::string lost_text = read(lost);
  fs::remove(lost);
  swarmsim({"sweep", sweep, "--out", (dir / "one").string()});
  EXPECT_EQ(fs::last_write_time(kept), kept_time);
  ASSERT_TRUE(fs::exists(lost));
  EXPECT_EQ(without_wall_time(results_csv(collect_cells({(dir / "one").string()}))),
            without_wall_time(results_csv(three)));
}

TEST(Shard, ChangedConfigReruns) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "s.yaml", "base: tiny.yaml\ngrid:\n  seed: [0, 1]\n");
  const std::string sweep = (dir / "s.yaml").string(), out = (dir / "out").string();
  swarmsim({"sweep", sweep, "--out", out});
  const auto before = collect_cells({out});
  swarmsim({"sweep", sweep, "--out", out, "--set", "sim.t_max=2"});  // same cell names, other config
  const auto after = collect_cells({out});
  ASSERT_EQ(after.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(before[i].episodes[0].metrics.sim_time_s, 3.0);
    EXPECT_DOUBLE_EQ(after[i].episodes[0].metrics.sim_time_s, 2.0);
  }
}

// A cell finished by an older build, whose config.yaml lacks keys added since (at their defaults),
// is still finished; one whose stored value differs from the cell's is not.
TEST(Shard, ConfigWithoutNewerKeysAtTheirDefaultsIsStillDone) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "s.yaml", "base: tiny.yaml\ngrid:\n  seed: [0, 1]\n");
  const std::string sweep = (dir / "s.yaml").string(), out = (dir / "out").string();
  swarmsim({"sweep", sweep, "--out", out});
  const fs::path older = fs::path(out) / "seed-0" / "config.yaml", changed = fs::path(out) / "seed-1" / "config.yaml";
  std::string text = read(older);
  const std::string key = "  w_agent: 0\n";
  ASSERT_NE(text.find(key), std::string::npos) << text;
  write(older, text.erase(text.find(key), key.size()));
  text = read(changed);
  write(changed, text.replace(text.find(key), key.size(), "  w_agent: 1\n"));
  ::testing::internal::CaptureStdout();
  swarmsim({"sweep", sweep, "--out", out, "--dry-run"});
  const std::string status = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(status.find("seed-0  done"), std::string::npos) << status;
  EXPECT_NE(status.find("seed-1  stale"), std::string::npos) << status;
}

// --reuse copies a finished cell of another sweep whose config is this cell's, byte for byte
// (wall times included, so it did not run again), and runs the rest.
TEST(Shard, ReuseCopiesFinishedCellsWithTheSameConfig) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "a.yaml", "base: tiny.yaml\ngrid:\n  seed: [0, 1]\n");
  write(dir / "b.yaml", "base: tiny.yaml\ngrid:\n  sim.t_max: [3]\n  seed: [1, 2]\n");  // 3 s is tiny's own
  swarmsim({"sweep", (dir / "a.yaml").string(), "--out", (dir / "studies/a").string()});
  const std::string b = (dir / "b.yaml").string(), out = (dir / "b").string(), studies = (dir / "studies").string();
  ::testing::internal::CaptureStdout();
  swarmsim({"sweep", b, "--out", out, "--reuse", studies, "--dry-run"});
  const std::string listing = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(listing.find("sim.t_max-3__seed-1  todo, copy of"), std::string::npos) << listing;
  EXPECT_NE(listing.find("sim.t_max-3__seed-2  todo\n"), std::string::npos) << listing;
  swarmsim({"sweep", b, "--out", out, "--reuse", studies});
  const fs::path from = dir / "studies/a/seed-1", to = dir / "b/sim.t_max-3__seed-1";
  for (const char* f : {"metrics.json", "digest.txt", "config.yaml"}) EXPECT_EQ(read(to / f), read(from / f)) << f;
  EXPECT_NE(read(to / "cell.json").find("sim.t_max-3__seed-1"), std::string::npos);
  const auto cells = collect_cells({out});
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_EQ(cells[1].episodes.at(0).seed, 2u);
  EXPECT_NE(read(dir / "b/sim.t_max-3__seed-2/digest.txt"), read(to / "digest.txt"));
  EXPECT_THROW(swarmsim({"sweep", b, "--out", out, "--reuse", (dir / "nothere").string()}), CLI::ValidationError);
}

TEST(Shard, FailingCellDoesNotStopTheOthers) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "s.yaml", "base: tiny.yaml\ngrid:\n  policy: ['student:nothere.weights', goal]\n");
  try {
    swarmsim({"sweep", (dir / "s.yaml").string(), "--out", (dir / "out").string()});
    FAIL() << "a failed cell must fail the command";
  } catch (const CommandFailed& e) {
    EXPECT_EQ(e.code, 1);
    EXPECT_NE(std::string(e.what()).find("policy-student-nothere.weights"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(dir / "out/policy-goal/metrics.json"));
  EXPECT_FALSE(fs::exists(dir / "out/policy-student-nothere.weights/metrics.json"));
  EXPECT_NE(read(dir / "out/policy-student-nothere.weights/error.txt").find("nothere.weights"), std::string::npos);
}

TEST(Shard, VerifyFindsIdenticalDigests) {
  const auto dir = test_dir();
  const auto exp = tiny_experiment(dir);
  ::testing::internal::CaptureStdout();
  swarmsim({"verify", exp.string(), "--episodes", "3", "--policy", "flocking"});
  const std::string report = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(report.find("verify: OK, 3 episode(s), identical digests in 3 runs"), std::string::npos) << report;
  EXPECT_NE(report.find("verify: 2 shards"), std::string::npos) << report;
}

TEST(Shard, DryRunWritesNothing) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "s.yaml", "base: tiny.yaml\ngrid:\n  seed: range(0,3)\n");
  ::testing::internal::CaptureStdout();
  swarmsim({"sweep", (dir / "s.yaml").string(), "--out", (dir / "out").string(), "--dry-run"});
  const std::string listing = ::testing::internal::GetCapturedStdout();
  EXPECT_FALSE(fs::exists(dir / "out"));
  for (const char* name : {"[0] seed-0  todo", "[1] seed-1  todo", "[2] seed-2  todo"})
    EXPECT_NE(listing.find(name), std::string::npos) << listing;
}

TEST(Shard, CellsFilterSelectsByName) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "s.yaml", "base: tiny.yaml\ngrid:\n  policy: [goal, flocking]\n  seed: [0, 1]\n");
  swarmsim({"sweep", (dir / "s.yaml").string(), "--out", (dir / "out").string(), "--cells", "^policy-goal"});
  EXPECT_TRUE(fs::exists(dir / "out/policy-goal__seed-1/metrics.json"));
  EXPECT_FALSE(fs::exists(dir / "out/policy-flocking__seed-0"));
  EXPECT_THROW(swarmsim({"sweep", (dir / "s.yaml").string(), "--out", (dir / "out").string(), "--cells", "nomatch"}),
               ConfigError);
}

TEST(Shard, SlurmScriptRunsTheSweepPerArrayTask) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "s.yaml", "name: tiny sweep\nbase: tiny.yaml\ngrid:\n  seed: range(0,6)\n");
  swarmsim({"sweep", (dir / "s.yaml").string(), "--out", (dir / "out").string(), "--slurm", "--slurm-tasks", "4",
            "--threads", "2", "--set", "sim.t_max=2", "--slurm-option=--partition=short"});
  const std::string script = read(dir / "out/sweep.sbatch");
  for (const std::string& line : std::vector<std::string>{
           "#!/bin/bash\n", "#SBATCH --job-name=swarmsim-tiny-sweep\n", "#SBATCH --array=0-3\n",
        "#SBATCH --cpus-per-task=2\n", "#SBATCH --partition=short\n",
        "#SBATCH --output=" + fs::absolute(dir / "out").lexically_normal().string() + "/slurm-%A_%a.out\n",
        " 'sweep' '" + fs::absolute(dir / "s.yaml").lexically_normal().string() + "' '--out' '",
        "'--set' 'sim.t_max=2'\n"})
    EXPECT_NE(script.find(line), std::string::npos) << "missing " << line << " in\n" << script;
  EXPECT_EQ(script.find("--shard"), std::string::npos);  // the task's shard comes from the environment
  EXPECT_FALSE(fs::exists(dir / "out/seed-0"));          // writing the script runs nothing
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
}

}  // namespace
}  // namespace swarmsim::experiments
