// Sweep files: grid expansion, range(), zip, override precedence, cell names and clear errors.
#include "experiments/sweep.hpp"

#include <gtest/gtest.h>

#include "engine/config_io.hpp"
#include "sweep_fixtures.hpp"

namespace swarmsim::experiments {
namespace {

using engine::ConfigError;
using testing::test_dir;
using testing::tiny_experiment;
using testing::write;
namespace fs = std::filesystem;

// The ConfigError message of load_sweep (and of loading every cell), or "" when it loads.
std::string sweep_error(const fs::path& file, const std::vector<std::string>& overrides = {}) {
  try {
    const Sweep s = load_sweep(file.string(), overrides);
    for (const auto& c : s.cells) load_cell(s, c);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Sweep, GridIsCartesianProductWithLastKeyFastest) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "s.yaml", "base: tiny.yaml\ngrid:\n  policy: [goal, flocking]\n  sim.t_max: [3, 4.5, 6]\n");
  const Sweep s = load_sweep((dir / "s.yaml").string());
  ASSERT_EQ(s.cells.size(), 6u);
  EXPECT_EQ(s.axes, (std::vector<std::string>{"policy", "sim.t_max"}));
  const std::vector<std::string> names{"policy-goal__sim.t_max-3",     "policy-goal__sim.t_max-4.5",
                                       "policy-goal__sim.t_max-6",     "policy-flocking__sim.t_max-3",
                                       "policy-flocking__sim.t_max-4.5", "policy-flocking__sim.t_max-6"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(s.cells[i].index, int(i));
    EXPECT_EQ(s.cells[i].name, names[i]);
  }
  const Experiment e = load_cell(s, s.cells[4]);
  EXPECT_EQ(e.policy, "flocking");
  EXPECT_DOUBLE_EQ(e.engine.sim.t_max, 4.5);
  EXPECT_EQ(s.cells[4].keys, (std::vector<std::pair<std::string, std::string>>{{"policy", "flocking"}, {"sim.t_max", "4.5"}}));
}

TEST(Sweep, RangeIsHalfOpenWithOptionalStep) {
  EXPECT_EQ(parse_range("range(0,4)", "k"), (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(parse_range("range( 2 , 10, 3 )", "k"), (std::vector<std::int64_t>{2, 5, 8}));
  EXPECT_EQ(parse_range("range(-2,0)", "k"), (std::vector<std::int64_t>{-2, -1}));
  for (const char* bad : {"range(5,2)", "range(3,3)", "range(a,b)", "range(0,3,0)", "range(0.5,3)", "range(0)"})
    EXPECT_THROW(parse_range(bad, "k"), ConfigError) << bad;
  EXPECT_EQ(parse_range("range(0,10000)", "k").size(), kMaxSweepCells);
  EXPECT_THROW(parse_range("range(0,10001)", "k"), ConfigError);
  // Found by tests/fuzz/fuzz_sweep (corpus/sweep/range_past_int64): std::stoll's out_of_range escaped.
  EXPECT_THROW(parse_range("range(2,88888888888888888888,2)", "k"), ConfigError);
  EXPECT_EQ(parse_range("range(-9000000000000000000,9000000000000000000,9000000000000000000)", "k"),
            (std::vector<std::int64_t>{-9000000000000000000, 0}))
      << "b - a overflows int64";
  EXPECT_EQ(parse_range("range(9223372036854775805,9223372036854775807,3)", "k"),
            (std::vector<std::int64_t>{9223372036854775805}));

  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "s.yaml", "base: tiny.yaml\ngrid:\n  seed: range(10,15)\n");
  const Sweep s = load_sweep((dir / "s.yaml").string());
  ASSERT_EQ(s.cells.size(), 5u);
  EXPECT_EQ(s.cells[0].name, "seed-10");
  EXPECT_EQ(load_cell(s, s.cells[3]).seed, 13u);
}

TEST(Sweep, ZipGroupsAreOneAxisEach) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "s.yaml",
        "base: tiny.yaml\ngrid:\n  sim.t_max: [3, 5]\nzip:\n  - policy: [goal, flocking, goal]\n    seed: range(7,10)\n");
  const Sweep s = load_sweep((dir / "s.yaml").string());
  ASSERT_EQ(s.cells.size(), 6u);
  EXPECT_EQ(s.cells[0].name, "sim.t_max-3__policy-goal__seed-7");
  EXPECT_EQ(s.cells[4].name, "sim.t_max-5__policy-flocking__seed-8");
  const Experiment e = load_cell(s, s.cells[5]);
  EXPECT_EQ(e.policy, "goal");
  EXPECT_EQ(e.seed, 9u);
  EXPECT_DOUBLE_EQ(e.engine.sim.t_max, 5.0);
}

