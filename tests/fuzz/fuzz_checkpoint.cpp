// The resume state of `swarmsim train --resume`: DIR/checkpoint.yaml (the input) against a run
// folder made once, holding the tiny DAgger run's config.yaml and dagger.yaml, one dataset and
// one weight file, all read back and cross-checked by dagger::open_run.
#include <filesystem>
#include <vector>

#include "dagger/dataset.hpp"
#include "dagger/training_loop.hpp"
#include "engine/config_io.hpp"
#include "experiments/runner.hpp"
#include "policies/nn/trainer.hpp"
#include "tests/fuzz/fuzz_sandbox.hpp"

namespace {

using namespace swarmsim;
namespace fs = std::filesystem;

struct Run {
  dagger::DaggerConfig dc;
  experiments::Experiment e;
  engine::Model m;
  dagger::TrainSetup setup;
  std::string dir;

  static dagger::DaggerConfig dagger_file() {
    const std::string file = SWARMSIM_SOURCE_DIR "/tests/experiments/tiny_dagger.yaml";
    return engine::read_config<dagger::DaggerConfig>(engine::load_yaml_file(file), file);
  }

  Run()
      : dc(dagger_file()),
        e(experiments::load_experiment(SWARMSIM_SOURCE_DIR "/tests/experiments/" + dc.experiment, dc.set)),
        m(experiments::compile_model(e, true, false)) {
    setup.dagger = dc;
    setup.model = &m;
    setup.expert = e.expert;
    setup.student = e.student;
    setup.experiment_yaml = experiments::resolved_yaml(e);
    setup.dagger_yaml = engine::write_config(setup.dagger);
    dir = (fuzz::sandbox().dir() / "train").string();
    dagger::open_run(setup, dir, false);
    dagger::IterationData it;
    it.depth_height = e.student.depth_height;
    it.depth_width = e.student.depth_width;
    dagger::Demo d;
    const std::vector<float> depth(std::size_t(it.depth_height * it.depth_width), 5.0f), imu(engine::kImuSize, 0.1f);
    for (int t = 0; t < 12; ++t) {
      d.seq.push_back({{}, depth, imu}, engine::Vec3(1, 0, 0));
      d.executed_expert.push_back(1);
    }
    it.demos.push_back(d);
    dagger::write_iteration(dir, it);
    const policies::Trainer trainer(e.student, m.cfg.limits.v_max, policies::frames_of(m.cfg.sensors));
    policies::save_weights(dir + "/checkpoints/round_1.weights", trainer.weights());
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Run run;
  fuzz::sandbox().write("train/checkpoint.yaml", {reinterpret_cast<const char*>(data), size});
  try {
    dagger::open_run(run.setup, run.dir, /*resume=*/true);
  } catch (const engine::ConfigError&) {
  }
  return 0;
}
