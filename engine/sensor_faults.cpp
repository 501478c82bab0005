#include "engine/sensor_faults.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "engine/rng.hpp"

namespace swarmsim::engine {

namespace {

RngKey key(const Data& d, int i, Stream s) {
  return {d.seed, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(d.step), s};
}

// Draws from a Poisson distribution of mean `mean` by inverting its CDF at uniform(k, 0).
int poisson(const RngKey& k, double mean) {
  const double u = uniform(k, 0);
  double p = std::exp(-mean), cdf = p;
  int n = 0;
  while (u >= cdf && p > 0) {
    ++n;
    p *= mean / n;
    cdf += p;
  }
  return n;
}

// Agent i's part of slot `slot` of `all`: slots of n agents' buffers of per_agent elements each.
template <class T>
std::span<T> slice(std::vector<T>& all, std::size_t per_agent, int n, int slot, int i) {
  return {all.data() + (std::size_t(slot) * n + i) * per_agent, per_agent};
}

}  // namespace

bool frame_dropped(const Model& m, const Data& d, int i) {
  const double p = m.cfg.faults.frame_drop;
  return p > 0 && d.step > 0 && uniform(key(d, i, Stream::kFrameDrop)) < p;
}

void corrupt_frame(const Model& m, Data& d, int i) {
  const auto& f = m.cfg.faults;
  if (f.false_positives > 0) {
    constexpr double kMinSize = 0.01, kMaxSize = 0.05;  // of the image, per axis: a distant drone's box
    const RngKey k = key(d, i, Stream::kFalseBox);
    const std::span<float> slots = detection_slots(m, d, i);
    const int free = m.cfg.sensors.max_detections - d.detection_count[i];
    const int extra = std::min(poisson(k, f.false_positives), free);
    for (int b = 0; b < extra; ++b) {
      float* box = slots.data() + kBoxSize * (d.detection_count[i] + b);
      box[0] = static_cast<float>(uniform(k, 1 + 4 * b));
      box[1] = static_cast<float>(uniform(k, 2 + 4 * b));
      box[2] = static_cast<float>(kMinSize + (kMaxSize - kMinSize) * uniform(k, 3 + 4 * b));
      box[3] = static_cast<float>(kMinSize + (kMaxSize - kMinSize) * uniform(k, 4 + 4 * b));
    }
    d.detection_count[i] += extra;
  }
  if (f.depth_dropout > 0) {
    const RngKey k = key(d, i, Stream::kDepthDropout);
    const std::span<float> depth = depth_of(m, d, i);
    for (std::size_t p = 0; p < depth.size(); ++p)
      if (uniform(k, p) < f.depth_dropout) depth[p] = 0.0f;
  }
}

void delay_frames(const Model& m, Data& d, int i, bool dropped) {
  const int latency = m.cfg.faults.frame_latency;
  if (latency == 0) return;
  const std::span<std::uint8_t> gray = gray_of(m, d, i);
  const std::span<float> depth = depth_of(m, d, i), boxes = detection_slots(m, d, i);
  const auto late = [&](int slot) {
    return std::tuple{slice(d.late.gray, gray.size(), d.n, slot, i), slice(d.late.depth, depth.size(), d.n, slot, i),
                      slice(d.late.boxes, boxes.size(), d.n, slot, i), &d.late.count[std::size_t(slot) * d.n + i]};
  };
  if (d.step == 0) {  // until L captures exist, the first one is seen
    for (int s = 0; s < latency; ++s) {
      auto [g, z, b, c] = late(s);
      std::ranges::copy(gray, g.begin()), std::ranges::copy(depth, z.begin()), std::ranges::copy(boxes, b.begin());
      *c = d.detection_count[i];
    }
  } else if (dropped) {  // this tick's capture repeats the last one
    auto [g, z, b, c] = late((d.step - 1) % latency);
    std::ranges::copy(g, gray.begin()), std::ranges::copy(z, depth.begin()), std::ranges::copy(b, boxes.begin());
    d.detection_count[i] = *c;
  }
  auto [g, z, b, c] = late(d.step % latency);
  std::swap_ranges(gray.begin(), gray.end(), g.begin());
  std::swap_ranges(depth.begin(), depth.end(), z.begin());
  std::swap_ranges(boxes.begin(), boxes.end(), b.begin());
  std::swap(d.detection_count[i], *c);
}

Vec3 delayed_action(const Model& m, Data& d, int i) {
  const int latency = m.cfg.faults.command_latency;
  if (latency == 0) return d.action[i];
  Vec3& slot = d.queued[std::size_t(d.step % latency) * d.n + i];
  const Vec3 executed = slot;
  slot = d.action[i];
  return executed;
}

}  // namespace swarmsim::engine