TEST(Sweep, OverridePrecedenceBaseThenSetThenAxesThenCommandLine) {
  const auto dir = test_dir();
  tiny_experiment(dir);  // t_max 3, episodes 1
  write(dir / "s.yaml", "base: tiny.yaml\nset:\n  sim.t_max: 7\n  episodes: 2\ngrid:\n  seed: [1, 2]\n");
  Sweep s = load_sweep((dir / "s.yaml").string());
  Experiment e = load_cell(s, s.cells[1]);
  EXPECT_DOUBLE_EQ(e.engine.sim.t_max, 7.0);
  EXPECT_EQ(e.episodes, 2);
  EXPECT_EQ(e.seed, 2u);
  EXPECT_DOUBLE_EQ(e.engine.sim.dt_control, 0.1);  // untouched keys keep the base's value

  s = load_sweep((dir / "s.yaml").string(), {"sim.t_max=9", "sim.dt_control=0.05"});
  e = load_cell(s, s.cells[0]);
  EXPECT_DOUBLE_EQ(e.engine.sim.t_max, 9.0);
  EXPECT_DOUBLE_EQ(e.engine.sim.dt_control, 0.05);
  EXPECT_EQ(s.cells[0].name, "seed-1");  // --set does not rename cells

  EXPECT_NE(sweep_error(dir / "s.yaml", {"seed=4"}).find("is an axis"), std::string::npos);
  // Found by tests/fuzz/fuzz_sweep: an empty scene path made fs::absolute throw filesystem_error.
  EXPECT_NE(sweep_error(dir / "s.yaml", {"scene="}).find("--set scene=: not a scene file path"), std::string::npos);
}

TEST(Sweep, SceneValuesAreRelativeToTheSweepFile) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  const std::string scenes = fs::relative(fs::path(SWARMSIM_SOURCE_DIR) / "scenes", dir / "sub").string();
  write(dir / "sub/s.yaml", "base: ../tiny.yaml\ngrid:\n  scene: [" + scenes + "/forest.yaml, " + scenes +
                                "/street.yaml]\n");
  const Sweep s = load_sweep((dir / "sub/s.yaml").string());
  ASSERT_EQ(s.cells.size(), 2u);
  EXPECT_EQ(s.cells[1].name, "scene-street");
  EXPECT_EQ(load_cell(s, s.cells[1]).scene.name, "street");
  EXPECT_EQ(load_cell(s, s.cells[0]).scene.name, "forest");
}

TEST(Sweep, BaseCanBeAnAxis) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "long.yaml", "scene: " + (fs::path(SWARMSIM_SOURCE_DIR) / "scenes/street.yaml").string() +
                               "\npolicy: flocking\nsim: {t_max: 8}\n");
  write(dir / "s.yaml", "set: {episodes: 3}\nzip:\n  base: [tiny.yaml, long.yaml, long.yaml]\n  policy: [goal, goal, flocking]\n");
  const Sweep s = load_sweep((dir / "s.yaml").string());
  ASSERT_EQ(s.cells.size(), 3u);
  EXPECT_EQ(s.cells[1].name, "base-long__policy-goal");
  const Experiment e = load_cell(s, s.cells[1]);
  EXPECT_EQ(e.scene.name, "street");
  EXPECT_EQ(e.policy, "goal");
  EXPECT_DOUBLE_EQ(e.engine.sim.t_max, 8.0);
  EXPECT_EQ(e.episodes, 3);
  EXPECT_DOUBLE_EQ(load_cell(s, s.cells[0]).engine.sim.t_max, 3.0);
}

TEST(Sweep, NoAxesIsOneCellNamedBase) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  write(dir / "s.yaml", "base: tiny.yaml\n");
  const Sweep s = load_sweep((dir / "s.yaml").string());
  ASSERT_EQ(s.cells.size(), 1u);
  EXPECT_EQ(s.cells[0].name, "base");
  EXPECT_EQ(s.name, "s");
}

// The committed generalisation sweeps (issue 28) load, and keep the table's split: seeds 20-39
// and scene family 2, where the DAgger files train on seeds 1000+ in family 1.
TEST(Sweep, GeneralisationCellsAreDisjointFromTraining) {
  const std::string src = SWARMSIM_SOURCE_DIR;
  std::size_t cells = 0, drawn = 0;
  for (const char* name : {"forest", "street", "swarm"}) {
    const Sweep s = load_sweep(src + "/experiments/studies/generalisation_" + name + ".yaml");
    for (const auto& c : s.cells) {
      const Experiment e = load_cell(s, c);
      ++cells;
      EXPECT_EQ(e.seed, 20u) << c.name;
      EXPECT_EQ(e.episodes, 20) << c.name;
      EXPECT_LT(c.name.size(), 200u) << c.name;  // a folder name
      if (e.scene.random_forest.enabled) {
        EXPECT_EQ(e.scene.random_forest.seed, 2u) << c.name;
      }
      if (e.scene.random_street.enabled) {
        EXPECT_EQ(e.scene.random_street.seed, 2u) << c.name;
      }
      drawn += e.scene.per_episode;
    }
  }
  EXPECT_EQ(cells, 18u + 12u + 24u);
  EXPECT_EQ(drawn, 18u + 12u + 18u);
  for (const char* name : {"forest", "street"}) {
    const std::string dagger = src + "/experiments/dagger_" + name + "_random.yaml";
    const YAML::Node d = YAML::LoadFile(dagger);
    const Experiment e = load_experiment(src + "/experiments/" + d["experiment"].as<std::string>(),
                                         d["set"].as<std::vector<std::string>>());
    EXPECT_GE(d["seed"].as<int>(), 1000) << dagger;
    EXPECT_TRUE(e.scene.per_episode) << dagger;
    EXPECT_EQ(e.scene.random_forest.enabled ? e.scene.random_forest.seed : e.scene.random_street.seed, 1u) << dagger;
  }
}

