#include "engine/detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "engine/render.hpp"
#include "engine/rng.hpp"

namespace swarmsim::engine {

namespace {

int find_root(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];  // path halving
  return a;
}

// The smaller label becomes the root, so labels do not depend on union order.
void unite(std::vector<int>& parent, int a, int b) {
  a = find_root(parent, a), b = find_root(parent, b);
  if (a < b) parent[b] = a;
  else if (b < a) parent[a] = b;
}

// Columns of one box twice: as they are, and with the left half moved past the right edge. In
// an image that wraps (a 360 deg panorama) the narrower of the two is the box's extent.
struct ColumnSpan {
  int x0 = 0, x1 = 0;  // px, plain columns
  int s0 = 0, s1 = 0;  // px, columns with x < width / 2 shifted by +width
  ColumnSpan(int x, int width) : x0(x), x1(x), s0(shift(x, width)), s1(s0) {}
  static int shift(int x, int width) { return x < width / 2 ? x + width : x; }
  void add(int x, int width) {
    x0 = std::min(x0, x), x1 = std::max(x1, x);
    s0 = std::min(s0, shift(x, width)), s1 = std::max(s1, shift(x, width));
  }
  void write(PixelBox& b, bool wrap_x) const {
    const bool shifted = wrap_x && s1 - s0 < x1 - x0;
    b.x0 = shifted ? s0 : x0, b.x1 = shifted ? s1 : x1;
  }
};

}  // namespace

std::vector<PixelBox> find_components(const std::uint8_t* gray, int width, int height,
                                      std::uint8_t value, int min_pixels, bool wrap_x) {
  // Per-thread scratch: detectors of different agents run concurrently. Only rows that hold
  // a drone pixel are labelled (and fully overwritten), so nothing needs clearing per frame.
  thread_local std::vector<int> label;
  thread_local std::vector<int> parent;
  thread_local std::vector<char> row_used;
  label.resize(static_cast<std::size_t>(width) * height);
  row_used.assign(static_cast<std::size_t>(height), 0);
  parent.clear();
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = gray + static_cast<std::size_t>(y) * width;
    if (!std::memchr(row, value, static_cast<std::size_t>(width))) continue;
    row_used[y] = 1;
    int* lrow = label.data() + static_cast<std::size_t>(y) * width;
    const int* lup = (y && row_used[y - 1]) ? lrow - width : nullptr;
    for (int x = 0; x < width; ++x) {
      if (row[x] != value) {
        lrow[x] = -1;
        continue;
      }
      const int left = x ? lrow[x - 1] : -1;
      const int up = lup ? lup[x] : -1;
      if (left < 0 && up < 0) {
        lrow[x] = static_cast<int>(parent.size());
        parent.push_back(lrow[x]);
      } else if (left >= 0 && up >= 0) {
        lrow[x] = std::min(left, up);
        unite(parent, left, up);
      } else {
        lrow[x] = std::max(left, up);
      }
    }
    if (wrap_x && width > 1 && lrow[0] >= 0 && lrow[width - 1] >= 0)
      unite(parent, lrow[0], lrow[width - 1]);
  }
  std::vector<int> slot(parent.size(), -1);  // root label -> index into boxes
  std::vector<PixelBox> boxes;
  std::vector<ColumnSpan> spans;
  for (int y = 0; y < height; ++y) {
    if (!row_used[y]) continue;
    for (int x = 0; x < width; ++x) {
      const int l = label[static_cast<std::size_t>(y) * width + x];
      if (l < 0) continue;
      const int root = find_root(parent, l);
      if (slot[root] < 0) {
        slot[root] = static_cast<int>(boxes.size());
        boxes.push_back({x, y, x, y, 0, y * width + x});
        spans.emplace_back(x, width);
      }
      PixelBox& b = boxes[slot[root]];
      spans[slot[root]].add(x, width);
      b.y1 = y;
      ++b.pixels;
    }
  }
  for (std::size_t k = 0; k < boxes.size(); ++k) spans[k].write(boxes[k], wrap_x);
  std::erase_if(boxes, [&](const PixelBox& b) { return b.pixels < min_pixels; });
  std::sort(boxes.begin(), boxes.end(), [](const PixelBox& a, const PixelBox& b) {
    return a.pixels != b.pixels ? a.pixels > b.pixels : a.first < b.first;
  });
  return boxes;
}

