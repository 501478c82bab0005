// Drone detector on the gray frame (stand-in for the paper's YOLOv7-tiny): connected
// components of drone-gray pixels, the per-agent detection stage of observe(), and the scoring
// of its boxes against ground truth.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/data.hpp"
#include "engine/model.hpp"

namespace swarmsim::engine {

// Inclusive pixel bounds of one component. In an image that wraps horizontally, a box across the
// seam ends past the right edge: x1 >= width, its columns x1 - width and below are on the left.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // px, x0 <= x1 < 2 * width
  int pixels = 0;                      // px in the component
  int first = 0;                       // raster index of its first pixel (a unique tie-break)
};

// 4-connected components of pixels equal to `value` with at least `min_pixels` pixels, largest
// first, ties by first pixel in raster order. Two-pass union-find: deterministic. `wrap_x`: the
// image is a 360 deg panorama, its first and last columns are neighbours.
std::vector<PixelBox> find_components(const std::uint8_t* gray, int width, int height,
                                      std::uint8_t value, int min_pixels, bool wrap_x = false);

// Bounding box of the pixels of every id >= 0 in `ids` (width * height), ascending id; with
// `wrap_x`, the narrower of the box as it is and the box across the seam.
std::vector<PixelBox> id_boxes(const std::vector<int>& ids, int width, int height,
                               bool wrap_x = false);

// Fills d.detections and d.detection_count of agent i from its gray frame: the K largest
// components of drone gray, with the sensors' dropout and box jitter drawn from the counter RNG.
void detect_agent(const Model& m, Data& d, int i);

// [x, y, size_x, size_y] normalised to the image, (x, y) the box centre; x in [0, 1) also for a
// box across the seam.
void normalise_box(const PixelBox& b, int width, int height, float out[4]);

using NormBox = std::array<float, 4>;  // [x, y, size_x, size_y] in [0, 1]
double box_iou(const NormBox& a, const NormBox& b);

// Counts for precision and recall; sums over frames by adding fields.
struct DetectionScore {
  int true_positives = 0;
  int detections = 0;
  int truths = 0;
  double precision() const { return detections ? double(true_positives) / detections : 1.0; }
  double recall() const { return truths ? double(true_positives) / truths : 1.0; }
  DetectionScore& operator+=(const DetectionScore& o) {
    true_positives += o.true_positives, detections += o.detections, truths += o.truths;
    return *this;
  }
};

// Greedy matching in detection order: a detection is true when its best unmatched truth has
// IoU >= min_iou.
DetectionScore score_detections(const float* boxes, int count, const std::vector<NormBox>& truth,
                                double min_iou = 0.5);

}  // namespace swarmsim::engine
