// RL actor files and the actor Policy: the forward pass against a hand-computed case, an exact
// round trip, and refusals of missing, foreign, corrupt, truncated and mismatched files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>
#include <xxhash.h>

#include "engine/config_io.hpp"
#include "policies/rl_actor.hpp"

namespace swarmsim::policies {
namespace {

namespace fs = std::filesystem;

// Features of a 1x1 depth frame and no box slots: 19 inputs, one hidden layer of 2.
Actor tiny_actor() {
  Actor a;
  a.layout.depth_height = 1;
  a.layout.depth_width = 1;
  a.layout.boxes = 0;
  a.algorithm = "ppo";
  a.sizes = {19, 2, 3};
  a.action_scale = 2.0;
  a.clip = 1.5f;
  a.mean.assign(19, 0.0f);
  a.std.assign(19, 1.0f);
  a.mean[0] = 1.0f;
  a.std[0] = 2.0f;
  a.params.assign(actor_parameters(a.sizes), 0.0f);
  float* w1 = a.params.data();  // 2 x 19
  w1[0] = 0.5f;                 // h0 = tanh(0.5 x0 + 0.1)
  w1[19 + 18] = -1.0f;          // h1 = tanh(-x18 - 0.2)
  float* b1 = w1 + 2 * 19;
  b1[0] = 0.1f;
  b1[1] = -0.2f;
  float* w2 = b1 + 2;           // 3 x 2
  w2[0] = 1.0f;                 // a0 = 2 tanh(h0)
  w2[3] = 2.0f;                 // a1 = 2 tanh(2 h1 + 0.3)
  w2[4] = 0.25f;                // a2 = 2 tanh(0.25 h0 - 0.5 h1)
  w2[5] = -0.5f;
  float* b2 = w2 + 6;
  b2[1] = 0.3f;
  return a;
}

TEST(ActorNetwork, MatchesAHandComputedForwardPass) {
  Actor a = tiny_actor();
  std::vector<float> x(19, 0.0f);
  x[0] = 2.0f;    // (2 - 1) / 2 = 0.5
  x[18] = -4.0f;  // clipped to -1.5
  const double h0 = std::tanh(0.5 * 0.5 + 0.1), h1 = std::tanh(1.5 - 0.2);
  const Eigen::Vector3d want(2 * std::tanh(h0), 2 * std::tanh(2 * h1 + 0.3), 2 * std::tanh(0.25 * h0 - 0.5 * h1));
  const Eigen::Vector3d got = ActorNetwork(a)(x.data());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 1e-7) << k;  // float32 weights
  a.activation = Activation::kRelu;  // relu(0.35), relu(1.3)
  const double r0 = 0.5 * 0.5 + 0.1, r1 = 1.5 - 0.2;
  const Eigen::Vector3d relu = ActorNetwork(a)(x.data());
  EXPECT_NEAR(relu[0], 2 * std::tanh(r0), 1e-7);
  EXPECT_NEAR(relu[1], 2 * std::tanh(2 * r1 + 0.3), 1e-7);
  EXPECT_NEAR(relu[2], 2 * std::tanh(0.25 * r0 - 0.5 * r1), 1e-7);
}

struct ActorFile : ::testing::Test {
  fs::path dir = fs::temp_directory_path() / ("swarmsim_actor_" + std::to_string(::getpid()));
  std::string path = (dir / "actor.bin").string();
  Actor a = tiny_actor();
  void SetUp() override {
    fs::create_directories(dir);
    save_actor(path, a);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string bytes() const {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  }
  void write(const std::string& b) const { std::ofstream(path, std::ios::binary) << b; }
  // Writes `b` with its checksum recomputed: a well-formed file that says something wrong.
  void write_signed(std::string b) const {
    b.resize(b.size() - 8);
    const std::uint64_t sum = XXH3_64bits(b.data(), b.size());
    b.append(reinterpret_cast<const char*>(&sum), 8);
    write(b);
  }
  // Where the u32 layer sizes start: after magic, version, layout id, three blocks, activation, L.
  std::size_t sizes_at(const std::string& b) const {
    std::size_t at = 16;
    for (int k = 0; k < 3; ++k) {
      std::uint64_t n;
      std::memcpy(&n, b.data() + at, 8);
      at += 8 + n;
    }
    return at + 8;
  }
  void expect_error(const std::string& fragment) const {
    try {
      load_actor(path);
      FAIL() << "accepted a bad file, expected: " << fragment;
    } catch (const engine::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
    }
  }
};

TEST_F(ActorFile, RoundTripsExactly) {
  const Actor r = load_actor(path);
  EXPECT_EQ(r.params, a.params);
  EXPECT_EQ(r.mean, a.mean);
  EXPECT_EQ(r.std, a.std);
  EXPECT_EQ(r.sizes, a.sizes);
  EXPECT_EQ(r.clip, a.clip);
  EXPECT_EQ(r.action_scale, a.action_scale);
  EXPECT_EQ(r.algorithm, "ppo");
  EXPECT_EQ(engine::write_config(r.layout), engine::write_config(a.layout));
  EXPECT_EQ(engine::write_config(r.frames), engine::write_config(a.frames));
}

TEST_F(ActorFile, RefusesMissingForeignAndOtherVersion) {
  fs::remove(path);
  expect_error("cannot open RL actor file");
  write("SWSTUDNT and then a student weight file");
  expect_error("not a RL actor file (bad magic)");
  std::string b = bytes();
  write_signed(std::string(kActorMagic, 8) + std::string("\x02\x00\x00\x00", 4) + std::string(64, '\0'));
  expect_error("version 2");
}

TEST_F(ActorFile, RefusesCorruptAndTruncatedFiles) {
  std::string b = bytes();
  b[b.size() / 2] ^= 0x10;
  write(b);
  expect_error("checksum mismatch");
  b = bytes();
  save_actor(path, a);
  b = bytes();
  write(b.substr(0, b.size() - 40));
  expect_error("checksum mismatch");
  write(b.substr(0, 10));
  expect_error("truncated");
}

TEST_F(ActorFile, RefusesShapesThatDoNotFit) {
  std::string b = bytes();
  std::uint32_t inputs = 20;
  std::memcpy(b.data() + sizes_at(b), &inputs, 4);
  write_signed(b);
  expect_error("takes 20 inputs, its feature layout has 19");
  b = bytes();
  save_actor(path, a);
  b = bytes();
  const std::uint32_t layout = 7;
  std::memcpy(b.data() + 12, &layout, 4);
  write_signed(b);
  expect_error("feature layout 7");
  Actor bad = a;
  bad.params.pop_back();
  try {
    save_actor(path, bad);
    FAIL() << "saved an actor of the wrong parameter count";
  } catch (const engine::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("parameters, its layers need"), std::string::npos) << e.what();
  }
  bad = a;
  bad.sizes.back() = 2;
  EXPECT_THROW(save_actor(path, bad), engine::ConfigError);
}

// Every agent of every live episode flies its own features through the same network; the actor
// refuses sensors other than the ones it was trained with.
TEST(RlActorPolicy, ActsPerAgentAndRefusesOtherSensors) {
  const fs::path dir = fs::temp_directory_path() / ("swarmsim_actor_policy_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "a.bin").string();
  engine::Model m;
  m.n_agents = 2;
  m.cfg.sensors.depth.width = 2;
  m.cfg.sensors.depth.height = 2;
  m.cfg.sensors.max_detections = 1;
  Actor a = tiny_actor();
  a.frames = frames_of(m.cfg.sensors);
  save_actor(path, a);
  engine::Data d(m);
  std::vector<float> depth{3, 4, 5, 6, 1, 2, 3, 4}, boxes(2 * 4, 0.0f);
  std::vector<int> count{0, 0};
  d.depth = depth, d.detections = boxes, d.detection_count = count;
  for (int i = 0; i < 2; ++i) d.imu[i * engine::kImuSize] = float(1 + i);
  RlActorPolicy policy(path);
  EXPECT_EQ(policy.name(), "rl:ppo");
  std::vector<engine::Data*> live{&d};
  policy.begin(m, live);
  policy.act(m, live);
  const ActorNetwork net(a);
  for (int i = 0; i < 2; ++i) {
    std::vector<float> x(19, 0.0f);
    x[0] = float(1 + i);
    x[18] = i == 0 ? 3.0f : 1.0f;  // the min over the 2x2 frame
    const Eigen::Vector3d want = net(x.data());
    for (int k = 0; k < 3; ++k) EXPECT_EQ(d.action[i][k], want[k]) << "agent " << i;
  }
  engine::EngineConfig other = m.cfg;
  other.sensors.max_range = 10;
  try {
    policy.check(other);
    FAIL() << "accepted other sensors";
  } catch (const engine::ConfigError& e) {
    EXPECT_STREQ(e.what(), ("sensors.max_range: the experiment has 10, the RL actor (" + path +
                            ") was trained with 20").c_str());
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace swarmsim::policies
