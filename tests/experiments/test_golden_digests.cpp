// Golden digests: short runs of every policy, of `digest --frames`, of the step benchmark and of
// the DAgger recorder, pinned to the values this binary produced when they were last changed on
// purpose. A refactor that changes a trajectory, a frame or a recorded sample fails here.
// Update a value only in a commit that says why it changed.
//
// Digests are compared on one machine (README, Determinism): the frame digests depend on the
// Embree ISA, so they are pinned per ISA and skipped on an ISA without a pinned value. The avx2
// values were pinned on an avx2 machine at the commit whose avx512 values passed CI.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "dagger/recorder.hpp"
#include "engine/digest.hpp"
#include "engine/render.hpp"
#include "experiments/policy_factory.hpp"
#include "experiments/runner.hpp"
#include "experiments/throughput.hpp"
#include "expert/expert_policy.hpp"
#include "policies/student.hpp"

namespace swarmsim::experiments {
namespace {

const std::string kSrc = SWARMSIM_SOURCE_DIR;

struct Golden {
  std::string digest;  // combined over the episodes, as `swarmsim digest` prints it
  std::string isa;     // Embree ISA of the run, "none" when nothing was rendered
};

Golden digest_of(const std::string& experiment, const std::string& policy,
                 const std::vector<std::string>& overrides, bool frames = false) {
  const Experiment e = load_experiment(kSrc + "/experiments/" + experiment, overrides);
  auto p = make_policy(e, policy);
  RunOptions opt;
  opt.frame_digest = frames;
  opt.progress = false;
  const RunOutput r = run_episodes(e, *p, opt);
  return {r.digest, r.isa.empty() ? "none" : r.isa};
}

// Expects `want[isa]` for runs that render, `want["none"]` for those that do not.
void expect_golden(const Golden& got, const std::map<std::string, std::string>& want) {
  const auto it = want.find(got.isa);
  if (it == want.end()) GTEST_SKIP() << "no golden digest pinned for Embree ISA " << got.isa << " (got " << got.digest << ")";
  EXPECT_EQ(got.digest, it->second) << "ISA " << got.isa;
}

const std::vector<std::string> kTwo = {"episodes=2", "seed=3", "sim.t_max=4"};
const std::vector<std::string> kOne = {"episodes=1", "seed=5", "sim.t_max=2"};

TEST(GoldenDigests, Goal) {
  expect_golden(digest_of("street.yaml", "goal", kTwo), {{"none", "eeae410cdd7d701b9cae9c9529f11c92"}});
}

TEST(GoldenDigests, Flocking) {
  expect_golden(digest_of("forest.yaml", "flocking", kTwo), {{"none", "abe5d3fb164c59968915808999ca5d69"}});
}

TEST(GoldenDigests, ExpertStreet) {
  expect_golden(digest_of("street.yaml", "expert", kOne), {{"none", "8f59325862cc9884cd8538989a446f8f"}});
}

TEST(GoldenDigests, ExpertForest) {
  expect_golden(digest_of("forest.yaml", "expert", kOne), {{"none", "aa29031479f8c794215f5e62d64f30fb"}});
}

TEST(GoldenDigests, StreetStudent) {
  expect_golden(digest_of("street.yaml", "student:" + kSrc + "/policies/models/street.weights", kTwo),
                {{"avx512", "e2c5e1762cf21960a203b9737b81bd64"}, {"avx2", "8ebec68029067cb66d49d511b5f01790"}});
}

TEST(GoldenDigests, ForestStudent) {
  expect_golden(digest_of("forest.yaml", "student:" + kSrc + "/policies/models/forest.weights", kTwo),
                {{"avx512", "9ba2a867a772b2bdabdf63f4d5591aa3"}, {"avx2", "72381e30dd586d25916f861b495b9ba2"}});
}

// The random-forest student (it reads its altitude) over forests drawn per episode.
TEST(GoldenDigests, ForestRandomStudent) {
  std::vector<std::string> drawn = kTwo;
  drawn.push_back("scene=../scenes/forest_random.yaml");
  expect_golden(digest_of("forest.yaml", "student:" + kSrc + "/policies/models/forest_random.weights", drawn),
                {{"avx512", "008b3c0f99a8a28597440cb914a4c94d"}});
}

// The paper's forward cameras: yaw glances, fov.memory's known set in the expert, pinhole frames.
TEST(GoldenDigests, ExpertStreetForward) {
  expect_golden(digest_of("street_forward.yaml", "expert", kOne), {{"none", "8a00cf154983dcf928d4f3b74e7ccc7b"}});
}

TEST(GoldenDigests, StreetForwardStudent) {
  expect_golden(digest_of("street_forward.yaml", "student:" + kSrc + "/policies/models/street_forward.weights", kTwo),
                {{"avx512", "6403e82a5b01cc9604895dcc4e8473f8"}, {"avx2", "0c34286c5beeaf685ef736883e1028da"}});
}

TEST(GoldenDigests, FrameDigest) {
  expect_golden(digest_of("forest.yaml", "flocking", kOne, /*frames=*/true),
                {{"avx512", "02d65faf2383873ae7dcf9216c52b782"}, {"avx2", "198c732ee21d74e3d2221d87e08a9861"}});
}

// The step benchmark's timed tick: the episode digests after a fixed number of ticks.
TEST(GoldenDigests, StepBench) {
  const Experiment e = load_experiment(kSrc + "/experiments/street.yaml", {"seed=7"});
  Workload w;
  w.policy = "student:" + kSrc + "/policies/models/street.weights";
  w.episodes = 2;
  w.steps = 15;
  StepBench b(e, w);
  b.run();
  std::vector<std::string> digests;
  for (const auto& d : b.episodes()) digests.push_back(d.digest.hex());
  expect_golden({engine::combine_digests(digests), engine::render_isa(*b.model().world->render)},
                {{"avx512", "e60f50616fc739bf068363f5d9240b65"}, {"avx2", "06ad59bd51480cd36fe83c5de409aef8"}});
}

// The DAgger recorder at iteration 1 (student and expert mixed): every recorded sample, the
// executed-by-expert flags and the episodes' own digests.
TEST(GoldenDigests, DaggerCollector) {
  const Experiment e = load_experiment(kSrc + "/experiments/street.yaml", {"sim.t_max=2"});
  const engine::Model m = compile_model(e, /*policy_reads_frames=*/true, /*gray_read=*/false);
  policies::StudentPolicy student(kSrc + "/policies/models/street.weights");
  expert::ExpertPolicy expert(e.expert);
  dagger::ExpertLabeller labeller(expert);
  const std::vector<std::uint64_t> seeds = {11, 12};
  dagger::RecordRequest req;
  req.seeds = seeds;
  req.parallel_episodes = 2;
  req.iteration = 1;
  const dagger::Recorded c = dagger::record_demonstrations(m, student.network().config(), labeller, &student, req);
  engine::Digest h;
  for (const dagger::Demo& demo : c.demos) {
    const policies::Sequence& s = demo.seq;
    h.update(&demo.episode, sizeof demo.episode);
    h.update(&demo.agent, sizeof demo.agent);
    h.update(s.detections);
    h.update(s.detection_count);
    h.update(s.depth);
    h.update(s.imu);
    h.update(s.actions);
    h.update(demo.executed_expert);
  }
  EXPECT_EQ(c.stats.agent_steps, 2 * 5 * 20);
  expect_golden({h.hex(), engine::render_isa(*m.world->render)},
                {{"avx512", "d4e078d72bc5e73ae3f736489ad56175"}, {"avx2", "8d48912d1e2e73837627bf2ca9adeb50"}});
}

// The students read the gray camera through the detector only, so they run on drone footprints;
// whole gray frames must give the same episodes (and the model must really differ).
TEST(GoldenDigests, FootprintsAndWholeFramesFlyTheSameEpisodes) {
  for (const char* scene : {"street", "forest"}) {
    const std::string weights = "student:" + kSrc + "/policies/models/" + scene + ".weights";
    const std::vector<std::string> set = {"episodes=2", "seed=21", "sim.t_max=8"};
    std::vector<std::string> full = set;
    full.push_back("sensors.gray_frame=full");
    const Experiment e = load_experiment(kSrc + "/experiments/" + scene + ".yaml", set);
    EXPECT_TRUE(compile_model(e, true, make_policy(e, weights)->reads_gray()).gray_drones_only);
    EXPECT_EQ(digest_of(std::string(scene) + ".yaml", weights, set).digest,
              digest_of(std::string(scene) + ".yaml", weights, full).digest) << scene;
  }
}

}  // namespace
}  // namespace swarmsim::experiments
