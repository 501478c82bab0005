// An RL actor file, as `--policy rl:FILE` reads it: the loader, then the network built from it
// and one action (every shape the file claims must fit). The trailing checksum is recomputed
// over the mutated bytes, so the fuzzer reaches the parser behind it.
#include <vector>

#include "engine/config_io.hpp"
#include "policies/rl_actor.hpp"
#include "tests/fuzz/fuzz_sandbox.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmsim;
  const std::string file = fuzz::sandbox().write("fuzz.actor", fuzz::with_checksum(data, size));
  try {
    const policies::ActorNetwork net(policies::load_actor(file));
    const std::vector<float> features(static_cast<std::size_t>(net.inputs()), 0.5f);
    net(features.data());
  } catch (const engine::ConfigError&) {
  }
  return 0;
}
