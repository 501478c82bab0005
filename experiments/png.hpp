// PNG encoding (libpng) of 8-bit gray or RGB images, for `swarmsim render`.
#pragma once

#include <cstdint>
#include <string>

namespace swarmsim::experiments {

// The PNG file bytes of a row-major image with 1 (gray) or 3 (RGB) channels.
std::string encode_png(int width, int height, int channels, const std::uint8_t* pixels);

}  // namespace swarmsim::experiments
