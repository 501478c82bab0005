// The inputs of `swarmsim collect`: a result folder's metrics.json, then (after a NUL) its
// cell.json and (after another) its config.yaml, merged into results.csv and results.md.
#include <filesystem>

#include "engine/config_io.hpp"
#include "experiments/collect.hpp"
#include "tests/fuzz/fuzz_sandbox.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmsim;
  const auto parts = fuzz::split_nul(data, size);
  const std::filesystem::path cell = fuzz::sandbox().dir() / "collect" / "cell";
  std::filesystem::remove_all(cell);
  std::filesystem::create_directories(cell);
  const char* names[] = {"metrics.json", "cell.json", "config.yaml"};
  for (std::size_t i = 0; i < parts.size() && i < 3; ++i)
    fuzz::sandbox().write("collect/cell/" + std::string(names[i]), parts[i]);
  try {
    const auto cells = experiments::collect_cells({cell.parent_path().string()});
    experiments::results_csv(cells);
    experiments::results_markdown(cells);
  } catch (const engine::ConfigError&) {
  }
  return 0;
}
