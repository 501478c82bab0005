// A scene file: the loader's validation and random-forest expansion, then the model compile
// (obstacle index) under the default engine settings.
#include "engine/config.hpp"
#include "engine/config_io.hpp"
#include "engine/model.hpp"
#include "scenes/scene_loader.hpp"
#include "tests/fuzz/fuzz_sandbox.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmsim;
  const std::string file = fuzz::sandbox().write("fuzz_scene.yaml", {reinterpret_cast<const char*>(data), size});
  try {
    const engine::Scene s = scenes::load_scene(file);
    engine::compile(engine::EngineConfig{}, s, /*policy_reads_frames=*/false);
  } catch (const engine::ConfigError&) {
  }
  return 0;
}
