// A student weight file, as `--policy student:FILE` reads it: the loader, then the student built
// from it (the network must accept every parameter the file carries). The trailing checksum is
// recomputed over the mutated bytes, so the fuzzer reaches the parser behind it.

#include "engine/config_io.hpp"
#include "policies/student.hpp"
#include "policies/weights.hpp"
#include "tests/fuzz/fuzz_sandbox.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmsim;
  const std::string file = fuzz::sandbox().write("fuzz.weights", fuzz::with_checksum(data, size));
  try {
    const policies::Weights w = policies::load_weights(file);
    policies::StudentPolicy student(w);
  } catch (const engine::ConfigError&) {
  }
  return 0;
}
