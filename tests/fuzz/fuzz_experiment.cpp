// An experiment file through the whole validation, as `swarmsim run` and the Python module's
// Experiment(path, overrides) take it: the YAML, then NUL-separated "dotted.key=value" overrides
// (the CLI's --set; the module turns its dict into the same strings), then the model compile.
// The resolved config must load again to itself.
#include <cstdlib>

#include "engine/config_io.hpp"
#include "experiments/experiment.hpp"
#include "experiments/resources.hpp"
#include "experiments/runner.hpp"
#include "tests/fuzz/fuzz_sandbox.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmsim;
  const auto parts = fuzz::split_nul(data, size);
  const std::string file = fuzz::sandbox().write("fuzz_input.yaml", parts[0]);
  const std::vector<std::string> overrides(parts.begin() + 1, parts.end());
  try {
    const experiments::Experiment e = experiments::load_experiment(file, overrides);
    const std::string resolved = experiments::resolved_yaml(e);
    const std::string again = fuzz::sandbox().write("fuzz_resolved.yaml", resolved);
    if (experiments::resolved_yaml(experiments::load_experiment(again)) != resolved) std::abort();
    experiments::check_resources(experiments::estimate_run(e), /*confirmed=*/false);
    experiments::compile_model(e, /*policy_reads_frames=*/false, /*gray_read=*/false);
  } catch (const engine::ConfigError&) {
  }
  return 0;
}
