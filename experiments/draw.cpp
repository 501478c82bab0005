#include "experiments/draw.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace swarmsim::experiments {

namespace {

// 5 x 7 glyphs, one byte per row, bit 4 the leftmost column.
const std::map<char, std::array<std::uint8_t, 7>>& glyphs() {
  static const std::map<char, std::array<std::uint8_t, 7>> g = {
      {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
      {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
      {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
      {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
      {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
      {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
      {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}}, {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
      {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}}, {'x', {0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11}},
      {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}}, {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}},
      {'a', {0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F}}, {'g', {0x00, 0x0F, 0x11, 0x11, 0x0F, 0x01, 0x0E}},
      {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}}, {'n', {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11}},
      {'d', {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F}},
  };
  return g;
}

}  // namespace

Canvas::Canvas(int w, int h, Rgb fill) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3) {
  for (std::size_t p = 0; p < rgb.size(); p += 3) std::copy(fill.begin(), fill.end(), rgb.begin() + p);
}

void Canvas::put(int x, int y, const Rgb& c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  std::copy(c.begin(), c.end(), rgb.begin() + 3 * (static_cast<std::size_t>(y) * width + x));
}

void Canvas::fill_rect(int x0, int y0, int x1, int y1, const Rgb& c) {
  for (int y = std::max(y0, 0); y <= std::min(y1, height - 1); ++y)
    for (int x = std::max(x0, 0); x <= std::min(x1, width - 1); ++x) put(x, y, c);
}

void Canvas::fill_disc(double cx, double cy, double r, const Rgb& c) {
  for (int y = static_cast<int>(std::floor(cy - r)); y <= static_cast<int>(std::ceil(cy + r)); ++y)
    for (int x = static_cast<int>(std::floor(cx - r)); x <= static_cast<int>(std::ceil(cx + r)); ++x)
      if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) <= r) put(x, y, c);
}

void Canvas::circle(double cx, double cy, double r, const Rgb& c) {
  const int steps = std::max(16, static_cast<int>(2 * M_PI * r));
  for (int k = 0; k < steps; ++k) {
    const double a = 2 * M_PI * k / steps;
    put(static_cast<int>(std::floor(cx + r * std::cos(a))), static_cast<int>(std::floor(cy + r * std::sin(a))), c);
  }
}

void Canvas::line(double x0, double y0, double x1, double y1, const Rgb& c) {
  const int steps = std::max(1, static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))));
  for (int k = 0; k <= steps; ++k) {
    const double f = static_cast<double>(k) / steps;
    put(static_cast<int>(std::floor(x0 + f * (x1 - x0))), static_cast<int>(std::floor(y0 + f * (y1 - y0))), c);
  }
}

void Canvas::text(int x, int y, const std::string& s, const Rgb& c, int scale) {
  for (std::size_t k = 0; k < s.size(); ++k) {
    const auto it = glyphs().find(s[k]);
    if (it == glyphs().end()) continue;
    const int gx = x + static_cast<int>(k) * 6 * scale;
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col)
        if (it->second[row] & (0x10 >> col))
          fill_rect(gx + col * scale, y + row * scale, gx + (col + 1) * scale - 1, y + (row + 1) * scale - 1, c);
  }
}

void Canvas::paste(const Canvas& src, int x, int y) {
  for (int sy = 0; sy < src.height; ++sy)
    for (int sx = 0; sx < src.width; ++sx) {
      const std::uint8_t* p = &src.rgb[3 * (static_cast<std::size_t>(sy) * src.width + sx)];
      put(x + sx, y + sy, {p[0], p[1], p[2]});
    }
}

void turbo(double x, std::uint8_t rgb[3]) {
  x = std::clamp(x, 0.0, 1.0);
  const double r = 0.13572138 + x * (4.61539260 + x * (-42.66032258 + x * (132.13108234 + x * (-152.94239396 + x * 59.28637943))));
  const double g = 0.09140261 + x * (2.19418839 + x * (4.84296658 + x * (-14.18503333 + x * (4.27729857 + x * 2.82956604))));
  const double b = 0.10667330 + x * (12.64194608 + x * (-60.58204836 + x * (110.36276771 + x * (-89.90310912 + x * 27.34824973))));
  for (int c = 0; c < 3; ++c)
    rgb[c] = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(c == 0 ? r : c == 1 ? g : b, 0.0, 1.0)));
}

void draw_box(std::vector<std::uint8_t>& rgb, int w, int h, const engine::NormBox& b, const std::uint8_t colour[3]) {
  const int x0 = static_cast<int>(std::floor((b[0] - b[2] / 2) * w));
  const int x1 = std::max(x0, static_cast<int>(std::ceil((b[0] + b[2] / 2) * w)) - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor((b[1] - b[3] / 2) * h)), 0, h - 1);
  const int y1 = std::clamp(static_cast<int>(std::ceil((b[1] + b[3] / 2) * h)) - 1, 0, h - 1);
  auto put = [&](int x, int y) {
    x = (x % w + w) % w;
    std::copy(colour, colour + 3, rgb.begin() + 3 * (static_cast<std::size_t>(y) * w + x));
  };
  for (int x = x0; x <= x1; ++x) put(x, y0), put(x, y1);
  for (int y = y0; y <= y1; ++y) put(x0, y), put(x1, y);
}

}  // namespace swarmsim::experiments
