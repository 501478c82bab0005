// collect: result folders -> results.csv (one row per episode, axis values as columns) and a
// Table 1 in results.md grouped by scene, policy and the non-seed axes.
#include "experiments/collect.hpp"

#include <gtest/gtest.h>

#include "engine/config_io.hpp"
#include "engine/digest.hpp"
#include "sweep_fixtures.hpp"

namespace swarmsim::experiments {
namespace {

using testing::read;
using testing::swarmsim;
using testing::test_dir;
using testing::tiny_experiment;
using testing::write;
namespace fs = std::filesystem;

EpisodeResult episode(std::uint64_t seed, double d_uav, bool success, const std::string& digest) {
  EpisodeResult r;
  r.seed = seed;
  r.metrics.d_min_uav = d_uav;
  r.metrics.d_g = 2.0;
  r.metrics.phi_order = 0.9;
  r.metrics.speed = 1.5;
  r.metrics.success = success;
  r.digest = digest;
  return r;
}

std::vector<CollectedCell> two_policies_two_seeds() {
  std::vector<CollectedCell> cells;
  int index = 0;
  for (const std::string policy : {"goal", "flocking"})
    for (const int seed : {0, 1}) {
      CollectedCell c;
      c.index = index++;
      c.name = "policy-" + policy + "__seed-" + std::to_string(seed);
      c.scene = "forest";
      c.policy = policy;
      c.keys = {{"policy", policy}, {"seed", std::to_string(seed)}, {"swarm.gain", "0.5"}};
      c.episodes = {episode(seed, policy == "goal" ? 1.0 + seed : 3.0, seed == 0, std::string(32, 'a' + c.index))};
      cells.push_back(c);
    }
  return cells;
}

TEST(Collect, CsvHasOneRowPerEpisodeWithAxisColumns) {
  const std::string csv = results_csv(two_policies_two_seeds());
  const std::string header =
      "cell,scene,policy,seed,swarm.gain,d_min_obs,d_min_uav,d_g,phi_order,speed,success,crashes,"
      "expert_failures,sim_time_s,wall_time_s,digest\n";
  ASSERT_EQ(csv.substr(0, header.size()), header);
  EXPECT_NE(csv.find("\npolicy-goal__seed-1,forest,goal,1,0.5,,2,2,0.9,1.5,0,0,0,0,0," + std::string(32, 'b') + "\n"),
            std::string::npos)
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
}

TEST(Collect, MarkdownGroupsSeedsIntoTableRows) {
  const auto cells = two_policies_two_seeds();
  const std::string md = results_markdown(cells);
  EXPECT_EQ(md.rfind(table_header(), 0), 0u);
  std::vector<EpisodeResult> goal{cells[0].episodes[0], cells[1].episodes[0]};
  std::vector<EpisodeResult> flocking{cells[2].episodes[0], cells[3].episodes[0]};
  const std::string rows = table_row("forest", "goal (swarm.gain=0.5)", goal) +
                           table_row("forest", "flocking (swarm.gain=0.5)", flocking);
  EXPECT_EQ(md.substr(table_header().size(), rows.size()), rows);
  EXPECT_NE(rows.find("1.500 ± 0.500"), std::string::npos);  // d_min_uav of goal over seeds 0 and 1
  EXPECT_NE(rows.find("| 0.50 |"), std::string::npos);       // success rate
  std::vector<std::string> digests;
  for (const auto& c : cells) digests.push_back(c.episodes[0].digest);
  EXPECT_NE(md.find("4 episodes in 4 result folders; digest of all episodes in order: " +
                    engine::combine_digests(digests)),
            std::string::npos);
}

TEST(Collect, BaseThatOnlyPicksTheSceneIsNotPartOfTheMethod) {
  auto cells = two_policies_two_seeds();
  for (auto& c : cells) c.keys.insert(c.keys.begin(), {"base", "forest.yaml"});
  EXPECT_NE(results_markdown(cells).find("| forest | goal (swarm.gain=0.5) |"), std::string::npos);
  cells[1].keys[0].second = "forest_fast.yaml";  // two bases for one scene: they must stay apart
  const std::string md = results_markdown(cells);
  EXPECT_NE(md.find("| forest | goal (base=forest.yaml, swarm.gain=0.5) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| forest | goal (base=forest_fast.yaml, swarm.gain=0.5) |"), std::string::npos) << md;
}

TEST(Collect, CommandWritesTablesFromSweepAndRunFolders) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "s.yaml", "base: tiny.yaml\ngrid:\n  policy: [flocking, goal]\n");
  swarmsim({"sweep", (dir / "s.yaml").string(), "--out", (dir / "sweep").string()});
  write(dir / "sweep/policy-goal__x/metrics.json.tmp", "half a file");  // never a result
  swarmsim({"collect", (dir / "sweep").string()});
  const std::string csv = read(dir / "sweep/results.csv");
  const auto flocking = csv.find("\npolicy-flocking,forest,flocking,0,");
  const auto goal = csv.find("\npolicy-goal,forest,goal,0,");
  ASSERT_NE(flocking, std::string::npos) << csv;
  ASSERT_NE(goal, std::string::npos) << csv;
  EXPECT_LT(flocking, goal);  // sweep order, not alphabetical
  const std::string md = read(dir / "sweep/results.md");
  EXPECT_NE(md.find("| forest | flocking |"), std::string::npos) << md;
  EXPECT_NE(md.find("| forest | goal |"), std::string::npos) << md;

  // Several folders, one of them a plain run folder, merged into --out.
  fs::copy(dir / "sweep/policy-goal", dir / "run");
  fs::remove(dir / "run/cell.json");
  swarmsim({"collect", (dir / "sweep").string(), (dir / "run").string(), "--out", (dir / "merged").string()});
  EXPECT_NE(read(dir / "merged/results.csv").find("\nrun,forest,goal,0,"), std::string::npos);
  EXPECT_NE(read(dir / "merged/results.md").find("3 episodes in 3 result folders"), std::string::npos);
  EXPECT_THROW(swarmsim({"collect", (dir / "nothere").string()}), engine::ConfigError);
}

}  // namespace
}  // namespace swarmsim::experiments
