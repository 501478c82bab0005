// A sweep file (NUL-separated --set overrides after it): expansion, then the first cells' experiments,
// as `swarmsim sweep` checks every cell before running any.
#include <algorithm>

#include "engine/config_io.hpp"
#include "experiments/resources.hpp"
#include "experiments/sweep.hpp"
#include "tests/fuzz/fuzz_sandbox.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmsim;
  const auto parts = fuzz::split_nul(data, size);
  const std::string file = fuzz::sandbox().write("fuzz_sweep.yaml", parts[0]);
  try {
    const experiments::Sweep s =
        experiments::load_sweep(file, std::vector<std::string>(parts.begin() + 1, parts.end()));
    // A cell costs ~20 ms in this build and a sweep may hold 10,000; cells past the first few only
    // repeat the same checks on other values, so they are skipped to stay far under -timeout.
    constexpr std::size_t kCellsChecked = 16;
    experiments::RunEstimate total;
    for (std::size_t c = 0; c < std::min(s.cells.size(), kCellsChecked); ++c)
      total += experiments::estimate_run(experiments::load_cell(s, s.cells[c]));
    experiments::check_resources(total, /*confirmed=*/false);
  } catch (const engine::ConfigError&) {
  }
  return 0;
}