TEST(Sweep, NamePiecesAreFilesystemSafe) {
  EXPECT_EQ(name_piece("../scenes/forest.yaml"), "forest");
  EXPECT_EQ(name_piece("student:policies/models/street.weights"), "student-street");
  EXPECT_EQ(name_piece("0.25"), "0.25");
  EXPECT_EQ(name_piece("[1, 2, 3]"), "1-2-3");
  EXPECT_EQ(name_piece("a b/c"), "c");
  EXPECT_EQ(name_piece("***"), "_");
}

TEST(Sweep, BadFilesGiveClearErrors) {
  const auto dir = test_dir();
  tiny_experiment(dir);
  auto error_of = [&](const std::string& text) {
    write(dir / "bad.yaml", text);
    return sweep_error(dir / "bad.yaml");
  };
  auto expect_error = [&](const std::string& text, const std::vector<std::string>& parts) {
    const std::string msg = error_of(text);
    ASSERT_FALSE(msg.empty()) << text;
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  };
  expect_error("base: tiny.yaml\ngrids:\n  seed: [1]\n", {"bad.yaml:2", "grids", "unknown key"});
  expect_error("grid:\n  seed: [1]\n", {"bad.yaml", "base", "missing"});
  expect_error("base: nothere.yaml\n", {"bad.yaml:1", "nothere.yaml", "does not exist"});
  expect_error("base: tiny.yaml\ngrid:\n  seed: range(5,1)\n", {"bad.yaml:3", "grid.seed", "range(5,1)"});
  expect_error("base: tiny.yaml\nzip: {seed: range(0,3)}\n", {"zip[0].seed", "quote it"});
  expect_error("base: tiny.yaml\ngrid:\n  seed: 3\n", {"grid.seed", "expected a list"});
  // Found by fuzz_sweep in CI: a million cells ran the checker out of memory before any error.
  expect_error("base: tiny.yaml\ngrid:\n  seed: range(0,10001)\n", {"grid.seed", "10001 values", "at most 10000"});
  expect_error("base: tiny.yaml\ngrid:\n  seed: range(0,200)\n  sim.t_max: range(1,100)\n  episodes: range(1,9)\n",
               {"bad.yaml", "more than 10000 cells", "(200 x 99 x ...)", "split"});
  expect_error("base: tiny.yaml\ngrid:\n  seed: []\n", {"grid.seed", "no values"});
  expect_error("base: tiny.yaml\nzip:\n  - {seed: [1, 2, 3], policy: [goal, flocking]}\n",
               {"bad.yaml:3", "policy", "has 2 values", "'seed' has 3", "equally long"});
  expect_error("base: tiny.yaml\ngrid:\n  seed: [1]\nzip:\n  - {seed: [1]}\n", {"seed", "varies in two places"});
  expect_error("base: tiny.yaml\nset:\n  seed: 1\ngrid:\n  seed: [1]\n", {"set.seed", "also varies"});
  expect_error("base: tiny.yaml\ngrid:\n  base: [tiny.yaml]\n", {"base", "varies in two places"});
  expect_error("grid:\n  base: [tiny.yaml, gone.yaml]\n", {"bad.yaml:2", "gone.yaml", "does not exist"});
  // Keys the experiment does not know are caught when the cell is loaded, naming the sweep and the cell.
  expect_error("base: tiny.yaml\ngrid:\n  sim.tmax: [1, 2]\n", {"bad.yaml", "cell 'sim.tmax-1'", "tmax"});
  expect_error("base: tiny.yaml\ngrid:\n  policy: [goal, dance]\n", {"cell 'policy-dance'", "dance"});
  expect_error("base: tiny.yaml\ngrid:\n  sim.t_max: [3, -1]\n", {"cell 'sim.t_max--1'", "t_max"});
  expect_error("base: tiny.yaml\ngrid:\n  policy: ['student:a/x.w', 'student:b/x.w']\n", {"share the folder name"});
}

}  // namespace
}  // namespace swarmsim::experiments
