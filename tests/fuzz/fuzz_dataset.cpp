// A DAgger dataset (DIR/data/iter_0.h5), as --resume and --refit read it back into sequences.
#include <filesystem>

#include "dagger/dataset.hpp"
#include "engine/config_io.hpp"
#include "tests/fuzz/fuzz_sandbox.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmsim;
  const std::string run = (fuzz::sandbox().dir() / "run").string();
  std::filesystem::create_directories(run + "/data");
  fuzz::sandbox().write("run/data/iter_0.h5", {reinterpret_cast<const char*>(data), size});
  try {
    dagger::load_sequences(run, 0);
  } catch (const engine::ConfigError&) {
  }
  return 0;
}
