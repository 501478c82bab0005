#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dagger/dataset.hpp"
#include "engine/config_io.hpp"
#include "engine/rng.hpp"

namespace swarmsim::dagger {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::path(SWARMSIM_BINARY_DIR) / "test_out" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

float value(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return float(engine::uniform({seed, a, b, engine::Stream::kUser}));
}

// Demos with distinct, seed-dependent values in every array; depth 4 x 5 (non-square on purpose).
// imu_size kImuSize + 1: recorded for a student that reads the altitude.
IterationData make_iteration(int iteration, int episodes, int agents, int ticks, int imu_size = engine::kImuSize) {
  IterationData it;
  it.iteration = iteration;
  it.seed = 1000 + iteration;
  it.config = "scene: test\n# iteration " + std::to_string(iteration) + " \xc3\xa9\n";
  it.depth_height = 4;
  it.depth_width = 5;
  std::uint64_t n = 0;
  for (int e = 0; e < episodes; ++e)
    for (int a = 0; a < agents; ++a) {
      Demo d;
      d.episode = e;
      d.agent = a;
      d.seed = it.seed + e;
      d.success = (e + a) % 2 == 0;
      d.seq.max_boxes = 3;
      d.seq.imu_size = imu_size;
      for (int t = 0; t < ticks + a; ++t) {
        std::vector<float> boxes(12), depth(20), imu(static_cast<std::size_t>(imu_size));
        for (auto& x : boxes) x = value(it.seed, t, n++);
        for (auto& x : depth) x = 20 * value(it.seed, t, n++);
        for (auto& x : imu) x = value(it.seed, t, n++) - 0.5f;
        d.seq.push_back({std::span(boxes).first(std::size_t(t % 4) * engine::kBoxSize), depth, imu},
                        engine::Vec3(t, -a, 0.5 * e));
        d.executed_expert.push_back(t % 3 == 0);
      }
      it.demos.push_back(std::move(d));
    }
  return it;
}

void expect_same(const Demo& a, const Demo& b) {
  EXPECT_EQ(a.episode, b.episode);
  EXPECT_EQ(a.agent, b.agent);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.seq.ticks, b.seq.ticks);
  EXPECT_EQ(a.seq.max_boxes, b.seq.max_boxes);
  EXPECT_EQ(a.seq.imu_size, b.seq.imu_size);
  EXPECT_EQ(a.seq.detections, b.seq.detections);
  EXPECT_EQ(a.seq.detection_count, b.seq.detection_count);
  EXPECT_EQ(a.seq.depth, b.seq.depth);
  EXPECT_EQ(a.seq.imu, b.seq.imu);
  EXPECT_EQ(a.seq.actions, b.seq.actions);
  EXPECT_EQ(a.executed_expert, b.executed_expert);
}

TEST(Dataset, RoundTrip) {
  const fs::path dir = fresh_dir("dataset_round_trip");
  // 12 episodes: demo_10 sorts before demo_2 by name; the reader must restore numeric order.
  const IterationData it = make_iteration(0, 12, 2, 7);
  write_iteration(dir.string(), it);
  EXPECT_TRUE(fs::exists(dir / "data" / "iter_0.h5"));
  EXPECT_FALSE(fs::exists(dir / "data" / "iter_0.h5.tmp"));
  const IterationData back = read_iteration(iteration_file(dir.string(), 0));
  EXPECT_EQ(back.iteration, 0);
  EXPECT_EQ(back.seed, it.seed);
  EXPECT_EQ(back.config, it.config);
  EXPECT_EQ(back.depth_height, 4);
  EXPECT_EQ(back.depth_width, 5);
  ASSERT_EQ(back.demos.size(), it.demos.size());
  for (std::size_t k = 0; k < it.demos.size(); ++k) expect_same(it.demos[k], back.demos[k]);
}

TEST(Dataset, RoundTripKeepsTheAltitudeAfterTheImu) {
  const fs::path dir = fresh_dir("dataset_altitude");
  const IterationData it = make_iteration(0, 2, 2, 5, engine::kImuSize + 1);
  write_iteration(dir.string(), it);
  const IterationData back = read_iteration(iteration_file(dir.string(), 0));
  ASSERT_EQ(back.demos.size(), it.demos.size());
  for (std::size_t k = 0; k < it.demos.size(); ++k) expect_same(it.demos[k], back.demos[k]);
  EXPECT_EQ(back.demos[0].seq.imu_size, engine::kImuSize + 1);
  EXPECT_EQ(back.demos[0].seq.tick(1).imu.size(), std::size_t(engine::kImuSize + 1));
}

