// RGBA8 images, PNG output (libpng at fast settings) and PNG input (stb_image).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "base/error.h"

namespace flurry::media {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // row-major from the top-left, 4 bytes a pixel
  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(std::size_t(w) * h * 4, 0) {}
  std::uint8_t* pixel(int x, int y) { return &rgba[(std::size_t(y) * width + x) * 4]; }
  const std::uint8_t* pixel(int x, int y) const { return &rgba[(std::size_t(y) * width + x) * 4]; }
};

// Writes PNG (compression level 1, SUB filter: ~4x faster than stb_image_write's defaults on
// busy frames) to "<path>.tmp-<pid>.<host>" and renames it onto path when complete. On failure
// leaves nothing under path: BadInput when the path cannot be written, Io when a write fails.
Status writePng(const Image& image, const std::string& path);

// Reads a PNG (any bit depth and colour type, through stb_image) as RGBA8. Unreadable naming
// the file when it is missing, no regular file, too large, or no PNG stb_image can decode.
Result<Image> readImage(const std::string& path);
// The same from a file's bytes in memory (the fuzz target's entry); `name` stands for the file
// in messages.
Result<Image> decodeImage(const std::uint8_t* bytes, std::size_t size, const std::string& name);

}  // namespace flurry::media
