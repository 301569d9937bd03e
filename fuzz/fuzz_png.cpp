// The image reader of `flurry compare` (stb_image through media::decodeImage) on arbitrary
// bytes: an image or an error naming the input, never a crash or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "media/image.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const flurry::Result<flurry::media::Image> image =
      flurry::media::decodeImage(data, size, "fuzz.png");
  if (image) {
    // compare's loops trust width x height x 4 bytes (ASan checks the copy out of stb_image).
    const std::size_t expected = std::size_t(image->width) * std::size_t(image->height) * 4;
    if (image->width <= 0 || image->height <= 0 || image->rgba.size() != expected) std::abort();
    return 0;
  }
  if (image.error().message.rfind("fuzz.png: ", 0) != 0) {
    std::fprintf(stderr, "fuzz_png: error without the input's name: '%s'\n",
                 image.error().message.c_str());
    std::abort();
  }
  return 0;
}
