#include <gtest/gtest.h>

#include "dagger/recorder.hpp"
#include "dagger/mixing.hpp"
#include "dagger_fixtures.hpp"
#include "policies/student_config.hpp"

namespace swarmsim::dagger {
namespace {

using engine::Vec3;
using testing::small_model;
using testing::StubExpert;
using testing::StubStudent;

TEST(Mixing, CollisionPredictedTowardsATreeNotAway) {
  engine::Cylinder tree;
  tree.x = 3.0;
  tree.y = 0.0;
  tree.radius = 0.5;
  const engine::Model m = small_model(1.0, {tree});
  engine::Data d = engine::make_data(m, 1);
  MixConfig mix;
  EXPECT_TRUE(predicts_collision(mix, m, d, 0, Vec3(2, 0, 0)));   // reaches the trunk in ~1.3 s
  EXPECT_FALSE(predicts_collision(mix, m, d, 0, Vec3(-2, 0, 0)));
  EXPECT_FALSE(predicts_collision(mix, m, d, 2, Vec3(2, 0, 0)));  // 6 m to the side
  mix.horizon = 0.3;                                               // too short to get there
  EXPECT_FALSE(predicts_collision(mix, m, d, 0, Vec3(2, 0, 0)));
}

TEST(Mixing, CollisionPredictedWithNeighboursAndGround) {
  const engine::Model m = small_model();
  engine::Data d = engine::make_data(m, 1);
  MixConfig mix;
  EXPECT_TRUE(predicts_collision(mix, m, d, 0, Vec3(0, 3, 0)));   // into agent 1, 3 m away
  EXPECT_FALSE(predicts_collision(mix, m, d, 0, Vec3(0, 0, -3)));  // 5 m up: ~3.4 m in 1.5 s
  d.pos[0].z() = 3.0;
  EXPECT_TRUE(predicts_collision(mix, m, d, 0, Vec3(0, 0, -3)));   // 3 m up: the ground
  d.pos[0].z() = 5.0;
  d.vel[1] = Vec3(0, 3, 0);                                       // agent 1 moves away as fast
  EXPECT_FALSE(predicts_collision(mix, m, d, 0, Vec3(0, 3, 0)));
}

TEST(Mixing, SwitchRuleFollowsXiAndCollisions) {
  engine::Cylinder tree;
  tree.x = 3.0;
  tree.radius = 0.5;
  const engine::Model m = small_model(1.0, {tree});
  const engine::Data d = engine::make_data(m, 1);
  MixConfig mix;
  mix.xi = 0.5;
  const Vec3 a_exp(0, -1, 0);
  EXPECT_FALSE(expert_executes(mix, 1.0, 1, m, d, 2, Vec3(0, -1.3, 0), a_exp));  // gap 0.3 < xi
  EXPECT_TRUE(expert_executes(mix, 1.0, 1, m, d, 2, Vec3(0, -1.6, 0), a_exp));   // gap 0.6
  EXPECT_TRUE(expert_executes(mix, 0.0, 0, m, d, 2, Vec3(0, -1.0, 0), a_exp));   // iteration 0
  // Agent 0 faces the tree: a student action close to the expert's still loses if it collides.
  EXPECT_TRUE(expert_executes(mix, 1.0, 1, m, d, 0, Vec3(2.0, 0, 0), Vec3(2.2, 0, 0)));
  EXPECT_FALSE(expert_executes(mix, 1.0, 1, m, d, 0, Vec3(-2.0, 0, 0), Vec3(-2.2, 0, 0)));
}

TEST(Mixing, BetaRuleDrawsTheExpertWithProbabilityBeta) {
  const engine::Model m = small_model();
  engine::Data d = engine::make_data(m, 7);
  MixConfig mix;
  mix.rule = MixRule::kBeta;
  const Vec3 a(1, 0, 0);  // identical actions: only the coin decides
  for (double beta : {0.0, 0.3, 1.0}) {
    int expert = 0;
    const int n = 4000;
    for (int t = 0; t < n; ++t) {
      d.step = t;
      expert += expert_executes(mix, beta, 2, m, d, t % 3, a, a);
    }
    EXPECT_NEAR(double(expert) / n, beta, 0.03) << beta;
  }
  // The same key gives the same draw; another iteration gives other draws.
  d.step = 11;
  int same = 0, other_iter = 0;
  for (int t = 0; t < 200; ++t) {
    d.step = t;
    same += expert_executes(mix, 0.5, 2, m, d, 0, a, a) == expert_executes(mix, 0.5, 2, m, d, 0, a, a);
    other_iter += expert_executes(mix, 0.5, 2, m, d, 0, a, a) == expert_executes(mix, 0.5, 3, m, d, 0, a, a);
  }
  EXPECT_EQ(same, 200);
  EXPECT_LT(other_iter, 150);
}

TEST(Collector, StudentCloseToTheExpertIsExecutedAndLabelsAreTheExperts) {
  const engine::Model m = small_model(1.0);
  policies::StudentConfig scfg;
  scfg.depth_height = 16;
  scfg.depth_width = 16;
  StubExpert expert(1.0);
  StubStudent student(Vec3(1.2, 0, 0));  // within xi = 0.5 of the expert's (1, 0.01 i, 0.001 t)
  const std::vector<std::uint64_t> seeds{3, 4};
  RecordRequest req;
  req.seeds = seeds;
  req.parallel_episodes = 2;
  req.iteration = 1;
  Recorded got = record_demonstrations(m, scfg, expert, &student, req);
  ASSERT_EQ(got.demos.size(), 6u);
  EXPECT_EQ(got.stats.episodes, 2);
  EXPECT_EQ(got.stats.agent_steps, 6 * 10);  // 1 s at 10 Hz
  EXPECT_EQ(got.stats.student_steps, got.stats.agent_steps);
  for (const Demo& demo : got.demos) {
    EXPECT_EQ(demo.seed, seeds[demo.episode]);
    ASSERT_EQ(demo.seq.ticks, 10);
    EXPECT_EQ(demo.seq.depth.size(), 10u * 16 * 16);
    for (int t = 0; t < demo.seq.ticks; ++t) {
      EXPECT_EQ(demo.executed_expert[t], 0);
      EXPECT_FLOAT_EQ(demo.seq.actions[3 * t], 1.0f);
      EXPECT_FLOAT_EQ(demo.seq.actions[3 * t + 1], float(0.01 * demo.agent));
      EXPECT_FLOAT_EQ(demo.seq.actions[3 * t + 2], float(0.001 * t));
    }
  }

  // Far from the expert: the expert flies every step; iteration 0: the student is not asked.
  StubStudent wild(Vec3(-2, 0, 0));
  got = record_demonstrations(m, scfg, expert, &wild, req);
  EXPECT_EQ(got.stats.student_steps, 0);
  for (const Demo& demo : got.demos)
    for (auto e : demo.executed_expert) EXPECT_EQ(e, 1);
  req.iteration = 0;
  got = record_demonstrations(m, scfg, expert, nullptr, req);
  EXPECT_EQ(got.stats.student_steps, 0);
  EXPECT_EQ(got.stats.agent_steps, 60);
}

TEST(Collector, ExecutedActionDrivesTheEpisode) {
  // The student (0.5 m/s) and the expert (2 m/s) differ by more than xi = 0.5 only when xi is
  // small: the distance flown in 2 s tells whose action was executed.
  const engine::Model m = small_model(2.0);
  policies::StudentConfig scfg;
  StubExpert expert(2.0);
  StubStudent slow(Vec3(1.7, 0, 0));
  const std::vector<std::uint64_t> seeds{5};
  RecordRequest req;
  req.seeds = seeds;
  req.iteration = 1;
  const Recorded by_student = record_demonstrations(m, scfg, expert, &slow, req);
  req.mix.xi = 0.1;
  const Recorded by_expert = record_demonstrations(m, scfg, expert, &slow, req);
  EXPECT_EQ(by_student.stats.student_steps, by_student.stats.agent_steps);
  EXPECT_EQ(by_expert.stats.student_steps, 0);
  // The IMU's first entry is the forward velocity: the last tick shows who flew.
  const auto vx = [](const Recorded& c) { return c.demos[0].seq.imu[(c.demos[0].seq.ticks - 1) * engine::kImuSize]; };
  EXPECT_LT(vx(by_student), vx(by_expert) - 0.1);
}

TEST(Collector, RecordsTheAltitudeForAStudentThatReadsIt) {
  // The drones start at 5 m and the expert flies level: the altitude entry reads ~5 m after the
  // IMU vector, which is the one recorded without it.
  const engine::Model m = small_model(1.0);
  policies::StudentConfig scfg;
  StubExpert expert(2.0);
  const std::vector<std::uint64_t> seeds{5};
  RecordRequest req;
  req.seeds = seeds;
  const Recorded plain = record_demonstrations(m, scfg, expert, nullptr, req);
  scfg.altitude_input = true;
  const Recorded with = record_demonstrations(m, scfg, expert, nullptr, req);
  ASSERT_EQ(with.demos.size(), plain.demos.size());
  const int I = engine::kImuSize;
  for (std::size_t k = 0; k < with.demos.size(); ++k) {
    const policies::Sequence &a = with.demos[k].seq, &b = plain.demos[k].seq;
    ASSERT_EQ(a.imu_size, I + 1);
    ASSERT_EQ(a.ticks, b.ticks);
    for (int t = 0; t < a.ticks; ++t) {
      for (int j = 0; j < I; ++j) EXPECT_EQ(a.imu[std::size_t(t) * (I + 1) + j], b.imu[std::size_t(t) * I + j]);
      EXPECT_NEAR(a.imu[std::size_t(t) * (I + 1) + I], 5.0, 0.2) << "tick " << t;
    }
  }
}

TEST(Collector, ProgressSaysWhereEachBatchIsAndChangesNothing) {
  const engine::Model m = small_model(1.0);
  policies::StudentConfig scfg;
  StubExpert expert(1.0);
  StubStudent student(Vec3(1.2, 0, 0));
  const std::vector<std::uint64_t> seeds{3, 4, 5};
  RecordRequest req;
  req.seeds = seeds;
  req.parallel_episodes = 2;
  req.iteration = 1;
  const Recorded quiet = record_demonstrations(m, scfg, expert, &student, req);
  std::vector<RecordProgress> seen;
  req.progress = [&](const RecordProgress& p) { seen.push_back(p); };
  req.progress_every = 0;  // every tick
  const Recorded told = record_demonstrations(m, scfg, expert, &student, req);
  ASSERT_EQ(seen.size(), 20u);  // two batches of 10 ticks (1 s at 10 Hz)
  for (std::size_t k = 0; k < seen.size(); ++k) {
    const bool second = k >= 10;
    EXPECT_EQ(seen[k].episodes, 3);
    EXPECT_EQ(seen[k].episodes_done, second ? 2 : 0);
    EXPECT_EQ(seen[k].first_seed, second ? 5u : 3u);
    EXPECT_EQ(seen[k].last_seed, second ? 5u : 4u);
    EXPECT_EQ(seen[k].live, second ? 1 : 2);
    EXPECT_NEAR(seen[k].t, 0.1 * double(k % 10 + 1), 1e-9);
  }
  ASSERT_EQ(told.demos.size(), quiet.demos.size());
  for (std::size_t k = 0; k < told.demos.size(); ++k) {
    EXPECT_EQ(told.demos[k].seq.actions, quiet.demos[k].seq.actions);
    EXPECT_EQ(told.demos[k].seq.imu, quiet.demos[k].seq.imu);
  }
}

}  // namespace
}  // namespace swarmsim::dagger
