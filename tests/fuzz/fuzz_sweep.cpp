// A sweep file (NUL-separated --set overrides after it): expansion, then every cell's experiment,
// as `swarmsim sweep` checks them all before running any.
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
    experiments::RunEstimate total;
    for (const auto& cell : s.cells) total += experiments::estimate_run(experiments::load_cell(s, cell));
    experiments::check_resources(total, /*confirmed=*/false);
  } catch (const engine::ConfigError&) {
  }
  return 0;
}
