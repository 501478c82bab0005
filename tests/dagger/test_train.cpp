#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include "dagger/dataset.hpp"
#include "dagger/training_loop.hpp"
#include "engine/config_io.hpp"
#include "experiments/experiment.hpp"
#include "experiments/runner.hpp"

namespace swarmsim::dagger {
namespace {

namespace fs = std::filesystem;

// The forest, scaled down: 2 s episodes, 180x90 gray frames, 32x32 depth, a narrow network.
struct Small {
  experiments::Experiment e;
  engine::Model m;
  TrainSetup setup;
  Small()
      : e(experiments::load_experiment(
            SWARMSIM_SOURCE_DIR "/experiments/forest.yaml",
            {"sim.t_max=2", "sensors.gray.width=180", "sensors.gray.height=90",
             "sensors.depth.width=32", "sensors.depth.height=32", "student.det_layers=[8, 8]",
             "student.det_fc=16", "student.depth_stem=4", "student.depth_blocks=[8]",
             "student.depth_conv1d=[16, 16]", "student.depth_fc=16", "student.imu_layers=[16, 16]",
             "student.imu_fc=16", "student.tcn_channels=16", "student.head_layers=[16]",
             "student.train.batch_chunks=4", "student.train.chunk_ticks=10",
             "student.train.val_fraction=0.2", "student.train.patience=100",
             "student.train.lr=3e-3"})),
        m(experiments::compile_model(e, true, false)) {
    setup.model = &m;
    setup.expert = e.expert;
    setup.student = e.student;
    setup.dagger.iterations = 1;
    setup.dagger.initial_episodes = 2;
    setup.dagger.episodes = 1;
    setup.dagger.parallel_episodes = 2;
    setup.dagger.epochs = 8;
    setup.dagger.mix.xi = 1.0;
    setup.experiment_yaml = experiments::resolved_yaml(e);
    setup.dagger_yaml = engine::write_config(setup.dagger);
  }
};

fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::path(SWARMSIM_BINARY_DIR) / "test_out" / name;
  fs::remove_all(p);
  return p;
}

struct Stop {};

TEST(Train, EndToEndLossDecreasesResumeAndThreadsGiveTheSameWeights) {
  Small s;
  omp_set_num_threads(2);
  s.setup.threads = 2;
  std::vector<RoundReport> reports;
  const fs::path full = fresh_dir("train_full");
  const policies::Weights w = train_dagger(s.setup, full.string(), false,
                                           [&](const RoundReport& r) { reports.push_back(r); });
  ASSERT_EQ(reports.size(), 3u);  // expert rollouts, one DAgger iteration, the final training
  EXPECT_TRUE(reports[0].collected && !reports[0].trained);
  EXPECT_EQ(reports[0].collect.student_steps, 0);
  EXPECT_EQ(reports[0].collect.agent_steps, 2 * 5 * 20);
  EXPECT_TRUE(reports[1].collected && reports[1].trained);
  EXPECT_EQ(reports[1].aggregate, 3 * 5 * 20);
  EXPECT_TRUE(reports[2].trained && !reports[2].collected);
  for (int r : {1, 2}) {
    const auto& loss = reports[r].train.train_loss;
    ASSERT_GE(loss.size(), 2u);
    EXPECT_LT(loss.back(), 0.8 * loss.front()) << "round " << r;
  }
  EXPECT_TRUE(fs::exists(full / "student.weights"));
  EXPECT_TRUE(fs::exists(full / "config.yaml"));
  EXPECT_EQ(load_sequences(full.string(), 1).size(), 15u);
  const std::string digest = weights_digest(w);
  const policies::Weights saved = policies::load_weights((full / "student.weights").string());
  EXPECT_EQ(digest, weights_digest(saved));
  ASSERT_TRUE(saved.frames);  // the cameras it was trained on, checked by every later eval
  EXPECT_EQ(engine::write_config(*saved.frames), engine::write_config(policies::frames_of(s.m.cfg.sensors)));

  // A second start into the same folder must not clobber it.
  EXPECT_THROW(train_dagger(s.setup, full.string(), false), engine::ConfigError);

  // Interrupted after the DAgger iteration (plus a stale temporary file), then resumed.
  const fs::path cut = fresh_dir("train_resumed");
  EXPECT_THROW(train_dagger(s.setup, cut.string(), false,
                            [](const RoundReport& r) { if (r.round == 1) throw Stop{}; }),
               Stop);
  std::ofstream(cut / "data" / "iter_1.h5.tmp") << "half a file";
  int resumed_rounds = 0;
  const policies::Weights w_resumed =
      train_dagger(s.setup, cut.string(), true, [&](const RoundReport&) { ++resumed_rounds; });
  EXPECT_EQ(resumed_rounds, 1);
  EXPECT_EQ(weights_digest(w_resumed), digest);

  // One thread: the same weights.
  omp_set_num_threads(1);
  s.setup.threads = 1;
  const fs::path one = fresh_dir("train_one_thread");
  EXPECT_EQ(weights_digest(train_dagger(s.setup, one.string(), false)), digest);
  omp_set_num_threads(2);

  // A refit trains one fresh student on every dataset of the run, with the run's weighting.
  s.setup.dagger.takeover_weight = 5;
  RefitReport refit;
  const fs::path re = fresh_dir("train_refit");
  const policies::Weights w_refit = refit_student(s.setup, full.string(), re.string(), nullptr, &refit);
  EXPECT_EQ(refit.iterations, 2);
  EXPECT_EQ(refit.aggregate, 3 * 5 * 20);
  EXPECT_LT(refit.train.train_loss.back(), 0.8 * refit.train.train_loss.front());
  policies::StudentConfig cfg = s.setup.student;
  cfg.train.epochs = s.setup.dagger.epochs;
  policies::Trainer fresh(cfg, s.m.cfg.limits.v_max);
  fresh.fit(load_sequences(full.string(), 1, {5, 0}), 2);
  EXPECT_EQ(weights_digest(w_refit), weights_digest(fresh.weights()));
  EXPECT_EQ(weights_digest(policies::load_weights((re / "student.weights").string())), weights_digest(w_refit));
  EXPECT_TRUE(policies::load_weights((re / "student.weights").string()).frames);
  EXPECT_THROW(refit_student(s.setup, full.string(), re.string()), engine::ConfigError);  // never overwrites
  // Given a start, the refit fine-tunes it: training continues from the run's final student.
  RefitReport tuned;
  const fs::path tuned_dir = fresh_dir("train_refit_start");
  const policies::Weights w_tuned = refit_student(s.setup, full.string(), tuned_dir.string(), &w, &tuned);
  policies::Weights start = w;
  start.config.train = cfg.train;
  policies::Trainer continued(std::move(start));
  continued.fit(load_sequences(full.string(), 1, {5, 0}), 2);
  EXPECT_EQ(weights_digest(w_tuned), weights_digest(continued.weights()));
  EXPECT_EQ(YAML::LoadFile((re / "refit.yaml").string())["start_digest"].as<std::string>(), "fresh");
  EXPECT_EQ(YAML::LoadFile((tuned_dir / "refit.yaml").string())["start_digest"].as<std::string>(), digest);
  EXPECT_LT(tuned.train.train_loss.front(), refit.train.train_loss.front());
  EXPECT_THROW(refit_student(s.setup, (full / "nothing").string(), fresh_dir("train_refit_none").string()),
               engine::ConfigError);
  s.setup.dagger.takeover_weight = 1;

  // A finished run extended by one more iteration equals a run started with two; its last
  // round's training is kept, so the extension trains twice and collects once.
  s.setup.dagger.iterations = 2;
  s.setup.dagger_yaml = engine::write_config(s.setup.dagger);
  const std::string two = weights_digest(train_dagger(s.setup, fresh_dir("train_two").string(), false));
  std::vector<RoundReport> extended;
  EXPECT_EQ(weights_digest(train_dagger(s.setup, full.string(), true,
                                        [&](const RoundReport& r) { extended.push_back(r); })),
            two);
  ASSERT_EQ(extended.size(), 2u);
  EXPECT_TRUE(extended[0].collected && !extended[0].trained);
  EXPECT_TRUE(extended[1].trained && !extended[1].collected);
  EXPECT_EQ(load_sequences(full.string(), 2).size(), 20u);
  EXPECT_NE(two, digest);
  // ... but a run is never shortened.
  s.setup.dagger.iterations = 1;
  s.setup.dagger_yaml = engine::write_config(s.setup.dagger);
  EXPECT_THROW(train_dagger(s.setup, full.string(), true), engine::ConfigError);

  // Resuming with another configuration is refused.
  s.setup.dagger.epochs = 3;
  s.setup.dagger_yaml = engine::write_config(s.setup.dagger);
  EXPECT_THROW(train_dagger(s.setup, cut.string(), true), engine::ConfigError);
}

}  // namespace
}  // namespace swarmsim::dagger
