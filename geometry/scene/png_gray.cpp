#include "geometry/scene/png_gray.h"

#include <png.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace motionopt {
namespace {

// Refuses images that would take gigabytes before a byte of them is decoded.
constexpr std::uint64_t kMaxPixels = 16u << 20;

}  // namespace

GrayImage read_gray_png(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open the PNG file");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(file)),
                                         std::istreambuf_iterator<char>());
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()))
    throw std::runtime_error(path + ": not a readable PNG file (" + image.message + ")");
  const std::uint64_t pixels = std::uint64_t(image.width) * image.height;
  if (pixels == 0 || pixels > kMaxPixels) {
    png_image_free(&image);
    throw std::runtime_error(path + ": PNG of " + std::to_string(image.width) + " x " +
                             std::to_string(image.height) +
                             " pixels; expected at least one and at most 16 M pixels");
  }
  image.format = PNG_FORMAT_GRAY;
  GrayImage out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.pixels.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.pixels.data(), 0, nullptr)) {
    const std::string message = image.message;
    png_image_free(&image);
    throw std::runtime_error(path + ": corrupt PNG file (" + message + ")");
  }
  return out;
}

void write_gray_png(const GrayImage& image, const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_GRAY;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, image.pixels.data(), 0, nullptr))
    throw std::runtime_error(path + ": cannot encode the PNG (" + png.message + ")");
  std::vector<unsigned char> bytes(size);
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, image.pixels.data(), 0, nullptr))
    throw std::runtime_error(path + ": cannot encode the PNG (" + png.message + ")");
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(size));
    if (!out) throw std::runtime_error(path + ": cannot write the PNG");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace motionopt
