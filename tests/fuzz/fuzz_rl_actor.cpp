// An RL actor file, as `--policy rl:FILE` reads it: the loader, then the network built from it
// and one action (every shape the file claims must fit). The trailing checksum is recomputed
// over the mutated bytes, so the fuzzer reaches the parser behind it.
#include <xxhash.h>

#include <cstring>
#include <vector>

#include "engine/config_io.hpp"
#include "policies/rl_actor.hpp"
#include "tests/fuzz/fuzz_sandbox.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmsim;
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 8) {
    const std::uint64_t sum = XXH3_64bits(bytes.data(), bytes.size() - 8);
    std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
  }
  const std::string file = fuzz::sandbox().write("fuzz.actor", bytes);
  try {
    const policies::ActorNetwork net(policies::load_actor(file));
    const std::vector<float> features(static_cast<std::size_t>(net.inputs()), 0.5f);
    net(features.data());
  } catch (const engine::ConfigError&) {
  }
  return 0;
}
