// Writes a weight file and one evaluated batch for policies/tools/torch_crosscheck.py:
//   crosscheck_dump DIR  ->  DIR/weights.bin, DIR/case.bin
// case.bin (little-endian): i32 S, T, K, h, w; raw inputs per [sequence][tick]: f32 detections
// (S*T*K*4), i32 counts (S*T), f32 pooled depth (S*T*h*w), f32 imu (S*T*18); then per column
// (column = tick * S + sequence, 3 values each): f64 outputs computed in double, f32 outputs
// computed in float, f64 R; then f64 dL/dparams (double) of L = sum(R * outputs).
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "engine/rng.hpp"
#include "policies/nn/network.hpp"
#include "policies/nn/sample.hpp"
#include "policies/weights.hpp"
#include "student_fixtures.hpp"

using namespace swarmsim;
using namespace swarmsim::policies;

namespace {

template <class T>
void put(std::ofstream& f, const std::vector<T>& v) {
  f.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
}

template <class T>
nn::Batch<T> batch_of(const StudentConfig& cfg, const InputStats& st, const std::vector<Sequence>& seqs) {
  nn::Batch<T> b;
  const int S = int(seqs.size()), ticks = seqs[0].ticks, pixels = cfg.depth_height * cfg.depth_width;
  int boxes = 0;
  for (const auto& s : seqs)
    for (int c : s.detection_count) boxes += c;
  reset_inputs(b.in, S * ticks, boxes, engine::kBoxSize, pixels, nn::imu_inputs(cfg));
  b.sequences = S;
  b.ticks = ticks;
  for (int t = 0; t < ticks; ++t)
    for (int s = 0; s < S; ++s) {
      const Sequence& q = seqs[s];
      fill_column(b.in, st, BoxFeatures{}, t * S + s, q.tick(t));
    }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: crosscheck_dump DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  StudentConfig cfg = testing::tiny_config();
  cfg.depth_height = 12;  // odd intermediate sizes exercise the padding
  cfg.depth_width = 10;
  cfg.depth_blocks = {4, 5};
  cfg.dropout = 0;
  const int S = 3, T = 14, K = 3;
  std::vector<Sequence> seqs;
  for (int s = 0; s < S; ++s) seqs.push_back(testing::random_sequence(cfg, T, 60 + s, K));

  Weights w{cfg, 2.5, fit_stats(seqs), {}, {}};
  const nn::Network net(cfg, w.output_scale);
  w.params.resize(net.size());
  net.init(9, w.params.data());
  for (std::size_t i = 0; i < w.params.size(); ++i)  // non-trivial biases and gains too
    w.params[i] += float(0.05 * (2 * engine::uniform({3, i, 0, engine::Stream::kUser}) - 1));
  save_weights(dir + "/weights.bin", w);

  const std::vector<double> pd(w.params.begin(), w.params.end());
  nn::Tape<double> td;
  const auto bd = batch_of<double>(cfg, w.stats, seqs);
  net.forward(pd.data(), bd, td);
  nn::Tape<float> tf;
  net.forward(w.params.data(), batch_of<float>(cfg, w.stats, seqs), tf);
  nn::Mat<double> R(3, td.out.cols());
  for (Eigen::Index i = 0; i < R.size(); ++i)
    R.data()[i] = 2 * engine::uniform({4, std::uint64_t(i), 0, engine::Stream::kUser}) - 1;
  std::vector<double> g(net.size(), 0.0);
  net.backward(pd.data(), g.data(), bd, td, R);

  std::ofstream f(dir + "/case.bin", std::ios::binary);
  put(f, std::vector<std::int32_t>{S, T, K, cfg.depth_height, cfg.depth_width});
  std::vector<float> det, depth, imu;
  std::vector<std::int32_t> counts;
  for (const Sequence& s : seqs) {
    det.insert(det.end(), s.detections.begin(), s.detections.end());
    counts.insert(counts.end(), s.detection_count.begin(), s.detection_count.end());
    depth.insert(depth.end(), s.depth.begin(), s.depth.end());
    imu.insert(imu.end(), s.imu.begin(), s.imu.end());
  }
  put(f, det);
  put(f, counts);
  put(f, depth);
  put(f, imu);
  put(f, std::vector<double>(td.out.data(), td.out.data() + td.out.size()));
  put(f, std::vector<float>(tf.out.data(), tf.out.data() + tf.out.size()));
  put(f, std::vector<double>(R.data(), R.data() + R.size()));
  put(f, g);
  return f ? 0 : 1;
}
