// Temporary folders and tiny experiment/sweep files for the sweep, shard and collect tests.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include "experiments/commands.hpp"

namespace swarmsim::experiments::testing {

namespace fs = std::filesystem;

// A fresh folder under the build tree named after the running test.
inline fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(SWARMSIM_BINARY_DIR) / "test-tmp" / (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

inline std::string read(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

// An experiment with 3 s episodes of the cheap goal policy in the forest.
inline fs::path tiny_experiment(const fs::path& dir) {
  const fs::path p = dir / "tiny.yaml";
  write(p, "scene: " + (fs::path(SWARMSIM_SOURCE_DIR) / "scenes/forest.yaml").string() +
               "\nseed: 0\nepisodes: 1\npolicy: goal\ntrajectories: false\nsim:\n  t_max: 3.0\n");
  return p;
}

// Runs `swarmsim ARGS...` in-process through the real command registration.
inline void swarmsim(const std::vector<std::string>& args) {
  unsetenv("SLURM_ARRAY_TASK_ID");  // ctest inside an array job must still run every cell
  CLI::App app;
  app.require_subcommand(1);
  add_sweep_command(app);
  add_collect_command(app);
  add_verify_command(app);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  app.parse(reversed);
}

}  // namespace swarmsim::experiments::testing
