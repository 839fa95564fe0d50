// 8-bit grey PNG images (libpng's simplified API: any PNG, colour converted to grey), as
// MuJoCo reads an hfield's PNG.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace motionopt {

struct GrayImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row-major, the image's top row first
};

// Throws std::runtime_error "<path>: <what>" for a missing, unreadable or corrupt file and
// for images over 16 M pixels. libpng prints nothing.
GrayImage read_gray_png(const std::string& path);
// Writes `image` as an 8-bit grey PNG (through a temporary file renamed into place). Throws
// std::runtime_error naming the file on failure.
void write_gray_png(const GrayImage& image, const std::string& path);

}  // namespace motionopt