std::vector<PixelBox> id_boxes(const std::vector<int>& ids, int width, int height, bool wrap_x) {
  std::vector<PixelBox> by_id;
  std::vector<ColumnSpan> spans;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int id = ids[static_cast<std::size_t>(y) * width + x];
      if (id < 0) continue;
      if (id >= static_cast<int>(by_id.size())) {
        by_id.resize(id + 1);
        spans.resize(id + 1, ColumnSpan(0, width));
      }
      PixelBox& b = by_id[id];
      if (b.pixels == 0) {
        b = {x, y, x, y, 0, y * width + x};
        spans[id] = ColumnSpan(x, width);
      }
      spans[id].add(x, width);
      b.y1 = y;
      ++b.pixels;
    }
  }
  for (std::size_t k = 0; k < by_id.size(); ++k) spans[k].write(by_id[k], wrap_x);
  std::erase_if(by_id, [](const PixelBox& b) { return b.pixels == 0; });
  return by_id;
}

void normalise_box(const PixelBox& b, int width, int height, float out[4]) {
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  const float cx = 0.5f * static_cast<float>(b.x0 + b.x1 + 1) / w;
  out[0] = cx < 1.0f ? cx : cx - 1.0f;  // a box across a wrapping image's seam
  out[1] = 0.5f * static_cast<float>(b.y0 + b.y1 + 1) / h;
  out[2] = static_cast<float>(b.x1 - b.x0 + 1) / w;
  out[3] = static_cast<float>(b.y1 - b.y0 + 1) / h;
}

double box_iou(const NormBox& a, const NormBox& b) {
  auto overlap = [](double ca, double sa, double cb, double sb) {
    return std::max(0.0, std::min(ca + sa / 2, cb + sb / 2) - std::max(ca - sa / 2, cb - sb / 2));
  };
  // x is periodic in a wrapping image; in any other, boxes one image-width apart cannot overlap.
  double ox = 0;
  for (double shift : {-1.0, 0.0, 1.0}) ox = std::max(ox, overlap(a[0], a[2], b[0] + shift, b[2]));
  const double inter = ox * overlap(a[1], a[3], b[1], b[3]);
  const double uni = double(a[2]) * a[3] + double(b[2]) * b[3] - inter;
  return uni > 0 ? inter / uni : 0.0;
}

DetectionScore score_detections(const float* boxes, int count, const std::vector<NormBox>& truth,
                                double min_iou) {
  DetectionScore s;
  s.detections = count;
  s.truths = static_cast<int>(truth.size());
  std::vector<char> used(truth.size(), 0);
  for (int k = 0; k < count; ++k) {
    const NormBox det{boxes[4 * k], boxes[4 * k + 1], boxes[4 * k + 2], boxes[4 * k + 3]};
    int best = -1;
    double best_iou = min_iou;
    for (std::size_t t = 0; t < truth.size(); ++t) {
      const double iou = used[t] ? 0.0 : box_iou(det, truth[t]);
      if (iou >= best_iou) best = static_cast<int>(t), best_iou = iou;
    }
    if (best >= 0) used[best] = 1, ++s.true_positives;
  }
  return s;
}

void detect_agent(const Model& m, Data& d, int i) {
  const auto& s = m.cfg.sensors;
  const int width = s.gray.width, height = s.gray.height, k_max = s.max_detections;
  const std::vector<PixelBox> comps = find_components(gray_of(m, std::as_const(d), i).data(), width, height,
                                                      render_drone_gray(*d.world->render), s.min_box_pixels,
                                                      s.gray.wraps());
  const std::span<float> out = detection_slots(m, d, i);
  std::fill(out.begin(), out.end(), 0.0f);
  const RngKey key{d.seed, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(d.step),
                   Stream::kDetection};
  // Draw indices: dropout uses uniform(c), jitter normal(kJitterBase + 4c + axis); disjoint.
  constexpr std::uint64_t kJitterBase = 1u << 20;
  int count = 0;
  for (std::size_t c = 0; c < comps.size() && count < k_max; ++c) {
    if (s.detection_dropout > 0 && uniform(key, c) < s.detection_dropout) continue;
    float* box = out.data() + kBoxSize * count;
    normalise_box(comps[c], width, height, box);
    if (s.box_jitter > 0) {
      for (int a = 0; a < kBoxSize; ++a) {
        const double j = s.box_jitter * normal(key, kJitterBase + 4 * c + a);
        const float v = static_cast<float>(box[a] + j);
        box[a] = a == 0 && s.gray.wraps() ? v - std::floor(v) : std::clamp(v, 0.0f, 1.0f);
      }
    }
    ++count;
  }
  d.detection_count[i] = count;
}

}  // namespace swarmsim::engine
