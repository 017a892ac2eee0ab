#pragma once
// An 8-bit RGB picture read from a PNG with libpng's simplified API, for tests that look at
// what duet drew (render's frames, the live view's screenshot). Link PkgConfig::DUET_TEST_LIBPNG.
#include <png.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace duet::test {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< row-major, 3 bytes a pixel, top row first
  std::array<std::uint8_t, 3> at(int x, int y) const {
    const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/// The picture, or an Image with empty rgb when the file is not a readable PNG.
inline Image readPng(const std::filesystem::path& path) {
  Image im;
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) return im;
  png.format = PNG_FORMAT_RGB;
  im.width = int(png.width);
  im.height = int(png.height);
  im.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, im.rgb.data(), 0, nullptr)) im.rgb.clear();
  return im;
}

}  // namespace duet::test
