// Weight files: exact round trip; missing, corrupt, truncated, foreign and mismatched files are
// rejected with a ConfigError naming the file.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>
#include <xxhash.h>

#include "engine/config_io.hpp"
#include "policies/nn/trainer.hpp"
#include "policies/weights.hpp"
#include "student_fixtures.hpp"

namespace swarmsim::policies {
namespace {

namespace fs = std::filesystem;

struct WeightsFile : ::testing::Test {
  fs::path dir = fs::temp_directory_path() / ("swarmsim_weights_" + std::to_string(::getpid()));
  std::string path = (dir / "w.bin").string();
  Weights w;
  void SetUp() override {
    fs::create_directories(dir);
    Trainer t(testing::tiny_config(), 2.5);
    w = t.weights();
    w.stats.depth_mean = 7.25f;
    w.stats.imu_std[3] = 0.125f;
    save_weights(path, w);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string bytes() const {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  }
  void write(const std::string& b) const { std::ofstream(path, std::ios::binary) << b; }
  void expect_error(const std::string& fragment, const StudentConfig* expect = nullptr) const {
    try {
      load_weights(path, expect);
      FAIL() << "accepted a bad file, expected: " << fragment;
    } catch (const engine::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
    }
  }
};

TEST_F(WeightsFile, RoundTripsExactly) {
  const Weights r = load_weights(path);
  EXPECT_EQ(r.params, w.params);
  EXPECT_EQ(r.stats, w.stats);
  EXPECT_EQ(r.output_scale, w.output_scale);
  EXPECT_EQ(engine::write_config(r.config), engine::write_config(w.config));
  EXPECT_FALSE(r.frames);
  const StudentConfig same = testing::tiny_config();
  EXPECT_NO_THROW(load_weights(path, &same));
}

TEST_F(WeightsFile, RoundTripsTheTrainingFrames) {
  engine::SensorConfig sensors;
  sensors.depth.projection = engine::Projection::kEquirectangular;
  sensors.depth.hfov_deg = 360;
  sensors.gray.width = 333;
  w.frames = frames_of(sensors);
  save_weights(path, w);
  const Weights r = load_weights(path);
  ASSERT_TRUE(r.frames);
  EXPECT_EQ(engine::write_config(*r.frames), engine::write_config(*w.frames));
  EXPECT_EQ(r.params, w.params);
}

// With boxes read as bearings the file holds 5 box means and stds, and the parameters of the
// wider first detection layer.
TEST_F(WeightsFile, RoundTripsBearingFeatures) {
  StudentConfig cfg = testing::tiny_config();
  cfg.det_features = DetFeatures::kBearing;
  Weights b = Trainer(cfg, 2.5, frames_of(engine::SensorConfig{})).weights();
  ASSERT_EQ(b.stats.box_mean.size(), 5u);
  EXPECT_GT(b.params.size(), w.params.size());
  b.stats.box_std[4] = 0.375f;
  save_weights(path, b);
  const Weights r = load_weights(path);
  EXPECT_EQ(r.stats, b.stats);
  EXPECT_EQ(r.params, b.params);
  EXPECT_EQ(r.config.det_features, DetFeatures::kBearing);
}

// With the altitude input the file holds 19 IMU means and stds and the wider first IMU layer.
TEST_F(WeightsFile, RoundTripsTheAltitudeInput) {
  StudentConfig cfg = testing::tiny_config();
  cfg.altitude_input = true;
  Weights a = Trainer(cfg, 2.5).weights();
  ASSERT_EQ(a.stats.imu_mean.size(), std::size_t(engine::kImuSize + 1));
  EXPECT_EQ(a.params.size(), w.params.size() + std::size_t(cfg.imu_layers[0]));
  a.stats.imu_mean.back() = 3.25f;
  save_weights(path, a);
  const Weights r = load_weights(path);
  EXPECT_EQ(r.stats, a.stats);
  EXPECT_EQ(r.params, a.params);
  EXPECT_TRUE(r.config.altitude_input);
}

// A version 1 file is a version 2 file without the frames block.
TEST_F(WeightsFile, ReadsVersionOneFiles) {
  std::string b = bytes();
  std::uint64_t yaml_size;
  std::memcpy(&yaml_size, b.data() + 12, 8);
  const std::size_t frames_at = 20 + yaml_size;
  ASSERT_EQ(b.substr(frames_at, 8), std::string(8, '\0'));
  b.erase(frames_at, 8);
  b[8] = 1;
  b.resize(b.size() - 8);
  const std::uint64_t sum = XXH3_64bits(b.data(), b.size());
  b.append(reinterpret_cast<const char*>(&sum), 8);
  write(b);
  const Weights r = load_weights(path);
  EXPECT_EQ(r.params, w.params);
  EXPECT_EQ(r.stats, w.stats);
  EXPECT_FALSE(r.frames);
}

TEST_F(WeightsFile, RejectsMissingFile) {
  fs::remove(path);
  expect_error("cannot open");
}

TEST_F(WeightsFile, RejectsCorruptByte) {
  std::string b = bytes();
  b[b.size() / 2] ^= 0x40;
  write(b);
  expect_error("checksum");
}

TEST_F(WeightsFile, RejectsTruncatedFile) {
  const std::string b = bytes();
  write(b.substr(0, b.size() - 100));
  expect_error("checksum");
  write(b.substr(0, 10));
  expect_error("truncated");
}

TEST_F(WeightsFile, RejectsForeignFileAndOtherVersion) {
  write("this is not a weight file at all");
  expect_error("bad magic");
  const std::string v = std::string(kWeightsMagic, 8) + std::string("\x03\x00\x00\x00", 4) + std::string(64, '\0');
  write(v);
  expect_error("version 3");
}

TEST_F(WeightsFile, RejectsMismatchedArchitecture) {
  StudentConfig other = testing::tiny_config();
  other.tcn_channels = 7;
  expect_error("architecture mismatch at student.tcn_channels", &other);
  StudentConfig retrain = testing::tiny_config();
  retrain.train.lr = 0.5;  // training settings may differ
  EXPECT_NO_THROW(load_weights(path, &retrain));
}

TEST_F(WeightsFile, RefusesToSaveWrongParameterCount) {
  Weights bad = w;
  bad.params.pop_back();
  EXPECT_THROW(save_weights(path, bad), engine::ConfigError);
}

// Statistics of 5 box features under a "box" config would make a file no reader can parse.
TEST_F(WeightsFile, RefusesToSaveStatsOfAnotherFeatureCount) {
  Weights bad = w;
  bad.stats = InputStats(nn::kBearingFeatures);
  EXPECT_THROW(save_weights(path, bad), engine::ConfigError);
  EXPECT_EQ(load_weights(path).params, w.params);  // the earlier file is untouched
}

// The street student was saved before the sensor keys were recorded: it reads as trained with
// the default sensors, which it was; the forest student records them. Both refuse an experiment
// that clips depth elsewhere or mounts the cameras otherwise.
class FramesRecordOfCommitted : public ::testing::TestWithParam<const char*> {};
INSTANTIATE_TEST_SUITE_P(FramesRecord, FramesRecordOfCommitted, ::testing::Values("street", "forest"),
                         [](const auto& info) { return std::string(info.param); });

TEST_P(FramesRecordOfCommitted, StudentsCheckTheSensorKeysToo) {
  const std::string file = std::string(SWARMSIM_SOURCE_DIR) + "/policies/models/" + GetParam() + ".weights";
  const Weights w = load_weights(file);
  ASSERT_TRUE(w.frames);
  engine::SensorConfig s;
  s.gray = w.frames->gray;
  s.depth = w.frames->depth;
  EXPECT_NO_THROW(check_frames(*w.frames, s, file));
  s.max_range = 10;
  try {
    check_frames(*w.frames, s, "f.weights");
    FAIL() << "accepted another depth clip";
  } catch (const engine::ConfigError& e) {
    EXPECT_STREQ(e.what(), "sensors.max_range: the experiment has 10, the student (f.weights) was trained with 20");
  }
  s.max_range = w.frames->max_range;
  s.mount[2] = 0.05;
  EXPECT_THROW(check_frames(*w.frames, s, file), engine::ConfigError);
  s.mount = w.frames->mount;
  s.depth_noise = 0.05;  // noise is not part of the record
  EXPECT_NO_THROW(check_frames(*w.frames, s, file));
}

}  // namespace
}  // namespace swarmsim::policies
