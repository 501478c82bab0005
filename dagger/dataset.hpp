// DAgger datasets on disk: one HDF5 file per iteration, DIR/data/iter_<k>.h5, in a
// robomimic-style layout that h5py reads without custom code:
//   /data                      attrs: iteration, seed, config (YAML text, a fixed-length UTF-8
//                                     string), total (agent-steps),
//                                     num_demos, checksum (XXH3-64 of every demo, see below)
//   /data/demo_<episode>_<agent>/
//       obs/detections         float32 (T, K, 4)  [x, y, size_x, size_y] in [0, 1]
//       obs/detection_count    int32   (T)
//       obs/depth              float32 (T, H, W)  m, pooled to the student's input size
//       obs/imu                float32 (T, 18)    v, a, R row-major, reference direction
//       actions                float32 (T, 3)     m/s, expert labels a_exp
//       executed_expert        uint8   (T)        1 = the expert's action was flown
//       attrs: num_samples, episode, agent, seed, success
// Files are written under a temporary name and renamed when complete: a file is never
// rewritten in place, and a present iter_<k>.h5 was complete when it was written. They use the
// HDF5 1.8 format (superblock 2), whose metadata is checksummed; older files are refused
// (dagger/examples/upgrade_dataset.py converts them).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dagger/recorder.hpp"

namespace swarmsim::dagger {

struct IterationData {
  int iteration = 0;
  std::uint64_t seed = 0;      // seed of the iteration's first episode
  std::string config;          // the resolved configuration the data was collected with
  int depth_height = 32;       // px, pooled depth frames of every demo
  int depth_width = 32;        // px
  std::vector<Demo> demos;     // ordered by (episode, agent)
};

std::string iteration_file(const std::string& dir, int iteration);  // DIR/data/iter_<k>.h5

// Writes DIR/data/iter_<k>.h5 atomically; throws engine::ConfigError naming the file.
void write_iteration(const std::string& dir, const IterationData& data);

// Reads one iteration file; a missing, truncated or corrupt file (HDF5 errors, wrong shapes,
// checksum mismatch) is an engine::ConfigError naming the file.
IterationData read_iteration(const std::string& file);

// Extra loss weight on the agent-steps where the expert took over from the student.
struct TakeoverWeighting {
  double weight = 1;   // loss weight of a takeover tick (1 = plain eq. 11)
  int lead_ticks = 0;  // ticks before each takeover that get the weight too
};

// Sets d.seq.weight from d.executed_expert: `weight` on every takeover tick of a student round
// (iteration >= 1; iteration 0 is all expert) and on the lead_ticks before it, 1 elsewhere.
void weigh_takeovers(Demo& d, int iteration, const TakeoverWeighting& w);

// The training sequences of iterations 0 .. last, in iteration then (episode, agent) order.
std::vector<policies::Sequence> load_sequences(const std::string& dir, int last,
                                               const TakeoverWeighting& w = {});

}  // namespace swarmsim::dagger
