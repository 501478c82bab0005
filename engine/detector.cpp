#include "engine/detector.hpp"

#include <algorithm>
#include <cstring>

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

}  // namespace

std::vector<PixelBox> find_components(const std::uint8_t* gray, int width, int height,
                                      std::uint8_t value, int min_pixels) {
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
  }
  std::vector<int> slot(parent.size(), -1);  // root label -> index into boxes
  std::vector<PixelBox> boxes;
  for (int y = 0; y < height; ++y) {
    if (!row_used[y]) continue;
    for (int x = 0; x < width; ++x) {
      const int l = label[static_cast<std::size_t>(y) * width + x];
      if (l < 0) continue;
      const int root = find_root(parent, l);
      if (slot[root] < 0) {
        slot[root] = static_cast<int>(boxes.size());
        boxes.push_back({x, y, x, y, 0, y * width + x});
      }
      PixelBox& b = boxes[slot[root]];
      b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x), b.y1 = y;
      ++b.pixels;
    }
  }
  std::erase_if(boxes, [&](const PixelBox& b) { return b.pixels < min_pixels; });
  std::sort(boxes.begin(), boxes.end(), [](const PixelBox& a, const PixelBox& b) {
    return a.pixels != b.pixels ? a.pixels > b.pixels : a.first < b.first;
  });
  return boxes;
}

std::vector<PixelBox> id_boxes(const std::vector<int>& ids, int width, int height) {
  std::vector<PixelBox> by_id;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int id = ids[static_cast<std::size_t>(y) * width + x];
      if (id < 0) continue;
      if (id >= static_cast<int>(by_id.size())) by_id.resize(id + 1);
      PixelBox& b = by_id[id];
      if (b.pixels == 0) b = {x, y, x, y, 0, y * width + x};
      b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x), b.y1 = y;
      ++b.pixels;
    }
  }
  std::erase_if(by_id, [](const PixelBox& b) { return b.pixels == 0; });
  return by_id;
}

void normalise_box(const PixelBox& b, int width, int height, float out[4]) {
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  out[0] = 0.5f * static_cast<float>(b.x0 + b.x1 + 1) / w;
  out[1] = 0.5f * static_cast<float>(b.y0 + b.y1 + 1) / h;
  out[2] = static_cast<float>(b.x1 - b.x0 + 1) / w;
  out[3] = static_cast<float>(b.y1 - b.y0 + 1) / h;
}

double box_iou(const NormBox& a, const NormBox& b) {
  auto overlap = [](double ca, double sa, double cb, double sb) {
    return std::max(0.0, std::min(ca + sa / 2, cb + sb / 2) - std::max(ca - sa / 2, cb - sb / 2));
  };
  const double inter = overlap(a[0], a[2], b[0], b[2]) * overlap(a[1], a[3], b[1], b[3]);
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

}  // namespace swarmsim::engine
