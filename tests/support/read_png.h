// Tests read many PNGs into images they already hold: media::readImage's Result unwrapped into
// an Image and a message, for ASSERT_TRUE(readPng(path, image, error)) << error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include "media/image.h"

namespace flurry::test {

inline bool unwrapImage(Result<media::Image> read, media::Image& image, std::string& error) {
  if (!read) {
    error = read.error().message;
    return false;
  }
  image = std::move(*read);
  return true;
}

inline bool readPng(const std::string& path, media::Image& image, std::string& error) {
  return unwrapImage(media::readImage(path), image, error);
}

inline bool decodePng(const std::uint8_t* bytes, std::size_t size, const std::string& name,
                      media::Image& image, std::string& error) {
  return unwrapImage(media::decodeImage(bytes, size, name), image, error);
}

}  // namespace flurry::test