TEST(Dataset, AppendKeepsEarlierIterationsAndOrder) {
  const fs::path dir = fresh_dir("dataset_append");
  const IterationData a = make_iteration(0, 2, 3, 5), b = make_iteration(1, 3, 3, 4);
  write_iteration(dir.string(), a);
  const auto before = fs::last_write_time(dir / "data" / "iter_0.h5");
  write_iteration(dir.string(), b);
  EXPECT_EQ(fs::last_write_time(dir / "data" / "iter_0.h5"), before);  // never rewritten
  const auto seqs = load_sequences(dir.string(), 1);
  ASSERT_EQ(seqs.size(), a.demos.size() + b.demos.size());
  for (std::size_t k = 0; k < a.demos.size(); ++k) EXPECT_EQ(seqs[k].actions, a.demos[k].seq.actions);
  for (std::size_t k = 0; k < b.demos.size(); ++k)
    EXPECT_EQ(seqs[a.demos.size() + k].depth, b.demos[k].seq.depth);
  EXPECT_EQ(load_sequences(dir.string(), 0).size(), a.demos.size());
}

TEST(Dataset, TakeoversAreWeightedInStudentRoundsOnly) {
  // executed_expert is set on ticks 0, 3, 6 (see make_iteration).
  const fs::path dir = fresh_dir("dataset_takeovers");
  write_iteration(dir.string(), make_iteration(0, 1, 1, 8));
  write_iteration(dir.string(), make_iteration(1, 1, 1, 8));
  const auto seqs = load_sequences(dir.string(), 1, {4.0, 1});
  ASSERT_EQ(seqs.size(), 2u);
  EXPECT_TRUE(seqs[0].weight.empty());  // iteration 0: the expert flew everything
  EXPECT_EQ(seqs[1].weight, (std::vector<float>{4, 1, 4, 4, 1, 4, 4, 1}));
  EXPECT_TRUE(load_sequences(dir.string(), 1)[1].weight.empty());  // weight 1: plain eq. 11
}

// Expects a ConfigError whose message names `file`.
void expect_reported(const std::function<void()>& f, const std::string& file) {
  try {
    f();
    ADD_FAILURE() << "no error for " << file;
  } catch (const engine::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

TEST(Dataset, TruncatedFileIsReportedEarlierIterationsStayReadable) {
  const fs::path dir = fresh_dir("dataset_truncated");
  write_iteration(dir.string(), make_iteration(0, 2, 2, 30));
  write_iteration(dir.string(), make_iteration(1, 2, 2, 30));
  const fs::path f1 = dir / "data" / "iter_1.h5";
  fs::resize_file(f1, fs::file_size(f1) / 2);
  expect_reported([&] { load_sequences(dir.string(), 1); }, "iter_1.h5");
  expect_reported([&] { read_iteration(f1.string()); }, "iter_1.h5");
  EXPECT_EQ(load_sequences(dir.string(), 0).size(), 4u);
  expect_reported([&] { read_iteration((dir / "data" / "iter_7.h5").string()); }, "iter_7.h5");
}

TEST(Dataset, CorruptBytesAreDetectedByTheChecksum) {
  const fs::path dir = fresh_dir("dataset_corrupt");
  write_iteration(dir.string(), make_iteration(0, 1, 2, 30));
  const IterationData it = make_iteration(1, 1, 2, 30);
  write_iteration(dir.string(), it);
  // Flip one byte of the uncompressed imu data of demo_0_1 (found by its exact bytes).
  const fs::path f1 = dir / "data" / "iter_1.h5";
  std::string bytes;
  {
    std::ifstream in(f1, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto& imu = it.demos[1].seq.imu;
  const std::string needle(reinterpret_cast<const char*>(imu.data()), 16 * sizeof(float));
  const auto pos = bytes.find(needle);
  ASSERT_NE(pos, std::string::npos);
  bytes[pos + 5] ^= 0x40;
  {
    std::ofstream out(f1, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  expect_reported([&] { read_iteration(f1.string()); }, "iter_1.h5");
  EXPECT_EQ(read_iteration((dir / "data" / "iter_0.h5").string()).demos.size(), 2u);
}

TEST(Dataset, PythonExampleReadsItWithH5py) {
  if (std::system("/usr/bin/python3 -c 'import h5py' 2>/dev/null") != 0) GTEST_SKIP() << "no h5py";
  const fs::path dir = fresh_dir("dataset_python");
  write_iteration(dir.string(), make_iteration(0, 2, 2, 6));
  write_iteration(dir.string(), make_iteration(1, 1, 2, 3));
  const fs::path log = dir / "python.txt";
  const std::string cmd = "/usr/bin/python3 " SWARMSIM_SOURCE_DIR "/dagger/examples/load_dataset.py " +
                          dir.string() + " > " + log.string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  // 2 x 2 demos of 6 / 7 ticks + 1 x 2 demos of 3 / 4 ticks = 33 agent-steps.
  EXPECT_NE(text.find("total: 6 demos, 33 agent-steps"), std::string::npos) << text;
  EXPECT_NE(text.find("obs/depth (6, 4, 5)"), std::string::npos) << text;
}

}  // namespace
}  // namespace swarmsim::dagger
