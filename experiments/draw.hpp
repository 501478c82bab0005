// Drawing on 8-bit RGB images for `swarmsim render` and `swarmsim video`: a colour map for depth,
// box outlines, filled shapes, lines and a small bitmap font for time stamps.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/detector.hpp"

namespace swarmsim::experiments {

using Rgb = std::array<std::uint8_t, 3>;

// A row-major RGB image.
struct Canvas {
  int width = 0, height = 0;         // px
  std::vector<std::uint8_t> rgb;     // (height * width * 3)
  Canvas(int w, int h, Rgb fill);
  void put(int x, int y, const Rgb& c);  // ignores pixels outside
  void fill_rect(int x0, int y0, int x1, int y1, const Rgb& c);  // inclusive corners, clipped
  void fill_disc(double cx, double cy, double r, const Rgb& c);  // px centre and radius
  void circle(double cx, double cy, double r, const Rgb& c);     // 1 px outline
  void line(double x0, double y0, double x1, double y1, const Rgb& c);
  // Text in a 5 x 7 font scaled by `scale`, top-left corner at (x, y); knows digits, space,
  // . = : / - x and the letters of "t s agent seed" (others are left blank).
  void text(int x, int y, const std::string& s, const Rgb& c, int scale = 1);
  // Pastes `src` with its top-left corner at (x, y).
  void paste(const Canvas& src, int x, int y);
};

// Turbo colour map (Mikhailov 2019, polynomial fit), x in [0, 1].
void turbo(double x, std::uint8_t rgb[3]);

// Outline of a normalised box on an RGB image; columns wrap (boxes across a panorama's seam).
void draw_box(std::vector<std::uint8_t>& rgb, int w, int h, const engine::NormBox& b, const std::uint8_t colour[3]);

}  // namespace swarmsim::experiments
